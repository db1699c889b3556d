"""Per-frequency influence matrices of the full deep-water Green function.

    G(x, xi) = -(1/4 pi) [1/r + 1/r1 + 2 K F(X, Y)],  X = K R, Y = -K (z + zeta),

with the wave term F of :mod:`wavebody.green.infinite_depth`. The wave term is integrated over
each source panel by a rule chosen per pair: the centroid for distant pairs, the panel's 2 x 2
Gauss rule when the pair is close to the image point or the panel is not small against the
wavelength, and a 4 x 4 subdivision of the Gauss rule when the image of the collocation point is
within a few panel radii (the logarithmic singularity of F at the free surface).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from wavebody.green.infinite_depth import wave_term

FOUR_PI = 4.0 * np.pi
_G = 0.5 / np.sqrt(3.0)


@njit(cache=True, inline="always")
def _accumulate(xi, yi, zi, nix, niy, niz, qx, qy, qz, w, njx, njy, njz, k, want_d, tab):
    dx = xi - qx
    dy = yi - qy
    rh = np.sqrt(dx * dx + dy * dy)
    big_x = k * rh
    big_y = -k * (zi + qz)
    f, fx = wave_term(big_x, big_y, tab[0], tab[1], tab[2], tab[3])
    r0 = np.sqrt(big_x * big_x + big_y * big_y)
    vert = f + 1.0 / r0
    if rh > 0.0:
        if want_d:
            hor = -fx * (njx * dx + njy * dy) / rh
            nz = njz
        else:
            hor = fx * (nix * dx + niy * dy) / rh
            nz = niz
    else:
        hor = 0.0
        nz = njz if want_d else niz
    return w * f, w * k * (hor + nz * vert)


@njit(cache=True, parallel=True)
def wave_influence(k, centers, normals, areas, radii, corners, qpoints, qweights, s_rankine, x_rankine,
                   want_d, tab):
    """Full influence matrices at wavenumber k = omega^2/g (1/m).

    Returns (S, X) complex (n, n): S_ij = int_j G(x_i, xi) dS, and X_ij = int_j dG/dn_xi dS
    (``want_d``, direct formulation) or n_i . grad_x int_j G dS (source formulation).
    ``s_rankine`` = S0 + S1 and ``x_rankine`` = X0 + X1 are the Rankine parts.
    """
    n = centers.shape[0]
    s_out = np.empty((n, n), dtype=np.complex128)
    x_out = np.empty((n, n), dtype=np.complex128)
    gauss = np.array([0.5 - _G, 0.5 + _G])
    for i in prange(n):
        xi = centers[i, 0]
        yi = centers[i, 1]
        zi = centers[i, 2]
        nix = normals[i, 0]
        niy = normals[i, 1]
        niz = normals[i, 2]
        for j in range(n):
            cx = centers[j, 0]
            cy = centers[j, 1]
            cz = centers[j, 2]
            d_img = np.sqrt((xi - cx) ** 2 + (yi - cy) ** 2 + (zi + cz) ** 2)
            rj = radii[j]
            ws = 0.0 + 0.0j
            wx = 0.0 + 0.0j
            njx = normals[j, 0]
            njy = normals[j, 1]
            njz = normals[j, 2]
            if d_img < 3.0 * rj:
                # subdivided rule on the flat bilinear panel (log singularity near the image point)
                nsub = 4
                for a in range(nsub):
                    for b in range(nsub):
                        for ga in range(2):
                            for gb in range(2):
                                u = (a + gauss[ga]) / nsub
                                v = (b + gauss[gb]) / nsub
                                qx = (1 - u) * (1 - v) * corners[j, 0, 0] + u * (1 - v) * corners[j, 1, 0] + u * v * corners[j, 2, 0] + (1 - u) * v * corners[j, 3, 0]
                                qy = (1 - u) * (1 - v) * corners[j, 0, 1] + u * (1 - v) * corners[j, 1, 1] + u * v * corners[j, 2, 1] + (1 - u) * v * corners[j, 3, 1]
                                qz = (1 - u) * (1 - v) * corners[j, 0, 2] + u * (1 - v) * corners[j, 1, 2] + u * v * corners[j, 2, 2] + (1 - u) * v * corners[j, 3, 2]
                                dux = (1 - v) * (corners[j, 1, 0] - corners[j, 0, 0]) + v * (corners[j, 2, 0] - corners[j, 3, 0])
                                duy = (1 - v) * (corners[j, 1, 1] - corners[j, 0, 1]) + v * (corners[j, 2, 1] - corners[j, 3, 1])
                                duz = (1 - v) * (corners[j, 1, 2] - corners[j, 0, 2]) + v * (corners[j, 2, 2] - corners[j, 3, 2])
                                dvx = (1 - u) * (corners[j, 3, 0] - corners[j, 0, 0]) + u * (corners[j, 2, 0] - corners[j, 1, 0])
                                dvy = (1 - u) * (corners[j, 3, 1] - corners[j, 0, 1]) + u * (corners[j, 2, 1] - corners[j, 1, 1])
                                dvz = (1 - u) * (corners[j, 3, 2] - corners[j, 0, 2]) + u * (corners[j, 2, 2] - corners[j, 1, 2])
                                jx = duy * dvz - duz * dvy
                                jy = duz * dvx - dux * dvz
                                jz = dux * dvy - duy * dvx
                                w = 0.25 * np.sqrt(jx * jx + jy * jy + jz * jz) / (nsub * nsub)
                                a1, a2 = _accumulate(xi, yi, zi, nix, niy, niz, qx, qy, qz, w, njx, njy, njz, k, want_d, tab)
                                ws += a1
                                wx += a2
            elif d_img < 8.0 * rj or k * rj > 0.5:
                for q in range(qweights.shape[1]):
                    a1, a2 = _accumulate(xi, yi, zi, nix, niy, niz, qpoints[j, q, 0], qpoints[j, q, 1], qpoints[j, q, 2],
                                         qweights[j, q], njx, njy, njz, k, want_d, tab)
                    ws += a1
                    wx += a2
            else:
                a1, a2 = _accumulate(xi, yi, zi, nix, niy, niz, cx, cy, cz, areas[j], njx, njy, njz, k, want_d, tab)
                ws += a1
                wx += a2
            s_out[i, j] = -(s_rankine[i, j] + 2.0 * k * ws) / FOUR_PI
            x_out[i, j] = -(x_rankine[i, j] + 2.0 * k * wx) / FOUR_PI
    return s_out, x_out
