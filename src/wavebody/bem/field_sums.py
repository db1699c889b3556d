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

import numba
import numpy as np

from wavebody.bem import field_blocks as fb
from wavebody.bem import field_kernels as fk
from wavebody.bem.linear import blas_threads
from wavebody.bem.panels import PanelArrays

__all__ = ["layer_potentials", "solid_angles", "ACA_TOLERANCE", "SKELETON_MIN_POINTS"]

#: The adaptive cross approximation of a far block stops when the last cross is below this
#: fraction of the block's (estimated) Frobenius norm; at most ACA_MAX_RANK crosses.
ACA_TOLERANCE = 1e-6
ACA_MAX_RANK = 48
#: Points far from the whole hull go through its skeleton panels (:func:`_skeleton_sums`) when
#: there are at least this many; the skeleton is found on a sample of them (the pivoted QR on a
#: random sketch of its rows), to this tolerance.
SKELETON_MIN_POINTS = 600
SKELETON_SAMPLE = 160
SKELETON_TOLERANCE = 1e-6
SKELETON_SKETCH = 120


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
    fk.dense_rows(k, points, np.zeros_like(points), *geometry, sample, rows)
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
    chunks = [remote[a:a + fb.POINT_CLUSTER] for a in range(0, remote.size, fb.POINT_CLUSTER)]
    p_start = np.arange(len(chunks), dtype=np.int64) * fb.POINT_CLUSTER
    p_end = np.minimum(p_start + fb.POINT_CLUSTER, remote.size)
    pairs = np.stack([np.arange(len(chunks)), np.zeros(len(chunks), dtype=np.int64)], axis=1)
    owner = np.arange(len(chunks), dtype=np.int64) % out.shape[0]
    args = (k, points, np.zeros_like(points)) + geometry
    trial = np.zeros((out.shape[0],) + out.shape[1:], dtype=out.dtype)
    exact = np.zeros_like(trial)
    one = np.zeros(1, dtype=np.int64)
    for target, strengths, part in ((exact, (src, dip), np.arange(n, dtype=np.int64)),
                                    (trial, (gathered, gathered_d), skeleton.astype(np.int64))):
        fk.near_sums(*args, *strengths, use_dipoles, check.astype(np.int64), one, np.array([check.size]), part, one,
                   np.array([part.size]), np.zeros((1, 2), dtype=np.int64), np.zeros(1, dtype=np.int64), target)
    want, got = exact.sum(axis=0)[check], trial.sum(axis=0)[check]
    if np.abs(got - want).max() > 100 * SKELETON_TOLERANCE * max(np.abs(want).max(), 1e-300):
        return np.zeros(points.shape[0], dtype=bool)
    fk.near_sums(*args, gathered, gathered_d, use_dipoles, remote.astype(np.int64), p_start, p_end,
               skeleton.astype(np.int64), np.zeros(1, dtype=np.int64), np.array([rank], dtype=np.int64), pairs, owner,
               out)
    done = np.zeros(points.shape[0], dtype=bool)
    done[remote] = True
    return done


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
    table, step = np.zeros((3, 4, 4)), 0.0
    if finite and np.any(pts[:, 2] == 0.0):  # points on the free surface: the wave term from a table
        xy = np.concatenate([pts[:, :2], p.centers[:, :2]])
        table, step = fk.finite_depth_table(float(k), depth, float(np.hypot(*np.ptp(xy, axis=0))), tab, ftab)
    aux = (fk.panel_moments(p), table, step)
    geometry = (p.centers, p.normals, p.areas, p.radii, p.corners, p.qpoints, p.qweights, aux, finite, depth, tab,
                ftab)
    workers = numba.get_num_threads()
    threads = np.zeros((workers, pts.shape[0], src.shape[1]), dtype=np.complex128)
    rest = np.arange(pts.shape[0])
    cache = {} if cache is None else cache
    if "remote" not in cache:
        cache["remote"] = fb.remote_points(pts, p)
    remote = cache["remote"]
    if np.count_nonzero(remote) >= SKELETON_MIN_POINTS:
        done = _skeleton_sums(float(k), pts, np.flatnonzero(remote), geometry, src, dip, use_dipoles, threads)
        rest = rest[~done]
    if rest.size:
        if ("blocks", rest.size) not in cache:
            cache[("blocks", rest.size)] = fb.cluster_pairs(pts[rest], p)
        near, far = cache[("blocks", rest.size)]
        args = (float(k), pts, np.zeros_like(pts)) + geometry + (src, dip, use_dipoles)
        for blocks, kernel in ((near, fk.near_sums), (far, fk.far_sums)):
            if blocks.pairs.shape[0]:
                extra = (ACA_TOLERANCE, ACA_MAX_RANK) if kernel is fk.far_sums else ()
                owner = fb.worker_shares(blocks, workers, far=kernel is fk.far_sums)
                kernel(*args, rest[blocks.points], blocks.point_start, blocks.point_end, blocks.panels,
                       blocks.panel_start, blocks.panel_end, blocks.pairs, *extra, owner, threads)
    out += threads.sum(axis=0)
    out += 1j * _imaginary_sums(float(k), pts, p, src, dip if use_dipoles else None, water_depth, ftab)
    if "angle" not in cache:
        near_hull = fb.near_box(pts, p)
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
    fk.angles(pts, p.centers, p.normals, p.radii, p.corners, p.qpoints, p.qweights, angle)
    return angle
