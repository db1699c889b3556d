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
``n1 = n_x``, ``n3 = n_z``, ``n5 = z n_x - x n_z`` (right-handed rotation
about +y, moments about the origin ``(0, 0, 0)`` on the free surface at the
axis; a positive pitch moves the keel towards -x and the top towards +x).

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

Two discretisations of the matching on r = a are implemented:

``scheme="edge"`` (default)
    The radial velocity ``U(z)`` on the gap interface is the unknown.  It is
    expanded in ``n_terms`` functions that carry the exact corner behaviour
    (distance to the corner (a, -T) to the power -1/3, 270 degree corner):
    ``(1 - u^2/d^2)^(-1/3) C_2p^(1/6)(u/d)`` (even Gegenbauer polynomials; even
    in u because of the sea-bed Neumann condition).  The exterior and interior
    coefficients follow from ``U`` by orthogonality; continuity of the
    potential across the gap is imposed by Galerkin projection onto the same
    functions.  All projections of the eigenfunctions onto this basis are in
    closed form (Bessel functions of order 2p + 1/6).  The eigenfunction
    series are summed with ``n_series`` exterior modes (the interior count is
    scaled by d/h so both regions have the same vertical resolution).
    Convergence in ``n_terms`` is very fast; the series truncation error
    decays like n_series^(-4/3) and is small at the default.

``scheme="plain"``
    Textbook matching with ``n_terms`` exterior and ``~n_terms d/h``
    interior eigenfunctions: radial velocity over the whole depth projected
    onto ``Z_k``, potential over the gap onto ``Y_l``.  Converges like
    n_terms^-2 only (the corner singularity); kept as an independent
    cross-check of the edge scheme.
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

import os
_SECOND = float(os.environ.get("TC_SECOND", "0.5"))


def families(n_terms):
    """Split n_terms edge functions between the rho^-1/3 and rho^1/3 families."""
    n2 = int(round(_SECOND * n_terms))
    return [(1.0 / 6.0, n_terms - n2), (5.0 / 6.0, n2)]


# --------------------------------------------------------------------------
# dispersion relation
# --------------------------------------------------------------------------


def wavenumbers(omega: float, h: float, g: float, n_evanescent: int):
    """Return ``(k0, kn)``: the real root of ``K = k tanh(k h)`` and the first
    ``n_evanescent`` positive roots of ``K = -k tan(k h)``, ``K = omega^2/g``.

    The n-th evanescent root lies in ``((n - 1/2) pi/h, n pi/h)`` and solves
    ``F(k) = k h + arctan(K/k) - n pi = 0``; F is increasing and convex on the
    bracket, so Newton's method started at the right end ``n pi / h`` (where
    F > 0) converges monotonically.  Each root is checked against the bracket.
    """
    if omega <= 0.0:
        raise ValueError("omega must be positive")
    K = omega * omega / g

    def disp0(k):
        return k * math.tanh(k * h) - K

    lo = K
    hi = K / math.tanh(K * h)
    if disp0(hi) <= 0.0:
        k0 = hi  # tanh(k h) == 1 in double precision
    else:
        k0 = optimize.brentq(disp0, lo, hi, xtol=1e-15 * hi,
                             rtol=4 * np.finfo(float).eps, maxiter=200)

    n = np.arange(1, n_evanescent + 1, dtype=float)
    k = n * math.pi / h
    for _ in range(200):
        F = k * h + np.arctan(K / k) - n * math.pi
        dF = h - K / (k * k + K * K)
        step = F / dF
        k = k - step
        if np.all(np.abs(step) <= 1e-15 * k):
            break
    else:  # pragma: no cover - Newton on a convex function does not stall
        raise RuntimeError("evanescent roots did not converge")
    if np.any(k <= (n - 0.5) * math.pi / h) or np.any(k >= n * math.pi / h):
        raise RuntimeError("evanescent root outside its bracket")
    return k0, k


def group_velocity(omega: float, k0: float, h: float) -> float:
    """Finite-depth group velocity ``(omega/2k0)(1 + 2k0h/sinh 2k0h)``."""
    x = 2.0 * k0 * h
    ratio = x / math.sinh(x) if x < 700.0 else 0.0
    return 0.5 * omega / k0 * (1.0 + ratio)


