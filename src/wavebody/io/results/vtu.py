"""Hull pressures as VTK XML unstructured-grid files (``.vtu``) that ParaView opens, through meshio.

Two kinds of output, each a set of ``.vtu`` files and a ParaView collection file (``.pvd``) naming
them, so that ParaView's time slider steps through the set:

- :func:`write_hull_pressure`: one file per frequency; for each named complex pressure p (Pa per
  metre of wave amplitude, or per unit velocity amplitude for a radiation pressure) the cell arrays
  ``<name>_re``, ``<name>_im`` and ``<name>_abs`` (Re p, Im p, |p|, Pa per m); the file's field
  data hold ``omega`` (rad/s) and ``period`` (s). The collection's time steps are the frequency
  indices 0, 1, ... (the field data tell the frequency).
- :func:`write_hull_pressure_time_series`: for one frequency, ``n_steps`` files of the
  instantaneous pressure Re[p exp(-i omega t)] (cell array ``<name>``, Pa per m) at
  t = j T / n_steps over one period T; the collection's time steps are these times in seconds,
  and each file's field data hold ``time``, ``omega``, ``period``.

Every file also has the cell array ``panel_index``: the cells are the panels in the mesh's order
(triangles and quadrilaterals as VTK's triangle and quad cells; a quadrilateral with a repeated
vertex is a triangle). With ``point_data=True`` the same arrays are also given on the vertices,
as the area-weighted average of the panels around each vertex (smooth shading in ParaView).

The whole set is written to temporary files and only then moved into place, the ``.pvd`` last
(:func:`wavebody.io._atomic.atomic_replace_all`): a failed write leaves no partial set.

meshio is an optional dependency (``pip install 'wavebody[meshio]'``), imported when a file is
written.

Example
-------
>>> import numpy as np
>>> from wavebody.mesh.shapes import sphere
>>> from wavebody.io.results.vtu import panel_cells, vertex_average, write_hull_pressure
>>> hull = sphere(radius=1.0, panels=100)
>>> [(kind, len(cells)) for kind, cells in panel_cells(hull)]
[('quad', 80), ('triangle', 20)]
>>> bool(np.allclose(vertex_average(hull, np.full(hull.nb_faces, 2.0e3)), 2.0e3))
True
>>> p = {"pressure_total_beta0": np.ones((2, hull.nb_faces), dtype=complex)}
>>> # needs the optional meshio
>>> [f.name for f in write_hull_pressure(".", hull, p, omega=[0.5, 1.0])]  # doctest: +SKIP
['hull_pressure_000.vtu', 'hull_pressure_001.vtu', 'hull_pressure.pvd']
"""

from __future__ import annotations

import base64
import os
import sys
import xml.etree.ElementTree as ET
import zlib
from collections.abc import Mapping
from pathlib import Path
from typing import Any
from xml.sax.saxutils import escape

import numpy as np

from wavebody.errors import InputError, WavebodyError
from wavebody.io._atomic import atomic_replace_all
from wavebody.mesh.mesh import Mesh

__all__ = ["panel_cells", "vertex_average", "write_hull_pressure", "write_hull_pressure_time_series", "write_pvd"]

_INSTALL_HINT = "pip install 'wavebody[meshio]'"
#: Name of the cell array numbering the panels (so that a cell can be traced back to its panel).
PANEL_INDEX = "panel_index"
_BLOCK = 32768  # bytes: the uncompressed block size of VTK's compressed format, as meshio writes it


def _meshio() -> Any:
    try:
        import meshio
    except ImportError:
        raise WavebodyError(f"writing .vtu files needs the optional package meshio ({_INSTALL_HINT})") from None
    return meshio


