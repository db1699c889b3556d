"""The numba kernels of the field sums (:mod:`wavebody.bem.field_sums`): the real parts (S, D) of
the influence of a panel at a point, one pair (:func:`pair`), a row or a column of a block
(:func:`line`, the centroid pairs of deep water through the batched wave kernel), and the sums of
the near blocks entry by entry, of the far blocks by adaptive cross approximation, the dense rows
of a sample and the solid angles.

Every kernel includes the bracket's -1/4 pi; the Rankine terms are the exact panel integrals
(Gauss far away, and beyond :data:`QUADRUPOLE_RADII` radii of a free-surface point the panel's
second-order expansion about its centroid), the wave part by the pair's rule.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from wavebody._numba import install as _install_kernel_cache
from wavebody.bem.panels import PanelArrays
from wavebody.bem.wave_quadrature import (
    M_INV_4PI,
    _accumulate,
    _deep_parts,
    _entry,
    _kernel_real,
    _normal_part,
    _real,
    _rule,
)
from wavebody.green.infinite_depth import wave_terms
from wavebody.green.rankine import panel_integrals

_install_kernel_cache()  # before the kernels below are decorated: their cache directory

__all__ = ["near_sums", "far_sums", "dense_rows", "angles", "line", "pair", "quadrupole", "panel_moments",
           "finite_depth_table", "QUADRUPOLE_RADII"]

#: Beyond this many panel radii a panel's Rankine integrals seen from the free surface are its
#: second-order expansion about the centroid (one root instead of the Gauss rule's four; the
#: relative error (r / d)^4 below 1e-5).
QUADRUPOLE_RADII = 16.0
#: The finite-depth table's step is the depth over this; it serves the pairs at least
#: TABLE_MIN_STEPS steps from the image of the source (the cubics' error below ~1e-5 there).
TABLE_STEPS_PER_DEPTH = 100
TABLE_MIN_STEPS = 20.0


@njit(cache=True, parallel=True)
def angles(points, centers, normals, radii, corners, qpoints, qweights, angle):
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
def pair(i, j, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, finite, depth, tab,
          ftab, o):
    """The real parts (S_ij, D_ij) of the influence of panel j at point i (the bracket's -1/4 pi
    included): the Rankine terms exactly, the wave part by the pair's rule."""
    px = points[i, 0]
    py = points[i, 1]
    pz = points[i, 2]
    s_r, d_r = rankine(px, py, pz, j, centers, normals, radii, corners, qpoints, qweights, finite, depth, o)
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
def rankine(px, py, pz, j, centers, normals, radii, corners, qpoints, qweights, finite, depth, o):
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
def quadrupole(px, py, pz, j, centers, normals, areas, moments):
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


@njit(cache=True, inline="always")
def _lagrange(t):
    """The cubic Lagrange weights of the nodes 0, 1, 2, 3 at t."""
    return (-(t - 1.0) * (t - 2.0) * (t - 3.0) / 6.0, t * (t - 2.0) * (t - 3.0) / 2.0,
            -t * (t - 1.0) * (t - 3.0) / 2.0, t * (t - 1.0) * (t - 2.0) / 6.0)


@njit(cache=True, inline="always")
def _from_table(table, x, y):
    """(value, d/dR, d/dzeta) of the finite-depth wave term at a free-surface point from the
    frequency's table (:func:`finite_depth_table`), x = R / step and y = -zeta / step: the
    tensor-product cubic through the 4 x 4 nodes around."""
    i0 = min(max(int(x) - 1, 0), table.shape[1] - 4)
    j0 = min(max(int(y) - 1, 0), table.shape[2] - 4)
    wx0, wx1, wx2, wx3 = _lagrange(x - i0)
    wy0, wy1, wy2, wy3 = _lagrange(y - j0)
    out0 = 0.0
    out1 = 0.0
    out2 = 0.0
    for a in range(4):
        wa = wx0 if a == 0 else (wx1 if a == 1 else (wx2 if a == 2 else wx3))
        for b in range(4):
            w = wa * (wy0 if b == 0 else (wy1 if b == 1 else (wy2 if b == 2 else wy3)))
            out0 += w * table[0, i0 + a, j0 + b]
            out1 += w * table[1, i0 + a, j0 + b]
            out2 += w * table[2, i0 + a, j0 + b]
    return out0, out1, out2


@njit(cache=True, parallel=True)
def _fill_table(k, step, tab, ftab, out):
    for a in prange(out.shape[1]):
        rh = a * step
        for b in range(out.shape[2]):
            qz = -b * step
            if a == 0 and b == 0:  # the singular corner: never used (closer than TABLE_MIN_STEPS)
                out[0, a, b] = 0.0
                out[1, a, b] = 0.0
                out[2, a, b] = 0.0
                continue
            val, d_r, d_z, d_zeta = _kernel_real(rh, 0.0, qz, k, True, tab, ftab)
            out[0, a, b] = val
            out[1, a, b] = d_r
            out[2, a, b] = d_zeta


