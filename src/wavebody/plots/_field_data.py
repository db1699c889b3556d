"""What the field figures read off a results dataset and the hull meshes: the chosen frequency and
heading, the grid of field points, the waterlines and the waterplane centroids.

Pure numpy and xarray (no matplotlib), so that it is tested without drawing.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from wavebody.errors import InputError
from wavebody.mesh.clipping import waterline_segments
from wavebody.mesh.mesh import Mesh

Meshes = Mesh | Sequence[Mesh] | Mapping[str, Mesh] | None


def nearest_index(values: np.ndarray, value: float | None, *, name: str, unit: str, angle: bool = False) -> int:
    """Index of the entry of ``values`` nearest to ``value`` (the only one when ``value`` is None).

    Headings (``angle=True``) are compared modulo 2 pi.
    """
    values = np.asarray(values, dtype=float).reshape(-1)
    if value is None:
        if values.size != 1:
            raise InputError(f"{name}: the dataset has {values.size} values ({unit}); pass {name}= to choose one")
        return 0
    value = float(value)
    if angle:
        distance = np.abs(np.angle(np.exp(1j * (values - value))))
    else:
        distance = np.abs(values - value)
        distance[np.isnan(distance)] = np.inf
        if np.isinf(value):  # inf - inf is NaN: the infinite frequency is nearest to inf
            distance = np.where(values == value, 0.0, np.inf)
    if not np.isfinite(distance).any():
        raise InputError(f"{name} = {value:g} {unit}: not among the dataset's values {values.tolist()}")
    return int(np.argmin(distance))


def selection(ds: xr.Dataset, omega: float | None, wave_direction: float | None) -> tuple[int, int]:
    """(omega index, wave_direction index) nearest to the requested frequency (rad/s) and heading (rad)."""
    i = nearest_index(ds["omega"].values, omega, name="omega", unit="rad/s")
    j = nearest_index(ds["wave_direction"].values, wave_direction, name="wave_direction", unit="rad", angle=True)
    return i, j


def field_variable(ds: xr.Dataset, name: str) -> xr.DataArray:
    """``ds[name]`` as (omega, wave_direction, point), with a message naming what is missing."""
    if name not in ds:
        raise InputError(f"the dataset has no '{name}' variable: ask for field values ([field] in the case file)")
    var = ds[name]
    point = "field_point" if "field_point" in var.dims else "waterline_point"
    return var.transpose("omega", "wave_direction", point, ...)


def grid(ds: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    """The x (nx,) and y (ny,) coordinates (m) of the grid of field points (the first nx * ny
    points, index iy * nx + ix), from the ``field_grid`` = [nx, ny] attribute."""
    if "field_grid" not in ds.attrs:
        raise InputError("the dataset's field points are not a grid (no 'field_grid' attribute): a map needs one "
                         "(grid = {x = ..., y = ...} in [field])")
    nx, ny = (int(n) for n in np.asarray(ds.attrs["field_grid"]).reshape(-1)[:2])
    n_points = ds.sizes.get("field_point", 0)
    if nx < 1 or ny < 1 or nx * ny > n_points:
        raise InputError(f"field_grid = [{nx}, {ny}] does not fit the dataset's {n_points} field points")
    x = np.asarray(ds["field_x"].values, dtype=float)[: nx * ny].reshape(ny, nx)
    y = np.asarray(ds["field_y"].values, dtype=float)[: nx * ny].reshape(ny, nx)
    return x[0].copy(), y[:, 0].copy()


def grid_values(ds: xr.Dataset, name: str, i: int, j: int) -> np.ndarray:
    """(ny, nx) complex values of the field variable ``name`` on the grid at omega index ``i`` and
    heading index ``j``; NaN (a point inside a body) stays NaN."""
    x, y = grid(ds)
    values = np.asarray(field_variable(ds, name).values[i, j], dtype=complex)
    return values[: x.size * y.size].reshape(y.size, x.size)


def mesh_list(meshes: Meshes) -> list[tuple[str, Mesh]]:
    """(name, mesh) pairs from one mesh, a sequence of meshes or a mapping name -> mesh."""
    if meshes is None:
        return []
    if isinstance(meshes, Mesh):
        return [(meshes.name, meshes)]
    if isinstance(meshes, Mapping):
        items = [(str(k), m) for k, m in meshes.items()]
    else:
        items = [(getattr(m, "name", ""), m) for m in meshes]
    for name, m in items:
        if not isinstance(m, Mesh):
            raise InputError(f"meshes: expected wavebody.mesh.mesh.Mesh objects, got {type(m).__name__} for {name!r}")
    return items


def waterlines(meshes: Meshes) -> list[tuple[str, np.ndarray]]:
    """(name, (n, 2, 2) segments) of each mesh's waterline: its boundary edges on z = 0, in x, y (m)."""
    return [(name, waterline_segments(m)[:, :, :2]) for name, m in mesh_list(meshes)]


def waterplane_centroid(segments: np.ndarray) -> np.ndarray | None:
    """Centroid (x, y) in m of the area that closed waterline ``segments`` (n, 2, 2) enclose, or the
    mean of the segments' midpoints when they enclose no area (None without segments).

    Green's theorem on the segments summed: each loop's orientation is the same (as the panels
    traverse them), and the centroid's ratio does not depend on it.
    """
    seg = np.asarray(segments, dtype=float)
    if seg.size == 0:
        return None
    (x0, y0), (x1, y1) = seg[:, 0].T, seg[:, 1].T
    cross = x0 * y1 - x1 * y0
    area = 0.5 * cross.sum()
    scale = float(np.ptp(seg[..., 0]) * np.ptp(seg[..., 1]))
    if abs(area) <= 1e-9 * max(scale, 1e-300):
        return seg.mean(axis=(0, 1))
    return np.array([((x0 + x1) * cross).sum(), ((y0 + y1) * cross).sum()]) / (6.0 * area)


def waterline_bodies(ds: xr.Dataset) -> list[str]:
    """The body names of the waterline points, in order of first appearance (one unnamed body
    when the dataset has no ``waterline_body``)."""
    if "waterline_body" not in ds.variables:
        return ["body"]
    names = [str(b) for b in np.asarray(ds["waterline_body"].values).reshape(-1)]
    return list(dict.fromkeys(names))


def body_points(ds: xr.Dataset, body: str) -> np.ndarray:
    """Indices of the waterline points of ``body``."""
    n = ds.sizes["waterline_point"]
    if "waterline_body" not in ds.variables:
        return np.arange(n)
    names = np.array([str(b) for b in np.asarray(ds["waterline_body"].values).reshape(-1)])
    return np.flatnonzero(names == body)


def body_mesh(meshes: Meshes, body: str, n_bodies: int) -> Mesh | None:
    """The mesh of ``body``: the one of that name, or the only mesh when there is one body."""
    items = mesh_list(meshes)
    for name, m in items:
        if name == body:
            return m
    if n_bodies == 1 and len(items) == 1:
        return items[0][1]
    return None
