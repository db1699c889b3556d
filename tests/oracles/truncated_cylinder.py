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
    The radial velocity ``U(z)`` on the gap interface r = a, -h < z < -T is
    the unknown.  It is expanded in ``n_terms`` functions of ``x = u/d``
    built on the local corner expansion at (a, -T) (270 degree corner, so
    ``U ~ rho^(2j/3 - 1)``): ``n_terms - 2`` functions
    ``(1 - x^2)^(-1/3) C_2p^(1/6)(x)`` (even Gegenbauer polynomials; even in
    u because of the sea-bed Neumann condition), plus ``(1 - x^2)^(1/3)``
    and ``1`` for the rho^(1/3) and rho^1 terms.  Exterior and interior
    coefficients follow from ``U`` by orthogonality (the body-wall velocity
    supplies the rest of the exterior projection); continuity of the
    potential across the gap is imposed by Galerkin projection onto the same
    functions (a symmetric system).  Every projection of an eigenfunction on
    a basis function is closed form (Gegenbauer's integral, Bessel functions
    of order 2p + nu).  The eigenfunction series are summed with n_series,
    2, 4 and 8 n_series exterior modes (interior count scaled by d/h) and
    Richardson-extrapolated with the known tail exponents 4/3, 5/3, 2.
    Measured self-consistency: ~1e-7 relative (A, B), see the tests.

``scheme="plain"``
    Textbook matching with ``n_terms`` exterior and ``~n_terms d/h``
    interior eigenfunctions: radial velocity over the whole depth projected
    onto ``Z_k``, potential over the gap onto ``Y_l``.  Converges only like
    n_terms^-2 (the corner singularity is not represented); kept as an
    independent cross-check of the edge scheme (it shares nothing with it
    except the eigenfunctions, particular solutions and load integrals).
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
    "hydrodynamics",
    "zero_frequency_heave_force",
]


def _edge_families(n_terms):
    """Edge-function families ``(nu, count)`` for ``n_terms`` functions.

    The radial velocity on the gap near the corner (a, -T) behaves like
    rho^(2j/3 - 1), j = 1, 2, 3, ... (rho: distance to the corner).  nu = 1/6
    carries rho^(-1/3) times integer powers; one nu = 5/6 function adds the
    rho^(1/3) term and one nu = 1/2 function (a constant) the rho^1 term.
    Only one function of each extra family is used: the families are nearly
    linearly dependent and more of them would only degrade the conditioning.
    """
    if n_terms < 3:
        raise ValueError("the edge scheme needs n_terms >= 3")
    return [(1.0 / 6.0, n_terms - 2), (5.0 / 6.0, 1), (0.5, 1)]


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


def _jv_even_steps(nu, P, x):
    """``J_(nu + 2p)(x)`` for p = 0..P-1 (columns), x > 0 (rows).

    Where x exceeds the highest order the upward three-term recurrence
    J_(n+1) = (2n/x) J_n - J_(n-1) is stable and replaces most Bessel calls;
    elsewhere scipy's jv is used directly.
    """
    out = np.empty((x.size, P))
    top = nu + 2 * (P - 1)
    big = x > top + 10.0
    if np.any(~big):
        out[~big] = special.jv(nu + 2 * np.arange(P)[None, :], x[~big, None])
    if np.any(big):
        xb = x[big]
        jm, j = special.jv(nu, xb), special.jv(nu + 1.0, xb)
        out[big, 0] = jm
        order = nu + 1.0
        for p in range(1, P):
            for _ in range(2):  # advance the order by 2, through nu + 2p - 1
                jm, j = j, (2.0 * order / xb) * j - jm
                order += 1.0
            # now jm = J_(nu + 2p), j = J_(nu + 2p + 1)
            out[big, p] = jm
    return out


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
                x = kappa * d
                return 0.5 * d * sgn[None, :] * _jv_even_steps(nu, P, x) / x[:, None]**nu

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

# Richardson exponents of the series-truncation error of the edge scheme.
# The series terms decay like k^-7/3, k^-8/3, k^-3 (products of the
# rho^-1/3, rho^1/3 and rho^1 edge projections with ~1/k eigenfunction
# weights), so the truncation error is c1 K^-4/3 + c2 K^-5/3 + c3 K^-2 + ...;
# the levels n_series * (1, 2, 4, 8) remove these three terms.  (Measured:
# the extrapolated values change by < 1e-7 relative when n_series doubles.)
_RICHARDSON = (4.0 / 3.0, 5.0 / 3.0, 2.0)