# --------------------------------------------------------------------------
# eigenfunctions and their depth integrals
# --------------------------------------------------------------------------


def _gauss(n, lo, hi):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (hi - lo) * x + 0.5 * (hi + lo), 0.5 * (hi - lo) * w


class _Vertical:
    """Depth integrals of the exterior (index n, 0 = propagating) and interior
    (index l) eigenfunctions.  ``u = z + h`` throughout."""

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
        self.e2h = e2h

        def ch(x):  # cosh(k0 x) / cosh(k0 h), 0 <= x <= h
            return math.exp(k0 * (x - h)) * (1.0 + math.exp(-2.0 * k0 * x)) / (1.0 + e2h)

        def sh(x):  # sinh(k0 x) / cosh(k0 h)
            return math.exp(k0 * (x - h)) * (1.0 - math.exp(-2.0 * k0 * x)) / (1.0 + e2h)

        def Z0(u):
            return np.exp(k0 * (u - h)) * (1.0 + np.exp(-2.0 * k0 * u)) / (1.0 + e2h)

        Nn = np.empty(N)      # int_{-h}^{0} Z_n^2 dz
        s0 = np.empty(N)      # int_{-T}^{0} Z_n dz
        s1 = np.empty(N)      # int_{-T}^{0} z Z_n dz
        g0 = np.empty(N)      # int_{0}^{d} Z_n du
        g2 = np.empty(N)      # int_{0}^{d} u^2 Z_n du
        M = np.empty((1, n_int))  # int_{0}^{d} Z_0 Y_l du (full matrix: .M)

        sech = 2.0 * math.exp(-k0 * h) / (1.0 + e2h)
        Nn[0] = 0.5 * h * sech * sech + 0.5 * math.tanh(k0 * h) / k0
        M[0] = sign_l * k0 * sh(d) / (k0 * k0 + lam * lam)
        if k0 * h < 1.0:
            # long waves: the closed forms cancel badly; the integrand is
            # smooth and nearly polynomial, so Gauss-Legendre is exact enough
            uw, ww = _gauss(40, d, h)
            s0[0] = np.sum(ww * Z0(uw))
            s1[0] = np.sum(ww * (uw - h) * Z0(uw))
            ug, wg = _gauss(40, 0.0, d)
            g0[0] = np.sum(wg * Z0(ug))
            g2[0] = np.sum(wg * ug * ug * Z0(ug))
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
        self._M0 = M[0].copy()

        Q = np.full(n_int, 0.5 * d)   # int_0^d Y_l^2 du
        Q[0] = d
        q0 = np.zeros(n_int)          # int_0^d Y_l du
        q0[0] = d
        q2 = np.empty(n_int)          # int_0^d u^2 Y_l du
        q2[0] = d**3 / 3.0
        q2[1:] = 2.0 * d * sign_l[1:] / lam[1:] ** 2

        self.Nn, self.s0, self.s1, self.g0, self.g2 = Nn, s0, s1, g0, g2
        self._M = None
        self.Q, self.q0, self.q2 = Q, q0, q2


    @property
    def M(self):
        """``int_0^d Z_n Y_l du`` (N x L), built on first use (plain scheme)."""
        if self._M is None:
            d, lam = self.d, self.lam
            M = np.empty((self.kn.size + 1, lam.size))
            M[0] = self._M0
            kk = self.kn[:, None]
            ll = lam[None, :]
            # sinc form stays regular if some k_n happens to equal lambda_l
            M[1:] = 0.5 * d * (np.sinc((kk - ll) * d / math.pi)
                               + np.sinc((kk + ll) * d / math.pi))
            self._M = M
        return self._M


