"""Per-frequency influence matrices of the full free-surface Green function: their real parts.

    deep water:    G = -(1/4 pi) [1/r + 1/r1 + 2 K F(K R, -K (z + zeta))]
    finite depth:  G = -(1/4 pi) [1/r + 1/r1 + H(R, z, zeta)],  H = 1/r2 + smooth wave part

The Rankine terms (1/r, the free-surface image 1/r1 and, in finite depth, the sea-bed image 1/r2)
are integrated exactly over the panels once per mesh and passed in; the rest is integrated pair by
pair by the rule each pair needs (:mod:`wavebody.bem.wave_quadrature`). Here are the layouts of
the assembly (:func:`wave_influence`): row by row, pair-symmetric tiles (the identity or a mirror:
one kernel evaluation for the entries (i, j) and (j, i)) and the pairs of inverse rotations.

Only the real parts are formed here, into real arrays: the imaginary part of the wave term (the
propagating wave, smooth and of low rank) is given in separable form by
:mod:`wavebody.green.propagating` with one rule per column (the one its distant pairs take), and
:func:`wavebody.bem.near_imaginary.near_imaginary` gives the sparse correction of the pairs with a
finer rule.
"""

from __future__ import annotations

import functools

import numba
import numpy as np
from numba import njit, prange

from wavebody._numba import install as _install_kernel_cache
from wavebody.bem.wave_quadrature import (
    M_INV_4PI,
    _accumulate,
    _deep_parts,
    _entry,
    _finite_real,
    _kernel,
    _normal_part,
    _real,
    _rule,
)
from wavebody.green.finite_depth import MAX_TERMS, finite_depth_term_rows, prepare_finite_depth, vertical_rows
from wavebody.green.infinite_depth import wave_terms

_install_kernel_cache()  # before the kernels below are decorated: their cache directory

#: side of the square tiles of the pair-symmetric assembly (entries): faster than 32 and 48; 128
#: is much slower (with complex tiles its three 128 x 128 buffers pass malloc's mmap threshold:
#: fresh pages, faulted in, for every tile)
TILE = 64


@functools.lru_cache(maxsize=1)
def placeholder_finite_depth_table() -> tuple:
    """A valid finite-depth table passed (unused) to the kernel in deep water (numba needs types)."""
    return tuple(prepare_finite_depth(1.0, 10.0, 9.81))


@njit(cache=True, inline="always")
def _centroid_pair(ri, j, rj, i, k, fpoints, fnormals, centers, normals, areas, want_d, finite, tab, ftab):
    """Wave parts of the entries (ri, j) and (rj, i) from one kernel evaluation at the centroids.

    Valid when the field point of row ``ri`` is g x_i and that of row ``rj`` is g' x_j, x the
    centroids, with |g x_i - x_j| = |g' x_j - x_i| horizontally for a horizontal isometry g and
    g' = g^-1 (the identity or a mirror: g' = g, ri = i, rj = j; a rotation by 2 pi p / n:
    g' the rotation by -2 pi p / n): the two entries then have the same horizontal distance
    with z and zeta swapped."""
    dx = fpoints[ri, 0] - centers[j, 0]
    dy = fpoints[ri, 1] - centers[j, 1]
    rh = np.sqrt(dx * dx + dy * dy)
    val, d_r, d_z, d_zeta = _kernel(rh, fpoints[ri, 2], centers[j, 2], k, finite, tab, ftab)
    return _centroid_pair_from(ri, j, rj, i, dx, dy, rh, val, d_r, d_z, d_zeta, fpoints, fnormals, centers, normals,
                               areas, want_d)


