"""Tests of the dispersion relation omega^2 = g k tanh(k h)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from wavebody.errors import CaseError
from wavebody.waves.dispersion import wavenumber

G = 9.81


def residual(k, omega, h, g=G):
    """Relative residual of the dispersion relation."""
    return np.abs(g * k * np.tanh(k * h) - omega**2) / omega**2


def test_deep_water_is_exact():
    omega = np.linspace(0.01, 10.0, 101)
    np.testing.assert_array_equal(wavenumber(omega, np.inf, G), omega**2 / G)


def test_zero_and_infinite_frequency():
    for h in (0.5, 10.0, np.inf):
        k = wavenumber(np.array([0.0, 1.0, np.inf]), h, G)
        assert k[0] == 0.0
        assert k[2] == np.inf
        assert 0.0 < k[1] < np.inf


def test_scalar_in_scalar_out():
    k = wavenumber(1.0, 10.0, G)
    assert isinstance(k, float)
    assert residual(k, 1.0, 10.0) < 1e-15


def test_shape_and_broadcasting():
    omega = np.linspace(0.1, 3.0, 12).reshape(3, 4)
    k = wavenumber(omega, 5.0, G)
    assert k.shape == (3, 4)
    depths = np.array([1.0, 10.0, 100.0, np.inf])
    k = wavenumber(1.0, depths, G)
    assert k.shape == (4,)
    assert np.all(np.diff(k) < 0)  # deeper water, longer waves... k decreases towards omega^2/g
    assert k[-1] == 1.0 / G


@pytest.mark.parametrize("kh", np.logspace(-12, 3, 61))
def test_inverse_of_dispersion(kh):
    """k -> omega(k) -> wavenumber(omega) returns k to 1e-14, over every regime of kh."""
    h = 3.0
    k = kh / h
    omega = np.sqrt(G * k * np.tanh(kh))
    assert wavenumber(omega, h, G) == pytest.approx(k, rel=1e-14)


def test_against_brentq():
    h = 7.0
    for omega in np.logspace(-3, 1.5, 40):
        ref = brentq(lambda k, w=omega: G * k * np.tanh(k * h) - w**2, 1e-12, 1e6, xtol=1e-300, rtol=1e-15, maxiter=500)
        assert wavenumber(omega, h, G) == pytest.approx(ref, rel=1e-14)


def test_residual_dense_sweep():
    y = np.logspace(-12, 3, 20001)  # omega^2 h / g
    h = 1.0
    omega = np.sqrt(y * G / h)
    assert residual(wavenumber(omega, h, G), omega, h).max() < 1e-14


def test_continuous_across_branches():
    """No jump at the shallow-series (y = 1e-5) and deep (y = 40) switches: agrees with brentq."""
    h = 2.0
    for y0 in (1e-5, 40.0):
        for y in y0 * np.array([1.0 - 1e-9, 1.0, 1.0 + 1e-9]):
            omega = np.sqrt(y * G / h)
            ref = brentq(lambda x, y=y: x * np.tanh(x) - y, 1e-6, 100.0, xtol=1e-300, rtol=1e-15) / h
            assert wavenumber(omega, h, G) == pytest.approx(ref, rel=1e-14)


def test_limits():
    h = 4.0
    omega = 1e-4
    assert wavenumber(omega, h, G) == pytest.approx(omega / np.sqrt(G * h), rel=1e-8)  # shallow water
    omega = 10.0
    assert wavenumber(omega, h, G) == omega**2 / G  # kh > 40: deep water
    assert wavenumber(1.0, 1e6, G) == 1.0 / G  # very deep finite depth


def test_tiny_and_huge_values_stay_finite():
    k = wavenumber(np.array([1e-150, 1e-20, 1e100]), 10.0, G)
    assert np.all(np.isfinite(k)) and np.all(k > 0)
    assert k[0] == pytest.approx(1e-150 / np.sqrt(G * 10.0), rel=1e-14)


def test_other_gravity():
    assert wavenumber(2.0, np.inf, 1.62) == 4.0 / 1.62


@settings(max_examples=300, deadline=None)
@given(
    omega=st.floats(min_value=1e-6, max_value=1e3),
    h=st.floats(min_value=1e-3, max_value=1e5),
    g=st.floats(min_value=0.1, max_value=100.0),
)
def test_residual_property(omega, h, g):
    k = wavenumber(omega, h, g)
    assert residual(k, omega, h, g) < 1e-14
    # tanh x <= min(1, x): both the deep- and the shallow-water wavenumbers are lower bounds
    assert k >= omega**2 / g * (1 - 1e-15)
    assert k >= omega / np.sqrt(g * h) * (1 - 1e-15)


@pytest.mark.parametrize(
    "omega, h, g, match",
    [
        (-1.0, 10.0, G, "omega = -1.0 rad/s must be >= 0"),
        (np.array([1.0, np.nan]), 10.0, G, "omega = nan"),
        (1.0, -3.0, G, "water_depth = -3.0 m must be positive or inf"),
        (1.0, 0.0, G, "water_depth = 0.0 m"),
        (1.0, np.nan, G, "water_depth = nan"),
        (1.0, 10.0, 0.0, "g = 0.0"),
        (1.0, 10.0, -9.81, "g = -9.81"),
    ],
)
def test_bad_input(omega, h, g, match):
    with pytest.raises(CaseError, match=match.replace("(", r"\(")):
        wavenumber(omega, h, g)
