"""The potential of the hull's (and the lid's) layers at points of the fluid: the field kernel.

Green's identity gives the potential at a point x of the fluid from the hull's panel potentials
phi and normal velocities vn (the direct formulation's unknowns and data),

    phi(x) = sum_j S_j(x) vn_j - sum_j D_j(x) phi_j,

with S_j(x) = int_j G(x, xi) dS and D_j(x) = int_j dG/dn_xi dS over panel j (normal out of the
body) and G = -(1/4 pi) [1/r + 1/r1 (+ 1/r2) + wave part] the free-surface Green function of
:mod:`wavebody.bem.wave_quadrature`. The Rankine terms (the source, its free-surface image and in
finite depth its sea-bed image) are integrated exactly over each panel
(:func:`wavebody.green.rankine.panel_integrals`: exact near the panel, Gauss far from it) and the
wave part by the rule the pair needs (the centroid far away, Gauss or a subdivided Gauss rule near
the panel's image), as the influence matrices take them, so that points close to the hull get the
exact near-field integrals rather than the centroid's value. The imaginary part (the propagating
wave, smooth) comes from its plane-wave expansion, as products of factors.

The same sweep over the panels adds up the solid angle the hull and its free-surface image
subtend at x: 0 in the fluid, 4 pi inside a body (:func:`solid_angles`), which tells the points
inside a hull from those in the water.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np
from numba import njit, prange

from wavebody._numba import install as _install_kernel_cache
from wavebody.bem.linear import blas_threads
from wavebody.bem.panels import PanelArrays
from wavebody.bem.wave_quadrature import M_INV_4PI, _accumulate, _deep_parts, _entry, _normal_part, _real, _rule
from wavebody.green.infinite_depth import wave_terms
from wavebody.green.rankine import panel_integrals

_install_kernel_cache()  # before the kernels below are decorated: their cache directory

__all__ = ["layer_potentials", "solid_angles", "cluster_pairs", "ClusterPairs", "ACA_TOLERANCE", "POINT_CLUSTER",
           "PANEL_CLUSTER"]

#: Field points and panels per leaf of the cluster trees (the near blocks' size).
POINT_CLUSTER = 64
PANEL_CLUSTER = 64
#: A cluster pair is far (compressed) when the distance between their bounding boxes is at least
#: this many times the larger box's diagonal.
ADMISSIBLE = 0.5
#: The adaptive cross approximation of a far block stops when the last cross is below this
#: fraction of the block's (estimated) Frobenius norm; at most ACA_MAX_RANK crosses.
ACA_TOLERANCE = 1e-6
ACA_MAX_RANK = 48
#: Points far from the whole hull go through its skeleton panels (:func:`_skeleton_sums`) when
#: there are at least this many; the skeleton is found on a sample of them, to this tolerance.
SKELETON_MIN_POINTS = 600
SKELETON_DISTANCE = 0.5
SKELETON_SAMPLE = 160
SKELETON_TOLERANCE = 1e-6
SKELETON_SKETCH = 120
#: Beyond this many panel radii a panel's Rankine integrals seen from the free surface are its
#: second-order expansion about the centroid (one root instead of the Gauss rule's four; the
#: relative error (r / d)^4 below 1e-5).
QUADRUPOLE_RADII = 16.0


@dataclass(frozen=True)
class ClusterPairs:
    """The blocks of the (points x panels) influence, in compact form for the kernels.

    Cluster c of the points is ``points[point_start[c]:point_end[c]]`` (indices), of the panels
    ``panels[panel_start[d]:panel_end[d]]``; ``pairs`` (b, 2) holds the (c, d) of each block."""

    points: np.ndarray
    point_start: np.ndarray
    point_end: np.ndarray
    panels: np.ndarray
    panel_start: np.ndarray
    panel_end: np.ndarray
    pairs: np.ndarray


@dataclass
class _Tree:
    """A cluster tree by recursive coordinate bisection: node c holds ``order[start[c]:end[c]]``,
    its bounding box ``lo[c]``, ``hi[c]``, its children ``kids[c]`` (empty for a leaf)."""

    order: np.ndarray
    start: list
    end: list
    lo: list
    hi: list
    kids: list


def _tree(centers: np.ndarray, boxes_lo: np.ndarray, boxes_hi: np.ndarray, leaf: int) -> _Tree:
    order = np.arange(centers.shape[0])
    tree = _Tree(order, [], [], [], [], [])

    def node(a: int, b: int) -> int:
        idx = tree.order[a:b]
        c = len(tree.start)
        tree.start.append(a)
        tree.end.append(b)
        tree.lo.append(boxes_lo[idx].min(axis=0))
        tree.hi.append(boxes_hi[idx].max(axis=0))
        tree.kids.append(())
        if b - a > leaf:
            axis = int(np.argmax(np.ptp(centers[idx], axis=0)))
            tree.order[a:b] = idx[np.argsort(centers[idx, axis], kind="stable")]
            mid = a + (b - a) // 2
            tree.kids[c] = (node(a, mid), node(mid, b))
        return c

    node(0, centers.shape[0])
    return tree


def cluster_pairs(points: np.ndarray, panels: PanelArrays) -> tuple[ClusterPairs, ClusterPairs]:
    """The near and the far blocks of the influence of ``panels`` on ``points``.

    Points and panels are split into cluster trees (recursive coordinate bisection down to
    :data:`POINT_CLUSTER` and :data:`PANEL_CLUSTER`); going down both trees from the roots, a
    pair of clusters whose bounding boxes (the panels' with their corners) are at least
    :data:`ADMISSIBLE` times the larger diagonal apart is a far block (smooth, of low numerical
    rank), a pair of leaves that is not is a near block, and any other pair is split (the larger
    cluster). The far blocks are as large as the geometry allows (an H-matrix partition)."""
    corners = panels.corners
    pt = _tree(points, points, points, POINT_CLUSTER)
    qt = _tree(panels.centers, corners.min(axis=1), corners.max(axis=1), PANEL_CLUSTER)
    near, far = [], []
    todo = [(0, 0)]
    while todo:
        c, d = todo.pop()
        gap = np.maximum(0.0, np.maximum(pt.lo[c] - qt.hi[d], qt.lo[d] - pt.hi[c]))
        diag_p = float(np.linalg.norm(pt.hi[c] - pt.lo[c]))
        diag_q = float(np.linalg.norm(qt.hi[d] - qt.lo[d]))
        if float(np.linalg.norm(gap)) >= ADMISSIBLE * max(diag_p, diag_q):
            far.append((c, d))
        elif not pt.kids[c] and not qt.kids[d]:
            near.append((c, d))
        elif qt.kids[d] and (not pt.kids[c] or diag_q >= diag_p):
            todo += [(c, e) for e in qt.kids[d]]
        else:
            todo += [(e, d) for e in pt.kids[c]]

    def made(blocks):
        arr = np.array(sorted(blocks, key=lambda cd: -(pt.end[cd[0]] - pt.start[cd[0]])
                              * (qt.end[cd[1]] - qt.start[cd[1]])), dtype=np.int64).reshape(-1, 2)
        return ClusterPairs(pt.order.astype(np.int64), np.array(pt.start, np.int64), np.array(pt.end, np.int64),
                            qt.order.astype(np.int64), np.array(qt.start, np.int64), np.array(qt.end, np.int64),
                            arr)

    return made(near), made(far)


def _shares(blocks: ClusterPairs, workers: int, far: bool) -> np.ndarray:
    """The worker of each block: the largest first, each to the least loaded worker (the cost of a
    near block its entries, of a far one its rows and columns; numba's parallel loop would cut
    the list into contiguous runs, the large blocks all in the first)."""
    p = blocks.point_end[blocks.pairs[:, 0]] - blocks.point_start[blocks.pairs[:, 0]]
    q = blocks.panel_end[blocks.pairs[:, 1]] - blocks.panel_start[blocks.pairs[:, 1]]
    cost = (p + q).astype(float) if far else (p * q).astype(float)
    load = np.zeros(workers)
    owner = np.empty(cost.size, dtype=np.int64)
    for b in np.argsort(-cost, kind="stable"):
        w = int(np.argmin(load))
        owner[b] = w
        load[w] += cost[b]
    return owner


def _remote(points: np.ndarray, panels: PanelArrays) -> np.ndarray:
    """The points at least :data:`SKELETON_DISTANCE` times the hull's bounding-box diagonal from
    its box."""
    corners = panels.corners.reshape(-1, 3)
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    gap = np.maximum(0.0, np.maximum(lo - points, points - hi))
    return np.linalg.norm(gap, axis=1) >= SKELETON_DISTANCE * float(np.linalg.norm(hi - lo))


def _skeleton_sums(k: float, points: np.ndarray, remote: np.ndarray, geometry: tuple, src: np.ndarray,
                   dip: np.ndarray, use_dipoles: bool, out: np.ndarray) -> np.ndarray:
    """The sums at the points ``remote`` (far from the whole hull) through skeleton panels.

    Seen from afar the hull's influence has a low numerical rank: a column-pivoted QR of its S
    and D rows at a random sample of the remote points picks r skeleton panels J and the
    interpolation T with K(x, .) = K(x, J) [I T] (Halko, Martinsson & Tropp 2011, the
    interpolative decomposition), so that each remote point needs its r entries with the
    skeleton and the strengths gathered on it, src_J + T src_rest, instead of all n. The result
    is checked at other remote points against the full sums; where the check fails (never seen)
    the points are left to the blocks. Returns the (m,) mask of the points done."""
    import scipy.linalg

    centers = geometry[0]
    n = centers.shape[0]
    rng = np.random.default_rng(12345)
    # half the sample the remote points nearest the hull (where the rank is decided), half at random
    corners = geometry[4].reshape(-1, 3)
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    gap = np.linalg.norm(np.maximum(0.0, np.maximum(lo - points[remote], points[remote] - hi)), axis=1)
    size = min(remote.size, SKELETON_SAMPLE)
    nearest = remote[np.argsort(gap, kind="stable")[: size // 2]]
    sample = np.concatenate([nearest, rng.choice(np.setdiff1d(remote, nearest), size=size - nearest.size,
                                                 replace=False)])
    spare = np.setdiff1d(remote, sample)
    check = rng.choice(spare, size=min(spare.size, 24), replace=False)
    rows = np.empty((2 * sample.size, n))
    _dense(k, points, np.zeros_like(points), *geometry, sample, rows)
    scale = float(np.linalg.norm(np.ptp(corners, axis=0)))  # the D rows weigh as the S rows
    rows[sample.size:] *= scale
    # one BLAS thread: beside numba's threads (spinning after their loops) more only contend
    with blas_threads(1):
        # the pivoted QR of a random sketch of the rows (their column space kept to the tolerance),
        # of the rows themselves when the sketch is too thin for the rank
        for sketch in (min(rows.shape[0], SKELETON_SKETCH), rows.shape[0]):
            mixed = rows if sketch == rows.shape[0] else rng.standard_normal((sketch, rows.shape[0])) @ rows
            _, r_fac, piv = scipy.linalg.qr(mixed, mode="economic", pivoting=True, check_finite=False)
            diag = np.abs(np.diag(r_fac))
            rank = int(np.count_nonzero(diag > SKELETON_TOLERANCE * diag[0]))
            if rank < sketch - 8:
                break
        if rank >= min(rows.shape) - 8:  # the sample does not tell the rank: leave it to the blocks
            return np.zeros(points.shape[0], dtype=bool)
        skeleton, others = piv[:rank], piv[rank:]
        interp = scipy.linalg.solve_triangular(r_fac[:rank, :rank], r_fac[:rank, rank:], check_finite=False)
        gathered = np.zeros_like(src)
        gathered[skeleton] = src[skeleton] + interp @ src[others]
        gathered_d = np.zeros_like(dip)
        if use_dipoles:
            gathered_d[skeleton] = dip[skeleton] + interp @ dip[others]
    chunks = [remote[a:a + POINT_CLUSTER] for a in range(0, remote.size, POINT_CLUSTER)]
    p_start = np.arange(len(chunks), dtype=np.int64) * POINT_CLUSTER
    p_end = np.minimum(p_start + POINT_CLUSTER, remote.size)
    pairs = np.stack([np.arange(len(chunks)), np.zeros(len(chunks), dtype=np.int64)], axis=1)
    owner = np.arange(len(chunks), dtype=np.int64) % out.shape[0]
    args = (k, points, np.zeros_like(points)) + geometry
    trial = np.zeros((out.shape[0],) + out.shape[1:], dtype=out.dtype)
    exact = np.zeros_like(trial)
    one = np.zeros(1, dtype=np.int64)
    for target, strengths, part in ((exact, (src, dip), np.arange(n, dtype=np.int64)),
                                    (trial, (gathered, gathered_d), skeleton.astype(np.int64))):
        _near_sums(*args, *strengths, use_dipoles, check.astype(np.int64), one, np.array([check.size]), part, one,
                   np.array([part.size]), np.zeros((1, 2), dtype=np.int64), np.zeros(1, dtype=np.int64), target)
    want, got = exact.sum(axis=0)[check], trial.sum(axis=0)[check]
    if np.abs(got - want).max() > 100 * SKELETON_TOLERANCE * max(np.abs(want).max(), 1e-300):
        return np.zeros(points.shape[0], dtype=bool)
    _near_sums(*args, gathered, gathered_d, use_dipoles, remote.astype(np.int64), p_start, p_end,
               skeleton.astype(np.int64), np.zeros(1, dtype=np.int64), np.array([rank], dtype=np.int64), pairs, owner,
               out)
    done = np.zeros(points.shape[0], dtype=bool)
    done[remote] = True
    return done


def _near_box(points: np.ndarray, panels: PanelArrays) -> np.ndarray:
    """The points that may be inside the hull: within its bounding box (its image above z = 0
    included: a hull cut at z = 0 closes with it)."""
    corners = panels.corners.reshape(-1, 3)
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    hi[2] = max(hi[2], -lo[2])
    pad = 1e-9 * float(np.ptp(corners, axis=0).max())
    return np.all((points >= lo - pad) & (points <= hi + pad), axis=1)


def layer_potentials(points: np.ndarray, panels: PanelArrays, sources: np.ndarray, dipoles: np.ndarray | None,
                     k: float, water_depth: float, tab, ftab,
                     cache: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The potentials sum_j S_j(x) sources_j - sum_j D_j(x) dipoles_j at ``points``.

    Parameters
    ----------
    points : (m, 3) float
        Points of the fluid (m), z <= 0.
    panels : PanelArrays
        The panels carrying the layers (the hull, or the lid).
    sources : (n, c) complex
        Source strengths per panel and column (m/s per unit of the column's problem: the normal
        velocity of the direct formulation).
    dipoles : (n, c) complex or None
        Dipole strengths (m^2/s: the panel potentials); None for a source layer alone.
    k : float
        The quadrature wavenumber (1/m): the largest of K = omega^2 / g and the propagating
        wavenumber, as the influence matrices use it (deep water: K, the kernel's wavenumber).
    water_depth : float
        Depth (m) or inf.
    tab, ftab : tuple
        The deep-water and finite-depth kernel tables of the frequency (those of the solve).
    cache : dict, optional
        Kept between the calls of a sweep (the same points and panels): the block partition and
        the solid angles, which do not depend on the frequency.

    Returns
    -------
    potentials : (m, c) complex
        m^2/s per unit of the column's problem.
    solid_angle : (m,) float
        The solid angle (sr) that ``panels`` and their free-surface image subtend at each point
        (:func:`solid_angles`).
    """
    pts = np.ascontiguousarray(points, dtype=float)
    src = np.ascontiguousarray(sources, dtype=np.complex128)
    use_dipoles = dipoles is not None
    dip = np.ascontiguousarray(dipoles, dtype=np.complex128) if use_dipoles else src
    out = np.zeros((pts.shape[0], src.shape[1]), dtype=np.complex128)
    angle = np.zeros(pts.shape[0])
    finite = bool(np.isfinite(water_depth))
    depth = float(water_depth) if finite else 0.0
    p = panels
    geometry = (p.centers, p.normals, p.areas, p.radii, p.corners, p.qpoints, p.qweights, panel_moments(p), finite,
                depth, tab, ftab)
    workers = numba.get_num_threads()
    threads = np.zeros((workers, pts.shape[0], src.shape[1]), dtype=np.complex128)
    rest = np.arange(pts.shape[0])
    cache = {} if cache is None else cache
    if "remote" not in cache:
        cache["remote"] = _remote(pts, p)
    remote = cache["remote"]
    if np.count_nonzero(remote) >= SKELETON_MIN_POINTS:
        done = _skeleton_sums(float(k), pts, np.flatnonzero(remote), geometry, src, dip, use_dipoles, threads)
        rest = rest[~done]
    if rest.size:
        if ("blocks", rest.size) not in cache:
            cache[("blocks", rest.size)] = cluster_pairs(pts[rest], p)
        near, far = cache[("blocks", rest.size)]
        args = (float(k), pts, np.zeros_like(pts)) + geometry + (src, dip, use_dipoles)
        for blocks, kernel in ((near, _near_sums), (far, _far_sums)):
            if blocks.pairs.shape[0]:
                extra = (ACA_TOLERANCE, ACA_MAX_RANK) if kernel is _far_sums else ()
                owner = _shares(blocks, workers, far=kernel is _far_sums)
                kernel(*args, rest[blocks.points], blocks.point_start, blocks.point_end, blocks.panels,
                       blocks.panel_start, blocks.panel_end, blocks.pairs, *extra, owner, threads)
    out += threads.sum(axis=0)
    out += 1j * _imaginary_sums(float(k), pts, p, src, dip if use_dipoles else None, water_depth, ftab)
    if "angle" not in cache:
        near_hull = _near_box(pts, p)
        cache["angle"] = np.zeros(pts.shape[0])
        if np.any(near_hull):
            cache["angle"][near_hull] = solid_angles(pts[near_hull], p)
    angle[:] = cache["angle"]
    return out, angle


def _imaginary_sums(k: float, points: np.ndarray, p: PanelArrays, src: np.ndarray, dip: np.ndarray | None,
                    water_depth: float, ftab) -> np.ndarray:
    """The imaginary parts' sums (m, c): the propagating wave C Z(z) Z(zeta) J0(k R) is smooth, so
    its plane-wave expansion (:mod:`wavebody.green.propagating`) gives them as products of
    factors, by the rule the influence matrices take for their distant pairs (the centroid, or
    the panel's Gauss rule where k r > 0.5) for every pair."""
    from wavebody.bem.assembly import expansion_disk
    from wavebody.green.propagating import Vertical, column_factors, directions_needed, row_factors

    vertical = Vertical.finite(float(ftab[1]), float(water_depth)) if np.isfinite(water_depth) else Vertical.deep(k)
    center, reach = expansion_disk([points, p.qpoints.reshape(-1, 3)])
    m = directions_needed(vertical.k * 2.0 * reach)
    gauss = (k * p.radii > 0.5)[:, None]
    qpoints = np.where(gauss[:, :, None], p.qpoints, p.centers[:, None, :])
    weights = np.where(gauss, p.qweights, np.where(np.arange(p.qweights.shape[1]) == 0, p.areas[:, None], 0.0))
    rows = row_factors(vertical, points, None, center, m)
    q_s, q_x = column_factors(vertical, qpoints, weights, p.normals if dip is not None else None, center, m)
    out = rows @ (q_s.T @ src)
    if dip is not None:
        out -= rows @ (q_x.T @ dip)
    return out


def solid_angles(points: np.ndarray, panels: PanelArrays) -> np.ndarray:
    """The solid angle (sr) that the panels and their mirror image in z = 0 subtend at ``points``.

    With the normals out of the body, a hull cut at z = 0 and its image close into one surface:
    the sum is 0 at points of the fluid, of magnitude 4 pi at points inside the body and 2 pi on
    its surface (a submerged hull is closed on its own, its image then adds nothing below z = 0).
    """
    pts = np.ascontiguousarray(points, dtype=float)
    angle = np.zeros(pts.shape[0])
    p = panels
    _angles(pts, p.centers, p.normals, p.radii, p.corners, p.qpoints, p.qweights, angle)
    return angle


@njit(cache=True, parallel=True)
def _angles(points, centers, normals, radii, corners, qpoints, qweights, angle):
    for i in prange(points.shape[0]):
        o = np.empty(5)
        total = 0.0
        for j in range(centers.shape[0]):
            panel_integrals(points[i, 0], points[i, 1], points[i, 2], j, corners, normals, centers, radii, qpoints,
                            qweights, o)
            total += o[4]
            panel_integrals(points[i, 0], points[i, 1], -points[i, 2], j, corners, normals, centers, radii, qpoints,
                            qweights, o)
            total += o[4]
        angle[i] = total




@njit(cache=True, inline="always")
def _pair(i, j, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, finite, depth, tab,
          ftab, o):
    """The real parts (S_ij, D_ij) of the influence of panel j at point i (the bracket's -1/4 pi
    included): the Rankine terms exactly, the wave part by the pair's rule."""
    px = points[i, 0]
    py = points[i, 1]
    pz = points[i, 2]
    s_r, d_r = _rankine(px, py, pz, j, centers, normals, radii, corners, qpoints, qweights, finite, depth, o)
    cx = centers[j, 0]
    cy = centers[j, 1]
    cz = centers[j, 2]
    d_img = np.sqrt((px - cx) ** 2 + (py - cy) ** 2 + (pz + cz) ** 2)
    if _rule(d_img, radii[j], k) == 0:  # the centroid rule of _entry, inlined: no call per pair
        ws, wx = _accumulate(px, py, pz, 0.0, 0.0, 0.0, cx, cy, cz, areas[j], normals[j, 0], normals[j, 1],
                             normals[j, 2], k, True, finite, tab, ftab)
    else:
        ws, wx = _entry(i, j, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, True,
                        finite, tab, ftab, _real())
    return M_INV_4PI * (s_r + ws), M_INV_4PI * (d_r + wx)


@njit(cache=True, inline="always")
def _rankine(px, py, pz, j, centers, normals, radii, corners, qpoints, qweights, finite, depth, o):
    """The Rankine terms (S, D) of panel j at the point p: the source, its free-surface image and
    in finite depth its sea-bed image, integrated exactly (Gauss far away)."""
    panel_integrals(px, py, pz, j, corners, normals, centers, radii, qpoints, qweights, o)
    s_r = o[0]
    d_r = o[4]
    if pz == 0.0:  # a point of the free surface is its own image
        s_r += s_r
        d_r += d_r
    else:
        panel_integrals(px, py, -pz, j, corners, normals, centers, radii, qpoints, qweights, o)
        s_r += o[0]
        d_r += o[4]
    if finite:
        panel_integrals(px, py, -2.0 * depth - pz, j, corners, normals, centers, radii, qpoints, qweights, o)
        s_r += o[0]
        d_r += o[4]
    return s_r, d_r


@njit(cache=True, inline="always")
def _quadrupole(px, py, pz, j, centers, normals, areas, moments):
    """(int_j 1/r dS, int_j d/dn_xi 1/r dS) at the point p by the panel's expansion about its
    centroid c to second order: A / d + Q : grad grad (1/d) / 2, Q the panel's second moments
    (:func:`panel_moments`), and the normal derivative of that; the error is of the fourth order
    in the panel's radius over the distance, as the 2 x 2 Gauss rule's."""
    rx = px - centers[j, 0]
    ry = py - centers[j, 1]
    rz = pz - centers[j, 2]
    d2 = rx * rx + ry * ry + rz * rz
    inv = 1.0 / np.sqrt(d2)
    inv2 = inv * inv
    inv3 = inv2 * inv
    inv5 = inv3 * inv2
    qxx = moments[j, 0]
    qyy = moments[j, 1]
    qzz = moments[j, 2]
    qxy = moments[j, 3]
    qxz = moments[j, 4]
    qyz = moments[j, 5]
    trace = qxx + qyy + qzz
    qrx = qxx * rx + qxy * ry + qxz * rz
    qry = qxy * rx + qyy * ry + qyz * rz
    qrz = qxz * rx + qyz * ry + qzz * rz
    rqr = rx * qrx + ry * qry + rz * qrz
    area = areas[j]
    s = area * inv + 0.5 * (3.0 * rqr * inv5 - trace * inv3)
    # T_c = Q_ab d_a d_b d_c (1/d) = -15 (r.Q.r) r_c / d^7 + 3 (tr Q r_c + 2 (Q r)_c) / d^5
    inv7 = inv5 * inv2
    tx = -15.0 * rqr * rx * inv7 + 3.0 * (trace * rx + 2.0 * qrx) * inv5
    ty = -15.0 * rqr * ry * inv7 + 3.0 * (trace * ry + 2.0 * qry) * inv5
    tz = -15.0 * rqr * rz * inv7 + 3.0 * (trace * rz + 2.0 * qrz) * inv5
    nx = normals[j, 0]
    ny = normals[j, 1]
    nz = normals[j, 2]
    d = area * (nx * rx + ny * ry + nz * rz) * inv3 - 0.5 * (nx * tx + ny * ty + nz * tz)
    return s, d


def panel_moments(panels: PanelArrays) -> np.ndarray:
    """(n, 6) second moments of the panels about their centroids, Q = int (xi - c)(xi - c)^T dS
    (m^4), as xx, yy, zz, xy, xz, yz, by the panels' Gauss rule."""
    r = panels.qpoints - panels.centers[:, None, :]
    w = panels.qweights
    pairs = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
    return np.ascontiguousarray(np.stack([(w * r[:, :, a] * r[:, :, b]).sum(axis=1) for a, b in pairs], axis=1))


@njit(cache=True)
def _line(i_of, j_of, count, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, moments,
          finite, depth, tab, ftab, s_out, d_out):
    """The real (S, D) of ``count`` pairs (point ``i_of[e]``, panel ``j_of[e]``) into ``s_out``,
    ``d_out``: a row (one point, many panels) or a column (many points, one panel) of a block.
    In deep water the pairs of the centroid rule go through the batched kernel
    (:func:`wavebody.green.infinite_depth.wave_terms`: its passes overlap from one entry to the
    next), the others through :func:`_pair`'s rules."""
    o = np.empty(5)
    bx = np.empty(count)
    by = np.empty(count)
    brh = np.empty(count)
    which = np.empty(count, dtype=np.int64)
    nb = np.int64(0)
    for e in range(count):
        i = i_of[e]
        j = j_of[e]
        px = points[i, 0]
        py = points[i, 1]
        pz = points[i, 2]
        cx = centers[j, 0]
        cy = centers[j, 1]
        cz = centers[j, 2]
        d_img = np.sqrt((px - cx) ** 2 + (py - cy) ** 2 + (pz + cz) ** 2)
        if _rule(d_img, radii[j], k) == 0:
            if d_img > QUADRUPOLE_RADII * radii[j] and pz == 0.0:  # the panel as a source quadrupole
                s_r, d_r = _quadrupole(px, py, pz, j, centers, normals, areas, moments)
                s_r += s_r
                d_r += d_r
                if finite:  # the sea-bed image, twice as far
                    s_b, d_b = _quadrupole(px, py, -2.0 * depth - pz, j, centers, normals, areas, moments)
                    s_r += s_b
                    d_r += d_b
            else:
                s_r, d_r = _rankine(px, py, pz, j, centers, normals, radii, corners, qpoints, qweights, finite, depth,
                                    o)
            s_out[e] = s_r
            d_out[e] = d_r
            if finite:  # the finite-depth wave term has no batched kernel: the centroid rule here
                ws, wx = _accumulate(px, py, pz, 0.0, 0.0, 0.0, cx, cy, cz, areas[j], normals[j, 0], normals[j, 1],
                                     normals[j, 2], k, True, finite, tab, ftab)
                s_out[e] += ws
                d_out[e] += wx
                continue
            rh = np.sqrt((px - cx) ** 2 + (py - cy) ** 2)
            which[nb] = e
            brh[nb] = rh
            bx[nb] = k * rh
            by[nb] = -k * (pz + cz)
            nb += 1
        else:
            s_out[e], d_out[e] = _pair(i, j, k, points, fnormals, centers, normals, areas, radii, corners, qpoints,
                                       qweights, finite, depth, tab, ftab, o)
            s_out[e] /= M_INV_4PI
            d_out[e] /= M_INV_4PI
    if nb > 0:
        bf = np.empty(nb, dtype=np.complex128)
        bfx = np.empty(nb, dtype=np.complex128)
        work = np.empty((5, nb))
        patch = np.empty(nb, dtype=np.int64)
        wave_terms(bx, by, nb, bf, bfx, work, patch, tab[0], tab[1], tab[2], tab[3])
        for t in range(nb):
            e = which[t]
            i = i_of[e]
            j = j_of[e]
            val, d_r, d_z, d_zeta = _deep_parts(k, work[2, t], bf[t], bfx[t])
            inv_rh = 1.0 / brh[t] if brh[t] > 0.0 else 0.0
            wx = _normal_part(points[i, 0] - centers[j, 0], points[i, 1] - centers[j, 1], inv_rh, d_r, d_z, d_zeta,
                              0.0, 0.0, 0.0, normals[j, 0], normals[j, 1], normals[j, 2], True)
            s_out[e] += areas[j] * val
            d_out[e] += areas[j] * wx
    for e in range(count):
        s_out[e] *= M_INV_4PI
        d_out[e] *= M_INV_4PI


@njit(cache=True, parallel=True)
def _near_sums(k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, moments, finite, depth,
               tab, ftab, src, dip, use_dipoles, p_idx, p_start, p_end, q_idx, q_start, q_end, pairs, owner, out):
    """The near blocks' sums, row by row (:func:`_line`), into ``out[worker]`` (the blocks of
    ``owner``)."""
    c = src.shape[1]
    for tid in prange(out.shape[0]):
        for b in range(pairs.shape[0]):
            if owner[b] != tid:
                continue
            pc = pairs[b, 0]
            qc = pairs[b, 1]
            q = q_end[qc] - q_start[qc]
            cols = q_idx[q_start[qc]:q_end[qc]]
            s_row = np.empty(q)
            d_row = np.empty(q)
            rows = np.empty(q, dtype=np.int64)
            for a in range(p_start[pc], p_end[pc]):
                i = p_idx[a]
                rows[:] = i
                _line(rows, cols, q, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                      moments, finite, depth, tab, ftab, s_row, d_row)
                for e in range(q):
                    j = cols[e]
                    for col in range(c):
                        out[tid, i, col] += s_row[e] * src[j, col]
                    if use_dipoles:
                        for col in range(c):
                            out[tid, i, col] -= d_row[e] * dip[j, col]


@njit(cache=True, parallel=True)
def _far_sums(k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, moments, finite, depth,
              tab, ftab, src, dip, use_dipoles, p_idx, p_start, p_end, q_idx, q_start, q_end, pairs, tol, max_rank,
              owner, out):
    """The far blocks' sums, each block's S and D (stacked, 2 p x q) by an adaptive cross
    approximation with partial pivoting (Bebendorf 2000): crosses of one row and one column of
    the remainder, each evaluated entry by entry, until the last cross is below ``tol`` of the
    approximation's Frobenius norm (estimated by the sum of the crosses' squared norms); then
    S @ src - D @ dip through the factors, into
    ``out[worker]`` (the blocks of ``owner``)."""
    c = src.shape[1]
    for tid in prange(out.shape[0]):
        for b in range(pairs.shape[0]):
            if owner[b] != tid:
                continue
            pc = pairs[b, 0]
            qc = pairs[b, 1]
            p0 = p_start[pc]
            p = p_end[pc] - p0
            q0 = q_start[qc]
            q = q_end[qc] - q0
            u = np.zeros((max_rank, 2 * p))
            v = np.zeros((max_rank, q))
            used = np.zeros(2 * p, dtype=np.bool_)
            row = np.empty(q)
            row_d = np.empty(q)
            col = np.empty(2 * p)
            col_s = np.empty(p)
            col_d = np.empty(p)
            cols = q_idx[q0:q0 + q]
            rows_p = p_idx[p0:p0 + p]
            row_i = np.empty(q, dtype=np.int64)
            col_j = np.empty(p, dtype=np.int64)
            # the D rows scaled by the clusters' distance: S and D then weigh alike in the norm
            dist2 = 0.0
            for axis in range(3):
                mid_p = 0.0
                mid_q = 0.0
                for a in range(p):
                    mid_p += points[p_idx[p0 + a], axis]
                for e in range(q):
                    mid_q += centers[q_idx[q0 + e], axis]
                dist2 += (mid_p / p - mid_q / q) ** 2
            scale = np.sqrt(dist2)
            norm2 = 0.0
            rank = 0
            r_star = 0
            while rank < max_rank:
                used[r_star] = True
                i = p_idx[p0 + (r_star % p)]
                row_i[:] = i  # the row of point i: its S and D entries at once
                _line(row_i, cols, q, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                      moments, finite, depth, tab, ftab, row, row_d)
                if r_star >= p:
                    for e in range(q):
                        row[e] = row_d[e] * scale
                for l in range(rank):
                    f = u[l, r_star]
                    for e in range(q):
                        row[e] -= f * v[l, e]
                j_star = 0
                best = 0.0
                for e in range(q):
                    if abs(row[e]) > best:
                        best = abs(row[e])
                        j_star = e
                if best == 0.0:  # this row is already represented: the next unused one
                    nxt = -1
                    for a in range(2 * p):
                        if not used[a]:
                            nxt = a
                            break
                    if nxt < 0:
                        break
                    r_star = nxt
                    continue
                pivot = row[j_star]
                j = q_idx[q0 + j_star]
                col_j[:] = j  # the column of panel j: S rows, then D rows
                _line(rows_p, col_j, p, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                      moments, finite, depth, tab, ftab, col_s, col_d)
                for a in range(p):
                    col[a] = col_s[a]
                    col[p + a] = col_d[a] * scale
                for l in range(rank):
                    f = v[l, j_star]
                    for a in range(2 * p):
                        col[a] -= f * u[l, a]
                uu = 0.0
                vv = 0.0
                for a in range(2 * p):
                    u[rank, a] = col[a] / pivot
                    uu += u[rank, a] * u[rank, a]
                for e in range(q):
                    v[rank, e] = row[e]
                    vv += row[e] * row[e]
                # the norm's estimate without the crosses' inner products (the crosses of partial
                # pivoting are nearly orthogonal; the r^2 (p + q) products cost more than the entries)
                norm2 += uu * vv
                rank += 1
                if uu * vv <= tol * tol * norm2:
                    break
                r_star = -1
                best = -1.0
                for a in range(2 * p):
                    if not used[a] and abs(col[a]) > best:
                        best = abs(col[a])
                        r_star = a
                if r_star < 0:
                    break
            # the block's sums: S @ src - D @ dip = U_S (V src) - U_D (V dip)
            for l in range(rank):
                for col_i in range(c):
                    vs = 0.0 + 0.0j
                    vd = 0.0 + 0.0j
                    for e in range(q):
                        vs += v[l, e] * src[q_idx[q0 + e], col_i]
                        if use_dipoles:
                            vd += v[l, e] * dip[q_idx[q0 + e], col_i]
                    for a in range(p):
                        i = p_idx[p0 + a]
                        out[tid, i, col_i] += u[l, a] * vs
                        if use_dipoles:
                            out[tid, i, col_i] -= u[l, p + a] / scale * vd


@njit(cache=True, parallel=True)
def _dense(k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, moments, finite, depth, tab,
           ftab, rows_of, out):
    """The real S rows (first half of ``out``) and D rows (second half) of the points ``rows_of``."""
    m = rows_of.shape[0]
    n = centers.shape[0]
    cols = np.arange(n)
    for a in prange(m):
        rows = np.full(n, rows_of[a])
        s_row = np.empty(n)
        d_row = np.empty(n)
        _line(rows, cols, n, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, moments,
              finite, depth, tab, ftab, s_row, d_row)
        out[a] = s_row
        out[m + a] = d_row