@njit(cache=True, inline="always")
def _centroid_pair_from(ri, j, rj, i, dx, dy, rh, val, d_r, d_z, d_zeta, fpoints, fnormals, centers, normals, areas,
                        want_d):
    """:func:`_centroid_pair` from the horizontal offset (dx, dy) of the pair (ri, j), its length
    ``rh`` and the kernel's (value, d/dR, d/dz, d/dzeta) there."""
    # one reciprocal for both directions (the centroid rule's pairs are apart: rh > 0 unless one is
    # right above the other, then the horizontal parts vanish)
    inv_rh = 1.0 / rh if rh > 0.0 else 0.0
    x_ij = _normal_part(dx, dy, inv_rh, d_r, d_z, d_zeta, fnormals[ri, 0], fnormals[ri, 1], fnormals[ri, 2],
                            normals[j, 0], normals[j, 1], normals[j, 2], want_d)
    ex = fpoints[rj, 0] - centers[i, 0]
    ey = fpoints[rj, 1] - centers[i, 1]
    x_ji = _normal_part(ex, ey, inv_rh, d_r, d_zeta, d_z, fnormals[rj, 0], fnormals[rj, 1], fnormals[rj, 2],
                            normals[i, 0], normals[i, 1], normals[i, 2], want_d)
    return areas[j] * val, areas[j] * x_ij, areas[i] * val, areas[i] * x_ji


@njit(cache=True, inline="always")
def _is_centroid_pair(ri, j, i, k, fpoints, centers, radii):
    """Both entries of the pair of (ri, j) take the centroid rule (see :func:`_entry`): the
    collocation point of row ``ri`` against panel j, and its partner, row rj against panel i
    (the same distance to the image, the larger of the two panel radii)."""
    rmax = max(radii[i], radii[j])
    d2_img = ((fpoints[ri, 0] - centers[j, 0]) ** 2 + (fpoints[ri, 1] - centers[j, 1]) ** 2
              + (fpoints[ri, 2] + centers[j, 2]) ** 2)
    return d2_img >= 64.0 * rmax * rmax and k * rmax <= 0.5  # the distance >= 8 rmax, without a root


@njit(cache=True, inline="always")
def _with_rankine(ri, j, rj, i, s_ij, x_ij, s_ji, x_ji, s_rankine, x_rankine):
    """Entries (ri, j) and (rj, i) of S and X: the wave parts plus the Rankine parts, times -1/4 pi."""
    return ((s_rankine[ri, j] + s_ij) * M_INV_4PI, (x_rankine[ri, j] + x_ij) * M_INV_4PI,
            (s_rankine[rj, i] + s_ji) * M_INV_4PI, (x_rankine[rj, i] + x_ji) * M_INV_4PI)


