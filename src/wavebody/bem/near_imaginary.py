"""The imaginary parts' corrections of the pairs near the free surface.

The imaginary part of the wave term (the propagating wave) is given in separable form
(:mod:`wavebody.green.propagating`) with one rule per column; the pairs whose field point is near
the panel's image in z = 0 (:func:`near_pattern`, frequency-independent) may take a finer rule
(:func:`wavebody.bem.wave_quadrature._rule`), and :func:`near_imaginary` gives the difference as a
sparse matrix.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from wavebody._numba import install as _install_kernel_cache
from wavebody.bem.wave_quadrature import M_INV_4PI, NEAR_RADII, _accumulate, _entry, _gauss, _imag, _rule

_install_kernel_cache()  # before the kernels below are decorated: their cache directory


@njit(cache=True, parallel=True)
def _near_counts(fpoints, centers, radii, counts):
    for i in prange(fpoints.shape[0]):
        c = 0
        for j in range(centers.shape[0]):
            d2 = ((fpoints[i, 0] - centers[j, 0]) ** 2 + (fpoints[i, 1] - centers[j, 1]) ** 2
                  + (fpoints[i, 2] + centers[j, 2]) ** 2)
            if d2 < (NEAR_RADII * radii[j]) ** 2:
                c += 1
        counts[i] = c


@njit(cache=True, parallel=True)
def _near_fill(fpoints, centers, radii, offsets, cols):
    for i in prange(fpoints.shape[0]):
        c = offsets[i]
        for j in range(centers.shape[0]):
            d2 = ((fpoints[i, 0] - centers[j, 0]) ** 2 + (fpoints[i, 1] - centers[j, 1]) ** 2
                  + (fpoints[i, 2] + centers[j, 2]) ** 2)
            if d2 < (NEAR_RADII * radii[j]) ** 2:
                cols[c] = j
                c += 1


def near_pattern(fpoints: np.ndarray, centers: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The entries (i, j) whose field point is within :data:`NEAR_RADII` radii of panel j's
    image in z = 0, in CSR form: (offsets (m + 1,), columns). Frequency-independent."""
    counts = np.zeros(fpoints.shape[0], dtype=np.int64)
    _near_counts(fpoints, centers, radii, counts)
    offsets = np.zeros(fpoints.shape[0] + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    cols = np.empty(int(offsets[-1]), dtype=np.int64)
    _near_fill(fpoints, centers, radii, offsets, cols)
    return offsets, cols


@njit(cache=True, parallel=True)
def _near_imaginary(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, want_d, finite,
                    tab, ftab, rows, cols, out_s, out_x):
    # by entries, not rows: the near pairs crowd into the rows near the waterline, which a split
    # of the rows would give to one thread
    for t in prange(cols.size):
        e = np.int64(t)  # prange's index is unsigned: _entry would be compiled a second time for it
        i = rows[e]
        j = cols[e]
        d_img = np.sqrt((fpoints[i, 0] - centers[j, 0]) ** 2 + (fpoints[i, 1] - centers[j, 1]) ** 2
                        + (fpoints[i, 2] + centers[j, 2]) ** 2)
        rule = _rule(d_img, radii[j], k)
        gauss_column = k * radii[j] > 0.5
        if rule == 0 or (rule == 1 and gauss_column):
            out_s[e] = 0.0
            out_x[e] = 0.0
            continue
        ws, wx = _entry(i, j, k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                        want_d, finite, tab, ftab, _imag())
        if gauss_column:
            cs, cx = _gauss(i, j, k, fpoints, fnormals, normals, qpoints, qweights, want_d, finite, tab, ftab, True)
        else:
            cs, cx = _accumulate(fpoints[i, 0], fpoints[i, 1], fpoints[i, 2], fnormals[i, 0], fnormals[i, 1],
                                 fnormals[i, 2], centers[j, 0], centers[j, 1], centers[j, 2], areas[j],
                                 normals[j, 0], normals[j, 1], normals[j, 2], k, want_d, finite, tab, ftab, True)
        out_s[e] = (ws - cs) * M_INV_4PI
        out_x[e] = (wx - cx) * M_INV_4PI


def near_imaginary(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, want_d, finite,
                   tab, ftab, pattern, shared=None):
    """The imaginary parts' corrections of the pairs whose rule is finer than their column's.

    The imaginary parts are given in separable form (:mod:`wavebody.green.propagating`) with one
    rule per column: the panel's Gauss rule where k r > 0.5, else its centroid. The pairs that
    :func:`_rule` gives a finer rule (a field point near the panel's image) get the difference
    here, so that every entry's imaginary part takes the same rule as its real part. The two
    parts of an entry by different rules were measured to lose accuracy against Hulme (1982) on
    the validation's 1936-panel hemisphere: the Gauss rule for every imaginary part put the surge
    damping at ka = 8 2.8 % above his value, the centroid for every imaginary part that at ka = 10
    4.5 % above, both outside the validation's 1e-3 (about 3 %), which one rule per entry meets.

    Parameters are those of :func:`wavebody.bem.wave_matrices.wave_influence`, with ``pattern`` from
    :func:`near_pattern`, or with identical bodies from :func:`wavebody.bem.twins.twin_pattern`
    and ``shared`` the entries worked out (rows, columns) and where each entry of ``pattern``
    takes its value among them.

    Returns
    -------
    (S, X) : two scipy.sparse.csr_matrix, float (m, n)
        Im S and Im X minus their separable parts, -1/4 pi included.
    """
    import scipy.sparse

    offsets, cols = pattern
    if shared is None:
        rows, own_cols, gather = np.repeat(np.arange(fpoints.shape[0], dtype=np.int64), np.diff(offsets)), cols, None
    else:
        rows, own_cols, gather = shared
    out_s = np.empty(own_cols.size)
    out_x = np.empty(own_cols.size)
    if own_cols.size:
        _near_imaginary(k, fpoints, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, want_d,
                        finite, tab, ftab, rows, own_cols, out_s, out_x)
    if gather is not None:
        out_s, out_x = out_s[gather], out_x[gather]
    shape = (fpoints.shape[0], centers.shape[0])

    def csr(values):
        a = scipy.sparse.csr_matrix((values, cols, offsets), shape=shape)
        a.eliminate_zeros()
        return a

    return csr(out_s), csr(out_x)