def _rmul(R, z):
    """``R @ z`` for real R and complex z (much faster than mixed-type BLAS)."""
    z = np.asarray(z)
    return R @ z.real + 1j * (R @ z.imag)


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
            self.basis = _EdgeBasis(self.v, _edge_families(n_terms))
        self._radial = {}
        self._ops = {}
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
            # velocity rows:  A_k R_k' N_k - sum_l C_l S_l' M_kl = rhs1_k
            # potential rows: sum_k A_k M_kl - C_l Q_l = rhs2_l
            # the first block is diagonal: eliminate A, solve for C
            M = v.M[:nk, :nl]
            ext = 1.0 / (Rp * Nn)
            rhs1 = wall + pr0 * v.g0[:nk] + pr2 * v.g2[:nk]
            rhs2 = p0 * q0 + p2 * q2 - inc * v._M0[:nl]
            MS = M * Sp[None, :]
            S = ((M[1:].T * ext[1:].real) @ MS[1:] + ext[0] * np.outer(M[0], MS[0])
                 - np.diag(Q))
            C = np.linalg.solve(S, rhs2 - _rmul(M.T, ext * rhs1))
            A = (rhs1 + _rmul(MS, C)) * ext
            return A, C

        bs = self.basis
        E, G = bs.E[:nk], bs.G[:nl]
        Mat, ext, inv, free = self._edge_operator(m)
        rhs = (p0 * bs.w0 + p2 * bs.w2
               - G.T @ (Pi * inv)
               - _rmul(E.T, wall * ext)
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
        A = (_rmul(E, c) + wall) * ext
        C = (_rmul(G, c) - Pi) * inv
        if C0 is not None:
            C[0] = C0
        return A, C

    def _edge_operator(self, m):
        """Galerkin matrix of the edge scheme for order m at the current
        truncation (cached; each level adds the new modes to the previous)::

            Mat_qp = sum_k E_kq E_kp ext_k - sum_l G_lq G_lp inv_l
            ext_k = 1/(R_k'(a) N_k),  inv_l = 1/(S_l'(a) Q_l)  (S_l' != 0)
        """
        key = (m, self.nk)
        if key in self._ops:
            return self._ops[key]
        v, bs = self.v, self.basis
        Rp, Sp, _ = self.radial(m)
        ext_all = 1.0 / (Rp * v.Nn)               # A_k = (E c + F_k) ext_k
        free_all = Sp != 0.0                      # l = 0 has S' = 0 when m = 0
        inv_all = np.zeros(v.lam.size)
        inv_all[free_all] = 1.0 / (Sp[free_all] * v.Q[free_all])  # C_l = (G c - Pi_l) inv_l
        # previous level (fewer modes) to extend, if any
        prev = [k for k in self._ops if k[0] == m and k[1] < self.nk]
        if prev:
            nk0 = max(p[1] for p in prev)
            Mat0 = self._ops[(m, nk0)][0]
            nl0 = self._ops[(m, nk0)][2].size
            k_lo, l_lo = nk0, nl0
        else:
            # propagating mode (complex weight) separately, the rest is real
            Mat0 = ext_all[0] * np.outer(bs.E[0], bs.E[0])
            k_lo, l_lo = 1, 0
        Ek = bs.E[k_lo:self.nk]
        Gl = bs.G[l_lo:self.nl]
        Mat = (Mat0 + (Ek.T * ext_all[k_lo:self.nk].real) @ Ek
               - (Gl.T * inv_all[l_lo:self.nl]) @ Gl)
        out = (Mat, ext_all[:self.nk], inv_all[:self.nl], free_all[:self.nl])
        self._ops[key] = out
        return out

    # ---- surface integrals of a solution -----------------------------------

    def wall_integrals(self, A):
        """``int_{-T}^0 phi(a,z) dz`` and ``int_{-T}^0 z phi(a,z) dz``."""
        nk = A.size
        return _rmul(self.v.s0[:nk], A), _rmul(self.v.s1[:nk], A)

    def bottom_integral(self, m, C):
        """``int_0^a phi_hom(r,-T) r^(m+1) dr`` of the homogeneous interior part."""
        return _rmul(self.radial(m)[2][:C.size], C)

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


def _default_series(n_series, h, T, n_terms):
    """Base series length (the extrapolation also uses 2x, 4x and 8x)."""
    if n_series is not None:
        return int(n_series)
    d = h - T
    nu_max = 2.0 * max(n_terms - 3, 0) + 1.0 / 6.0
    need = max(2000.0,
               100.0 * h / T,                          # ~100 modes over the wall
               3.0 * nu_max**2 * h / (math.pi * d))    # Bessel-asymptotic tail regime
    return int(min(8000, math.ceil(need)))


def _make_problem(a, T, h, omega, g, n_terms, scheme, n_series):
    if not (a > 0.0 and 0.0 < T < h):
        raise ValueError("need a > 0 and 0 < T < h")
    if scheme not in DEFAULT_N_TERMS:
        raise ValueError("scheme must be 'edge' or 'plain'")
    if n_terms is None:
        n_terms = DEFAULT_N_TERMS[scheme]
    return _Problem(a, T, h, omega, g, n_terms, scheme,
                    _default_series(n_series, h, T, n_terms) if scheme == "edge" else 0)


DEFAULT_N_TERMS = {"edge": 16, "plain": 200}


def _coefficients(prob, I, rho):
    res = {}
    for key in ("11", "33", "55", "15", "51"):
        val = I["I" + key]
        res["A" + key] = -rho * val.real
        res["B" + key] = -rho * prob.omega * val.imag
    res["k0"] = prob.k0
    res["Cg"] = group_velocity(prob.omega, prob.k0, prob.h)
    return res


def _haskind(prob, I, rho):
    omega, g = prob.omega, prob.g
    ka = prob.k0 * prob.a
    N0 = prob.v.Nn[0]
    res = {}
    for name, m, far in (("F1", 1, I["far1"]), ("F3", 0, I["far3"]), ("F5", 1, I["far5"])):
        c_m = 2.0 * math.pi if m == 0 else math.pi
        res[name] = (-1j * omega * rho * c_m * _alpha(m, g, omega) * far * N0
                     * (2j / math.pi) / special.hankel1(m, ka))
    res["k0"] = prob.k0
    return res


def radiation_coefficients(a, T, h, omega, *, rho=1025.0, g=9.81, n_terms=None,
                           scheme="edge", n_series=None) -> dict:
    """Added mass and damping of the truncated cylinder (SI units).

    Returns a dict with A11, B11, A33, B33, A55, B55, A15, A51, B15, B51
    (``ij``: force ``i`` due to motion ``j``; moments about the origin on the
    free surface), plus ``k0`` and ``Cg``.  A15/B15 come from the pitch
    radiation problem and A51/B51 from the surge problem.

    ``n_terms``: number of edge-conditioned gap-velocity functions
    (``scheme="edge"``, default 16) or of exterior eigenfunctions
    (``scheme="plain"``, default 200).  ``n_series`` (edge scheme): base
    number of exterior eigenfunctions in the series; results are
    Richardson-extrapolated from n_series x (1, 2, 4, 8) modes.  Default:
    max(2000, 100 h/T, 3 nu_max^2 h/(pi (h-T))) capped at 8000, where
    nu_max = 2 n_terms - 5.8 is the highest Bessel order of the edge basis.
    """
    prob = _make_problem(a, T, h, omega, g, n_terms, scheme, n_series)
    return _coefficients(prob, prob.extrapolate(lambda: _radiation_raw(prob)), rho)


def excitation(a, T, h, omega, *, rho=1025.0, g=9.81, n_terms=None, method="diffraction",
               scheme="edge", n_series=None) -> dict:
    """Complex exciting loads F1, F3, F5 (N, N, N m per metre of wave
    amplitude) for the unit-amplitude incident wave along +x (``phi_I`` in
    the module docstring, time factor exp(-i omega t)); also ``k0``.

    ``method="diffraction"`` solves the scattering problem directly;
    ``method="haskind"`` uses Haskind's relation with the far-field
    coefficient A0 of the radiation potentials, evaluated exactly on a
    control cylinder r = R (the J_m/H_m Wronskian makes it R-independent)::

        F_i = -i omega rho c_m alpha_m A0_i N_0 (2 i / pi) / H_m(k0 a)

    with c_0 = 2 pi, c_1 = pi, alpha_m = -(i g/omega) eps_m i^m and
    N_0 = int_{-h}^0 Z_0^2 dz.
    """
    if method not in ("diffraction", "haskind"):
        raise ValueError("method must be 'diffraction' or 'haskind'")
    prob = _make_problem(a, T, h, omega, g, n_terms, scheme, n_series)
    if method == "haskind":
        return _haskind(prob, prob.extrapolate(lambda: _radiation_raw(prob)), rho)
    res = prob.extrapolate(lambda: _diffraction_raw(prob, rho))
    res["k0"] = prob.k0
    return res


def hydrodynamics(a, T, h, omega, *, rho=1025.0, g=9.81, n_terms=None, scheme="edge",
                  n_series=None) -> dict:
    """Everything at one frequency from one set-up (cheaper than separate
    calls): ``{"radiation": radiation_coefficients(...),
    "diffraction": excitation(..., method="diffraction"),
    "haskind": excitation(..., method="haskind")}``."""
    prob = _make_problem(a, T, h, omega, g, n_terms, scheme, n_series)
    I = prob.extrapolate(lambda: _radiation_raw(prob))
    dif = prob.extrapolate(lambda: _diffraction_raw(prob, rho))
    dif["k0"] = prob.k0
    return {"radiation": _coefficients(prob, I, rho), "diffraction": dif,
            "haskind": _haskind(prob, I, rho)}


def zero_frequency_heave_force(a, *, rho=1025.0, g=9.81) -> float:
    """Long-wave limit of the heave exciting force: ``rho g pi a^2`` (the
    hydrostatic force of a unit wave over the water-plane area)."""
    return rho * g * math.pi * a * a
