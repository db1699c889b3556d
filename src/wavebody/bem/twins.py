"""Identical bodies of a joined mesh: the self-influence blocks they share.

The free-surface Green function depends on the horizontal distance between its two points and on
their depths only, so a body whose panels are those of another body moved by a horizontal
translation T has the same influence on itself as that body: the entries (b0 + i, b0 + j) of the
joined mesh's matrices equal (a0 + i, a0 + j) when the panels b0 + i are the panels a0 + i moved by
T. :func:`find_twins` detects such ranges (exactly translated, panel for panel in the same order:
``mesh.translated``), and :class:`Twins` tells the kernels which entries to leave out and copies
them afterwards (:mod:`wavebody.bem.assembly`): the wave part of a frequency, the Rankine parts
and the imaginary parts' near corrections are then worked out once per distinct body.

Example
-------
>>> import numpy as np
>>> from wavebody.bem.panels import PanelArrays
>>> from wavebody.mesh.shapes import vertical_cylinder
>>> hull = vertical_cylinder(1.0, draft=1.0, panels=60)
>>> both = PanelArrays.from_mesh(hull.joined(hull.translated((6.0, 0.0, 0.0))))
>>> owner = np.repeat([0, 1], hull.nb_faces)
>>> find_twins(both, both, owner).copies == ((0, hull.nb_faces, hull.nb_faces),)
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wavebody.bem.panels import PanelArrays

__all__ = ["Twins", "find_twins", "body_ranges", "TWIN_TOLERANCE"]

#: Largest difference, relative to the body's size, between a panel's geometry and its twin's
#: moved by the translation: rounding only (the shared entries then equal those worked out to
#: about this relative error, far below the solver's tolerance).
TWIN_TOLERANCE = 1e-11


@dataclass(frozen=True)
class Twins:
    """Ranges of panels whose self-influence is that of an earlier range.

    Attributes
    ----------
    n : int
        Panels of the mesh.
    copies : tuple of (int, int, int)
        ``(a0, b0, length)``: the entries (b0 + i, b0 + j), 0 <= i, j < length, equal
        (a0 + i, a0 + j). The ranges [b0, b0 + length) are disjoint, and none is a source
        [a0, a0 + length) of another.
    """

    n: int
    copies: tuple[tuple[int, int, int], ...]
    shifts: tuple[tuple[float, float], ...] = ()

    @property
    def own(self) -> np.ndarray:
        """(n_own,) int64: the panels that are not copies, in order."""
        return np.flatnonzero(self.group < 0)

    def copy_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """(ranges, shifts): (c, 3) int64 ``(a0, b0, length)`` and (c, 2) float the horizontal
        translation (m) of each copy, for the kernels."""
        ranges = np.array(self.copies, dtype=np.int64).reshape(-1, 3)
        return ranges, np.array(self.shifts, dtype=float).reshape(-1, 2)

    def translated_values(self, values: np.ndarray, phase) -> np.ndarray:
        """(..., n) values of every panel from ``values`` (..., n_own) of the panels that are
        not copies (:attr:`own`): a copy's are its source's times ``phase(shift)`` ((...,) or
        scalar, the factor a translation by ``shift`` (dx, dy) brings)."""
        out = np.empty(values.shape[:-1] + (self.n,), dtype=np.result_type(values, complex))
        own = self.own
        out[..., own] = values
        for (a0, b0, length), shift in zip(self.copies, self.shifts):
            out[..., b0:b0 + length] = out[..., a0:a0 + length] * np.asarray(phase(shift))[..., None]
        return out

    @property
    def group(self) -> np.ndarray:
        """(n,) int64: the index of the copied range holding each panel, or -1. The entry (i, j)
        is a copy when ``group[i] == group[j] >= 0``."""
        g = np.full(self.n, -1, dtype=np.int64)
        for c, (_, b0, length) in enumerate(self.copies):
            g[b0:b0 + length] = c
        return g

    def sources(self) -> list[tuple[int, int]]:
        """The distinct source ranges ``(a0, length)``, in the order of their first copy."""
        out: list[tuple[int, int]] = []
        for a0, _, length in self.copies:
            if (a0, length) not in out:
                out.append((a0, length))
        return out

    def keep_index(self) -> tuple[np.ndarray, np.ndarray, int]:
        """(source, row, size) for the kernels that keep the source blocks of a matrix they do not
        store: ``source`` (n,) int64 the index of the source range of each panel or -1, ``row``
        (n,) int64 its row (and column) in a (size, size) array of the kept blocks or -1."""
        source = np.full(self.n, -1, dtype=np.int64)
        row = np.full(self.n, -1, dtype=np.int64)
        size = 0
        for s, (a0, length) in enumerate(self.sources()):
            source[a0:a0 + length] = s
            row[a0:a0 + length] = np.arange(size, size + length)
            size += length
        return source, row, size

    def fill(self, a: np.ndarray) -> np.ndarray:
        """Copy the source blocks of the (n, n) array ``a`` to their copies, in place; returns ``a``."""
        for a0, b0, length in self.copies:
            a[b0:b0 + length, b0:b0 + length] = a[a0:a0 + length, a0:a0 + length]
        return a

    def skipped(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Mask of the entries (rows[e], cols[e]) that are copies."""
        g = self.group
        return (g[rows] >= 0) & (g[rows] == g[cols])


