"""Deep-water wave term F(X, Y) = P + i pi e^-Y J0(X) and F_X against oracles.

Oracles (independent of the table construction, which uses Newman's form):

* Noblesse (1982) / Liang, Wu & Noblesse (2018):
  L(h, v) = -(4/pi) int_0^{pi/2} Re[e^M E1(M)] dtheta, M = v + i h cos(theta),
  h = X, v = -Y, and 2P = -L - 2 pi e^{-Y} H0(X).  Its h derivative uses
  d/dM[e^M E1(M)] = e^M E1(M) - 1/M, dM/dh = i cos(theta); H0' = 2/pi - H1.
* the wavenumber integral itself (principal value by quad weight='cauchy').
"""
import math
import warnings

import numpy as np
import pytest
import scipy.special as sp
from scipy.integrate import IntegrationWarning, quad

from wavebody.green.infinite_depth import load_deep_water_table, wave_term, wave_term_arrays

EULER = 0.5772156649015329


@pytest.fixture(scope="module")
def table():
    return load_deep_water_table()


def noblesse_P_PX(X, Y):
    """P and P_X from the Noblesse theta integral (scipy quad, complex exp1)."""
    def g(t):
        M = complex(-Y, X * math.cos(t))
        return np.exp(M) * sp.exp1(M)

    def f(t):
        return g(t).real

    def fh(t):
        M = complex(-Y, X * math.cos(t))
        return ((g(t) - 1.0 / M) * 1j * math.cos(t)).real

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IntegrationWarning)
        L = -(4.0 / math.pi) * quad(f, 0.0, 0.5 * math.pi, epsabs=1e-13, epsrel=1e-13, limit=200)[0]
        Lh = -(4.0 / math.pi) * quad(fh, 0.0, 0.5 * math.pi, epsabs=1e-13, epsrel=1e-13, limit=200)[0]
    ey = math.exp(-Y)
    P = -0.5 * L - math.pi * ey * sp.struve(0, X)
    PX = -0.5 * Lh - math.pi * ey * (2.0 / math.pi - sp.struve(1, X))
    return P, PX


def oracle_points(n, seed):
    """Log-uniform R0 in [1e-4, 100], theta uniform, plus surface/axis points."""
    rng = np.random.default_rng(seed)
    R0 = np.exp(rng.uniform(math.log(1e-4), math.log(100.0), n))
    th = rng.uniform(0.0, 0.5 * math.pi, n)
    X = R0 * np.sin(th)
    Y = R0 * np.cos(th)
    k = n // 10
    Y[:k] = 0.0  # both points on the free surface
    X[:k] = R0[:k]
    X[k:2 * k] = R0[k:2 * k] * 10.0 ** rng.uniform(-12, -3, k)  # near the axis
    Y[k:2 * k] = R0[k:2 * k]
    return X, Y


def test_against_noblesse_oracle():
    X, Y = oracle_points(2000, seed=20240601)
    F, FX = wave_term_arrays(X, Y)
    ref = np.array([noblesse_P_PX(x, y) for x, y in zip(X, Y)])
    ey = np.exp(-Y)
    F_ref = ref[:, 0] + 1j * math.pi * ey * sp.j0(X)
    FX_ref = ref[:, 1] - 1j * math.pi * ey * sp.j1(X)
    err_f = np.abs(F - F_ref) / np.maximum(np.abs(F_ref), 1.0)
    err_fx = np.abs(FX - FX_ref) / np.maximum(np.abs(FX_ref), 1.0)
    assert err_f.max() < 1e-9, (err_f.max(), X[err_f.argmax()], Y[err_f.argmax()])
    assert err_fx.max() < 1e-9, (err_fx.max(), X[err_fx.argmax()], Y[err_fx.argmax()])


