"""Kochin functions and the far-field (energy-flux) damping.

Time factor exp(-i omega t), n out of the body into the fluid. For a potential phi on the hull S,
the Kochin function in the direction theta (rad, from +x towards +y) is

    H(theta) = int_S [dphi/dn E - phi dE/dn] dS,
    E(x; theta) = Z(z) exp(-i k (x cos theta + y sin theta)),

with Z(z) = exp(k z) in deep water and cosh(k (z + h)) in depth h. Far from the body the
potential is phi ~ c H(theta) Z(z) exp(i k R) / sqrt(R) (R the horizontal distance), with
|c|^2 = k / (2 pi) in deep water and C0^2 / (2 pi k) in depth h, C0 = (k^2 - K^2) / (h (k^2 - K^2) + K),
K = omega^2 / g. The energy flux through a distant cylinder then gives the radiation damping

    B_ij = rho omega kappa Re int_0^2pi H_i(theta) conj(H_j(theta)) dtheta,

kappa = k / (4 pi) in deep water and N0 C0^2 / (2 pi) in depth h, N0 = (sinh 2kh + 2kh) / (4k)
(Newman 1977, Marine Hydrodynamics, sec. 6.18; both limits agree as h -> inf). Compared with the
damping from the hull pressure, it is the energy-balance check of Garrison's Part I.

Example
-------
>>> import numpy as np
>>> from wavebody.post.kochin import far_field_damping
>>> theta = np.linspace(0, 2 * np.pi, 8, endpoint=False)
>>> h = np.ones((1, 8), dtype=complex)           # an isotropic wave, one DOF
>>> b = far_field_damping(h, theta, omega=1.0, k=1.0 / 9.81, water_depth=np.inf, rho=1025.0, g=9.81)
>>> round(float(b[0, 0]), 3)  # rho omega k / (4 pi) * 2 pi
52.243
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from wavebody._numba import install as _install_kernel_cache
from wavebody.bem.angles import kochin_angles, uniform_angles  # the direction grids, re-exported

_install_kernel_cache()  # before the kernels below are decorated: their cache directory

__all__ = ["kochin_functions", "far_field_damping", "kochin_angles", "newman_damping", "uniform_angles"]

#: The Kochin sums run on numba's threads from this much work up (panels x directions x
#: (quadrature points + columns)); below, on one: a sum of a few milliseconds right after an LU,
#: next to OpenBLAS's spinning threads, took 4 - 10 times as long on two threads as on one
#: (two cylinders of 500 panels, 76 directions, 13 columns: 12 - 46 ms against 2.4 - 5.6 ms).
PARALLEL_SUM_MIN = 2_000_000


def _sector_shift(theta: np.ndarray, n_panels: int, rotation_order: int) -> int:
    """Directions per sector (theta[t + shift] = theta[t] + 2 pi / order) if ``theta`` is the
    uniform grid over [0, 2 pi) from 0 with a multiple of ``rotation_order`` directions and the
    panels split into that many sectors; 0 otherwise."""
    nt = theta.size
    if rotation_order < 2 or nt == 0 or nt % rotation_order or n_panels % rotation_order:
        return 0
    if not np.allclose(theta, 2.0 * np.pi * np.arange(nt) / nt, rtol=0.0, atol=1e-12):
        return 0
    return nt // rotation_order


def _depth_factor(k: float, z: np.ndarray, water_depth: float) -> tuple[np.ndarray, np.ndarray]:
    """Z(z) and Z'(z) / Z(z), scaled by 1 / cosh(k h) in finite depth to avoid overflow."""
    if np.isfinite(water_depth):
        h = float(water_depth)
        zz = np.exp(k * z) * (1.0 + np.exp(-2.0 * k * (z + h))) / (1.0 + np.exp(-2.0 * k * h))
        return zz, k * np.tanh(k * (z + h))
    return np.exp(k * z), np.full_like(z, k)


