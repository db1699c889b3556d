"""Cutting a mesh by a horizontal plane, and the waterline it leaves.

:func:`clip_below` keeps the part of every panel below a plane ``z = z0`` (by default the mean
free surface), with the cut made exactly at the plane; :func:`waterline_segments` lists the
boundary edges lying on that plane, from which a lid can be built.

Example
-------
>>> from wavebody.mesh.shapes import sphere
>>> from wavebody.mesh.clipping import clip_below
>>> full = sphere(radius=1.0, center=(0.0, 0.0, -2.0), panels=400).translated((0.0, 0.0, 2.3))
>>> wet = clip_below(full)
>>> bool(wet.vertices[:, 2].max() <= 0.0)
True
"""

from __future__ import annotations

import numpy as np

from wavebody.errors import MeshError
from wavebody.mesh.mesh import Mesh

__all__ = ["clip_below", "waterline_segments"]


def clip_below(mesh: Mesh, *, z: float = 0.0, tol: float = 1e-9) -> Mesh:
    """The part of a mesh below the horizontal plane ``z``, cut exactly at the plane.

    Each panel polygon is clipped against the half-space ``z' <= z`` (Sutherland-Hodgman). Panels
    entirely above the plane are dropped, as are pieces of zero area and panels lying in the plane
    itself (those belong to the waterplane, not the wetted hull: lids are added separately).
    Vertices within ``tol`` of the plane are first snapped onto it, and the new vertices made by
    the cut lie exactly at ``z``. A quadrilateral cut across one corner leaves a pentagon, which
    is split into a quadrilateral and a triangle. The vertex order of every piece follows the
    original panel, so orientation (normals out of the body) is preserved. Kept panels come out in
    their original order (a split pentagon gives two consecutive panels) and coincident vertices
    are merged.

    Parameters
    ----------
    mesh : Mesh
        The mesh to cut.
    z : float
        Height of the cutting plane in metres (0: the mean free surface).
    tol : float
        Distance in metres below which a vertex is considered to lie on the plane.

    Returns
    -------
    Mesh
        The clipped mesh, with the same name.

    Raises
    ------
    MeshError
        If no panel (of non-zero area) lies below the plane.
    """
    z0 = float(z)
    tol = float(tol)
    if not np.isfinite(z0):
        raise MeshError(f"mesh '{mesh.name}': clipping plane z must be finite, got {z}")
    if not (tol >= 0.0):
        raise MeshError(f"mesh '{mesh.name}': clipping tolerance tol must be >= 0, got {tol}")

    vertices = mesh.vertices.copy()
    vertices[np.abs(vertices[:, 2] - z0) <= tol, 2] = z0
    corners = vertices[mesh.faces]  # (n, 4, 3)
    height = corners[:, :, 2]
    below = np.all(height <= z0, axis=1)
    above = np.all(height >= z0, axis=1)
    in_plane = below & above
    keep_whole = below & ~in_plane
    crossing = ~below & ~above

    pieces: list[np.ndarray] = []
    owner: list[int] = []
    for i in np.flatnonzero(keep_whole):
        pieces.append(corners[i])
        owner.append(int(i))
    for i in np.flatnonzero(crossing):
        for piece in _clip_polygon(_distinct_corners(corners[i]), z0):
            pieces.append(piece)
            owner.append(int(i))

    if pieces:
        order = np.argsort(np.asarray(owner), kind="stable")
        panels = np.asarray(pieces)[order]
        # drop pieces of zero area (degenerate input panels or cuts through a single vertex)
        area = 0.5 * np.linalg.norm(np.cross(panels[:, 2] - panels[:, 0], panels[:, 3] - panels[:, 1]), axis=1)
        scale = np.ptp(vertices, axis=0).max() if len(vertices) else 1.0
        panels = panels[area > 1e-14 * max(scale, 1e-300) ** 2]
    else:
        panels = np.empty((0, 4, 3))
    if len(panels) == 0:
        raise MeshError(f"mesh '{mesh.name}' has no panel below z = {z0} m")
    return Mesh.from_panels(panels, name=mesh.name)