def finite_depth_table(k: float, water_depth: float, reach: float, tab, ftab) -> tuple[np.ndarray, float]:
    """The finite-depth wave term seen from the free surface z = 0 (value, d/dR, d/dzeta, the
    sea-bed image left out as :func:`wavebody.bem.wave_quadrature._kernel_real` gives it) on a
    grid of R in [0, ``reach``] and zeta in [-h, 0] of step h / :data:`TABLE_STEPS_PER_DEPTH`:
    (3, n_R, n_zeta) and the step (m). Interpolated by cubics (:func:`_from_table`) at the pairs
    at least :data:`TABLE_MIN_STEPS` steps from the source's image (the kernel's logarithmic
    singularity there), it costs a fraction of the kernel's evaluation; the error is about 1e-5 of
    each quantity's scale at worst (tested), far less in the sums."""
    step = float(water_depth) / TABLE_STEPS_PER_DEPTH
    n_r = int(np.ceil(reach / step)) + 4
    table = np.empty((3, n_r, TABLE_STEPS_PER_DEPTH + 1))
    _fill_table(float(k), step, tab, ftab, table)
    return table, step


@njit(cache=True)
def line(i_of, j_of, count, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, aux,
          finite, depth, tab, ftab, s_out, d_out):
    """The real (S, D) of ``count`` pairs (point ``i_of[e]``, panel ``j_of[e]``) into ``s_out``,
    ``d_out``: a row (one point, many panels) or a column (many points, one panel) of a block.
    In deep water the pairs of the centroid rule go through the batched kernel
    (:func:`wavebody.green.infinite_depth.wave_terms`: its passes overlap from one entry to the
    next), the others through :func:`pair`'s rules."""
    moments = aux[0]
    table = aux[1]
    step = aux[2]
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
                s_r, d_r = quadrupole(px, py, pz, j, centers, normals, areas, moments)
                s_r += s_r
                d_r += d_r
                if finite:  # the sea-bed image, twice as far
                    s_b, d_b = quadrupole(px, py, -2.0 * depth - pz, j, centers, normals, areas, moments)
                    s_r += s_b
                    d_r += d_b
            else:
                s_r, d_r = rankine(px, py, pz, j, centers, normals, radii, corners, qpoints, qweights, finite, depth,
                                    o)
            s_out[e] = s_r
            d_out[e] = d_r
            if finite:  # the finite-depth wave term has no batched kernel: the centroid rule here
                rh = np.sqrt((px - cx) ** 2 + (py - cy) ** 2)
                if step > 0.0 and pz == 0.0 and d_img >= TABLE_MIN_STEPS * step and rh < (table.shape[1] - 3) * step:
                    val, d_r, d_zeta = _from_table(table, rh / step, -cz / step)
                    inv_rh = 1.0 / rh if rh > 0.0 else 0.0
                    ws = areas[j] * val
                    wx = areas[j] * _normal_part(px - cx, py - cy, inv_rh, d_r, 0.0, d_zeta, 0.0, 0.0, 0.0,
                                                 normals[j, 0], normals[j, 1], normals[j, 2], True)
                else:
                    ws, wx = _accumulate(px, py, pz, 0.0, 0.0, 0.0, cx, cy, cz, areas[j], normals[j, 0],
                                         normals[j, 1], normals[j, 2], k, True, finite, tab, ftab)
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
            s_out[e], d_out[e] = pair(i, j, k, points, fnormals, centers, normals, areas, radii, corners, qpoints,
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
def near_sums(k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, aux, finite, depth,
               tab, ftab, src, dip, use_dipoles, p_idx, p_start, p_end, q_idx, q_start, q_end, pairs, owner, out):
    """The near blocks' sums, row by row (:func:`line`), into ``out[worker]`` (the blocks of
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
                line(rows, cols, q, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                      aux, finite, depth, tab, ftab, s_row, d_row)
                for e in range(q):
                    j = cols[e]
                    for col in range(c):
                        out[tid, i, col] += s_row[e] * src[j, col]
                    if use_dipoles:
                        for col in range(c):
                            out[tid, i, col] -= d_row[e] * dip[j, col]


@njit(cache=True, parallel=True)
def far_sums(k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, aux, finite, depth,
              tab, ftab, src, dip, use_dipoles, p_idx, p_start, p_end, q_idx, q_start, q_end, pairs, tol, max_rank,
              owner, out):
    """The far blocks' sums, each block's S and D (stacked, 2 p x q) by an adaptive cross
    approximation with partial pivoting (Bebendorf 2000): crosses of one row and one column of
    the remainder, each evaluated entry by entry, until the last cross is below ``tol`` of the
    approximation's Frobenius norm (estimated by the sum of the crosses' squared norms); then
    S @ src - D @ dip through the factors, into ``out[worker]`` (the blocks of ``owner``)."""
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
                line(row_i, cols, q, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                      aux, finite, depth, tab, ftab, row, row_d)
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
                line(rows_p, col_j, p, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                      aux, finite, depth, tab, ftab, col_s, col_d)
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
def dense_rows(k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, aux, finite, depth,
               tab, ftab, rows_of, out):
    """The real S rows (first half of ``out``) and D rows (second half) of the points ``rows_of``."""
    m = rows_of.shape[0]
    n = centers.shape[0]
    cols = np.arange(n)
    for a in prange(m):
        rows = np.full(n, rows_of[a])
        s_row = np.empty(n)
        d_row = np.empty(n)
        line(rows, cols, n, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, aux,
              finite, depth, tab, ftab, s_row, d_row)
        out[a] = s_row
        out[m + a] = d_row
