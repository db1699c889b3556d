"""MacCamy & Fuchs (1954): the wave field around one bottom-mounted vertical circular cylinder.

A column of radius ``a`` on the sea bed z = -h, piercing the surface, axis at the origin; incident
wave of unit amplitude travelling towards +x (time factor exp(-i omega t)),
eta_I = exp(i k x) = sum_m eps_m i^m J_m(k r) cos(m theta) (Jacobi-Anger; eps_0 = 1, eps_m = 2).
The wall is vertical over the whole depth, so the depth factor cosh k(z+h)/cosh kh separates and
the elevation eta (a solution of Helmholtz's equation outside the column, outgoing at infinity)
has d eta / d r = 0 at r = a:

    eta = sum_m eps_m i^m [J_m(k r) - J_m'(k a) H_m(k r) / H_m'(k a)] cos(m theta),

H_m the Hankel function of the first kind. On the wall the Wronskian
J_m H_m' - J_m' H_m = 2 i / (pi k a) leaves the run-up

    eta(a, theta) = (2 i / (pi k a)) sum_m eps_m i^m cos(m theta) / H_m'(k a).

The potential is phi = -(i g / omega) cosh k(z+h)/cosh kh eta and the dynamic pressure
p = rho g cosh k(z+h)/cosh kh eta. Written from these formulas, independently of the solver and of
the multiple-scattering oracle (:mod:`tests.oracles.cylinder_array`, which it is checked against).
"""

from __future__ import annotations

import numpy as np
from scipy.special import h1vp, hankel1, jv, jvp

__all__ = ["elevation", "runup", "n_terms"]


def n_terms(ka: float, kr: float) -> int:
    """Terms enough for 1e-12 at k r: beyond m ~ k r the Bessel terms fall off factorially."""
    return int(max(ka, kr) + 12 * max(ka, kr) ** (1 / 3) + 20)


def elevation(a: float, k: float, r, theta) -> np.ndarray:
    """eta(r, theta) per metre of incident amplitude (r >= a, m; theta rad from the wave direction)."""
    r, theta = np.broadcast_arrays(np.asarray(r, dtype=float), np.asarray(theta, dtype=float))
    m = np.arange(n_terms(k * a, float(np.max(k * r))))[:, None]
    eps = np.where(m == 0, 1.0, 2.0)
    kr = (k * r).ravel()[None, :]
    term = eps * 1j ** m * (jv(m, kr) - jvp(m, k * a) * hankel1(m, kr) / h1vp(m, k * a)) * np.cos(m * theta.ravel())
    return term.sum(axis=0).reshape(r.shape)


def runup(a: float, k: float, theta) -> np.ndarray:
    """eta(a, theta) on the wall, by the Wronskian (the closed form of :func:`elevation` at r = a)."""
    theta = np.asarray(theta, dtype=float)
    m = np.arange(n_terms(k * a, k * a))[:, None]
    eps = np.where(m == 0, 1.0, 2.0)
    term = eps * 1j ** m * np.cos(m * theta.ravel()) / h1vp(m, k * a)
    return (2j / (np.pi * k * a) * term.sum(axis=0)).reshape(theta.shape)
