"""The stacked solve of many small systems against one LU per system, and its refusals."""

from __future__ import annotations

import numpy as np
import pytest

from wavebody.bem.linear import factor_and_solve, solve_stacked
from wavebody.errors import SolverError


def _stack(c=7, n=23, m=5, seed=0):
    rng = np.random.default_rng(seed)
    a = 0.1 * (rng.standard_normal((c, n, n)) + 1j * rng.standard_normal((c, n, n)))
    b = rng.standard_normal((c, n, m)) + 1j * rng.standard_normal((c, n, m))
    return a, b


def test_equals_one_lu_per_system():
    a, b = _stack()
    x = solve_stacked(a, b, shift=0.5)
    for c in range(a.shape[0]):
        ref = factor_and_solve(a[c] + 0.5 * np.eye(a.shape[1]), b[c])
        assert np.abs(x[c] - ref).max() <= 1e-13 * np.abs(ref).max()
    assert np.abs(a[0]).max() < 1.0  # the matrices are kept (the shift is not added in place)


def test_real_systems_give_a_real_solution():
    a, b = _stack()
    x = solve_stacked(a.real, b.real, shift=0.5)
    assert x.dtype == np.float64
    assert np.abs(np.matmul(a.real + 0.5 * np.eye(a.shape[1]), x) - b.real).max() < 1e-12


def test_a_singular_system_is_named():
    a, b = _stack()
    a[3] = 0.0
    a[3, :, 0] = 1.0  # rank one
    with pytest.raises(SolverError, match=r"omega = 2 rad/s: the boundary-element system is singular \(block 3 of 7"):
        solve_stacked(a, b, label="omega = 2 rad/s")


def test_non_finite_entries_are_refused():
    a, b = _stack()
    b[2, 4, 1] = np.nan
    with pytest.raises(SolverError, match=r"right-hand side has non-finite entries.*\(2, 4, 1\)"):
        solve_stacked(a, b, shift=0.5, label="x")


def test_too_large_or_misshapen_stacks_are_refused():
    a, b = _stack(c=2, n=200, m=1)
    with pytest.raises(SolverError, match="at most"):
        solve_stacked(a, b)
    a, b = _stack()
    with pytest.raises(SolverError, match="right-hand sides have shape"):
        solve_stacked(a, b[:, :-1])
