"""``wavebody.Field``: the wave field a solve computes besides the loads.

Points of the fluid (a list, a horizontal grid, or both), the run-up along every waterline and the
pressures on the hull's panels; the totals include the waves the body radiates as it moves when the
RAOs are known (:mod:`wavebody.post.field_totals`).

Example
-------
>>> import numpy as np
>>> import wavebody as wb
>>> body = wb.FloatingBody(wb.shapes.vertical_cylinder(radius=1.0, draft=1.0, panels=200), dofs=["Heave"])
>>> field = wb.Field(grid={"x": (-4.0, 4.0, 9), "y": (-4.0, 4.0, 9), "z": 0.0})
>>> ds = wb.solve(body, omega=[1.5], field=field)
>>> ds.free_surface_elevation.shape, ds.attrs["field_grid"].tolist()
((1, 1, 81), [9, 9])
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from wavebody.errors import InputError
from wavebody.mesh.mesh import Mesh

if TYPE_CHECKING:
    from wavebody.post.field import FieldRequest

__all__ = ["Field", "check_field_points", "field_entries", "rigid_vertical_displacement"]


@dataclass(frozen=True)
class Field:
    """What to compute of the wave field (all per metre of incident wave amplitude).

    Parameters
    ----------
    points : (m, 3) float, optional
        Points of the fluid (m), z <= 0 (and above the sea bed); one inside a body is refused.
    grid : mapping, optional
        ``{"x": (start, stop, num), "y": (start, stop, num), "z": z0}`` (m; ``x`` and ``y`` may be
        mappings with those keys): a horizontal grid at z = z0 (default 0, the free surface);
        its points inside a body get NaN. The grid's points come first, x varying fastest
        (point index iy * nx + ix), then ``points``.
    velocity : bool
        Also the fluid velocity at the points (central differences of the potential; costs six
        more evaluations per point).
    runup : bool
        The free-surface elevation along each body's waterline, relative to the hull's motion.
    hull_pressure : bool
        The pressure on every hull panel (``panel_pressure*`` variables; large).
    """

    points: Any = ()
    grid: Mapping | None = None
    velocity: bool = False
    runup: bool = True
    hull_pressure: bool = False

    def __post_init__(self) -> None:
        pts = np.asarray(self.points if self.points is not None else (), dtype=float)
        if pts.size and (pts.ndim != 2 or pts.shape[1] != 3):
            raise InputError(f"field points: expected a list of [x, y, z] points, got an array of shape {pts.shape}")
        object.__setattr__(self, "points", pts.reshape(-1, 3))
        if self.grid is not None:
            object.__setattr__(self, "grid", _checked_grid(self.grid))
        for name in ("velocity", "runup", "hull_pressure"):
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise InputError(f"field {name} = {getattr(self, name)!r}: must be true or false")

    @property
    def grid_shape(self) -> tuple[int, int] | None:
        """(nx, ny) of the grid, or None."""
        if self.grid is None:
            return None
        return int(self.grid["x"][2]), int(self.grid["y"][2])

    @property
    def all_points(self) -> np.ndarray:
        """(m, 3) every point: the grid's (x fastest), then the listed ones."""
        parts = []
        if self.grid is not None:
            x = np.linspace(*self.grid["x"][:2], int(self.grid["x"][2]))
            y = np.linspace(*self.grid["y"][:2], int(self.grid["y"][2]))
            gx, gy = np.meshgrid(x, y)
            parts.append(np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, float(self.grid["z"]))], axis=1))
        parts.append(self.points)
        return np.concatenate(parts)

    def request(self) -> FieldRequest:
        """The sweep's request (:class:`wavebody.post.field.FieldRequest`)."""
        from wavebody.post.field import FieldRequest  # the kernels' module: numba only when solving

        return FieldRequest(points=self.all_points, gradient=bool(self.velocity), waterline=bool(self.runup),
                            hull=bool(self.hull_pressure))


