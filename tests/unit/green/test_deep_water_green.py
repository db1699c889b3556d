"""Properties of the assembled deep-water Green function: symmetry, free surface, Laplace, gradient."""

import numpy as np
import pytest

from wavebody.green.infinite_depth import deep_water_green

rng = np.random.default_rng(7)


def _points(n, zmax=0.0):
    p = rng.uniform(-2, 2, (n, 3))
    p[:, 2] = -rng.uniform(0.0, 2.0, n) + zmax
    return p


@pytest.mark.parametrize("K", [0.1, 1.0, 7.0])
def test_reciprocity(K):
    x, xi = _points(500), _points(500)
    g1, _ = deep_water_green(x, xi, K)
    g2, _ = deep_water_green(xi, x, K)
    np.testing.assert_allclose(g1, g2, rtol=1e-13, atol=1e-14)


@pytest.mark.parametrize("K", [0.1, 1.0, 7.0])
def test_free_surface_condition(K):
    xi = _points(300)
    x = _points(300)
    x[:, 2] = 0.0
    g, grad = deep_water_green(x, xi, K)
    np.testing.assert_allclose(grad[:, 2], K * g, rtol=1e-9, atol=1e-10 * np.abs(g).max())


@pytest.mark.parametrize("K", [0.3, 2.0])
def test_gradient_and_laplace_by_differences(K):
    xi = _points(200)
    x = _points(200) - np.array([0, 0, 0.05])
    keep = np.linalg.norm(x - xi, axis=1) > 0.3
    x, xi = x[keep], xi[keep]
    h = 1e-4
    g0, grad = deep_water_green(x, xi, K)
    lap = -6 * g0
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        gp, _ = deep_water_green(x + e, xi, K)
        gm, _ = deep_water_green(x - e, xi, K)
        np.testing.assert_allclose((gp - gm) / (2 * h), grad[:, k], rtol=1e-6, atol=1e-7)
        lap += gp + gm
    assert np.abs(lap / h**2).max() < 1e-4 * np.abs(grad).max()


def test_outgoing_far_field():
    """Far away on the surface G ~ -(i K / 2) e^{K(z + zeta)} H0^(1)(K R) (outgoing for exp(-i w t))."""
    from scipy.special import hankel1

    K = 1.0
    R = np.array([60.0, 80.0, 120.0])
    x = np.stack([R, 0 * R, -0.1 + 0 * R], axis=1)
    xi = np.array([[0.0, 0.0, -0.2]])
    g, _ = deep_water_green(x, xi, K)
    far = -0.5j * K * np.exp(-0.3 * K) * hankel1(0, K * R)
    np.testing.assert_allclose(g, far, rtol=2e-3, atol=1e-4 * np.abs(far).max())