def wave_influence(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, s_rankine,
                   x_rankine, want_d, finite, tab, ftab, pair_symmetric=False, vn=None, rotation_order=0, twins=None):
    """Real parts of the influence matrices at one frequency.

    The imaginary parts (the propagating wave, a smooth function of low numerical rank) are not
    formed here: :mod:`wavebody.green.propagating` gives them in separable form, and
    :class:`wavebody.bem.assembly.Block` adds them.

    Parameters
    ----------
    k : float
        Largest of the deep-water and propagating wavenumbers (1/m): sets the quadrature rule.
    fpoints, fnormals : (m, 3) float
        Field (collocation) points and their normals: the rows.
    centers, normals, areas, radii, corners, qpoints, qweights
        The source panels: the columns.
    s_rankine, x_rankine : (n, n) float
        Exact panel integrals of the Rankine terms (source and images) of the bracket.
    want_d : bool
        Direct formulation (X = dipole matrix D) or source formulation (X = K).
    finite : bool
        Finite depth (``ftab``, the fields of a FiniteDepthTable) or deep water (``tab``, the
        fields of the DeepWaterTable).
    pair_symmetric : bool
        The field points are the panel centroids under the identity or a mirror (m = n): a pair
        whose two directions both take the centroid rule is evaluated once for both entries
        (the kernel depends on R, z and zeta only, and the two directions swap z and zeta), which
        halves the kernel evaluations of the distant pairs.
    vn : (n, c) complex, optional
        If given, Re S is not stored: the product (Re S) @ vn is formed tile by tile instead (the
        right-hand side of the direct formulation; saves an N x N array).
    rotation_order : int
        n >= 2 when the field points are the panel centroids rotated by 2 pi p / n about the z axis
        for p = 1 ... n - 1, stacked (m = (n - 1) n_panels): the entry of rotation p, row i and
        column j and that of rotation n - p, row j and column i then share one kernel evaluation
        when both take the centroid rule (the rotations by 2 pi p / n and -2 pi p / n are
        inverse isometries).
    twins : Twins, optional
        With ``pair_symmetric``: ranges of panels whose block on itself is that of an earlier
        range (identical bodies, :mod:`wavebody.bem.twins`; their ``s_rankine`` and
        ``x_rankine`` blocks equal too): those entries are copied, not worked out.

    Returns
    -------
    S : (m, n) float, or (Re S) @ vn (m, c) complex if ``vn`` is given
        Re S_ij = Re int_j G(x_i, xi) dS.
    X : (m, n) float
        Re X_ij = Re int_j dG/dn_xi dS (direct) or Re n_i . grad_x int_j G dS (source).
    """
    m = fpoints.shape[0]
    store_s = vn is None
    if store_s:
        vn_parts = np.zeros((centers.shape[0], 0))
    else:  # the real and imaginary parts side by side: the real matrix times both in one product
        vn = np.asarray(vn, dtype=np.complex128)
        vn_parts = np.ascontiguousarray(np.concatenate([vn.real, vn.imag], axis=1))
    # one accumulator per numba thread (tiles of one row block run on different threads)
    acc = np.zeros((0 if store_s else numba.config.NUMBA_NUM_THREADS, m, vn_parts.shape[1]))
    rot = int(rotation_order)
    if rot and fpoints.shape[0] != (rot - 1) * centers.shape[0]:
        raise ValueError(f"rotation_order = {rot}: expected {(rot - 1) * centers.shape[0]} field points")
    # the outputs allocated by numpy, which asks the kernel for huge pages for large arrays (numba's
    # allocator does not): fewer page faults and TLB misses as the tiles write their transposes
    s_out = np.empty((m, centers.shape[0]) if store_s else (0, 0))
    x_out = np.empty((m, centers.shape[0]))
    if twins is not None and pair_symmetric and not rot and m == centers.shape[0]:
        return _with_twins(twins, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                           s_rankine, x_rankine, want_d, finite, tab, ftab, vn, vn_parts, acc, s_out, x_out)
    _wave_influence(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, s_rankine,
                    x_rankine, want_d, finite, tab, ftab, pair_symmetric, vn_parts, acc, rot, s_out, x_out)
    if store_s:
        return s_out, x_out
    return _streamed(acc, vn), x_out


def _streamed(acc: np.ndarray, vn: np.ndarray) -> np.ndarray:
    """(Re S) @ vn, complex (m, c), from the threads' accumulators of its real and imaginary parts."""
    total = acc.sum(axis=0)
    c = vn.shape[1]
    return total[:, :c] + 1j * total[:, c:]


def _with_twins(twins, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, s_rankine,
                x_rankine, want_d, finite, tab, ftab, vn, vn_parts, acc, s_out, x_out):
    """:func:`wave_influence` of a pair-symmetric block with identical bodies: the pair tiles leave
    out the copied entries (and, S not stored, keep the source blocks of S), which are then copied
    (X, S) or multiplied (the copies' part of S @ vn: the source block of S times their rows of vn)."""
    store_s = vn is None
    group = twins.group
    if store_s:
        keep_src = keep_row = np.full(0, -1, dtype=np.int64)
        s_keep = np.empty((0, 0))
    else:
        keep_src, keep_row, size = twins.keep_index()
        s_keep = np.empty((size, size))
    _pair_tiles(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, s_rankine,
                x_rankine, want_d, finite, tab, ftab, vn_parts, acc, group, keep_src, keep_row, s_keep, s_out, x_out,
                numba.get_num_threads())
    twins.fill(x_out)
    if store_s:
        return twins.fill(s_out), x_out
    for a0, b0, length in twins.copies:
        r0 = keep_row[a0]
        acc[0, b0:b0 + length] += s_keep[r0:r0 + length, r0:r0 + length] @ vn_parts[b0:b0 + length]
    return _streamed(acc, vn), x_out


