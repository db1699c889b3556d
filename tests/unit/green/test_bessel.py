"""Own numba Bessel functions against scipy.special."""
import numpy as np
import pytest
import scipy.special as sp

from wavebody.green import bessel

X = np.unique(np.concatenate([
    np.geomspace(1e-6, 200.0, 5000),
    np.linspace(1e-6, 200.0, 5000),
    [7.999999999, 8.0, 8.000000001, 1.0, 2.0, 20.0],
]))


def _values(f):
    return np.array([f(float(x)) for x in X])


@pytest.mark.parametrize("name, ref", [("j0", sp.j0), ("j1", sp.j1), ("y0", sp.y0), ("y1", sp.y1)])
def test_against_scipy(name, ref):
    got = _values(getattr(bessel, name))
    want = ref(X)
    # absolute 1e-13, relative for the large |Y0|, |Y1| near the origin
    err = np.abs(got - want) / np.maximum(1.0, np.abs(want))
    assert err.max() < 1e-13, (name, err.max(), X[err.argmax()])


def test_large_x_modulus_relative():
    x = X[X > 8.0]
    for fj, fy, rj, ry in [(bessel.j0, bessel.y0, sp.j0, sp.y0), (bessel.j1, bessel.y1, sp.j1, sp.y1)]:
        gj = np.array([fj(v) for v in x])
        gy = np.array([fy(v) for v in x])
        mod = np.hypot(rj(x), ry(x))
        assert (np.hypot(gj - rj(x), gy - ry(x)) / mod).max() < 1e-13


def test_pairs_match_single_functions():
    for x in X[::97]:
        j0, j1 = bessel.j0j1(x)
        y0, y1 = bessel.y0y1(x)
        a, b, c, d = bessel.jy01(x)
        assert j0 == pytest.approx(bessel.j0(x), abs=1e-15)
        assert j1 == pytest.approx(bessel.j1(x), abs=1e-15)
        assert y0 == pytest.approx(bessel.y0(x), rel=1e-14, abs=1e-15)
        assert y1 == pytest.approx(bessel.y1(x), rel=1e-14, abs=1e-15)
        assert (a, b) == pytest.approx((j0, j1), abs=1e-15)
        assert (c, d) == pytest.approx((y0, y1), rel=1e-14, abs=1e-15)


def test_origin():
    assert bessel.j0(0.0) == pytest.approx(1.0, abs=2e-15)
    assert bessel.j1(0.0) == 0.0


def test_j0j1_arrays_against_scipy():
    from wavebody.green.bessel import j0j1_arrays

    x = np.concatenate([[0.0, 1e-9, 1e-3], np.random.default_rng(5).uniform(0.0, 80.0, 5000)]).reshape(-1, 1)
    a, b = j0j1_arrays(x)
    assert a.shape == x.shape and b.shape == x.shape
    assert np.abs(a - sp.j0(x)).max() < 1e-14
    assert np.abs(b - sp.j1(x)).max() < 1e-14


def test_batch_equals_the_pair_function_bit_for_bit():
    # both branches (x <= 8 by the vectorised series, x > 8 again by j0j1), the boundary, the
    # origin; only the first m entries are written
    rng = np.random.default_rng(7)
    x = np.concatenate([[0.0, 8.0, np.nextafter(8.0, 9.0), 1e-300, 200.0], rng.uniform(0, 12, 60)])
    m = x.size - 4
    out0 = np.full(x.size, -7.0)
    out1 = np.full(x.size, -7.0)
    bessel.j0j1_batch(x, m, out0, out1)
    for k in range(m):
        assert (out0[k], out1[k]) == bessel.j0j1(x[k]), k
    assert np.all(out0[m:] == -7.0) and np.all(out1[m:] == -7.0)
    np.testing.assert_allclose(out0[:m], sp.j0(x[:m]), rtol=0, atol=3e-15)
    np.testing.assert_allclose(out1[:m], sp.j1(x[:m]), rtol=0, atol=3e-15)
