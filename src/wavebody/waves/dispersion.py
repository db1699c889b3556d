"""The linear dispersion relation omega^2 = g k tanh(k h).

Example
-------
>>> import numpy as np
>>> from wavebody.waves.dispersion import wavenumber
>>> k = wavenumber(np.array([0.0, 1.0, np.inf]), water_depth=10.0, g=9.81)
>>> float(k[0]), float(k[2])
(0.0, inf)
>>> bool(abs(9.81 * k[1] * np.tanh(k[1] * 10.0) - 1.0) < 1e-14)
True
"""

from __future__ import annotations

import logging

import numpy as np
from numpy.typing import ArrayLike

from wavebody.errors import CaseError

logger = logging.getLogger(__name__)


def wavenumber(omega: ArrayLike, water_depth: ArrayLike = np.inf, g: float = 9.81) -> np.ndarray | float:
    """Wavenumber k of a linear wave of angular frequency omega in water of depth h.

    Solves omega^2 = g k tanh(k h) for k >= 0, element by element. In deep water (h = inf) and
    whenever tanh(k h) equals 1 to double precision (k h > 20), k = omega^2 / g exactly. In shallow
    water (omega^2 h / g < 1e-5) a three-term series of x tanh x is used; in between, Newton's
    method from Guo's explicit approximation (2002), iterated to a relative step below 1e-15.

    Parameters
    ----------
    omega : float or array of float
        Angular frequency (rad/s), >= 0; 0 gives k = 0 and inf gives k = inf.
    water_depth : float or array of float
        Water depth h (m), > 0, or inf for deep water; broadcast against ``omega``.
    g : float
        Acceleration of gravity (m/s^2), > 0.

    Returns
    -------
    float or ndarray of float
        The wavenumber k (rad/m), of the broadcast shape of ``omega`` and ``water_depth``; a
        Python float when both are scalars.

    Raises
    ------
    CaseError
        If omega is negative or NaN, the depth is not positive (or NaN), or g is not positive.

    References
    ----------
    J. Guo, "Simple and explicit solution of wave dispersion equation", Coastal Engineering 45
    (2002) 71-74.
    """
    om = np.asarray(omega, dtype=np.float64)
    hh = np.asarray(water_depth, dtype=np.float64)
    scalar = om.ndim == 0 and hh.ndim == 0
    g = float(g)
    if not g > 0.0 or not np.isfinite(g):
        raise CaseError(f"wavenumber: g = {g} m/s^2 must be positive and finite")
    bad = ~(om >= 0.0)  # also catches NaN
    if np.any(bad):
        raise CaseError(f"wavenumber: omega = {om[bad].ravel()[0]} rad/s must be >= 0")
    bad = ~(hh > 0.0)
    if np.any(bad):
        raise CaseError(f"wavenumber: water_depth = {hh[bad].ravel()[0]} m must be positive or inf")

    om, hh = np.broadcast_arrays(om, hh)
    k = np.empty(om.shape, dtype=np.float64)
    with np.errstate(over="ignore"):
        k_deep = om * om / g  # may overflow to inf for omega > 1e154: k is then inf indeed
    with np.errstate(over="ignore", invalid="ignore"):
        y = k_deep * hh  # omega^2 h / g; inf for deep water
    # tanh(x) = 1 - 2 exp(-2x) + ..., equal to 1 in double precision beyond x ~ 19
    deep = np.isinf(hh) | np.isinf(om) | (y > 40.0)
    k[deep] = k_deep[deep]
    zero = ~deep & (om == 0.0)
    k[zero] = 0.0

    rest = ~deep & ~zero
    yr = y[rest]
    x = np.empty_like(yr)
    shallow = yr < 1e-5
    # x tanh x = y  =>  x^2 = y (1 + y/3 + 4 y^2 / 45 + O(y^3))
    ys = yr[shallow]
    x[shallow] = np.sqrt(ys * (1.0 + ys / 3.0 + 4.0 * ys * ys / 45.0))
    mid = ~shallow
    x[mid] = _solve_x_tanh_x(yr[mid])
    k[rest] = x / hh[rest]
    if scalar:
        return float(k)
    return k


def _solve_x_tanh_x(y: np.ndarray) -> np.ndarray:
    """Solve x tanh(x) = y for x > 0, given 1e-5 <= y <= 40 (Newton from Guo's approximation)."""
    # Guo (2002): x ~ y (1 - exp(-y^(5/4)))^(-2/5), relative error below 0.75 %
    x = y / (-np.expm1(-(y**1.25))) ** 0.4
    for _ in range(30):
        t = np.tanh(x)
        c = np.cosh(x)
        f = x * t - y
        df = t + x / (c * c)
        step = f / df
        x = x - step
        if np.all(np.abs(step) <= 1e-15 * x):
            break
    else:  # pragma: no cover - Newton converges in at most 5 steps from this start
        logger.debug("dispersion: Newton did not reach 1e-15 in 30 iterations")
    return x