@njit(cache=True, inline="always")
def _store(s_out, acc, vn, store_s, tid, i, j, value):
    """S_ij = ``value``: stored, or added to row i of this thread's S @ vn (``vn`` its real and
    imaginary parts side by side)."""
    if store_s:
        s_out[i, j] = value
    else:
        for c in range(vn.shape[1]):
            acc[tid, i, c] += value * vn[j, c]


@njit(cache=True, inline="always")
def _pair_values(ri, j, rj, i, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                 s_rankine, x_rankine, want_d, finite, tab, ftab):
    """Entries (ri, j) and (rj, i) of S and X, the field points of rows ``ri`` and ``rj`` being
    images of the centroids i and j under inverse horizontal isometries (see
    :func:`_centroid_pair`): one kernel evaluation for both when both take the centroid rule, else
    each by its own rule. Returns (S_ri_j, X_ri_j, S_rj_i, X_rj_i)."""
    if _is_centroid_pair(ri, j, i, k, fpoints, centers, radii):
        s_ij, x_ij, s_ji, x_ji = _centroid_pair(ri, j, rj, i, k, fpoints, fnormals, centers, normals, areas, want_d,
                                                finite, tab, ftab)
    else:
        s_ij, x_ij = _entry(ri, j, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                            want_d, finite, tab, ftab, _real())
        s_ji, x_ji = _entry(rj, i, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                            want_d, finite, tab, ftab, _real())
    return _with_rankine(ri, j, rj, i, s_ij, x_ij, s_ji, x_ji, s_rankine, x_rankine)


@njit(cache=True, inline="always")
def _put_tile_pair(i, j, i0, j0, diagonal, v_ij, x_ij, v_ji, x_ji, x_out, s_ij, s_ji, x_ji_tile):
    """Store the entries (i, j) and (j, i) of a pair-symmetric tile: X_ij in ``x_out`` (along its
    row), X_ji in the tile's transpose buffer ``x_ji_tile`` (copied out row by row when the tile is
    done: written directly, consecutive entries would be a row of ``x_out`` apart, each on its own
    page); S in the tile's buffers ``s_ij`` (rows of the tile) and ``s_ji`` (its transpose). A
    diagonal tile holds both triangles in ``s_ij`` and writes X_ji directly (its rows are the
    tile's own)."""
    x_out[i, j] = x_ij
    s_ij[i - i0, j - j0] = v_ij
    if diagonal:
        x_out[j, i] = x_ji
        s_ij[j - i0, i - j0] = v_ji
    else:
        x_ji_tile[j - j0, i - i0] = x_ji
        s_ji[j - j0, i - i0] = v_ji


@njit(cache=True, inline="always")
def _pair(ri, j, rj, i, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, s_rankine,
          x_rankine, want_d, finite, tab, ftab, s_out, x_out, acc, vn, store_s, tid):
    """:func:`_pair_values`, stored: X in ``x_out``, S in ``s_out`` or added to this thread's S @ vn."""
    s_ij, x_ij, s_ji, x_ji = _pair_values(ri, j, rj, i, k, fpoints, fnormals, centers, normals, areas, radii, corners,
                                          qpoints, qweights, s_rankine, x_rankine, want_d, finite, tab, ftab)
    _store_pair(ri, j, rj, i, s_ij, x_ij, s_ji, x_ji, s_out, x_out, acc, vn, store_s, tid)


@njit(cache=True, inline="always")
def _store_pair(ri, j, rj, i, s_ij, x_ij, s_ji, x_ji, s_out, x_out, acc, vn, store_s, tid):
    """Entries (ri, j) and (rj, i): X in ``x_out``, S in ``s_out`` or added to this thread's S @ vn."""
    _store(s_out, acc, vn, store_s, tid, ri, j, s_ij)
    x_out[ri, j] = x_ij
    _store(s_out, acc, vn, store_s, tid, rj, i, s_ji)
    x_out[rj, i] = x_ji