def body_ranges(owner: np.ndarray) -> list[tuple[int, int]] | None:
    """``(start, length)`` of each body's panels when every body's panels are contiguous (the
    order of a joined mesh), in body order; None otherwise."""
    owner = np.asarray(owner)
    if owner.size == 0:
        return None
    cuts = np.flatnonzero(np.diff(owner)) + 1
    starts = np.concatenate([[0], cuts])
    ends = np.concatenate([cuts, [owner.size]])
    if np.unique(owner[starts]).size != starts.size:  # a body in two runs
        return None
    return [(int(s), int(e - s)) for s, e in zip(starts, ends)]


def _translation(field: PanelArrays, src: PanelArrays, a0: int, b0: int, length: int) -> tuple[float, float] | None:
    """The horizontal translation (dx, dy) (m) that moves the panels (field rows and source
    columns) a0 ... a0 + length onto b0 ... b0 + length, to rounding; None when there is none."""
    sa, sb = slice(a0, a0 + length), slice(b0, b0 + length)
    shift = src.centers[b0] - src.centers[a0]
    size = float(np.ptp(src.corners[sa].reshape(-1, 3), axis=0).max())
    tol = TWIN_TOLERANCE * max(size, float(np.abs(src.centers[sa]).max()), float(np.abs(src.centers[sb]).max()))
    if abs(shift[2]) > tol:
        return None
    shift[2] = 0.0

    def moved(a: np.ndarray, b: np.ndarray) -> bool:
        return bool(np.all(np.abs(b - a - shift) <= tol))

    def same(a: np.ndarray, b: np.ndarray, scale: float) -> bool:
        return bool(np.all(np.abs(b - a) <= TWIN_TOLERANCE * scale))

    area = float(np.abs(src.areas[sa]).max())
    found = (moved(src.centers[sa], src.centers[sb]) and moved(src.corners[sa], src.corners[sb])
             and moved(src.qpoints[sa], src.qpoints[sb]) and moved(field.centers[sa], field.centers[sb])
             and same(src.normals[sa], src.normals[sb], 1.0) and same(field.normals[sa], field.normals[sb], 1.0)
             and same(src.areas[sa], src.areas[sb], area) and same(src.qweights[sa], src.qweights[sb], area)
             and same(src.radii[sa], src.radii[sb], size))
    return (float(shift[0]), float(shift[1])) if found else None


def find_twins(field: PanelArrays, src: PanelArrays, owner: np.ndarray) -> Twins | None:
    """The bodies of a joined mesh whose self-influence equals an earlier body's.

    Parameters
    ----------
    field, src : PanelArrays
        Collocation points and source panels of a block of the mesh on itself: the same panels,
        or ``field`` their image by a horizontal isometry that commutes with the translations
        found (a mirror image: checked, since the field points must move by the same translation).
    owner : (n,) int
        The body of each panel.

    Returns
    -------
    Twins or None
        None when no body is a translated copy of another (or the bodies' panels are not
        contiguous).
    """
    if field.n != src.n or np.asarray(owner).shape != (src.n,):
        return None
    ranges = body_ranges(owner)
    if ranges is None or len(ranges) < 2:
        return None
    distinct: list[tuple[int, int]] = []  # the first body of each kind
    copies, shifts = [], []
    for start, length in ranges:
        for a0, a_len in distinct:
            shift = _translation(field, src, a0, start, length) if a_len == length else None
            if shift is not None:
                copies.append((a0, start, length))
                shifts.append(shift)
                break
        else:
            distinct.append((start, length))
    return Twins(src.n, tuple(copies), tuple(shifts)) if copies else None


def twin_pattern(pattern: tuple[np.ndarray, np.ndarray], twins: Twins
                 ) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """A sparse pattern (CSR ``(offsets, columns)`` over n rows) whose copied entries are those
    of their sources, and the entries to work out.

    Returns
    -------
    pattern : ((n + 1,) int64, (nnz,) int64)
        The entries not copied, and the copies of the sources' entries (the copies' own entries
        are replaced: the pattern's test on distances could differ by rounding between twins).
    shared : ((e,) int64, (e,) int64, (nnz,) int64)
        Rows and columns of the e entries to work out, and for each entry of ``pattern`` the
        index of its value among them.
    """
    offsets, cols = pattern
    rows = np.repeat(np.arange(offsets.size - 1, dtype=np.int64), np.diff(offsets))
    own = ~twins.skipped(rows, cols)
    rows, cols = rows[own], cols[own]
    all_rows, all_cols, value = [rows], [cols], [np.arange(rows.size, dtype=np.int64)]
    for a0, b0, length in twins.copies:
        inside = (rows >= a0) & (rows < a0 + length) & (cols >= a0) & (cols < a0 + length)
        where = np.flatnonzero(inside)
        all_rows.append(rows[where] + (b0 - a0))
        all_cols.append(cols[where] + (b0 - a0))
        value.append(where)
    r, c, v = (np.concatenate(a) for a in (all_rows, all_cols, value))
    order = np.lexsort((c, r))
    new_offsets = np.zeros(offsets.size, dtype=np.int64)
    np.cumsum(np.bincount(r, minlength=offsets.size - 1), out=new_offsets[1:])
    return (new_offsets, np.ascontiguousarray(c[order])), (rows, cols, v[order])
