"""SplitMatrix (real part + low-rank imaginary part) against its dense complex array."""

import numpy as np
import pytest

from wavebody.bem.split_matrix import SplitMatrix


@pytest.fixture
def parts():
    rng = np.random.default_rng(5)
    return rng.standard_normal((9, 7)), rng.standard_normal((9, 3)), rng.standard_normal((7, 3))


def test_dense_and_products(parts):
    real, rows, cols = parts
    a = SplitMatrix(real, rows, cols)
    dense = real + 1j * rows @ cols.T
    assert np.array_equal(a.dense(), dense)
    rng = np.random.default_rng(6)
    v = rng.standard_normal((7, 4)) + 1j * rng.standard_normal((7, 4))
    assert np.allclose(a @ v, dense @ v, rtol=1e-14, atol=1e-13)
    assert np.allclose(a @ v[:, 0], dense @ v[:, 0], rtol=1e-14, atol=1e-13)
    rows_v = v.T.copy()
    out = a.rows_times_transpose(rows_v)
    assert out.flags.c_contiguous and out.shape == (4, 9)
    assert np.allclose(out, rows_v @ dense.T, rtol=1e-14, atol=1e-13)
    sq = SplitMatrix(real[:7], rows[:7], cols)
    assert np.array_equal(sq.dense(shift=0.5), real[:7] + 1j * rows[:7] @ cols.T + 0.5 * np.eye(7))


def test_shapes_that_do_not_fit_are_refused(parts):
    real, rows, cols = parts
    with pytest.raises(ValueError, match="do not fit"):
        SplitMatrix(real, rows[:5], cols)
    with pytest.raises(ValueError, match="do not fit"):
        SplitMatrix(real, rows, cols[:, :2])


def test_gmres_and_the_lu_accept_it(parts):
    """The solver's linear solve on a SplitMatrix equals the solve of the dense matrix."""
    from wavebody.bem.linear import solve_system

    rng = np.random.default_rng(8)
    n = 60
    real = 0.05 * rng.standard_normal((n, n))
    rows, cols = 0.05 * rng.standard_normal((n, 4)), 0.05 * rng.standard_normal((n, 4))
    a = SplitMatrix(real, rows, cols)
    b = rng.standard_normal((n, 3)) + 1j * rng.standard_normal((n, 3))
    exact = np.linalg.solve(a.dense(shift=0.5), b)
    for method in ("gmres", "lu"):
        x = solve_system(a, b, method=method, shift=0.5, rtol=1e-12)
        assert np.abs(x - exact).max() <= 1e-10 * np.abs(exact).max(), method
