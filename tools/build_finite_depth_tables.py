#!/usr/bin/env python
r"""Generate the coefficient module of :mod:`wavebody.green.modified_bessel`.

Output (committed to the repository, deterministic):
``src/wavebody/green/_modified_bessel_coefficients.py``.

Fitted functions
----------------
For :math:`0 \le x \le 2`, with :math:`q = x^2/4` and the Chebyshev variable
:math:`t = x^2/2 - 1 \in [-1, 1]` (Abramowitz & Stegun 9.6.10-13):

.. math::

    I_0(x) &= \sum_{m\ge0} \frac{q^m}{(m!)^2}, \qquad
    I_1(x)/x = \tfrac12 \sum_{m\ge0}\frac{q^m}{m!\,(m+1)!},\\
    A_0(x) &= K_0(x) + \log(x/2)\,I_0(x)
           = -\gamma I_0(x) + \sum_{m\ge1} \frac{H_m\, q^m}{(m!)^2},\\
    A_1(x) &= \big[K_1(x) - 1/x - \log(x/2)\,I_1(x)\big]/x
           = -\tfrac14\sum_{m\ge0}\frac{\psi(m+1)+\psi(m+2)}{m!\,(m+1)!}\,q^m,

(:math:`H_m` harmonic numbers, :math:`\psi(n) = -\gamma + H_{n-1}`); the
reference values come from these power series (all terms but the first of
:math:`A_0` are positive, so nothing cancels).

For :math:`2 < x \le 8` with :math:`t = (16/x - 5)/3` and for :math:`x > 8`
with :math:`t = 16/x - 1` (both in :math:`[-1, 1]`):

.. math::

    P_\nu(t) = \sqrt{x}\,e^{x} K_\nu(x),\qquad \nu = 0, 1,

reference values ``scipy.special.k0e(x) * sqrt(x)`` (and ``k1e``).

Every series is the Chebyshev interpolant at 40 first-kind nodes, truncated
before the first run of four coefficients below 3e-16 (all functions are O(1)).  The
script then checks the resulting :math:`K_0, K_1` against ``scipy.special``
on 20000 points and stops with an error if the relative error exceeds 1e-14.

Usage::

    .venv/bin/python tools/build_finite_depth_tables.py

References
----------
M. Abramowitz and I. A. Stegun (1964), Handbook of Mathematical Functions,
sections 9.6 and 9.8.
"""
from __future__ import annotations

import math
import pathlib
import sys

import numpy as np
import scipy.special as sp

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "src" / "wavebody" / "green" / "_modified_bessel_coefficients.py"
EULER = 0.57721566490153286061


def cheb_nodes(n: int) -> np.ndarray:
    """First-kind Chebyshev nodes cos(pi (j + 1/2) / n) on [-1, 1]."""
    return np.cos(np.pi * (np.arange(n) + 0.5) / n)


def cheb_coefficients(values: np.ndarray) -> np.ndarray:
    r"""Interpolation coefficients :math:`c_k = \frac{2-\delta_{k0}}{n}\sum_j f_j\cos(\pi k(j+1/2)/n)`."""
    n = values.shape[-1]
    # angle pi k (2j + 1) / (2n), reduced exactly modulo 2 pi in integers
    m = np.outer(np.arange(n), 2 * np.arange(n) + 1) % (4 * n)
    basis = np.cos(np.pi * m / (2.0 * n)) * (2.0 / n)
    basis[0] *= 0.5
    return basis @ values


