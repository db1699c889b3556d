"""Frequency-independent influence matrices of the Rankine source and its free-surface image.

For collocation point x_i and panel j (flat, constant density), with x' the mirror of x in z = 0:

    S0_ij = int_j 1/|x_i - xi| dS,      S1_ij = int_j 1/|x_i' - xi| dS
    D0_ij = int_j d/dn_xi (1/|x_i - xi|) dS,    D1_ij = the same seen from x_i'
    K0_ij = n_i . grad_x int_j 1/|x - xi| dS,   K1_ij = n_i . grad_x int_j 1/|x' - xi| dS

These are computed once per mesh and reused for every frequency of a sweep. The direct
(potential) formulation needs S and D, the source formulation S and K.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from wavebody.green.rankine import panel_integrals


@njit(cache=True, parallel=True)
def rankine_matrices(centers, normals, corners, radii, qpoints, qweights, want_d):
    """Return (S0, S1, X0, X1): X = D (dipole) if ``want_d`` else K (normal gradient at x_i)."""
    n = centers.shape[0]
    s0 = np.empty((n, n))
    s1 = np.empty((n, n))
    x0 = np.empty((n, n))
    x1 = np.empty((n, n))
    for i in prange(n):
        out = np.empty(5)
        px = centers[i, 0]
        py = centers[i, 1]
        pz = centers[i, 2]
        nix = normals[i, 0]
        niy = normals[i, 1]
        niz = normals[i, 2]
        for j in range(n):
            panel_integrals(px, py, pz, corners[j], normals[j], centers[j], radii[j], qpoints[j], qweights[j], out)
            s0[i, j] = out[0]
            if want_d:
                x0[i, j] = out[4]
            else:
                x0[i, j] = nix * out[1] + niy * out[2] + niz * out[3]
            panel_integrals(px, py, -pz, corners[j], normals[j], centers[j], radii[j], qpoints[j], qweights[j], out)
            s1[i, j] = out[0]
            if want_d:
                x1[i, j] = out[4]
            else:
                x1[i, j] = nix * out[1] + niy * out[2] - niz * out[3]
    return s0, s1, x0, x1