def kochin_functions(theta: np.ndarray, k: float, water_depth: float, qpoints: np.ndarray, qweights: np.ndarray,
                     normals: np.ndarray, phi: np.ndarray, dphi_dn: np.ndarray, *,
                     rotation_order: int = 0, copies: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """Kochin functions H_m(theta) of panel-constant potentials.

    Parameters
    ----------
    theta : (n_theta,) float
        Directions (rad).
    k : float
        Wavenumber (rad/m).
    water_depth : float
        Depth h (m) or ``inf``.
    qpoints, qweights : (n, q, 3), (n, q)
        Quadrature points (m) and weights (m^2) of the hull panels.
    normals : (n, 3)
        Unit normals out of the body.
    phi, dphi_dn : (n, m) complex
        Potentials (m^2/s per unit motion or wave amplitude) and their normal derivatives on the
        panels.
    rotation_order : int
        n >= 2 if the panels are in sector order, sector p being the first one rotated by
        2 pi p / n counter-clockwise about the z axis (a mesh from
        :func:`wavebody.mesh.symmetry.rotation_symmetrized`). On a grid ``theta`` from
        :func:`kochin_angles` with ``multiple_of`` = n, the plane-wave factors of sector p in the
        direction theta are those of the first sector in the direction theta - 2 pi p / n, so
        they are evaluated for the first sector only (n times fewer sines and cosines; any
        other grid falls back to the plain sum).
    copies : ((c, 3) int, (c, 2) float), optional
        Ranges of panels ``(a0, b0, length)`` that are the panels a0 ... a0 + length moved by
        the horizontal translation (dx, dy) (m) (identical bodies,
        :meth:`wavebody.bem.twins.Twins.copy_arrays`): their plane-wave factors are their
        source's times exp(-i k (dx cos theta + dy sin theta)), not evaluated again.

    Returns
    -------
    (m, n_theta) complex
        H (m^2 for a translation and m^3 for a rotation at unit velocity, m^2/s for the
        diffraction potential of a unit wave). In finite depth H is divided by cosh(k h) (as
        :func:`far_field_damping` expects).
    """
    pts = qpoints.reshape(-1, 3)
    z_fac, dz_log = _depth_factor(k, pts[:, 2], water_depth)
    nq = qweights.shape[1]
    theta = np.ascontiguousarray(theta, dtype=float)
    z_fac = np.ascontiguousarray(z_fac.reshape(-1, nq))
    dz_log = np.ascontiguousarray(dz_log.reshape(-1, nq))
    qpoints = np.ascontiguousarray(qpoints, dtype=float)
    qweights = np.ascontiguousarray(qweights, dtype=float)
    normals = np.ascontiguousarray(normals, dtype=float)
    phi = np.ascontiguousarray(phi, dtype=np.complex128)
    dphi_dn = np.ascontiguousarray(dphi_dn, dtype=np.complex128)
    shift = _sector_shift(theta, qweights.shape[0], int(rotation_order))
    if not shift:
        n = qweights.shape[0]
        ranges, moves = copies if copies is not None else (np.zeros((0, 3)), np.zeros((0, 2)))
        ranges = np.ascontiguousarray(ranges, dtype=np.int64).reshape(-1, 3)
        moves = np.ascontiguousarray(moves, dtype=float).reshape(-1, 2)
        copied = np.zeros(n, dtype=np.bool_)
        for _, b0, length in ranges:
            copied[b0:b0 + length] = True
        work = (n - int(copied.sum())) * theta.size * (nq + phi.shape[1] * (1 + ranges.shape[0]))
        sums = _kochin_sums if work >= PARALLEL_SUM_MIN else _kochin_sums_serial
        return sums(theta, float(k), qpoints, qweights, z_fac, dz_log, normals, phi, dphi_dn, copied, ranges, moves)
    ns = qweights.shape[0] // int(rotation_order)
    # the plane-wave factors of the first sector, in every direction (n_theta x n / order)
    e, de = _plane_wave_factors(theta, float(k), qpoints[:ns], qweights[:ns], z_fac[:ns], dz_log[:ns], normals[:ns])
    return _kochin_sum_sectors(e, de, shift, phi, dphi_dn)


@njit(cache=True, inline="always")
def _panel_factors(j, c, s, k, qpoints, qweights, z_fac, dz_log, normals):
    """E and dE/dn of panel j in the direction (c, s) = (cos t, sin t), summed over its quadrature
    points q: sum_q w Z(z) e^{-i k (x c + y s)} [1, -i k (n_x c + n_y s) + n_z Z'/Z]."""
    hor = -1j * k * (normals[j, 0] * c + normals[j, 1] * s)
    e_sum = 0.0 + 0.0j
    de_sum = 0.0 + 0.0j
    for q in range(qweights.shape[1]):
        arg = -k * (qpoints[j, q, 0] * c + qpoints[j, q, 1] * s)
        w = qweights[j, q] * z_fac[j, q] * complex(np.cos(arg), np.sin(arg))
        e_sum += w
        de_sum += w * (hor + normals[j, 2] * dz_log[j, q])
    return e_sum, de_sum


@njit(cache=True, inline="always")
def _direction_sum(t, theta, k, qpoints, qweights, z_fac, dz_log, normals, phi, dphi_dn, copied, ranges, moves, out):
    """out[:, t] = sum over panels j and their quadrature points q of
    w Z(z) e^{-i k (x cos t + y sin t)} [dphi_dn_j - phi_j (-i k (n_x cos t + n_y sin t) + n_z Z'/Z)].

    The panels of the ranges ``ranges`` (c, 3): (a0, b0, length), marked ``copied``, are those
    of a0 ... a0 + length moved by ``moves`` (c, 2) (dx, dy): their factors are their source
    panel's times the phase of the translation, exp(-i k (dx cos t + dy sin t))."""
    c_t = np.cos(theta[t])
    s_t = np.sin(theta[t])
    m = phi.shape[1]
    nc = ranges.shape[0]
    phase = np.empty(nc, dtype=np.complex128)
    for c in range(nc):
        arg = -k * (moves[c, 0] * c_t + moves[c, 1] * s_t)
        phase[c] = complex(np.cos(arg), np.sin(arg))
    acc = np.zeros(m, dtype=np.complex128)
    for j in range(qweights.shape[0]):
        if copied[j]:
            continue
        e_sum, de_sum = _panel_factors(j, c_t, s_t, k, qpoints, qweights, z_fac, dz_log, normals)
        for col in range(m):
            acc[col] += dphi_dn[j, col] * e_sum - phi[j, col] * de_sum
        for c in range(nc):
            a0 = ranges[c, 0]
            if a0 <= j < a0 + ranges[c, 2]:
                jj = ranges[c, 1] + j - a0
                e_c = e_sum * phase[c]
                de_c = de_sum * phase[c]
                for col in range(m):
                    acc[col] += dphi_dn[jj, col] * e_c - phi[jj, col] * de_c
    for col in range(m):
        out[col, t] = acc[col]


@njit(cache=True, parallel=True)
def _kochin_sums(theta, k, qpoints, qweights, z_fac, dz_log, normals, phi, dphi_dn, copied, ranges, moves):
    """(m, n_theta) complex: :func:`_direction_sum` of every direction, the directions shared
    out over numba's threads."""
    out = np.zeros((phi.shape[1], theta.shape[0]), dtype=np.complex128)
    for t in prange(theta.shape[0]):
        _direction_sum(t, theta, k, qpoints, qweights, z_fac, dz_log, normals, phi, dphi_dn, copied, ranges, moves,
                       out)
    return out


@njit(cache=True)
def _kochin_sums_serial(theta, k, qpoints, qweights, z_fac, dz_log, normals, phi, dphi_dn, copied, ranges, moves):
    """:func:`_kochin_sums` on the calling thread (see :data:`PARALLEL_SUM_MIN`)."""
    out = np.zeros((phi.shape[1], theta.shape[0]), dtype=np.complex128)
    for t in range(theta.shape[0]):
        _direction_sum(t, theta, k, qpoints, qweights, z_fac, dz_log, normals, phi, dphi_dn, copied, ranges, moves,
                       out)
    return out


@njit(cache=True, parallel=True)
def _plane_wave_factors(theta, k, qpoints, qweights, z_fac, dz_log, normals):
    """(n_theta, n) complex E and dE/dn of the panels (:func:`_panel_factors`) in every direction."""
    n_theta = theta.shape[0]
    n = qweights.shape[0]
    e = np.empty((n_theta, n), dtype=np.complex128)
    de = np.empty((n_theta, n), dtype=np.complex128)
    for t in prange(n_theta):
        c = np.cos(theta[t])
        s = np.sin(theta[t])
        for j in range(n):
            e[t, j], de[t, j] = _panel_factors(j, c, s, k, qpoints, qweights, z_fac, dz_log, normals)
    return e, de


@njit(cache=True, parallel=True)
def _kochin_sum_sectors(e, de, shift, phi, dphi_dn):
    """H[col, t] = sum_j dphi_dn[j, col] E_j(t) - phi[j, col] dE_j(t), the factors ``e``, ``de``
    being those of the first sector (n_s panels): panel p n_s + j of sector p takes those of
    panel j in the direction t - p ``shift``."""
    n_theta, n_s = e.shape
    n, m = phi.shape
    sectors = n // n_s
    out = np.zeros((m, n_theta), dtype=np.complex128)
    for t in prange(n_theta):
        acc = np.zeros(m, dtype=np.complex128)
        for p in range(sectors):
            tt = (t - p * shift) % n_theta
            for j in range(n_s):
                ej = e[tt, j]
                dej = de[tt, j]
                row = p * n_s + j
                for col in range(m):
                    acc[col] += dphi_dn[row, col] * ej - phi[row, col] * dej
        for col in range(m):
            out[col, t] = acc[col]
    return out


def far_field_damping(kochin: np.ndarray, theta: np.ndarray, *, omega: float, k: float, water_depth: float,
                      rho: float, g: float) -> np.ndarray:
    """Radiation damping (m, m) from the Kochin functions of m radiation potentials (unit velocity).

    ``kochin`` is (m, n_theta) on the uniform grid ``theta`` (as from :func:`kochin_functions`);
    the result is symmetric, in kg/s, kg m/s or kg m^2/s.
    """
    big_k = omega * omega / g
    dtheta = 2.0 * np.pi / len(theta)
    integral = (kochin @ kochin.conj().T).real * dtheta
    if np.isfinite(water_depth):
        h = float(water_depth)
        # C0 cosh^2(kh) and N0 / cosh^2(kh), since H was divided by cosh(kh)
        t = np.tanh(k * h)
        c0_cosh2 = k * k / (h * (k * k - big_k * big_k) + big_k)  # (k^2 - K^2) cosh^2 kh = k^2
        n0_sech2 = (t + k * h * (1.0 - t * t)) / (2.0 * k)      # (sinh 2kh + 2kh) / (4k cosh^2 kh)
        kappa = n0_sech2 * c0_cosh2 ** 2 / (2.0 * np.pi)
    else:
        kappa = k / (4.0 * np.pi)
    return rho * omega * kappa * integral


def newman_damping(excitation: np.ndarray, *, omega: float, k: float, water_depth: float, rho: float,
                   g: float) -> np.ndarray:
    """B_jj (n_dof,) from Newman's relation, B_jj = k / (8 pi rho g C_g) int_0^2pi |X_j(beta)|^2 dbeta.

    ``excitation`` is (n_beta, n_dof) complex on a uniform grid of headings over [0, 2 pi), per
    metre of wave amplitude; C_g = (omega / 2k)(1 + 2kh / sinh 2kh) is the group velocity.
    """
    x = np.asarray(excitation)
    if np.isfinite(water_depth):
        kh = k * float(water_depth)
        ratio = 2.0 * kh / np.sinh(2.0 * kh) if kh < 350 else 0.0
        cg = omega / (2.0 * k) * (1.0 + ratio)
    else:
        cg = omega / (2.0 * k)
    integral = np.mean(np.abs(x) ** 2, axis=0) * 2.0 * np.pi
    return k / (8.0 * np.pi * rho * g * cg) * integral