@pytest.mark.parametrize("X, Y", [(0.5, 0.5), (1.5, 0.7), (3.0, 1.2), (0.0, 0.8), (6.0, 2.0), (1.0, 3.0)])
def test_against_wavenumber_integral(X, Y):
    def f(t):
        return math.exp(-t * Y) * sp.j0(t * X)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IntegrationWarning)
        pv = quad(f, 0.0, 2.0, weight="cauchy", wvar=1.0, epsabs=1e-14, limit=200)[0]
        tail = quad(lambda t: f(t) / (t - 1.0), 2.0, np.inf, epsabs=1e-14, limit=500)[0]
    F, _ = wave_term(X, Y, *load_deep_water_table())
    assert F.real == pytest.approx(pv + tail, abs=1e-10)


def test_free_surface_ode(table):
    """F_Y (central differences of F) = -F - 1/R0."""
    rng = np.random.default_rng(7)
    R0 = np.exp(rng.uniform(math.log(0.2), math.log(60.0), 400))
    th = rng.uniform(0.0, 0.5 * math.pi, 400)
    X = R0 * np.sin(th)
    Y = np.maximum(R0 * np.cos(th), 1e-3)
    h = 1e-4
    Fp, _ = wave_term_arrays(X, Y + h)
    Fm, _ = wave_term_arrays(X, Y - h)
    F, _ = wave_term_arrays(X, Y)
    FY = (Fp - Fm) / (2.0 * h)
    rhs = -F - 1.0 / np.hypot(X, Y)
    assert np.abs(FY - rhs).max() / max(1.0, np.abs(rhs).max()) < 1e-7


def test_x_derivative_by_differences(table):
    rng = np.random.default_rng(8)
    X = rng.uniform(0.3, 50.0, 300)
    Y = rng.uniform(0.0, 20.0, 300)
    h = 1e-4
    Fp, _ = wave_term_arrays(X + h, Y)
    Fm, _ = wave_term_arrays(X - h, Y)
    _, FX = wave_term_arrays(X, Y)
    assert np.abs((Fp - Fm) / (2 * h) - FX).max() < 1e-7


def test_imaginary_part_exact():
    rng = np.random.default_rng(9)
    X = np.concatenate([rng.uniform(0.0, 120.0, 3000), [0.0, 8.0, 32.0]])
    Y = np.concatenate([rng.uniform(0.0, 60.0, 3000), [1.0, 0.0, 0.0]])
    F, FX = wave_term_arrays(X, Y)
    ey = np.exp(-Y)
    assert np.abs(F.imag - math.pi * ey * sp.j0(X)).max() < 1e-14
    assert np.abs(FX.imag + math.pi * ey * sp.j1(X)).max() < 1e-14


def test_axis_exact(table):
    """On the axis F_X = 0 and P = -e^{-Y} Ei(Y)."""
    Y = np.array([1e-6, 0.01, 0.5, 3.0, 20.0, 31.9, 32.5, 80.0])
    F, FX = wave_term_arrays(np.zeros_like(Y), Y)
    assert np.all(FX == 0.0)
    P = -np.exp(-Y) * sp.expi(Y)
    assert np.abs(F.real - P).max() < 1e-11 * max(1.0, np.abs(P).max())


def test_small_R0_limit():
    """P + e^{-Y} J0(X) log(Y + R0) -> log 2 - gamma as R0 -> 0 (error O(R0))."""
    for R0 in (1e-10, 1e-7, 1e-4):
        for th in np.linspace(0.0, 0.5 * math.pi, 7):
            X, Y = R0 * math.sin(th), R0 * math.cos(th)
            F, _ = wave_term(X, Y, *load_deep_water_table())
            Q = F.real + math.exp(-Y) * sp.j0(X) * math.log(Y + R0)
            assert abs(Q - (math.log(2.0) - EULER)) < 2.0 * R0 + 1e-11


def test_continuity_across_r_big(table):
    r_big = table.meta[1]
    th = np.linspace(0.0, 0.5 * math.pi, 181)
    Fs, FXs = [], []
    for r in (r_big * (1 - 1e-13), r_big * (1 + 1e-13)):
        F, FX = wave_term_arrays(r * np.sin(th), r * np.cos(th))
        Fs.append(F)
        FXs.append(FX)
    assert np.abs(Fs[0] - Fs[1]).max() < 1e-10
    assert np.abs(FXs[0] - FXs[1]).max() < 1e-10