class _EdgeBasis:
    """Gap-velocity basis built from families of weighted even Gegenbauer
    polynomials, ``x = u/d``::

        w_p(u) = (1 - x^2)^(nu - 1/2) C_2p^(nu)(x) / c_p

    scaled so that Gegenbauer's integral (Gradshteyn & Ryzhik 7.321) reads
    ``int_0^d w_p cos(kappa u) du = (d/2) (-1)^p J_(2p+nu)(kappa d) / (kappa d)^nu``.
    ``nu = 1/6`` gives the leading corner behaviour rho^(-1/3) (times integer
    powers of rho); ``nu = 5/6`` adds the second corner term rho^(1/3).
    """

    def __init__(self, vert: _Vertical, families):
        d, k0, T = vert.d, vert.k0, vert.T
        b = k0 * d
        Ecols, Gcols, w0s, w2s = [], [], [], []
        for nu, P in families:
            if P <= 0:
                continue
            p = np.arange(P)
            order = 2 * p + nu
            sgn = (-1.0) ** p
            # c_p = pi 2^(1 - nu) Gamma(2p + 2 nu) / ((2p)! Gamma(nu))
            log_c = (math.log(math.pi) + (1.0 - nu) * math.log(2.0)
                     + special.gammaln(2 * p + 2 * nu) - special.gammaln(2 * p + 1)
                     - special.gammaln(nu))

            def cos_proj(kappa):
                x = kappa[:, None] * d
                return 0.5 * d * sgn[None, :] * special.jv(order[None, :], x) / x**nu

            E = np.empty((vert.kn.size + 1, P))
            # int_0^d w_p cosh(k0 u) du / cosh(k0 h) = (d/2) I_(2p+nu)(b)/b^nu / cosh(k0 h)
            E[0] = (0.5 * d * special.ive(order, b) / b**nu
                    * 2.0 * math.exp(-k0 * T) / (1.0 + vert.e2h))
            E[1:] = cos_proj(vert.kn)
            G = np.empty((vert.lam.size, P))
            G[0] = 0.0
            G[0, 0] = 0.5 * d * 2.0**(-nu) / math.gamma(1.0 + nu)  # kappa -> 0
            G[1:] = cos_proj(vert.lam[1:])
            # polynomial moments int_0^d w_p u^j du (j = 0, 2): Gauss-Gegenbauer
            xg, wg = special.roots_gegenbauer(max(P + 4, 8), nu)
            Cp = np.array([special.eval_gegenbauer(2 * q, nu, xg) for q in p])
            scale = 0.5 * d * np.exp(-log_c)
            Ecols.append(E)
            Gcols.append(G)
            w0s.append(scale * (Cp @ wg))
            w2s.append(scale * (Cp @ (wg * (d * xg) ** 2)))
        self.E = np.hstack(Ecols)
        self.G = np.hstack(Gcols)
        self.w0 = np.concatenate(w0s)
        self.w2 = np.concatenate(w2s)
        self.P = self.E.shape[1]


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
    """``int_0^a S_l(r) r^(m+1) dr`` (bottom-integral weights for n3 / n5)."""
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
# the matched problem for one azimuthal order
# --------------------------------------------------------------------------

# Richardson exponents of the series-truncation error of the edge scheme
# (n_series^-4/3 then n_series^-5/3, from the k^-7/3 and k^-8/3 decay of the
# series terms with the r^-1/3 corner velocity); measured to hold cleanly.
_RICHARDSON = tuple(float(eval(x)) for x in os.environ.get("TC_RICH", "4/3,5/3").split(","))