@njit(cache=True, inline="always")
def _own_partner(ri, i, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, s_rankine,
                 x_rankine, want_d, finite, tab, ftab, s_out, x_out, acc, vn, store_s, tid):
    """Entry (ri, i) of a rotation by pi (its own inverse), row i's image against panel i: by its
    own rule, stored."""
    ws, wx = _entry(ri, i, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, want_d,
                    finite, tab, ftab, _real())
    _store(s_out, acc, vn, store_s, tid, ri, i, (s_rankine[ri, i] + ws) * M_INV_4PI)
    x_out[ri, i] = (x_rankine[ri, i] + wx) * M_INV_4PI


def _wave_influence(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, s_rankine,
                    x_rankine, want_d, finite, tab, ftab, pair_symmetric, vn, acc, rotation_order, s_out, x_out):
    """:func:`wave_influence` into ``s_out`` and ``x_out`` (``vn`` with no columns: store S; else
    accumulate S @ vn in ``acc``), by the kernel of the layout: each layout is its own compiled
    function, compiled the first time a solve needs it (one large function with every layout took
    minutes to compile)."""
    if rotation_order >= 2:
        kernel = _rotations_finite if finite else _rotations
    elif pair_symmetric and fpoints.shape[0] == centers.shape[0]:
        none = np.full(0, -1, dtype=np.int64)
        _pair_tiles(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, s_rankine,
                    x_rankine, want_d, finite, tab, ftab, vn, acc, none, none, none, np.empty((0, 0)), s_out, x_out,
                    numba.get_num_threads())
        return
    else:
        kernel = _rows
    kernel(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, s_rankine, x_rankine,
           want_d, finite, tab, ftab, vn, acc, rotation_order, s_out, x_out)


@njit(cache=True, parallel=True)
def _rotations_finite(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                      s_rankine, x_rankine, want_d, finite, tab, ftab, vn, acc, rotation_order, s_out, x_out):
    """:func:`_wave_influence` with a rotation in finite depth."""
    n = centers.shape[0]
    store_s = vn.shape[1] == 0
    # finite depth: tasks (i, j), each over the rotations p = 1 ... n_rot // 2 (entry (p, i, j)
    # paired with (n_rot - p, j, i) as below): the depths of the pair are those of every
    # rotation, so the fits' vertical sums are made once per task (vertical_rows) and each
    # rotation costs their radial sums only
    n_rot = rotation_order
    half = n_rot // 2
    for t in prange(n * n):
        tid = numba.get_thread_id()
        i = t // n
        j = t % n
        rows = np.empty((2, 3, 3, MAX_TERMS))
        made = False
        for p in range(1, half + 1):
            q = n_rot - p
            ri = (p - 1) * n + i
            rj = (q - 1) * n + j
            if p == q and j <= i:
                if j == i:
                    _own_partner(ri, i, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints,
                                 qweights, s_rankine, x_rankine, want_d, finite, tab, ftab, s_out, x_out, acc, vn,
                                 store_s, tid)
                continue  # j < i: the task (j, i) has the pair
            if not _is_centroid_pair(ri, j, i, k, fpoints, centers, radii):
                _pair(ri, j, rj, i, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints,
                      qweights, s_rankine, x_rankine, want_d, finite, tab, ftab, s_out, x_out, acc, vn, store_s,
                      tid)
                continue
            if not made:
                vertical_rows(fpoints[ri, 2], centers[j, 2], ftab[2], ftab[6], ftab[7], ftab[10], rows)
                made = True
            dx = fpoints[ri, 0] - centers[j, 0]
            dy = fpoints[ri, 1] - centers[j, 1]
            rh = np.sqrt(dx * dx + dy * dy)
            hh, h_r, h_z, h_zeta = finite_depth_term_rows(rh, fpoints[ri, 2], centers[j, 2], rows, ftab[0], ftab[1],
                                                          ftab[2], ftab[3], ftab[4], ftab[5], ftab[6], ftab[7],
                                                          ftab[8], ftab[9], ftab[10], ftab[11], ftab[12], ftab[13],
                                                          ftab[14])
            val, d_r, d_z, d_zeta = _finite_real(hh, h_r, h_z, h_zeta, rh, fpoints[ri, 2], centers[j, 2], ftab[2])
            w_ij, y_ij, w_ji, y_ji = _centroid_pair_from(ri, j, rj, i, dx, dy, rh, val, d_r, d_z, d_zeta, fpoints,
                                                         fnormals, centers, normals, areas, want_d)
            v_ij, x_ij, v_ji, x_ji = _with_rankine(ri, j, rj, i, w_ij, y_ij, w_ji, y_ji, s_rankine, x_rankine)
            _store_pair(ri, j, rj, i, v_ij, x_ij, v_ji, x_ji, s_out, x_out, acc, vn, store_s, tid)


