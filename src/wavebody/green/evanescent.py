r"""Roots of the finite-depth dispersion relation (propagating and evanescent).

With :math:`K = \omega^2/g` and depth :math:`h`, the propagating wavenumber
:math:`k > 0` solves :math:`k \tanh(kh) = K` and the evanescent wavenumbers
:math:`k_n` (:math:`n = 1, 2, \dots`) solve :math:`k_n \tan(k_n h) = -K`
(the same relation at :math:`k = i k_n`).  In dimensionless form,
:math:`x = kh`, :math:`x_n = k_n h`, :math:`\nu = Kh`:

.. math::

    x \tanh x = \nu, \qquad x_n \tan x_n = -\nu,\qquad
    x_n \in \big((n - \tfrac12)\pi,\ n\pi\big).

Method
------
Evanescent roots are computed through :math:`y_n = n\pi - x_n \in (0, \pi/2)`,
the root of the smooth, increasing function

.. math::

    f_n(y) = (n\pi - y)\sin y - \nu\cos y,\qquad f_n(0) = -\nu < 0,\quad
    f_n(\pi/2) = (n - \tfrac12)\pi > 0,

by Newton's method safeguarded by bisection on the bracket
:math:`[0, \pi/2]`, started from two fixed-point steps of
:math:`y = \arctan(\nu/(n\pi - y))` (exact in both limits
:math:`\nu \to 0` and :math:`\nu \to \infty`).  Keeping :math:`y_n` (not only
:math:`x_n`) gives :math:`\sin x_n \cos x_n = -\sin y_n\cos y_n` without
cancellation.  The propagating root uses Newton on :math:`x\tanh x - \nu`
from Guo's (2002) explicit approximation.  All roots are converged to a
relative step below 1e-15, for every :math:`\nu > 0` (tested for
:math:`10^{-8} \le \nu \le 10^{4}`).

References
----------
J. N. Newman (1990), Numerical solutions of the water-wave dispersion
relation, Appl. Ocean Res. 12, 14-18.
J. Guo (2002), Simple and explicit solution of wave dispersion equation,
Coastal Eng. 45, 71-74.
"""
from __future__ import annotations

import math

import numpy as np

from wavebody.errors import SolverError

__all__ = ["propagating_root", "evanescent_roots", "dispersion_roots"]


def propagating_root(nu: float) -> float:
    r"""Root :math:`x > 0` of :math:`x\tanh x = \nu` (:math:`\nu = Kh > 0`).

    Parameters
    ----------
    nu : float
        :math:`Kh = \omega^2 h/g`, positive and finite.

    Returns
    -------
    float
        :math:`x = kh`.
    """
    nu = float(nu)
    if not (nu > 0.0 and math.isfinite(nu)):
        raise SolverError(f"dispersion root: K h = {nu} must be positive and finite")
    if nu > 40.0:  # tanh(x) == 1 in double precision for x > 19
        return nu
    if nu < 1e-6:  # x^2 = nu (1 + nu/3 + 4 nu^2/45 + ...)
        return math.sqrt(nu * (1.0 + nu / 3.0 + 4.0 * nu * nu / 45.0))
    x = nu / (-math.expm1(-(nu**1.25))) ** 0.4
    for _ in range(50):
        t = math.tanh(x)
        c = math.cosh(x)
        step = (x * t - nu) / (t + x / (c * c))
        x -= step
        if abs(step) <= 1e-15 * x:
            break
    return x


def evanescent_roots(nu: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    r"""First ``n`` evanescent roots of :math:`x_m \tan x_m = -\nu`.

    Parameters
    ----------
    nu : float
        :math:`Kh > 0`.
    n : int
        Number of roots (:math:`m = 1..n`).

    Returns
    -------
    x : ndarray, shape (n,)
        :math:`x_m = k_m h \in ((m - 1/2)\pi, m\pi)`, increasing.
    y : ndarray, shape (n,)
        :math:`y_m = m\pi - x_m \in (0, \pi/2)`.
    """
    nu = float(nu)
    if not (nu > 0.0 and math.isfinite(nu)):
        raise SolverError(f"dispersion root: K h = {nu} must be positive and finite")
    m = np.arange(1, n + 1, dtype=np.float64)
    mp = m * math.pi
    y = np.arctan(nu / mp)
    y = np.arctan(nu / (mp - y))
    lo = np.zeros(n)
    hi = np.full(n, 0.5 * math.pi)
    for _ in range(100):
        s = np.sin(y)
        c = np.cos(y)
        f = (mp - y) * s - nu * c
        lo = np.where(f < 0.0, y, lo)
        hi = np.where(f > 0.0, y, hi)
        df = (mp - y) * c + (nu - 1.0) * s
        ynew = y - f / df
        bad = ~((ynew > lo) & (ynew < hi))
        ynew = np.where(bad, 0.5 * (lo + hi), ynew)
        done = np.abs(ynew - y) <= 1e-16 * mp
        y = ynew
        if np.all(done):
            break
    else:  # pragma: no cover - Newton converges in a few steps from this start
        raise SolverError(f"evanescent roots did not converge for K h = {nu}")
    return mp - y, y


def dispersion_roots(K: float, h: float, n: int) -> tuple[float, np.ndarray]:
    r"""Dimensional roots: propagating :math:`k` and evanescent :math:`k_1..k_n`.

    Parameters
    ----------
    K : float
        :math:`\omega^2/g` (1/m), positive.
    h : float
        Water depth (m), positive.
    n : int
        Number of evanescent roots.

    Returns
    -------
    k : float
        :math:`k\tanh kh = K`.
    kn : ndarray, shape (n,)
        :math:`k_n\tan k_n h = -K`, increasing.
    """
    x = propagating_root(K * h)
    xn, _ = evanescent_roots(K * h, n)
    return x / h, xn / h
