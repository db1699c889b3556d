"""Floating truncated vertical circular cylinder in water of finite depth.

Semi-analytical oracle by matched eigenfunction expansions (the method of
Garrett 1971 and Yeung 1981), written independently of the panel solver.

Geometry and conventions
------------------------
Radius ``a``, draft ``T`` (flat bottom at ``z = -T``), water depth ``h > T``;
``z`` up with ``z = 0`` the mean free surface, polar coordinates ``(r, theta)``
with ``x = r cos(theta)``.  Time factor ``exp(-i omega t)``; every potential is
the complex amplitude ``phi`` of ``Re[phi exp(-i omega t)]``.

Normals ``n`` point out of the body into the fluid.  Generalised normals:
``n1 = n_x``, ``n3 = n_z``, ``n5 = z n_x - x n_z`` (rotation about +y, moments
about the origin ``(0, 0, 0)`` on the free surface at the axis).

For unit-velocity radiation potentials ``phi_j`` (``d phi_j / dn = n_j``)::

    A_ij = -rho Re  int phi_j n_i dS
    B_ij = -rho omega Im int phi_j n_i dS

Exciting loads for the incident wave of unit amplitude travelling along +x,
``phi_I = -(i g / omega) cosh k0(z+h) / cosh(k0 h) exp(i k0 x)``::

    F_i = -i omega rho int (phi_I + phi_D) n_i dS

Regions and expansions (for one azimuthal order ``m``, factor cos(m theta)):

* exterior, r > a, -h < z < 0:
  ``sum_n A_n R_n(r) Z_n(z)`` with ``Z_0 = cosh k0(z+h)/cosh k0 h``,
  ``R_0 = H_m(k0 r)/H_m(k0 a)`` and, for n >= 1, ``Z_n = cos k_n(z+h)``,
  ``R_n = K_m(k_n r)/K_m(k_n a)``;
* interior, r < a, -h < z < -T (gap ``d = h - T``):
  ``phi_p + sum_l C_l S_l(r) Y_l(z)`` with ``Y_l = cos(l pi (z+h)/d)``,
  ``S_l = I_m(l pi r/d)/I_m(l pi a/d)`` and ``S_0 = (r/a)^m``.

Particular interior solutions (Laplace, ``phi_z = 0`` on z = -h, body-bottom
condition on z = -T), with ``u = z + h``:

* heave (m = 0, ``phi_z = 1`` on z = -T): ``phi_p = (u^2 - r^2/2) / (2 d)``;
* pitch (m = 1, ``phi_z = -r cos(theta)`` on z = -T):
  ``phi_p = -r cos(theta) (u^2 - r^2/4) / (2 d)``;
* surge and diffraction: ``phi_p = 0``.

Matching on r = a: the radial velocity over the whole depth (interior radial
velocity in the gap, the prescribed body-wall velocity on -T < z < 0) is
projected onto the exterior functions ``Z_k``; continuity of the potential in
the gap is projected onto the interior functions ``Y_l``.  The resulting
square linear system is solved directly.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import optimize, special

__all__ = [
    "wavenumbers",
    "group_velocity",
    "radiation_coefficients",
    "excitation",
    "zero_frequency_heave_force",
]


# --------------------------------------------------------------------------
# dispersion relation
# --------------------------------------------------------------------------


def wavenumbers(omega: float, h: float, g: float, n_evanescent: int):
    """Return ``(k0, kn)``: the real root of ``K = k tanh(k h)`` and the first
    ``n_evanescent`` positive roots of ``K = -k tan(k h)``, ``K = omega^2/g``.

    The n-th evanescent root is bracketed in ``((n - 1/2) pi/h, n pi/h)``.
    """
    if omega <= 0.0:
        raise ValueError("omega must be positive")
    K = omega * omega / g

    def disp0(k):
        return k * math.tanh(k * h) - K

    lo = K
    hi = K / math.tanh(K * h)
    if disp0(hi) <= 0.0:
        # deep enough that tanh(k h) == 1 in double precision
        k0 = hi
    else:
        k0 = optimize.brentq(disp0, lo, hi, xtol=1e-15 * hi, rtol=4 * np.finfo(float).eps,
                             maxiter=200)

    def dispn(k):
        # smooth form of K + k tan(k h) = 0
        return K * math.cos(k * h) + k * math.sin(k * h)

    kn = np.empty(n_evanescent)
    for n in range(1, n_evanescent + 1):
        lo = (n - 0.5) * math.pi / h
        hi = n * math.pi / h
        kn[n - 1] = optimize.brentq(dispn, lo, hi, xtol=1e-15 * hi,
                                    rtol=4 * np.finfo(float).eps, maxiter=200)
    return k0, kn


def group_velocity(omega: float, k0: float, h: float) -> float:
    """Finite-depth group velocity ``(omega/2k0)(1 + 2k0h/sinh 2k0h)``."""
    x = 2.0 * k0 * h
    ratio = x / math.sinh(x) if x < 700.0 else 0.0
    return 0.5 * omega / k0 * (1.0 + ratio)


# --------------------------------------------------------------------------
# vertical integrals
# --------------------------------------------------------------------------


def _gauss(n, lo, hi):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (hi - lo) * x + 0.5 * (hi + lo), 0.5 * (hi - lo) * w


class _Vertical:
    """All depth integrals of the eigenfunctions needed by the matching.

    Index ``n`` runs over the exterior functions (0 propagating), ``l`` over
    the interior functions.  ``u = z + h`` throughout.
    """

    def __init__(self, k0, kn, h, T, n_int):
        d = h - T
        self.h, self.T, self.d = h, T, d
        self.k0, self.kn = k0, kn
        N = kn.size + 1
        lam = np.arange(n_int) * math.pi / d
        self.lam = lam
        sign_l = (-1.0) ** np.arange(n_int)
        self.sign_l = sign_l

        # propagating-mode helpers, normalised by cosh(k0 h) without overflow
        e2h = math.exp(-2.0 * k0 * h)

        def ch(x):  # cosh(k0 x) / cosh(k0 h), 0 <= x <= h
            return math.exp(k0 * (x - h)) * (1.0 + math.exp(-2.0 * k0 * x)) / (1.0 + e2h)

        def sh(x):  # sinh(k0 x) / cosh(k0 h)
            return math.exp(k0 * (x - h)) * (1.0 - math.exp(-2.0 * k0 * x)) / (1.0 + e2h)

        self.Z0_at = lambda u: np.exp(k0 * (u - h)) * (1.0 + np.exp(-2.0 * k0 * u)) / (1.0 + e2h)
        self.dZ0_at = lambda u: k0 * np.exp(k0 * (u - h)) * (1.0 - np.exp(-2.0 * k0 * u)) / (1.0 + e2h)

        Nn = np.empty(N)      # int_{-h}^{0} Z_n^2 dz
        s0 = np.empty(N)      # int_{-T}^{0} Z_n dz
        s1 = np.empty(N)      # int_{-T}^{0} z Z_n dz
        g0 = np.empty(N)      # int_{0}^{d} Z_n du
        g2 = np.empty(N)      # int_{0}^{d} u^2 Z_n du
        M = np.empty((N, n_int))  # int_{0}^{d} Z_n Y_l du

        sech = 2.0 * math.exp(-k0 * h) / (1.0 + e2h)
        Nn[0] = 0.5 * h * sech * sech + 0.5 * math.tanh(k0 * h) / k0
        M[0] = sign_l * k0 * sh(d) / (k0 * k0 + lam * lam)
        if k0 * h < 1.0:
            # long waves: closed forms cancel badly, integrate the smooth
            # (nearly polynomial) integrand by Gauss-Legendre instead
            uw, ww = _gauss(40, d, h)
            zw = uw - h
            s0[0] = np.sum(ww * self.Z0_at(uw))
            s1[0] = np.sum(ww * zw * self.Z0_at(uw))
            ug, wg = _gauss(40, 0.0, d)
            g0[0] = np.sum(wg * self.Z0_at(ug))
            g2[0] = np.sum(wg * ug * ug * self.Z0_at(ug))
        else:
            s0[0] = (math.tanh(k0 * h) - sh(d)) / k0
            s1[0] = (ch(d) - 1.0) / k0**2 + T * sh(d) / k0
            g0[0] = sh(d) / k0
            g2[0] = d * d * sh(d) / k0 - 2.0 * d * ch(d) / k0**2 + 2.0 * sh(d) / k0**3

        k = kn
        Nn[1:] = 0.5 * h + np.sin(2.0 * k * h) / (4.0 * k)
        s0[1:] = (np.sin(k * h) - np.sin(k * d)) / k
        s1[1:] = (np.cos(k * h) - np.cos(k * d)) / k**2 + T * np.sin(k * d) / k
        g0[1:] = np.sin(k * d) / k
        g2[1:] = (d * d * np.sin(k * d) / k + 2.0 * d * np.cos(k * d) / k**2
                  - 2.0 * np.sin(k * d) / k**3)
        kk = k[:, None]
        ll = lam[None, :]
        # sinc form is regular when k_n happens to equal lambda_l
        M[1:] = 0.5 * d * (np.sinc((kk - ll) * d / math.pi) + np.sinc((kk + ll) * d / math.pi))

        Q = np.full(n_int, 0.5 * d)   # int_0^d Y_l^2 du
        Q[0] = d
        q0 = np.zeros(n_int)          # int_0^d Y_l du
        q0[0] = d
        q2 = np.empty(n_int)          # int_0^d u^2 Y_l du
        q2[0] = d**3 / 3.0
        q2[1:] = 2.0 * d * sign_l[1:] / lam[1:] ** 2

        self.Nn, self.s0, self.s1, self.g0, self.g2, self.M = Nn, s0, s1, g0, g2, M
        self.Q, self.q0, self.q2 = Q, q0, q2


# --------------------------------------------------------------------------
# radial functions
# --------------------------------------------------------------------------


def _exterior_log_derivatives(m, a, k0, kn):
    """``R_n'(a)`` for ``R_0 = H_m(k0 r)/H_m(k0 a)`` and ``R_n = K_m/K_m``."""
    out = np.empty(kn.size + 1, dtype=complex)
    out[0] = k0 * special.h1vp(m, k0 * a) / special.hankel1(m, k0 * a)
    x = kn * a
    out[1:] = kn * (-special.kve(m + 1, x) / special.kve(m, x) + m / x)
    return out