# ---------------------------------------------------------------------------------------- cells
def panel_cells(mesh: Mesh) -> list[tuple[str, np.ndarray]]:
    """The panels as meshio cell blocks, in the mesh's panel order.

    Consecutive panels of one kind form one block (meshio and VTK keep the order of the blocks,
    so cell k of the file is panel k). A quadrilateral with one vertex repeated (a triangle in
    the WAMIT/Nemoh convention, or a degenerate quadrilateral) becomes a triangle of its three
    distinct vertices, in their order.

    Parameters
    ----------
    mesh : Mesh
        The hull panels.

    Returns
    -------
    list of (str, (n, k) int array)
        ``("triangle", (n, 3))`` and ``("quad", (n, 4))`` blocks of vertex indices.

    Raises
    ------
    InputError
        If a panel has fewer than three distinct vertices, or a vertex repeated non-consecutively.
    """
    faces = np.asarray(mesh.faces)
    # a corner is kept when it differs from the next one around the panel: a repeated vertex
    # (a triangle's 4th = 3rd, or any other consecutive repeat) leaves three corners
    keep = faces != np.roll(faces, -1, axis=1)
    count = keep.sum(axis=1)
    distinct = np.array([len(set(row)) for row in faces.tolist()])
    bad = (count < 3) | (distinct != count)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InputError(f"mesh '{mesh.name}': panel {i} has vertices {faces[i].tolist()}, which make neither a "
                         "triangle nor a quadrilateral; such a panel cannot be written as a VTK cell")
    is_quad = count == 4
    blocks: list[tuple[str, np.ndarray]] = []
    starts = np.flatnonzero(np.diff(is_quad.astype(np.int8), prepend=np.int8(-1)) != 0)
    ends = np.append(starts[1:], faces.shape[0])
    for s, e in zip(starts, ends):
        if is_quad[s]:
            blocks.append(("quad", faces[s:e].astype(np.int64)))
        else:
            rows = faces[s:e]
            tri = rows[keep[s:e]].reshape(-1, 3)  # boolean indexing keeps the row-major order
            blocks.append(("triangle", tri.astype(np.int64)))
    return blocks


def vertex_average(mesh: Mesh, values: np.ndarray) -> np.ndarray:
    """Panel values averaged onto the vertices, weighted by the panel areas.

    The value at a vertex is sum(A_f v_f) / sum(A_f) over the panels f having that vertex as a
    corner (a repeated corner counted once). A vertex used by no panel (or only by panels of zero
    area) gets NaN; a NaN panel value makes its vertices NaN.

    Parameters
    ----------
    mesh : Mesh
        The panels; their areas (m^2) are the weights.
    values : (n_panels, ...) array
        One value (or one row of values) per panel, real or complex, in any unit.

    Returns
    -------
    (n_vertices, ...) array
        The averages, in the unit of ``values``.
    """
    values = np.asarray(values)
    if values.ndim < 1 or values.shape[0] != mesh.nb_faces:
        raise InputError(f"panel values of shape {values.shape}: expected {mesh.nb_faces} rows, one per panel "
                         f"of the mesh '{mesh.name}'")
    faces = np.asarray(mesh.faces)
    # each (panel, distinct corner) pair once: a triangle's repeated 4th corner is dropped
    first = np.ones(faces.shape, dtype=bool)
    for k in range(1, 4):
        first[:, k] = ~np.any(faces[:, :k] == faces[:, k:k + 1], axis=1)
    panel = np.broadcast_to(np.arange(faces.shape[0])[:, None], faces.shape)[first]
    vertex = faces[first]
    area = np.asarray(mesh.areas, dtype=float)[panel]
    tail = values.shape[1:]
    weighted = values[panel].reshape(panel.size, -1) * area[:, None]
    total = np.zeros((mesh.nb_vertices, weighted.shape[1]), dtype=np.result_type(values.dtype, float))
    np.add.at(total, vertex, weighted)
    weight = np.bincount(vertex, weights=area, minlength=mesh.nb_vertices)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(weight[:, None] > 0.0, total / np.where(weight > 0.0, weight, 1.0)[:, None], np.nan)
    return out.reshape((mesh.nb_vertices, *tail))


# ----------------------------------------------------------------------------------- validation
def _omegas(omega) -> np.ndarray:
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    if w.ndim != 1 or w.size == 0:
        raise InputError(f"omega: expected a frequency or a 1-D array of frequencies (rad/s), got shape {w.shape}")
    if np.any(np.isnan(w)) or np.any(w < 0.0):
        raise InputError(f"omega = {w.tolist()}: frequencies must be >= 0 rad/s (inf allowed)")
    return w


