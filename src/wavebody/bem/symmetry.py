"""Vertical symmetry planes: detection, half and quarter meshes, and the block decomposition.

A hull symmetric about the plane y = 0 (``"xz"``) and/or x = 0 (``"yz"``) is stored as the panels
H of one half (y > 0) or quarter (x > 0, y > 0). The full mesh is rebuilt in the order

    [H, g_1 H, g_2 H, g_1 g_2 H]        (g = the mirror images; one plane: [H, g H])

so that panel i of block g is the image of panel i of H. The mirror group has one real
character chi per combination of "even" / "odd" about each plane, and any panel data v splits
into the parts

    v_chi(x) = (1 / |G|) sum_g chi(g) v(g x),        v(g x) = sum_chi chi(g) v_chi(x).

The boundary-integral operator commutes with the mirrors, so each part solves its own system on
H, with the matrices

    S_chi = sum_g chi(g) S(g x_i, H_j)

(the influence of H on the mirrored collocation points: the integral over a mirrored panel equals
the integral over the panel at the mirrored point, normals mirrored with it). One plane: two
systems of size N/2; two planes: four of size N/4. Assembly costs 1/|G| and the dense solve
1/|G|^2 of the full problem, and no parity of the right-hand sides is assumed: every column
(radiation of any DOF about any centre, diffraction at any heading) is split the same way.

Example
-------
>>> from wavebody.mesh.shapes import box
>>> from wavebody.bem.symmetry import detect_planes
>>> detect_planes(box((4.0, 2.0, 1.0), panels=200))
('xz', 'yz')
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from wavebody.errors import SolverError
from wavebody.mesh.mesh import Mesh

__all__ = ["PLANES", "detect_planes", "resolve_planes", "half_mesh", "full_from_half", "symmetrized",
           "group", "characters", "split", "join"]

#: The two vertical planes: "xz" is y = 0 (y -> -y), "yz" is x = 0 (x -> -x).
PLANES = ("xz", "yz")
_AXIS = {"xz": 1, "yz": 0}
_TOL = 1e-8  # relative to the body size


def _size(mesh: Mesh) -> float:
    return max(float(np.ptp(mesh.vertices, axis=0).max()), 1e-300)


def _is_symmetric(mesh: Mesh, plane: str) -> bool:
    """True when the panels are their own mirror images through ``plane`` (none on the plane)."""
    from scipy.spatial import cKDTree

    axis = _AXIS[plane]
    tol = _TOL * _size(mesh)
    c = mesh.centers
    if np.any(np.abs(c[:, axis]) <= tol):
        return False  # a panel straddles the plane
    m = c.copy()
    m[:, axis] *= -1.0
    dist, idx = cKDTree(c).query(m, distance_upper_bound=10 * tol)
    if not np.all(np.isfinite(dist)) or np.any(idx >= c.shape[0]):
        return False
    n = mesh.normals.copy()
    n[:, axis] *= -1.0
    return bool(np.allclose(mesh.normals[idx], n, atol=1e-6) and np.allclose(mesh.areas[idx], mesh.areas,
                                                                             rtol=1e-6, atol=0.0))


def detect_planes(mesh: Mesh) -> tuple[str, ...]:
    """The symmetry planes of ``mesh`` among ``"xz"`` (y = 0) and ``"yz"`` (x = 0)."""
    return tuple(p for p in PLANES if _is_symmetric(mesh, p))


def resolve_planes(mesh: Mesh, symmetry) -> tuple[str, ...]:
    """The planes to use for ``symmetry`` = ``"auto"``, ``"none"``, or a sequence of plane names.

    Raises
    ------
    SolverError
        If a requested plane is unknown or the mesh is not symmetric about it.
    """
    if symmetry is None or (isinstance(symmetry, str) and symmetry == "none"):
        return ()
    if isinstance(symmetry, str) and symmetry == "auto":
        return detect_planes(mesh)
    names = (symmetry,) if isinstance(symmetry, str) else tuple(symmetry)
    for name in names:
        if name not in PLANES:
            raise SolverError(f"symmetry plane {name!r} unknown (allowed: 'xz' for y = 0, 'yz' for x = 0, "
                              "'auto' or 'none')")
        if not _is_symmetric(mesh, name):
            raise SolverError(f"mesh '{mesh.name}' is not symmetric about the plane {name} "
                              f"({'y' if name == 'xz' else 'x'} = 0): its panels are not mirror images of each "
                              "other (or some straddle the plane)")
    return tuple(p for p in PLANES if p in names)


def group(planes: Sequence[str]) -> list[tuple[float, float]]:
    """The mirror images as sign pairs (s_x, s_y), identity first, in the order of the blocks."""
    out = [(1.0, 1.0)]
    if "xz" in planes:
        out.append((1.0, -1.0))
    if "yz" in planes:
        out += [(-sx, sy) for sx, sy in out]
    return out


def characters(planes: Sequence[str]) -> np.ndarray:
    """(|G|, |G|) table chi[c, g] = +-1: row c is a character, column g a group element."""
    elems = group(planes)
    chars = elems  # the characters are labelled by the same sign pairs: parity about x = 0, y = 0
    table = np.empty((len(chars), len(elems)))
    for c, (ex, ey) in enumerate(chars):
        for k, (sx, sy) in enumerate(elems):
            table[c, k] = (ex if sx < 0 else 1.0) * (ey if sy < 0 else 1.0)
    return table


def half_mesh(mesh: Mesh, planes: Sequence[str]) -> Mesh:
    """The panels of ``mesh`` on the positive side of every plane in ``planes`` (y > 0, x > 0)."""
    keep = np.ones(mesh.nb_faces, dtype=bool)
    for p in planes:
        keep &= mesh.centers[:, _AXIS[p]] > 0.0
    return Mesh.from_panels(mesh.corners[keep], name=mesh.name)


def full_from_half(half: Mesh, planes: Sequence[str]) -> Mesh:
    """The whole mesh in block order [H, g_1 H, ...] (see the module docstring)."""
    full = half
    if "xz" in planes:
        full = full.joined(full.mirrored("xz"))
    if "yz" in planes:
        full = full.joined(full.mirrored("yz"))
    # merge the vertices on the planes (the panels and their corner order are kept)
    return Mesh.from_panels(full.corners, name=half.name)


def symmetrized(mesh: Mesh, planes: Sequence[str]) -> Mesh:
    """``mesh`` rebuilt from its half (or quarter) in block order: exactly symmetric panels."""
    return full_from_half(half_mesh(mesh, planes), planes) if planes else mesh


def mirrored_points(points: np.ndarray, sign: tuple[float, float]) -> np.ndarray:
    """Points or vectors (n, 3) under the mirror (s_x, s_y)."""
    out = np.array(points, dtype=float, copy=True)
    out[:, 0] *= sign[0]
    out[:, 1] *= sign[1]
    return np.ascontiguousarray(out)


def split(values: np.ndarray, planes: Sequence[str]) -> list[np.ndarray]:
    """The parts v_chi (n_half, ...) of full-mesh panel data ``values`` (N, ...) in block order."""
    table = characters(planes)
    ng = table.shape[1]
    blocks = values.reshape((ng, values.shape[0] // ng) + values.shape[1:])
    return [np.tensordot(row, blocks, axes=(0, 0)) / ng for row in table]


def join(parts: Sequence[np.ndarray], planes: Sequence[str]) -> np.ndarray:
    """Full-mesh panel data (N, ...) in block order from the parts v_chi."""
    table = characters(planes)
    stacked = np.stack(parts)  # (n_chi, n_half, ...)
    blocks = np.tensordot(table.T, stacked, axes=(1, 0))  # (n_g, n_half, ...)
    return blocks.reshape((-1,) + blocks.shape[2:])