class _Problem:
    def __init__(self, a, T, h, omega, g, n_terms, scheme, n_series):
        if not (a > 0.0 and 0.0 < T < h):
            raise ValueError("need a > 0 and 0 < T < h")
        if n_terms < 1:
            raise ValueError("n_terms must be >= 1")
        if scheme not in ("edge", "plain"):
            raise ValueError("scheme must be 'edge' or 'plain'")
        self.a, self.T, self.h, self.omega, self.g = a, T, h, omega, g
        self.scheme = scheme
        d = h - T

        def n_interior(n_ext):
            return max(2, int(round(n_ext * d / h)))

        if scheme == "plain":
            self.levels = [(n_terms, n_interior(n_terms))]
        else:
            base = int(n_series)
            self.levels = [(base * 2**j, n_interior(base * 2**j))
                           for j in range(len(_RICHARDSON) + 1)]
        n_ext, n_int = self.levels[-1]
        if n_ext < 2:
            raise ValueError("need at least 2 exterior modes")
        self.k0, self.kn = wavenumbers(omega, h, g, n_ext - 1)
        self.v = _Vertical(self.k0, self.kn, h, T, n_int)
        if scheme == "edge":
            self.basis = _EdgeBasis(self.v, families(n_terms))
        self._radial = {}
        self.set_level(0)

    def set_level(self, j):
        """Use the j-th truncation (exterior nk, interior nl modes)."""
        self.nk, self.nl = self.levels[j]

    def radial(self, m):
        if m not in self._radial:
            v = self.v
            self._radial[m] = (_exterior_log_derivatives(m, self.a, self.k0, self.kn),
                               _interior_log_derivatives(m, self.a, v.lam),
                               _bottom_moments(m, self.a, v.lam) * v.sign_l)
        return self._radial[m]

    def solve(self, m, wall, pr0, pr2, p0, p2, inc=0.0):
        """Solve one problem of order m at the current truncation; return (A, C).

        wall : known part F_k of the exterior radial-velocity projection:
               int_wall f Z_k dz (radiation) or minus the incident-wave
               projection (diffraction).
        pr0, pr2 : d phi_p/dr (a, u) = pr0 + pr2 u^2 on the gap.
        p0, p2   : phi_p(a, u) = p0 + p2 u^2 on the gap.
        inc      : known exterior potential on the gap, inc * Z_0(u)
                   (diffraction: alpha J_m(k0 a)).
        """
        v, nk, nl = self.v, self.nk, self.nl
        Rp, Sp, _ = self.radial(m)
        Rp, Sp = Rp[:nk], Sp[:nl]
        wall = np.asarray(wall, dtype=complex)[:nk]
        q0, q2, Q, Nn = v.q0[:nl], v.q2[:nl], v.Q[:nl], v.Nn[:nk]
        Pi = pr0 * q0 + pr2 * q2       # int d phi_p/dr Y_l du
        if self.scheme == "plain":
            S = np.zeros((nk + nl, nk + nl), dtype=complex)
            M = v.M[:nk, :nl]
            S[np.arange(nk), np.arange(nk)] = Rp * Nn
            S[:nk, nk:] = -M * Sp[None, :]
            S[nk:, :nk] = M.T
            S[np.arange(nk, nk + nl), np.arange(nk, nk + nl)] = -Q
            rhs1 = wall + pr0 * v.g0[:nk] + pr2 * v.g2[:nk]
            rhs2 = p0 * q0 + p2 * q2 - inc * v._M0[:nl]
            sol = np.linalg.solve(S, np.concatenate([rhs1, rhs2]))
            return sol[:nk], sol[nk:]

        bs = self.basis
        E, G = bs.E[:nk], bs.G[:nl]
        ext = 1.0 / (Rp * Nn)                   # A_k = (E c + F_k) ext_k
        free = Sp != 0.0                        # l = 0 has S' = 0 when m = 0
        inv = np.zeros(nl)
        inv[free] = 1.0 / (Sp[free] * Q[free])  # C_l = (G c - Pi_l) inv_l
        Mat = (E.T * ext) @ E - (G.T * inv) @ G
        rhs = (p0 * bs.w0 + p2 * bs.w2
               - G.T @ (Pi * inv)
               - E.T @ (wall * ext)
               - inc * E[0])
        P = bs.P
        if np.all(free):
            c = np.linalg.solve(Mat, rhs)
            C0 = None
        else:
            # m = 0: C_0 is a free constant; the extra equation is flux
            # compatibility int_0^d U du = int_0^d d phi_p/dr du
            big = np.zeros((P + 1, P + 1), dtype=complex)
            big[:P, :P] = Mat
            big[:P, P] = -G[0]
            big[P, :P] = G[0]
            sol = np.linalg.solve(big, np.concatenate([rhs, [Pi[0]]]))
            c, C0 = sol[:P], sol[P]
        A = (E @ c + wall) * ext
        C = ((G @ c - Pi) * inv).astype(complex)
        if C0 is not None:
            C[0] = C0
        return A, C

    # ---- surface integrals of a solution -----------------------------------

    def wall_integrals(self, A):
        """``int_{-T}^0 phi(a,z) dz`` and ``int_{-T}^0 z phi(a,z) dz``."""
        nk = A.size
        return np.dot(A, self.v.s0[:nk]), np.dot(A, self.v.s1[:nk])

    def bottom_integral(self, m, C):
        """``int_0^a phi_hom(r,-T) r^(m+1) dr`` of the homogeneous interior part."""
        return np.dot(C, self.radial(m)[2][:C.size])

    def extrapolate(self, func):
        """Evaluate ``func()`` (a dict of complex numbers) at every truncation
        level and Richardson-extrapolate in n_series (edge scheme)."""
        vals = []
        for j in range(len(self.levels)):
            self.set_level(j)
            vals.append(func())
        self.set_level(0)
        if len(vals) == 1:
            return vals[0]
        for p in _RICHARDSON:
            f = 2.0**p
            vals = [{k: (f * hi[k] - lo[k]) / (f - 1.0) for k in lo}
                    for lo, hi in zip(vals[:-1], vals[1:])]
        return vals[0]