def _interior_log_derivatives(m, a, lam):
    """``S_l'(a)`` for ``S_l = I_m(lam r)/I_m(lam a)``, ``S_0 = (r/a)^m``."""
    out = np.empty(lam.size)
    out[0] = m / a
    x = lam[1:] * a
    out[1:] = lam[1:] * (special.ive(m + 1, x) / special.ive(m, x) + m / x)
    return out


def _bottom_moments(m, a, lam):
    """``int_0^a S_l(r) r^(m+1) dr`` (the bottom integral weight for n3 / n5)."""
    out = np.empty(lam.size)
    x = lam[1:] * a
    if m == 0:
        out[0] = 0.5 * a * a
        out[1:] = a * special.ive(1, x) / special.ive(0, x) / lam[1:]
    elif m == 1:
        out[0] = 0.25 * a**3
        out[1:] = a * a * special.ive(2, x) / special.ive(1, x) / lam[1:]
    else:
        raise ValueError("only m = 0, 1 are needed")
    return out


# --------------------------------------------------------------------------
# the matched system
# --------------------------------------------------------------------------


class _Problem:
    def __init__(self, a, T, h, omega, g, n_terms, n_interior=None):
        if not (a > 0.0 and 0.0 < T < h):
            raise ValueError("need a > 0 and 0 < T < h")
        if n_terms < 2:
            raise ValueError("n_terms must be >= 2")
        self.a, self.T, self.h, self.omega, self.g = a, T, h, omega, g
        d = h - T
        if n_interior is None:
            # match the vertical resolution of both regions at r = a
            n_interior = max(2, int(round(n_terms * d / h)))
        self.k0, self.kn = wavenumbers(omega, h, g, n_terms - 1)
        self.v = _Vertical(self.k0, self.kn, h, T, n_interior)
        self.N, self.L = n_terms, n_interior

    def solve(self, m, rhs1, rhs2):
        """Solve for exterior coefficients A (N) and interior C (L).

        rows 0..N-1 : A_k R_k'(a) N_k - sum_l C_l S_l'(a) M_kl = rhs1_k
        rows N..N+L-1 : sum_n A_n M_nl - C_l Q_l = rhs2_l
        """
        v = self.v
        N, L = self.N, self.L
        Rp = _exterior_log_derivatives(m, self.a, self.k0, self.kn)
        Sp = _interior_log_derivatives(m, self.a, v.lam)
        S = np.zeros((N + L, N + L), dtype=complex)
        S[np.arange(N), np.arange(N)] = Rp * v.Nn
        S[:N, N:] = -v.M * Sp[None, :]
        S[N:, :N] = v.M.T
        S[np.arange(N, N + L), np.arange(N, N + L)] = -v.Q
        rhs = np.concatenate([np.asarray(rhs1, dtype=complex), np.asarray(rhs2, dtype=complex)])
        sol = np.linalg.solve(S, rhs)
        return sol[:N], sol[N:]

    # ---- surface integrals of a solution -----------------------------------

    def wall_integrals(self, A):
        """``int_{-T}^0 phi(a,z) dz`` and ``int_{-T}^0 z phi(a,z) dz``."""
        return np.dot(A, self.v.s0), np.dot(A, self.v.s1)

    def bottom_integral(self, m, C):
        """``int_0^a phi_hom(r,-T) r^(m+1) dr`` of the homogeneous interior part."""
        w = _bottom_moments(m, self.a, self.v.lam)
        return np.dot(C, self.v.sign_l * w)