def _periods(omega: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore"):
        return np.where(omega > 0.0, 2.0 * np.pi / np.where(omega > 0.0, omega, 1.0), np.inf)


def _pressures(mesh: Mesh, pressures: Mapping[str, Any], n_omega: int) -> dict[str, np.ndarray]:
    """The named arrays as complex (n_omega, n_panels), after checking names and shapes."""
    if not isinstance(mesh, Mesh):
        raise InputError(f"mesh: expected a wavebody.mesh.mesh.Mesh, got {type(mesh).__name__}")
    if not isinstance(pressures, Mapping) or not pressures:
        raise InputError("pressures: expected a non-empty mapping name -> complex array (n_omega, n_panels)")
    expected = (n_omega, mesh.nb_faces)
    out: dict[str, np.ndarray] = {}
    for name, value in pressures.items():
        if not isinstance(name, str) or not name.strip():
            raise InputError(f"pressures: array names must be non-empty strings, got {name!r}")
        array = np.asarray(value)
        if array.ndim == 1 and n_omega == 1:
            array = array[None, :]
        if array.shape != expected:
            raise InputError(
                f"pressure '{name}' has shape {array.shape}, expected (n_omega, n_panels) = {expected}: "
                f"{n_omega} frequencies and the {mesh.nb_faces} panels of the mesh '{mesh.name}'")
        if not (np.issubdtype(array.dtype, np.number) or array.dtype == bool):
            raise InputError(f"pressure '{name}': expected numbers, got dtype {array.dtype}")
        out[name] = array.astype(complex)
    return out


def _stem(stem: str) -> str:
    if not isinstance(stem, str) or not stem or os.sep in stem or (os.altsep and os.altsep in stem):
        raise InputError(f"stem = {stem!r}: expected a plain file-name prefix without a folder")
    return stem


def _unique(names: list[str]) -> None:
    seen: set[str] = set()
    for name in names:
        if name in seen:
            raise InputError(f"the array name '{name}' would be written twice: rename one of the pressures")
        seen.add(name)


# -------------------------------------------------------------------------------------- writing
def _grid(mesh: Mesh, blocks, cell: dict[str, np.ndarray], field: dict[str, float], point_data: bool):
    """A meshio.Mesh of the panels with the cell arrays ``cell`` (each (n_panels,)), and the field data."""
    meshio = _meshio()
    sizes = [len(data) for _, data in blocks]
    bounds = np.cumsum([0, *sizes])
    cell_data = {name: [np.ascontiguousarray(v[a:b]) for a, b in zip(bounds[:-1], bounds[1:])]
                 for name, v in cell.items()}
    points = {}
    if point_data:
        names = [n for n in cell if n != PANEL_INDEX]
        if names:
            averaged = vertex_average(mesh, np.stack([cell[n] for n in names], axis=1))
            points = {n: np.ascontiguousarray(averaged[:, k]) for k, n in enumerate(names)}
    return meshio.Mesh(np.array(mesh.vertices, dtype=np.float64), [(kind, data) for kind, data in blocks],
                       point_data=points, cell_data=cell_data), dict(field)


def _field_array(name: str, value: float) -> str:
    """A one-tuple Float64 <DataArray> in the zlib-compressed binary form of the file's other arrays.

    Base64 of the header [number of blocks, block size, last block's size, compressed sizes]
    (UInt32, meshio's default header type) followed by base64 of the zlib-compressed data, as
    VTK's compressed inline format is laid out. (Binary rather than ASCII, so that inf - omega
    or the period at the zero and infinite frequency limits - is stored exactly.)
    """
    data = np.array([value], dtype="=f8").tobytes()
    packed = zlib.compress(data)
    header = np.array([1, _BLOCK, len(data), len(packed)], dtype="=u4").tobytes()
    text = base64.b64encode(header).decode() + base64.b64encode(packed).decode()
    return (f'<DataArray type="Float64" Name="{escape(name, {chr(34): "&quot;"})}" NumberOfTuples="1" '
            f'format="binary">{text}</DataArray>')


def _vtu_writer(grid, field: dict[str, float]):
    def write(tmp: Path) -> None:
        _meshio().write(str(tmp), grid, file_format="vtu", binary=True, compression="zlib")
        if not field:
            return
        # meshio 5.3's VTU writer drops field data: the <FieldData> element is put in here, as
        # the first child of <UnstructuredGrid>, where VTK (and meshio's reader) look for it
        text = tmp.read_bytes()
        tag = b"<UnstructuredGrid>"
        at = text.find(tag)
        if at < 0:
            raise WavebodyError(f"{tmp}: meshio wrote no <UnstructuredGrid> element; cannot add the field data")
        arrays = "".join(_field_array(k, v) for k, v in field.items())
        insert = f"\n<FieldData>{arrays}</FieldData>".encode()
        tmp.write_bytes(text[: at + len(tag)] + insert + text[at + len(tag):])

    return write


def write_pvd(path: str | os.PathLike[str], entries: list[tuple[float, str]]) -> Path:
    """Write a ParaView collection file (``.pvd``) atomically; returns the path.

    Parameters
    ----------
    path : path-like
        The ``.pvd`` file.
    entries : list of (float, str)
        (time step, file name relative to the ``.pvd``'s folder) of each data set, in order.
    """
    atomic_replace_all([(path, _pvd_writer(entries))], suffix=".pvd")
    return Path(path)


def _pvd_text(entries: list[tuple[float, str]]) -> str:
    root = ET.Element("VTKFile", type="Collection", version="0.1",
                      byte_order="LittleEndian" if sys.byteorder == "little" else "BigEndian")
    collection = ET.SubElement(root, "Collection")
    for time, name in entries:
        ET.SubElement(collection, "DataSet", timestep=repr(float(time)), group="", part="0", file=str(name))
    ET.indent(root)
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _pvd_writer(entries: list[tuple[float, str]]):
    text = _pvd_text(entries)
    return lambda tmp: tmp.write_text(text, encoding="utf-8", newline="\n")


def _write_set(directory: Path, stem: str, grids: list, times: list[float]) -> list[Path]:
    width = max(3, len(str(len(grids) - 1)))
    names = [f"{stem}_{k:0{width}d}.vtu" for k in range(len(grids))]
    items = [(directory / n, _vtu_writer(*g)) for n, g in zip(names, grids)]
    items.append((directory / f"{stem}.pvd", _pvd_writer(list(zip(times, names)))))
    return atomic_replace_all(items)


def write_hull_pressure(directory: str | os.PathLike[str], mesh: Mesh, pressures: Mapping[str, Any], omega, *,
                        stem: str = "hull_pressure", point_data: bool = False) -> list[Path]:
    """Write the complex hull pressures, one ``.vtu`` file per frequency, and a ``.pvd`` naming them.

    Parameters
    ----------
    directory : path-like
        Folder of the files (made if missing).
    mesh : Mesh
        The solved hull; coordinates in metres.
    pressures : mapping str -> (n_omega, n_panels) complex array
        Panel pressures, Pa per metre of wave amplitude (``"pressure_total_beta0"``...; a
        radiation pressure per unit velocity amplitude); a (n_panels,) array when there is one
        frequency. Each gives the cell arrays ``<name>_re``, ``<name>_im`` and ``<name>_abs``.
    omega : float or (n_omega,) array
        The frequencies (rad/s), >= 0, inf allowed; in each file's field data with the period (s).
    stem : str
        Files ``<stem>_000.vtu``, ``<stem>_001.vtu``... (frequency index, at least 3 digits) and
        ``<stem>.pvd``, whose time steps are the frequency indices.
    point_data : bool
        Also write every array on the vertices (area-weighted average of the panels around each).

    Returns
    -------
    list of pathlib.Path
        The ``.vtu`` files in frequency order, then the ``.pvd`` file.

    Raises
    ------
    InputError
        If a pressure's shape does not match (n_omega, n_panels), a name is not a string, or a
        panel is not a triangle or quadrilateral.
    WavebodyError
        If meshio is not installed.
    """
    w = _omegas(omega)
    arrays = _pressures(mesh, pressures, w.size)
    stem = _stem(stem)
    names = [f"{n}_{part}" for n in arrays for part in ("re", "im", "abs")]
    _unique([PANEL_INDEX, *names])
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    blocks = panel_cells(mesh)
    index = np.arange(mesh.nb_faces, dtype=np.int64)
    periods = _periods(w)
    grids = []
    for k in range(w.size):
        cell: dict[str, np.ndarray] = {PANEL_INDEX: index}
        for name, p in arrays.items():
            cell[f"{name}_re"] = p[k].real.copy()
            cell[f"{name}_im"] = p[k].imag.copy()
            cell[f"{name}_abs"] = np.abs(p[k])
        grids.append(_grid(mesh, blocks, cell, {"omega": float(w[k]), "period": float(periods[k])}, point_data))
    return _write_set(directory, stem, grids, [float(k) for k in range(w.size)])


def write_hull_pressure_time_series(directory: str | os.PathLike[str], mesh: Mesh, pressures: Mapping[str, Any],
                                    omega, *, index: int | None = None, n_steps: int = 24,
                                    stem: str = "hull_pressure_time", point_data: bool = False) -> list[Path]:
    """Write the instantaneous hull pressure over one period of one frequency: ``n_steps`` ``.vtu``
    files and a ``.pvd`` whose time steps are the times in seconds.

    Step j is at t_j = j T / n_steps (T = 2 pi / omega; the step at t = T would repeat t = 0) and
    holds, for each named complex pressure p, the cell array ``<name>`` = Re[p exp(-i omega t_j)]
    (Pa per metre of wave amplitude), and the field data ``time`` (s), ``omega`` (rad/s),
    ``period`` (s).

    Parameters
    ----------
    directory : path-like
        Folder of the files (made if missing).
    mesh : Mesh
        The solved hull; coordinates in metres.
    pressures : mapping str -> (n_omega, n_panels) complex array
        As for :func:`write_hull_pressure` (a (n_panels,) array with one frequency).
    omega : float or (n_omega,) array
        The frequencies (rad/s) of the rows of the pressures.
    index : int, optional
        The row (frequency) to animate; may be left out when there is one frequency. omega there
        must be finite and > 0.
    n_steps : int
        Number of time steps over the period (>= 1).
    stem : str
        Files ``<stem>_000.vtu``... and ``<stem>.pvd``.
    point_data : bool
        Also write the arrays on the vertices (area-weighted averages).

    Returns
    -------
    list of pathlib.Path
        The ``.vtu`` files in time order, then the ``.pvd`` file.

    Raises
    ------
    InputError
        On mismatched shapes, a missing or out-of-range ``index``, a frequency of 0 or inf, or
        ``n_steps`` < 1.
    """
    w = _omegas(omega)
    arrays = _pressures(mesh, pressures, w.size)
    stem = _stem(stem)
    if index is None:
        if w.size != 1:
            raise InputError(f"index: there are {w.size} frequencies; pass index= (0 to {w.size - 1}) to choose one")
        index = 0
    if isinstance(index, bool) or not isinstance(index, int | np.integer) or not -w.size <= index < w.size:
        raise InputError(f"index = {index!r}: expected an integer from 0 to {w.size - 1}")
    index = int(index) % w.size
    omega_k = float(w[index])
    if not (np.isfinite(omega_k) and omega_k > 0.0):
        raise InputError(f"omega[{index}] = {omega_k}: a time series needs a finite frequency > 0 rad/s")
    if isinstance(n_steps, bool) or not isinstance(n_steps, int | np.integer) or n_steps < 1:
        raise InputError(f"n_steps = {n_steps!r}: expected an integer >= 1")
    _unique([PANEL_INDEX, *arrays])
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    blocks = panel_cells(mesh)
    panel = np.arange(mesh.nb_faces, dtype=np.int64)
    period = 2.0 * np.pi / omega_k
    times = [j * period / int(n_steps) for j in range(int(n_steps))]
    grids = []
    for t in times:
        phase = np.exp(-1j * omega_k * t)
        cell: dict[str, np.ndarray] = {PANEL_INDEX: panel}
        for name, p in arrays.items():
            cell[name] = (p[index] * phase).real
        grids.append(_grid(mesh, blocks, cell, {"time": t, "omega": omega_k, "period": period}, point_data))
    return _write_set(directory, stem, grids, times)