@njit(cache=True, parallel=True)
def _rotations(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
               s_rankine, x_rankine, want_d, finite, tab, ftab, vn, acc, rotation_order, s_out, x_out):
    """:func:`_wave_influence` with a rotation in deep water."""
    n = centers.shape[0]
    store_s = vn.shape[1] == 0
    # tasks (p, i), p = 1 ... n_rot // 2: row i of rotation p against every column j, paired with
    # row j of rotation n_rot - p against column i (rotation n_rot / 2 is its own partner)
    n_rot = rotation_order
    half = n_rot // 2
    for t in prange(half * n):
        tid = numba.get_thread_id()
        p = 1 + t // n
        i = t % n
        q = n_rot - p
        ri = (p - 1) * n + i
        j_start = 0
        if p == q:
            _own_partner(ri, i, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                         s_rankine, x_rankine, want_d, finite, tab, ftab, s_out, x_out, acc, vn, store_s, tid)
            j_start = i + 1
        for j in range(j_start, n):
            _pair(ri, j, (q - 1) * n + j, i, k, fpoints, fnormals, centers, normals, areas, radii, corners,
                  qpoints, qweights, s_rankine, x_rankine, want_d, finite, tab, ftab, s_out, x_out, acc, vn,
                  store_s, tid)


@njit(cache=True, inline="always")
def _copied(group, i, j):
    """The entry (i, j) is a twin's copy (see :class:`wavebody.bem.twins.Twins`; ``group`` empty: none is)."""
    return group.shape[0] > 0 and group[i] >= 0 and group[i] == group[j]


@njit(cache=True, inline="always")
def _keep_tile(s_keep, keep_src, keep_row, r0, c0, tile):
    """Copy the entries of ``tile`` (rows r0 ..., columns c0 ...) that lie in a source block of
    twins to ``s_keep`` (see :meth:`wavebody.bem.twins.Twins.keep_index`)."""
    for a in range(tile.shape[0]):
        src = keep_src[r0 + a]
        if src < 0:
            continue
        row = keep_row[r0 + a]
        for b in range(tile.shape[1]):
            if keep_src[c0 + b] == src:
                s_keep[row, keep_row[c0 + b]] = tile[a, b]


@njit(cache=True)
def _interleaved(tiles, threads):
    """``tiles`` reordered as every ``threads``-th one from the first, then from the second...:
    prange hands each thread one contiguous share of the list, and without a twin's tiles the
    costly ones (near the diagonal of the bodies left) crowd into the first share."""
    out = np.empty_like(tiles)
    q = 0
    for start in range(threads):
        for t in range(start, tiles.shape[0], threads):
            out[q, 0] = tiles[t, 0]
            out[q, 1] = tiles[t, 1]
            q += 1
    return out