def _checked_grid(grid: Mapping) -> dict:
    if not isinstance(grid, Mapping):
        raise InputError(f"field grid = {grid!r}: must be a table with keys x, y and z")
    unknown = sorted(set(grid) - {"x", "y", "z"})
    if unknown:
        raise InputError(f"field grid: unknown keys {unknown}; allowed: x, y, z")
    out: dict[str, Any] = {"z": grid.get("z", 0.0)}
    for axis in ("x", "y"):
        if axis not in grid:
            raise InputError(f"field grid: '{axis}' is missing (give {{ start, stop, num }})")
        spec = grid[axis]
        if isinstance(spec, Mapping):
            missing = [k for k in ("start", "stop", "num") if k not in spec]
            if missing or set(spec) - {"start", "stop", "num"}:
                raise InputError(f"field grid {axis} = {dict(spec)}: give exactly start, stop and num")
            spec = (spec["start"], spec["stop"], spec["num"])
        try:
            start, stop, num = spec
            start, stop = float(start), float(stop)
        except (TypeError, ValueError):
            raise InputError(f"field grid {axis} = {spec!r}: give (start, stop, num)") from None
        if isinstance(num, bool) or not float(num).is_integer() or int(num) < 1 or not np.isfinite(start + stop):
            raise InputError(f"field grid {axis} = {spec!r}: start and stop must be finite and num a positive integer")
        out[axis] = (start, stop, int(num))
    try:
        out["z"] = float(out["z"])
    except (TypeError, ValueError):
        raise InputError(f"field grid z = {out['z']!r}: must be a number (m)") from None
    if out["z"] > 0:
        raise InputError(f"field grid z = {out['z']} m: must be <= 0 (in the water)")
    return out


def check_field_points(field: Field, hull: Mesh, names: Sequence[str] = ()) -> None:
    """Refuse a listed point inside a body (a grid's may be: they get NaN).

    Raises
    ------
    InputError
        Naming the first listed point inside the hull (or one of its bodies' ``names``).
    """
    if not field.points.shape[0]:
        return
    from wavebody.bem.field_sums import solid_angles
    from wavebody.bem.panels import PanelArrays
    from wavebody.post.field import INSIDE_ANGLE

    angle = solid_angles(field.points, PanelArrays.from_mesh(hull))
    inside = np.abs(angle) > INSIDE_ANGLE
    if np.any(inside):
        i = int(np.flatnonzero(inside)[0])
        where = f"one of the bodies {list(names)}" if len(names) > 1 else f"the body '{hull.name}'"
        raise InputError(f"field point {i} = {field.points[i].tolist()} m is inside {where}: field values exist "
                         "in the water only")


def rigid_vertical_displacement(points: np.ndarray, dofs: Sequence[str], rotation_center) -> np.ndarray:
    """(n_dof, w) vertical displacement (m per m or rad) of rigid-body DOFs at ``points`` (w, 3):
    heave 1, roll y - y_c, pitch -(x - x_c), the others 0."""
    pts = np.asarray(points, dtype=float)
    c = np.asarray(rotation_center, dtype=float)
    rows = {"Heave": np.ones(len(pts)), "Roll": pts[:, 1] - c[1], "Pitch": -(pts[:, 0] - c[0])}
    return np.array([rows.get(d, np.zeros(len(pts))) for d in dofs]).reshape(len(dofs), len(pts))


def field_entries(raw, rao: np.ndarray | None, field: Field, *, modes=None, rotation_center=(0.0, 0.0, 0.0),
                  body_names: Sequence[str] = ()) -> tuple[dict, dict]:
    """The dataset entries and attributes of the wave field of a solve.

    Parameters
    ----------
    raw : RawResults
        The sweep's results, with the potentials ``field`` asked for.
    rao : (n_omega, n_dir, n_dof) complex or None
        The motions; without them the body is held fixed.
    field : Field
    modes : ModeSet, optional
        The DOFs of several bodies or generalized modes (their displacements give the run-up
        relative to the hull); otherwise the rigid DOFs of ``raw`` about ``rotation_center``.
    body_names : sequence of str
        The bodies' names (one body: its name labels every waterline point).

    Returns
    -------
    entries : dict
        ``{name: (dims, values)}`` for :func:`wavebody.dataset.builder.build_dataset`.
    attrs : dict
        ``field_grid`` = [nx, ny] and ``field_grid_z`` (m) when the points come from a grid.
    """
    from wavebody.post.field_totals import field_totals

    displacement, owner = None, None
    if raw.waterline_points is not None:
        pts = np.asarray(raw.waterline_points, dtype=float)
        if modes is not None:
            owner = modes.owner(pts)
            displacement = modes.displacements(pts, owner)[:, :, 2].T
        else:
            displacement = rigid_vertical_displacement(pts, raw.dofs, rotation_center)
    entries = field_totals(raw, rao, displacement)
    if raw.waterline_points is not None and body_names:
        labels = np.array(list(body_names), dtype=object)
        which = owner if owner is not None else np.zeros(len(raw.waterline_points), dtype=int)
        entries["waterline_body"] = (("waterline_point",), labels[which].astype(str))
    attrs = {}
    if field.grid_shape is not None:
        attrs["field_grid"] = np.array(field.grid_shape, dtype=np.int64)
        attrs["field_grid_z"] = float(field.grid["z"])
    return entries, attrs