def _radiation_raw(prob: _Problem):
    """Heave, surge and pitch at the current truncation: int phi_j n_i dS
    and the far-field (propagating-mode) coefficients A_0."""
    a, v = prob.a, prob.v
    d = v.d
    out = {}
    zeros = np.zeros(prob.nk)

    # heave, m = 0: phi_p = (u^2 - r^2/2)/(2d), no wall velocity
    A3, C3 = prob.solve(0, zeros, pr0=-a / (2.0 * d), pr2=0.0,
                        p0=-a * a / (4.0 * d), p2=1.0 / (2.0 * d))
    bottom_p = (0.5 * d * d * a * a - a**4 / 8.0) / (2.0 * d)
    out["I33"] = -2.0 * math.pi * (bottom_p + prob.bottom_integral(0, C3))
    out["far3"] = A3[0]

    # surge, m = 1: wall velocity cos(theta), no particular solution
    A1, C1 = prob.solve(1, v.s0, 0.0, 0.0, 0.0, 0.0)
    w0, w1 = prob.wall_integrals(A1)
    out["I11"] = math.pi * a * w0
    out["I51"] = math.pi * a * w1 + math.pi * prob.bottom_integral(1, C1)
    out["far1"] = A1[0]

    # pitch, m = 1: wall velocity z cos(theta);
    # phi_p = -r (u^2 - r^2/4)/(2d): d/dr = -(u^2 - 3r^2/4)/(2d)
    A5, C5 = prob.solve(1, v.s1, pr0=3.0 * a * a / (8.0 * d), pr2=-1.0 / (2.0 * d),
                        p0=a**3 / (8.0 * d), p2=-a / (2.0 * d))
    w0, w1 = prob.wall_integrals(A5)
    bottom_p = -(0.25 * d * d * a**4 - a**6 / 24.0) / (2.0 * d)
    out["I15"] = math.pi * a * w0
    out["I55"] = math.pi * a * w1 + math.pi * (bottom_p + prob.bottom_integral(1, C5))
    out["far5"] = A5[0]
    return out


# incident potential of order m: alpha_m J_m(k0 r) Z_0(z) cos(m theta),
# alpha_m = -(i g/omega) eps_m i^m  (Jacobi-Anger expansion of exp(i k0 x))
def _alpha(m, g, omega):
    return -1j * g / omega if m == 0 else 2.0 * g / omega


def _diffraction_raw(prob: _Problem, rho):
    """Exciting loads by the direct scattering solution (current truncation).

    Total potential: exterior alpha J_m Z_0 + sum A_n R_n Z_n, interior
    homogeneous (phi_z = 0 on the body bottom), no flux through the wall.
    """
    v, a, omega = prob.v, prob.a, prob.omega
    k0 = prob.k0
    ka = k0 * a
    out = {}
    for m in (0, 1):
        alpha = _alpha(m, prob.g, omega)
        wall = np.zeros(prob.nk, dtype=complex)
        wall[0] = -alpha * k0 * special.jvp(m, ka) * v.Nn[0]
        inc = alpha * special.jv(m, ka)
        A, C = prob.solve(m, wall, 0.0, 0.0, 0.0, 0.0, inc=inc)
        if m == 0:
            out["F3"] = -1j * omega * rho * (-2.0 * math.pi) * prob.bottom_integral(0, C)
        else:
            w0, w1 = prob.wall_integrals(A)
            w0 += inc * v.s0[0]
            w1 += inc * v.s1[0]
            out["F1"] = -1j * omega * rho * math.pi * a * w0
            out["F5"] = -1j * omega * rho * math.pi * (a * w1 + prob.bottom_integral(1, C))
    return out


