"""WAMIT low-order geometry files (``.gdf``, ILOWHI = 0).

Layout (WAMIT manual, chapter 6)::

    line 1   title (ignored)
    line 2   ULEN GRAV     reference length (for nondimensional outputs only) and gravity
    line 3   ISX ISY       1 = the plane x = 0 (ISX) / y = 0 (ISY) is a symmetry plane
    line 4   NPAN          number of panels in the file
    then     NPAN x 4 vertices, X Y Z each: 12 numbers per panel in free format

Values after the first ones on lines 2 to 4 are comments. Everything after line 4 is read as one
stream of numbers, however it is split into lines. Vertices are not shared between panels in the
file; coincident vertices are merged on reading. Vertex order is counter-clockwise seen from the
fluid, as in :class:`~wavebody.mesh.Mesh`, so no reordering is needed.

Higher-order files (ILOWHI = 1: ``NPATCH IGDEF`` on line 4, then patch data) are refused.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from wavebody import __version__
from wavebody.errors import MeshError, MeshReadError
from wavebody.io.meshfile import (
    _INT_RE,
    MeshFile,
    _atomic_write_text,
    _build_mesh,
    _check_flag,
    _floats,
    _label,
    _mesh_of,
    _one_line,
    _parse_float,
    _parse_int,
    _read_lines,
    _tokens_with_lines,
)
from wavebody.mesh.mesh import Mesh

__all__ = ["read", "write"]

def _header_tokens(lines: list[str], label: str, number: int, expected: str, count: int) -> list[str]:
    """The first ``count`` tokens of header line ``number`` (1-based), or a MeshReadError."""
    if number > len(lines) or (number == len(lines) and not lines[-1].strip()):
        raise MeshReadError(f"{label}, line {number}: the file ends before the header line with {expected}")
    tokens = lines[number - 1].split()
    if len(tokens) < count:
        found = repr(lines[number - 1].strip()) if tokens else "an empty line"
        raise MeshReadError(f"{label}, line {number}: expected {expected}, found {found}")
    return tokens


def read(path: str | os.PathLike[str]) -> MeshFile:
    """Read a low-order WAMIT ``.gdf`` file.

    Parameters
    ----------
    path : str or path-like
        The file to read.

    Returns
    -------
    MeshFile
        The mesh (named after the file stem), ``symmetry`` from ISX/ISY (``"yz"`` for ISX = 1,
        ``"xz"`` for ISY = 1; the mesh then holds only the stored part), and ``metadata`` with
        ``format="gdf"``, ``path``, ``title``, ``ulen``, ``gravity``, ``isx``, ``isy``.

    Raises
    ------
    MeshReadError
        If the file is missing or unreadable, a header value is missing or invalid, the number of
        coordinates does not match NPAN, a value is not a finite number, a panel is degenerate, or
        the file is a higher-order GDF. The message names the file and the line.
    """
    label = _label(path)
    lines = _read_lines(path)
    title = lines[0].strip() if lines else ""
    if not lines or (len(lines) == 1 and not title):
        raise MeshReadError(f"{label}: the file is empty")

    tokens = _header_tokens(lines, label, 2, "ULEN and GRAV", 2)
    ulen = _parse_float(tokens[0], f"{label}, line 2", "ULEN (a number)")
    gravity = _parse_float(tokens[1], f"{label}, line 2", "GRAV (a number)")

    tokens = _header_tokens(lines, label, 3, "ISX and ISY", 2)
    flags = []
    for token, name in zip(tokens[:2], ("ISX", "ISY")):
        value = _parse_int(token, f"{label}, line 3", f"{name} (0 or 1)")
        if value not in (0, 1):
            raise MeshReadError(f"{label}, line 3: {name} must be 0 or 1, found {value}")
        flags.append(value)
    isx, isy = flags

    tokens = _header_tokens(lines, label, 4, "NPAN (the number of panels)", 1)
    npan = _parse_int(tokens[0], f"{label}, line 4", "NPAN (the number of panels)")
    maybe_higher_order = len(tokens) >= 2 and _INT_RE.fullmatch(tokens[1]) is not None
    if npan <= 0:
        raise MeshReadError(f"{label}, line 4: NPAN must be a positive number of panels, found {npan}")

    values, line_of = _tokens_with_lines(lines, 4)
    need = 12 * npan
    if maybe_higher_order and len(values) != need:
        raise MeshReadError(
            f"{label}, line 4: '{tokens[0]} {tokens[1]}' reads as 'NPATCH IGDEF' of a higher-order "
            f"GDF file (ILOWHI = 1), and the data that follow do not hold 12 coordinates per panel; "
            f"only low-order GDF files (flat panels, ILOWHI = 0) are supported"
        )

    def describe(i: int) -> str:
        if i >= need:
            return "a number"
        return f"coordinate {'xyz'[i % 3]} of vertex {(i % 12) // 3 + 1} of panel {i // 12 + 1}"

    coords = _floats(values, line_of, label, describe)
    total = len(coords)
    if total < need:
        done, partial = divmod(total, 12)
        last = int(line_of[-1]) if total else 4
        if partial:
            raise MeshReadError(
                f"{label}, line {last}: expected 12 coordinates for panel {done + 1}, found {partial} "
                f"(the file ends there; NPAN = {npan} on line 4)"
            )
        raise MeshReadError(
            f"{label}, line {last}: the file ends after panel {done}, but NPAN = {npan} on line 4"
        )
    if total > need:
        raise MeshReadError(
            f"{label}, line {int(line_of[need])}: {total - need} value(s) after the {npan} panels "
            f"announced by NPAN on line 4 (is NPAN wrong?)"
        )

    name = Path(path).stem or "mesh"
    with np.errstate(over="ignore", invalid="ignore"):  # |x| > ~1e298 overflows the merge rounding
        merged = Mesh.from_panels(coords.reshape(npan, 4, 3), name=name)
    mesh = _build_mesh(
        merged.vertices, merged.faces, label=label, name=name, panel_lines=line_of[::12]
    )
    symmetry = tuple(plane for plane, flag in (("yz", isx), ("xz", isy)) if flag)
    metadata = {
        "format": "gdf",
        "path": label,
        "title": title,
        "ulen": ulen,
        "gravity": gravity,
        "isx": isx,
        "isy": isy,
    }
    return MeshFile(mesh, symmetry, metadata)


def write(
    path: str | os.PathLike[str],
    mesh: Mesh | MeshFile,
    *,
    ulen: float | None = None,
    gravity: float | None = None,
    isx: int | None = None,
    isy: int | None = None,
    title: str | None = None,
) -> None:
    """Write a low-order WAMIT ``.gdf`` file (atomically).

    Each vertex is written on its own line with 17 significant digits, so that reading the file
    back gives the same coordinates exactly.

    Parameters
    ----------
    path : str or path-like
        The file to write; replaced if it exists.
    mesh : Mesh or MeshFile
        The panels. With a MeshFile, the defaults below come from its symmetry and (for a file
        read as GDF) its metadata.
    ulen : float, optional
        Reference length ULEN (default 1.0).
    gravity : float, optional
        Gravity GRAV, in length units consistent with the coordinates (default 9.80665).
    isx, isy : {0, 1}, optional
        Symmetry flags for the planes x = 0 and y = 0 (default: from the MeshFile, else 0).
    title : str, optional
        The first line (default: the mesh name and the writing program).

    Raises
    ------
    MeshError
        If ``mesh`` is not a Mesh or MeshFile, a flag is not 0 or 1, or ULEN/GRAV is not finite.
    OSError
        If the file cannot be written.
    """
    m = _mesh_of(mesh)
    symmetry = mesh.symmetry if isinstance(mesh, MeshFile) else ()
    meta = mesh.metadata if isinstance(mesh, MeshFile) and mesh.metadata.get("format") == "gdf" else {}
    ulen = float(meta.get("ulen", 1.0) if ulen is None else ulen)
    gravity = float(meta.get("gravity", 9.80665) if gravity is None else gravity)
    if not (np.isfinite(ulen) and np.isfinite(gravity)):
        raise MeshError(f"ULEN and GRAV must be finite numbers, got {ulen!r} and {gravity!r}")
    isx = _check_flag(int("yz" in symmetry) if isx is None else isx, "isx")
    isy = _check_flag(int("xz" in symmetry) if isy is None else isy, "isy")
    if title is None:
        title = meta.get("title") or f"{m.name}, written by wavebody {__version__}"

    out = [
        _one_line(title),
        f"{ulen!r} {gravity!r}   ULEN GRAV",
        f"{isx} {isy}   ISX ISY",
        f"{m.nb_faces}   NPAN",
    ]
    fmt = "% .16e % .16e % .16e"
    out.extend(fmt % tuple(v) for v in np.asarray(m.corners).reshape(-1, 3).tolist())
    out.append("")
    _atomic_write_text(path, "\n".join(out))