def _radiation(prob: _Problem):
    """Solve heave, surge and pitch; return the integrals int phi_j n_i dS and
    the far-field coefficients A_0 of each potential."""
    a, v = prob.a, prob.v
    d = v.d
    out = {}

    # heave, m = 0: phi_p = (u^2 - r^2/2)/(2d)
    rhs1 = -a / (2.0 * d) * v.g0
    rhs2 = (v.q2 - 0.5 * a * a * v.q0) / (2.0 * d)
    A3, C3 = prob.solve(0, rhs1, rhs2)
    bottom_p = (0.5 * d * d * a * a - a**4 / 8.0) / (2.0 * d)
    I33 = -2.0 * math.pi * (bottom_p + prob.bottom_integral(0, C3))
    out["I33"] = I33
    out["far3"] = A3[0]

    # surge, m = 1: wall velocity cos(theta), no particular solution
    A1, C1 = prob.solve(1, v.s0, np.zeros(prob.L))
    w0, w1 = prob.wall_integrals(A1)
    out["I11"] = math.pi * a * w0
    out["I51"] = math.pi * a * w1 + math.pi * prob.bottom_integral(1, C1)
    out["far1"] = A1[0]

    # pitch, m = 1: wall velocity z cos(theta), bottom phi_z = -r cos(theta)
    rhs1 = v.s1 - (v.g2 - 0.75 * a * a * v.g0) / (2.0 * d)
    rhs2 = -a * (v.q2 - 0.25 * a * a * v.q0) / (2.0 * d)
    A5, C5 = prob.solve(1, rhs1, rhs2)
    w0, w1 = prob.wall_integrals(A5)
    bottom_p = -(0.25 * d * d * a**4 - a**6 / 24.0) / (2.0 * d)
    out["I15"] = math.pi * a * w0
    out["I55"] = math.pi * a * w1 + math.pi * (bottom_p + prob.bottom_integral(1, C5))
    out["far5"] = A5[0]
    return out