def _default_series(n_series, h, T):
    if n_series is not None:
        return int(n_series)
    # the base truncation (the extrapolation also uses 2x and 4x): at least
    # ~100 modes across the shorter of the wall and the gap
    return int(min(8000, max(1000, math.ceil(100.0 * h / min(T, h - T)))))


def radiation_coefficients(a, T, h, omega, *, rho=1025.0, g=9.81, n_terms=60,
                           scheme="edge", n_series=None) -> dict:
    """Added mass and damping of the truncated cylinder (SI units).

    Returns a dict with A11, B11, A33, B33, A55, B55, A15, A51, B15, B51
    (``ij``: force ``i`` due to motion ``j``; moments about the origin on the
    free surface), plus ``k0`` and ``Cg``.  A15/B15 come from the pitch
    radiation problem and A51/B51 from the surge problem.

    ``n_terms`` is the number of edge-conditioned gap-velocity functions
    (``scheme="edge"``) or of exterior eigenfunctions (``scheme="plain"``).
    ``n_series`` (edge scheme) is the base number of exterior eigenfunctions
    in the series; the results are Richardson-extrapolated from
    n_series, 2 n_series and 4 n_series modes (default n_series:
    ``100 h / min(T, h - T)`` clipped to [1000, 8000]).
    """
    prob = _Problem(a, T, h, omega, g, n_terms, scheme, _default_series(n_series, h, T))
    I = prob.extrapolate(lambda: _radiation_raw(prob))
    res = {}
    for key in ("11", "33", "55", "15", "51"):
        val = I["I" + key]
        res["A" + key] = -rho * val.real
        res["B" + key] = -rho * omega * val.imag
    res["k0"] = prob.k0
    res["Cg"] = group_velocity(omega, prob.k0, h)
    return res


def excitation(a, T, h, omega, *, rho=1025.0, g=9.81, n_terms=60, method="diffraction",
               scheme="edge", n_series=None) -> dict:
    """Complex exciting loads F1, F3, F5 (N, N, N m per metre of wave
    amplitude) for the unit-amplitude incident wave along +x (``phi_I`` in
    the module docstring, time factor exp(-i omega t)).

    ``method="diffraction"`` solves the scattering problem directly;
    ``method="haskind"`` uses Haskind's relation with the far-field
    coefficient A0 of the radiation potentials, evaluated exactly on a
    control cylinder r = R (the J_m/H_m Wronskian makes it R-independent)::

        F_i = -i omega rho c_m alpha_m A0_i N_0 (2 i / pi) / H_m(k0 a)

    with c_0 = 2 pi, c_1 = pi, alpha_m = -(i g/omega) eps_m i^m and
    N_0 = int_{-h}^0 Z_0^2 dz.
    """
    prob = _Problem(a, T, h, omega, g, n_terms, scheme, _default_series(n_series, h, T))
    ka = prob.k0 * a
    if method == "haskind":
        I = prob.extrapolate(lambda: _radiation_raw(prob))
        N0 = prob.v.Nn[0]
        res = {}
        for name, m, far in (("F1", 1, I["far1"]), ("F3", 0, I["far3"]), ("F5", 1, I["far5"])):
            c_m = 2.0 * math.pi if m == 0 else math.pi
            res[name] = (-1j * omega * rho * c_m * _alpha(m, g, omega) * far * N0
                         * (2j / math.pi) / special.hankel1(m, ka))
    elif method == "diffraction":
        res = prob.extrapolate(lambda: _diffraction_raw(prob, rho))
    else:
        raise ValueError("method must be 'diffraction' or 'haskind'")
    res["k0"] = prob.k0
    return res


def zero_frequency_heave_force(a, *, rho=1025.0, g=9.81) -> float:
    """Long-wave limit of the heave exciting force: ``rho g pi a^2`` (the
    hydrostatic force of a unit wave over the water-plane area)."""
    return rho * g * math.pi * a * a
