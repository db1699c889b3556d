"""Frequency-independent influence matrices of the Rankine source and its images.

For collocation point x_i and panel j (flat, constant density), with x' the mirror of x in the
plane z = z_m (x' = (x, y, 2 z_m - z)):

    S_ij = int_j 1/|x_i' - xi| dS
    D_ij = int_j d/dn_xi (1/|x_i' - xi|) dS          (direct formulation)
    K_ij = n_i . grad_x int_j 1/|x' - xi| dS          (source formulation)

with no mirroring for the source itself, z_m = 0 for the free-surface image and z_m = -h for the
sea-bed image. These are computed once per mesh and reused for every frequency of a sweep.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from wavebody.green.rankine import EXACT_RADIUS_FACTOR, panel_integrals


def rankine_influence(fpoints, fnormals, centers, normals, corners, radii, qpoints, qweights, mirror, z_plane,
                      want_d, add_to=None, twins=None):
    """Return (S, X) for the source 1/r (``mirror`` False) or its image in z = ``z_plane``.

    Rows are the field points ``fpoints`` (with normals ``fnormals``, used for K), columns the
    panels. X is the dipole matrix D if ``want_d`` else the normal-gradient matrix K. With
    ``add_to = (S0, X0)`` (float (m, n) arrays) the integrals are added to those arrays in place
    and they are returned (no new N x N arrays: the sums of the source and its images are formed
    without holding the parts). With ``twins`` (:class:`wavebody.bem.twins.Twins`, m = n: the
    panels on themselves or on their mirror image) the twins' blocks are copied from their
    sources', not integrated.
    """
    m = fpoints.shape[0]
    n = centers.shape[0]
    if add_to is None:
        s = np.empty((m, n))
        x = np.empty((m, n))
        add = False
    else:
        s, x = add_to
        if s.shape != (m, n) or x.shape != (m, n) or s.dtype != np.float64 or x.dtype != np.float64:
            raise ValueError(f"add_to must be two float arrays of shape {(m, n)}")
        add = True
    group = twins.group if twins is not None else np.full(0, -1, dtype=np.int64)
    _rankine_kernel(fpoints, fnormals, centers, normals, corners, radii, qpoints, qweights, mirror, z_plane, want_d,
                    s, x, add, group)
    if twins is not None:
        twins.fill(s)
        twins.fill(x)
    return s, x


@njit(cache=True, parallel=True)
def _rankine_kernel(fpoints, fnormals, centers, normals, corners, radii, qpoints, qweights, mirror, z_plane,
                    want_d, s, x, add, group):
    """Fill (or, with ``add``, add to) ``s`` and ``x``, but the entries (i, j) with
    ``group[i] == group[j] >= 0`` (``group`` empty: none): see :func:`rankine_influence`."""
    m = fpoints.shape[0]
    n = centers.shape[0]
    sz = -1.0 if mirror else 1.0
    for i in prange(m):
        out = np.empty(5)
        px = fpoints[i, 0]
        py = fpoints[i, 1]
        pz = 2.0 * z_plane - fpoints[i, 2] if mirror else fpoints[i, 2]
        nix = fnormals[i, 0]
        niy = fnormals[i, 1]
        niz = fnormals[i, 2] * sz
        copies = group.shape[0] > 0 and group[i] >= 0
        for j in range(n):
            if copies and group[j] == group[i]:
                continue
            panel_integrals(px, py, pz, j, corners, normals, centers, radii, qpoints, qweights, out)
            if want_d:
                xv = out[4]
            else:
                xv = nix * out[1] + niy * out[2] + niz * out[3]
            if add:
                s[i, j] += out[0]
                x[i, j] += xv
            else:
                s[i, j] = out[0]
                x[i, j] = xv


def rankine_sources(fpoints, centers, normals, corners, radii, qpoints, qweights, mirror=False, z_plane=0.0):
    """S alone (as :func:`rankine_influence`, no X): the (m, n) float integrals of 1/r over the
    panels at ``fpoints`` (mirrored in z = ``z_plane`` with ``mirror``). The far pairs take the
    Gauss rule of 1/r only, so it costs less than S and D together."""
    s = np.empty((fpoints.shape[0], centers.shape[0]))
    _source_kernel(fpoints, centers, normals, corners, radii, qpoints, qweights, mirror, z_plane, s)
    return s


@njit(cache=True, parallel=True)
def _source_kernel(fpoints, centers, normals, corners, radii, qpoints, qweights, mirror, z_plane, s):
    """Fill ``s``: see :func:`rankine_sources`."""
    for i in prange(fpoints.shape[0]):
        out = np.empty(5)
        px = fpoints[i, 0]
        py = fpoints[i, 1]
        pz = 2.0 * z_plane - fpoints[i, 2] if mirror else fpoints[i, 2]
        for j in range(centers.shape[0]):
            dx = px - centers[j, 0]
            dy = py - centers[j, 1]
            dz = pz - centers[j, 2]
            if dx * dx + dy * dy + dz * dz > (EXACT_RADIUS_FACTOR * radii[j]) ** 2:  # panel_integrals' Gauss rule
                v = 0.0
                for q in range(qweights.shape[1]):
                    rx = px - qpoints[j, q, 0]
                    ry = py - qpoints[j, q, 1]
                    rz = pz - qpoints[j, q, 2]
                    v += qweights[j, q] * (1.0 / np.sqrt(rx * rx + ry * ry + rz * rz))
                s[i, j] = v
            else:
                panel_integrals(px, py, pz, j, corners, normals, centers, radii, qpoints, qweights, out)
                s[i, j] = out[0]


def rankine_matrices(centers, normals, corners, radii, qpoints, qweights, want_d):
    """(S0, S1, X0, X1): the source itself (0) and its free-surface image (1)."""
    s0, x0 = rankine_influence(centers, normals, centers, normals, corners, radii, qpoints, qweights, False, 0.0,
                               want_d)
    s1, x1 = rankine_influence(centers, normals, centers, normals, corners, radii, qpoints, qweights, True, 0.0,
                               want_d)
    return s0, s1, x0, x1