def radiation_coefficients(a, T, h, omega, *, rho=1025.0, g=9.81, n_terms=60,
                           n_interior=None) -> dict:
    """Added mass and damping of the truncated cylinder (SI units).

    Returns a dict with A11, B11, A33, B33, A55, B55, A15, A51, B15, B51
    (``ij``: force ``i`` due to motion ``j``; moments about the origin on the
    free surface), plus ``k0`` and ``Cg``.  A15/B15 come from the pitch
    radiation problem and A51/B51 from the surge problem.
    """
    prob = _Problem(a, T, h, omega, g, n_terms, n_interior)
    I = _radiation(prob)
    res = {}
    for key in ("11", "33", "55", "15", "51"):
        val = I["I" + key]
        res["A" + key] = -rho * val.real
        res["B" + key] = -rho * omega * val.imag
    res["k0"] = prob.k0
    res["Cg"] = group_velocity(omega, prob.k0, h)
    return res


def excitation(a, T, h, omega, *, rho=1025.0, g=9.81, n_terms=60, n_interior=None,
               method="diffraction") -> dict:
    """Complex exciting loads F1, F3, F5 for the unit-amplitude incident wave
    along +x (``phi_I`` in the module docstring, time factor exp(-i omega t)).

    ``method="diffraction"`` solves the scattering problem directly;
    ``method="haskind"`` uses Haskind's relation with the far-field
    coefficient of the radiation potentials (evaluated exactly on a control
    cylinder r = R, where the J_m/H_m Wronskian makes it R-independent).
    """
    prob = _Problem(a, T, h, omega, g, n_terms, n_interior)
    v = prob.v
    k0 = prob.k0
    ka = k0 * a
    # incident potential, order m: alpha_m J_m(k0 r) Z_0(z) cos(m theta)
    alpha = {0: -1j * g / omega, 1: 2.0 * g / omega}  # -(i g/omega) eps_m i^m
    res = {"k0": k0}
    if method == "haskind":
        I = _radiation(prob)
        N0 = v.Nn[0]
        for name, m, far in (("F1", 1, I["far1"]), ("F3", 0, I["far3"]), ("F5", 1, I["far5"])):
            c_m = 2.0 * math.pi if m == 0 else math.pi
            res[name] = (-1j * omega * rho * c_m * alpha[m] * far * N0 * (2j / math.pi)
                         / special.hankel1(m, ka))
        return res
    if method != "diffraction":
        raise ValueError("method must be 'diffraction' or 'haskind'")

    # total potential: exterior alpha J_m Z_0 + sum A_n R_n Z_n; interior
    # homogeneous (phi_z = 0 on the body bottom); no flux through the wall.
    for m in (0, 1):
        rhs1 = np.zeros(prob.N, dtype=complex)
        rhs1[0] = -alpha[m] * k0 * special.jvp(m, ka) * v.Nn[0]
        rhs2 = -alpha[m] * special.jv(m, ka) * v.M[0]
        A, C = prob.solve(m, rhs1, rhs2)
        if m == 0:
            F3 = -1j * omega * rho * (-2.0 * math.pi) * prob.bottom_integral(0, C)
            res["F3"] = F3
        else:
            inc = alpha[1] * special.jv(1, ka)
            w0, w1 = prob.wall_integrals(A)
            w0 += inc * v.s0[0]
            w1 += inc * v.s1[0]
            res["F1"] = -1j * omega * rho * math.pi * a * w0
            res["F5"] = -1j * omega * rho * math.pi * (a * w1 + prob.bottom_integral(1, C))
    return res


def zero_frequency_heave_force(a, *, rho=1025.0, g=9.81) -> float:
    """Long-wave limit of the heave exciting force amplitude: rho g pi a^2."""
    return rho * g * math.pi * a * a