def test_continuity_across_patch_boundaries(table):
    rings = table.rings
    lo = (-1.0 - rings[:, 1]) / rings[:, 0]
    hi = (1.0 - rings[:, 1]) / rings[:, 0]
    eps = 1e-12
    # radial edges: inner edge of every ring but the first, at several angles
    tau = np.linspace(0.0, 1.0, 23)
    th = 2.0 * np.arctan(tau)
    for r in lo[1:]:
        a = wave_term_arrays(r * (1 - eps) * np.sin(th), r * (1 - eps) * np.cos(th))
        b = wave_term_arrays(r * (1 + eps) * np.sin(th), r * (1 + eps) * np.cos(th))
        assert (np.abs(a[0] - b[0]) / np.maximum(1.0, np.abs(a[0]))).max() < 1e-10
        assert (np.abs(a[1] - b[1]) / np.maximum(1.0, np.abs(a[1]))).max() < 1e-10
    # angular edges tau = j / n_tau inside every ring
    for k in range(rings.shape[0]):
        n_tau = int(rings[k, 4])
        r = np.linspace(lo[k], hi[k], 7)[1:-1]
        for j in range(1, n_tau):
            for dt in (-eps, eps):
                thj = 2.0 * math.atan(j / n_tau + dt)
                out = wave_term_arrays(r * math.sin(thj), r * math.cos(thj))
                if dt < 0:
                    a = out
                else:
                    b = out
            assert (np.abs(a[0] - b[0]) / np.maximum(1.0, np.abs(a[0]))).max() < 1e-10
            assert (np.abs(a[1] - b[1]) / np.maximum(1.0, np.abs(a[1]))).max() < 1e-10


def test_scalar_kernel_matches_arrays(table):
    X = np.array([0.0, 0.3, 5.0, 40.0, 0.5])
    Y = np.array([2.0, 0.0, 1.0, 3.0, 70.0])
    F, FX = wave_term_arrays(X, Y)
    for k in range(X.size):
        f, fx = wave_term(X[k], Y[k], *table)
        assert f == F[k] and fx == FX[k]


def test_the_batched_kernel_equals_the_scalar_one(table):
    # table patches (incl. X = 0 and Y = 0), the far field (R0 >= 32) and its near-axis branch,
    # mixed in one batch and only the first m entries used
    from wavebody.green.infinite_depth import wave_terms

    rng = np.random.default_rng(3)
    X = np.concatenate([[0.0, 0.3, 5.0, 40.0, 0.5, 31.9, 0.7], rng.uniform(0, 40, 30)])
    Y = np.concatenate([[2.0, 0.0, 1.0, 3.0, 70.0, 1.0, 33.0], rng.uniform(0, 40, 30)])
    m = X.size - 3
    F = np.zeros(X.size, dtype=complex)
    FX = np.zeros(X.size, dtype=complex)
    wave_terms(X, Y, m, F, FX, np.empty((5, X.size)), np.empty(X.size, dtype=np.int64), *table)
    for k in range(m):
        f, fx = wave_term(X[k], Y[k], *table)
        assert f == F[k] and fx == FX[k], k
    assert np.all(F[m:] == 0) and np.all(FX[m:] == 0)


def test_rejects_invalid_input():
    with pytest.raises(ValueError):
        wave_term_arrays([0.0], [0.0])
    with pytest.raises(ValueError):
        wave_term_arrays([-1.0], [1.0])


def test_a_table_outside_the_summed_triangle_is_refused():
    # the patch sum skips the entries i + j >= 11 (zero in a total-degree-10 table)
    from wavebody.green.infinite_depth import _padded_rows

    good = np.zeros((3, 2, 11, 11))
    good[:, :, 0, 10] = 1.0
    good[:, :, 10, 0] = 1.0
    assert _padded_rows(good).shape == (3, 2, 11, 12)
    bad = good.copy()
    bad[1, 0, 5, 6] = 1e-3
    with pytest.raises(ValueError, match="total degree 10"):
        _padded_rows(bad)
    with pytest.raises(ValueError, match="shape"):
        _padded_rows(np.zeros((3, 2, 12, 12)))