def cheb_eval(c: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Clenshaw evaluation of sum_k c_k T_k(t)."""
    b1 = np.zeros_like(t)
    b2 = np.zeros_like(t)
    for ck in c[:0:-1]:
        b1, b2 = 2.0 * t * b1 - b2 + ck, b1
    return t * b1 - b2 + c[0]


def small_series(x: np.ndarray) -> dict[str, np.ndarray]:
    """I0, I1/x, A0, A1 (module docstring) by their power series, 0 <= x <= 2."""
    q = 0.25 * x * x
    i0 = np.zeros_like(x)
    i1x = np.zeros_like(x)
    a0 = np.zeros_like(x)
    a1 = np.zeros_like(x)
    harm = 0.0  # H_m
    for m in range(40):
        if m > 0:
            harm += 1.0 / m
        t0 = q**m / math.factorial(m) ** 2
        t1 = q**m / (math.factorial(m) * math.factorial(m + 1))
        i0 += t0
        i1x += 0.5 * t1
        a0 += harm * t0
        psi1 = -EULER + harm  # psi(m+1)
        psi2 = psi1 + 1.0 / (m + 1)  # psi(m+2)
        a1 += -0.25 * (psi1 + psi2) * t1
    a0 -= EULER * i0
    return {"I0": i0, "I1X": i1x, "A0": a0, "A1": a1}


def fit(values_of_t, n: int = 40, tol: float = 3e-16) -> np.ndarray:
    c = cheb_coefficients(values_of_t(cheb_nodes(n)))
    for keep in range(n - 3):
        if np.max(np.abs(c[keep:keep + 4])) < tol:
            return c[:keep]
    raise RuntimeError("Chebyshev series did not converge")


def build() -> dict[str, np.ndarray]:
    def x_small(t):
        return np.sqrt(np.maximum(2.0 * (t + 1.0), 0.0))

    def x_mid(t):  # t = (16/x - 5)/3, x in [2, 8]
        return 16.0 / (3.0 * t + 5.0)

    def x_large(t):  # t = 16/x - 1, x >= 8
        return 16.0 / (t + 1.0)

    out = {}
    for name in ("I0", "I1X", "A0", "A1"):
        out[name + "_SMALL"] = fit(lambda t, name=name: small_series(x_small(t))[name])
    for band, xf in (("MID", x_mid), ("LARGE", x_large)):
        out[f"P0_{band}"] = fit(lambda t, xf=xf: sp.k0e(xf(t)) * np.sqrt(xf(t)))
        out[f"P1_{band}"] = fit(lambda t, xf=xf: sp.k1e(xf(t)) * np.sqrt(xf(t)))
    return out


def evaluate(c: dict[str, np.ndarray], x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """K0, K1 from the fitted series (numpy mirror of the numba kernel)."""
    k0 = np.empty_like(x)
    k1 = np.empty_like(x)
    s = x <= 2.0
    xs = x[s]
    t = 0.5 * xs * xs - 1.0
    lg = np.log(0.5 * xs)
    i0 = cheb_eval(c["I0_SMALL"], t)
    i1 = xs * cheb_eval(c["I1X_SMALL"], t)
    k0[s] = cheb_eval(c["A0_SMALL"], t) - lg * i0
    k1[s] = 1.0 / xs + lg * i1 + xs * cheb_eval(c["A1_SMALL"], t)
    for band, sel, tf in (("MID", (x > 2.0) & (x <= 8.0), lambda v: (16.0 / v - 5.0) / 3.0),
                          ("LARGE", x > 8.0, lambda v: 16.0 / v - 1.0)):
        xl = x[sel]
        t = tf(xl)
        e = np.exp(-xl) / np.sqrt(xl)
        k0[sel] = e * cheb_eval(c[f"P0_{band}"], t)
        k1[sel] = e * cheb_eval(c[f"P1_{band}"], t)
    return k0, k1


def check(c: dict[str, np.ndarray]) -> float:
    x = np.unique(np.concatenate([np.geomspace(1e-8, 600.0, 10000), np.linspace(1e-6, 60.0, 10000)]))
    k0, k1 = evaluate(c, x)
    err = max(np.max(np.abs(k0 / sp.k0(x) - 1.0)), np.max(np.abs(k1 / sp.k1(x) - 1.0)))
    # the small-x series against scipy (independent check of the power series)
    xs = np.linspace(1e-3, 2.0, 500)
    ref = small_series(xs)
    assert np.max(np.abs(ref["I0"] - sp.i0(xs))) < 1e-15
    assert np.max(np.abs(ref["A0"] - np.log(0.5 * xs) * sp.i0(xs) - sp.k0(xs)) / sp.k0(xs)) < 1e-14
    k1s = 1.0 / xs + np.log(0.5 * xs) * sp.i1(xs) + xs * ref["A1"]
    assert np.max(np.abs(k1s / sp.k1(xs) - 1.0)) < 1e-14
    return float(err)


def write(c: dict[str, np.ndarray]) -> None:
    lines = [
        '"""Chebyshev coefficients for :mod:`wavebody.green.modified_bessel`.',
        "",
        "GENERATED by tools/build_finite_depth_tables.py -- do not edit by hand.",
        '"""',
        "",
    ]
    for name, v in c.items():
        lines.append(f"{name} = (")
        lines.extend(f"    {float(a)!r}," for a in v)
        lines.append(")")
        lines.append("")
    OUT.write_text("\n".join(lines))


def main() -> int:
    c = build()
    err = check(c)
    for name, v in c.items():
        print(f"{name}: {v.size} coefficients")
    print(f"max relative error of K0, K1 vs scipy.special: {err:.2e}")
    if err > 1e-14:
        print("error too large; module not written", file=sys.stderr)
        return 1
    write(c)
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