@njit(cache=True, parallel=True)
def _pair_tiles(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                s_rankine, x_rankine, want_d, finite, tab, ftab, vn, acc, group, keep_src, keep_row, s_keep, s_out,
                x_out, threads):
    """:func:`_wave_influence` of a pair-symmetric block (identity or mirror). With twins
    (``group`` not empty, :class:`wavebody.bem.twins.Twins`) the copied entries are left out
    (zero in the tiles' S, their X unset) and, when S is not stored (``keep_src`` not empty), the
    source blocks' S are kept in ``s_keep``; ``threads``: numba's thread count (the share each takes)."""
    n = centers.shape[0]
    store_s = vn.shape[1] == 0
    keeping = keep_src.shape[0] > 0
    # tiles (I, J), I <= J, of TILE x TILE entries: entry (i, j) and its transpose (j, i) are
    # written in the same tile, so both stay in cache (a column of an N x N array is N pages)
    nb = (n + TILE - 1) // TILE
    tiles = np.empty((nb * (nb + 1) // 2, 2), dtype=np.int64)
    t = 0
    for bi in range(nb):
        for bj in range(bi, nb):
            # a tile wholly inside a twin's block holds copies only: left out of the list (not
            # skipped in the loop, which would leave the threads given those tiles idle)
            i_last = min(n, (bi + 1) * TILE) - 1
            j_last = min(n, (bj + 1) * TILE) - 1
            g = group[bi * TILE] if group.shape[0] > 0 else -1
            if g >= 0 and group[i_last] == g and group[bj * TILE] == g and group[j_last] == g:
                continue
            tiles[t, 0] = bi
            tiles[t, 1] = bj
            t += 1
    tiles = tiles[:t]
    if group.shape[0] > 0:
        tiles = _interleaved(tiles, threads)
    for t in prange(tiles.shape[0]):
        tid = numba.get_thread_id()
        bi = tiles[t, 0]
        bj = tiles[t, 1]
        i0 = bi * TILE
        j0 = bj * TILE
        i_end = min(n, i0 + TILE)
        j_end = min(n, j0 + TILE)
        # S of the tile (rows I, columns J) and of its transpose (rows J, columns I), stored or
        # multiplied by vn when the tile is done; X of the transpose likewise (see _put_tile_pair)
        s_ij = np.empty((i_end - i0, j_end - j0))
        s_ji = np.empty((j_end - j0, i_end - i0))
        x_ji_tile = np.empty((j_end - j0, i_end - i0))
        # deep water: a row's centroid pairs go through the batched kernel (wave_terms)
        cols = np.empty(TILE, dtype=np.int64)
        brh = np.empty(TILE)
        bx = np.empty(TILE)
        by = np.empty(TILE)
        bf = np.empty(TILE, dtype=np.complex128)
        bfx = np.empty(TILE, dtype=np.complex128)
        work = np.empty((5, TILE))
        patch = np.empty(TILE, dtype=np.int64)
        for i in range(i0, i_end):
            j_start = j0
            if bi == bj:
                if _copied(group, i, i):
                    s_ij[i - i0, i - j0] = 0.0
                else:
                    ws, wx = _entry(i, i, k, fpoints, fnormals, centers, normals, areas, radii, corners,
                                    qpoints, qweights, want_d, finite, tab, ftab, _real())
                    s_ij[i - i0, i - j0] = (s_rankine[i, i] + ws) * M_INV_4PI
                    x_out[i, i] = (x_rankine[i, i] + wx) * M_INV_4PI
                j_start = i + 1
            nb = np.int64(0)  # not the literal 0: the batched kernel would be compiled for it too
            for j in range(j_start, j_end):
                if _copied(group, i, j):
                    _put_tile_pair(i, j, i0, j0, bi == bj, 0.0, 0.0, 0.0, 0.0, x_out, s_ij, s_ji, x_ji_tile)
                    continue
                if not finite and _is_centroid_pair(i, j, i, k, fpoints, centers, radii):
                    dx = fpoints[i, 0] - centers[j, 0]
                    dy = fpoints[i, 1] - centers[j, 1]
                    cols[nb] = j
                    brh[nb] = np.sqrt(dx * dx + dy * dy)
                    bx[nb] = k * brh[nb]
                    by[nb] = -k * (fpoints[i, 2] + centers[j, 2])
                    nb += 1
                    continue
                v_ij, x_ij, v_ji, x_ji = _pair_values(i, j, j, i, k, fpoints, fnormals, centers, normals, areas,
                                                      radii, corners, qpoints, qweights, s_rankine, x_rankine,
                                                      want_d, finite, tab, ftab)
                _put_tile_pair(i, j, i0, j0, bi == bj, v_ij, x_ij, v_ji, x_ji, x_out, s_ij, s_ji, x_ji_tile)
            if nb > 0:
                wave_terms(bx, by, nb, bf, bfx, work, patch, tab[0], tab[1], tab[2], tab[3])
                for q in range(nb):
                    j = cols[q]
                    val, d_r, d_z, d_zeta = _deep_parts(k, work[2, q], bf[q], bfx[q])
                    w_ij, y_ij, w_ji, y_ji = _centroid_pair_from(
                        i, j, j, i, fpoints[i, 0] - centers[j, 0], fpoints[i, 1] - centers[j, 1], brh[q], val,
                        d_r, d_z, d_zeta, fpoints, fnormals, centers, normals, areas, want_d)
                    v_ij, x_ij, v_ji, x_ji = _with_rankine(i, j, j, i, w_ij, y_ij, w_ji, y_ji, s_rankine,
                                                           x_rankine)
                    _put_tile_pair(i, j, i0, j0, bi == bj, v_ij, x_ij, v_ji, x_ji, x_out, s_ij, s_ji,
                                   x_ji_tile)
        if bi != bj:
            _put_block(x_out, j0, i0, x_ji_tile)
        if keeping:
            _keep_tile(s_keep, keep_src, keep_row, i0, j0, s_ij)
            if bi != bj:
                _keep_tile(s_keep, keep_src, keep_row, j0, i0, s_ji)
        if store_s:
            _put_block(s_out, i0, j0, s_ij)
            if bi != bj:
                _put_block(s_out, j0, i0, s_ji)
        else:
            # this tile's part of S @ vn by BLAS (a diagonal tile holds both triangles)
            _add_block(acc[tid], i0, np.dot(s_ij, vn[j0:j_end]))
            if bi != bj:
                _add_block(acc[tid], j0, np.dot(s_ji, vn[i0:i_end]))


@njit(cache=True, parallel=True)
def _rows(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
          s_rankine, x_rankine, want_d, finite, tab, ftab, vn, acc, rotation_order, s_out, x_out):
    """:func:`_wave_influence` row by row (no pair symmetry)."""
    m = fpoints.shape[0]
    n = centers.shape[0]
    store_s = vn.shape[1] == 0
    for r in prange(m):
        i = np.int64(r)  # prange's index is unsigned: _entry would be compiled a second time for it
        tid = numba.get_thread_id()
        xi = fpoints[i, 0]
        yi = fpoints[i, 1]
        zi = fpoints[i, 2]
        for j in range(n):
            rj = radii[j]
            d_img = np.sqrt((xi - centers[j, 0]) ** 2 + (yi - centers[j, 1]) ** 2 + (zi + centers[j, 2]) ** 2)
            if _rule(d_img, rj, k) == 0:  # the centroid rule of _entry, here without a call
                ws, wx = _accumulate(xi, yi, zi, fnormals[i, 0], fnormals[i, 1], fnormals[i, 2], centers[j, 0],
                                     centers[j, 1], centers[j, 2], areas[j], normals[j, 0], normals[j, 1],
                                     normals[j, 2], k, want_d, finite, tab, ftab)
            else:
                ws, wx = _entry(i, j, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints,
                                qweights, want_d, finite, tab, ftab, _real())
            _store(s_out, acc, vn, store_s, tid, i, j, (s_rankine[i, j] + ws) * M_INV_4PI)
            x_out[i, j] = (x_rankine[i, j] + wx) * M_INV_4PI


@njit(cache=True, inline="always")
def _put_block(dst, r0, c0, block):
    """dst[r0:, c0:] = block over the block's shape (a loop: numba's slice assignment checks the
    shapes with a formatted error message that takes longer to compile than the kernel)."""
    for a in range(block.shape[0]):
        for b in range(block.shape[1]):
            dst[r0 + a, c0 + b] = block[a, b]


@njit(cache=True, inline="always")
def _add_block(dst, r0, block):
    """dst[r0:r0 + len(block)] += block (see :func:`_put_block`)."""
    for a in range(block.shape[0]):
        for b in range(block.shape[1]):
            dst[r0 + a, b] += block[a, b]