def waterline_segments(mesh: Mesh, z: float = 0.0, *, tol: float = 1e-9) -> np.ndarray:
    """The boundary edges of a mesh lying on the plane ``z`` (the waterline after clipping).

    A boundary edge is an edge used by a single panel; it is returned when both its ends lie
    within ``tol`` of the plane. Each segment is given in the direction its panel traverses it,
    so for a wetted hull with outward normals the segments run consistently around the waterline.

    Parameters
    ----------
    mesh : Mesh
        Typically a mesh clipped at ``z`` (vertices merged, as :func:`clip_below` returns them).
    z : float
        Height of the plane in metres.
    tol : float
        Distance in metres below which a vertex is considered to lie on the plane.

    Returns
    -------
    (n_segments, 2, 3) float array
        Start and end points of each waterline segment in metres (empty if there are none).
    """
    faces = mesh.faces
    start = faces
    end = np.roll(faces, -1, axis=1)
    start = start.ravel()
    end = end.ravel()
    real = start != end  # the repeated corner of a triangle makes a zero-length edge
    start, end = start[real], end[real]
    key = np.sort(np.stack([start, end], axis=1), axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    boundary = counts[inverse.ravel()] == 1
    on_plane = np.abs(mesh.vertices[:, 2] - float(z)) <= tol
    sel = boundary & on_plane[start] & on_plane[end]
    return np.stack([mesh.vertices[start[sel]], mesh.vertices[end[sel]]], axis=1).reshape(-1, 2, 3)


# ---------------------------------------------------------------------- helpers
def _distinct_corners(corners: np.ndarray) -> np.ndarray:
    """Corners of a panel with cyclically repeated points removed, shape (k, 3), k <= 4."""
    keep = [0]
    for k in range(1, len(corners)):
        if not np.array_equal(corners[k], corners[keep[-1]]):
            keep.append(k)
    if len(keep) > 1 and np.array_equal(corners[keep[-1]], corners[keep[0]]):
        keep.pop()
    return corners[keep]


def _clip_polygon(poly: np.ndarray, z0: float) -> list[np.ndarray]:
    """Clip a polygon (k, 3) against z <= z0 and return its pieces as (4, 3) panels.

    Points on the plane count as inside, so a cut vertex is made only where an edge strictly
    crosses the plane; its z is set to ``z0`` exactly.
    """
    out: list[np.ndarray] = []
    k = len(poly)
    for i in range(k):
        p = poly[i]
        q = poly[(i + 1) % k]
        p_in = p[2] <= z0
        q_in = q[2] <= z0
        if p_in:
            out.append(p)
        if p_in != q_in and p[2] != z0 and q[2] != z0:
            t = (z0 - p[2]) / (q[2] - p[2])
            r = p + t * (q - p)
            r[2] = z0
            out.append(r)
    if len(out) < 3:
        return []
    polygon = np.asarray(out)
    if np.all(polygon[:, 2] == z0):
        return []
    if len(polygon) == 3:
        return [np.concatenate([polygon, polygon[2:3]])]
    if len(polygon) == 4:
        return [polygon]
    return _split_polygon(polygon)


def _split_polygon(polygon: np.ndarray) -> list[np.ndarray]:
    """Split a convex-ish polygon of 5 (or more) corners into a quadrilateral and triangles.

    A pentagon becomes a quadrilateral plus a triangle; of the five ways to do so the one whose
    worse piece has the best shape (area over squared longest edge) is chosen. Larger polygons
    (not produced by cutting quadrilaterals) are fanned into triangles.
    """
    n = len(polygon)
    if n != 5:
        return [np.stack([polygon[0], polygon[j], polygon[j + 1], polygon[j + 1]]) for j in range(1, n - 1)]
    best: list[np.ndarray] = []
    best_quality = -np.inf
    for s in range(5):
        r = np.roll(polygon, -s, axis=0)
        quad = r[[0, 1, 2, 3]]
        tri = r[[0, 3, 4, 4]]
        quality = min(_shape_quality(quad), _shape_quality(tri))
        if _is_convex(quad) and quality > best_quality:
            best_quality = quality
            best = [quad, tri]
    if not best:  # no convex split: fan into triangles
        return [np.stack([polygon[0], polygon[j], polygon[j + 1], polygon[j + 1]]) for j in range(1, 4)]
    return best


def _shape_quality(panel: np.ndarray) -> float:
    """Area over squared longest edge of a (4, 3) panel (0 for degenerate panels)."""
    area = 0.5 * np.linalg.norm(np.cross(panel[2] - panel[0], panel[3] - panel[1]))
    edges = np.linalg.norm(np.roll(panel, -1, axis=0) - panel, axis=1)
    longest = edges.max()
    return float(area / longest**2) if longest > 0.0 else 0.0


def _is_convex(quad: np.ndarray) -> bool:
    """True if the four corners make a strictly convex quadrilateral (seen along its normal)."""
    normal = np.cross(quad[2] - quad[0], quad[3] - quad[1])
    for k in range(4):
        a, b, c = quad[k - 1], quad[k], quad[(k + 1) % 4]
        if np.dot(np.cross(b - a, c - b), normal) <= 0.0:
            return False
    return True
