"""The MacCamy & Fuchs field oracle against the multiple-scattering oracle of one column and the
total reflection limit."""

from __future__ import annotations

import numpy as np
import pytest

from tests.oracles import maccamy_fuchs as mf
from tests.oracles.cylinder_array import array_diffraction, elevation


@pytest.mark.parametrize("ka", [0.1, 1.0, 3.0])
def test_field_equals_one_column_of_the_array_oracle(ka):
    theta = np.radians(np.arange(0, 360, 15))
    for r in (1.0, 1.5, 2.0, 5.0):
        mine = mf.elevation(1.0, ka, r, theta)
        theirs = elevation(array_diffraction([(0.0, 0.0)], [1.0], ka, 2.0, 0.0), r * np.cos(theta), r * np.sin(theta))
        assert np.abs(mine - theirs).max() < 1e-9


@pytest.mark.parametrize("ka", [0.1, 1.0, 3.0])
def test_runup_closed_form_equals_the_series_at_the_wall(ka):
    theta = np.linspace(0, 2 * np.pi, 37)
    assert np.abs(mf.runup(1.0, ka, theta) - mf.elevation(1.0, ka, 1.0, theta)).max() < 1e-10


def test_short_waves_reflect_totally_in_front_and_leave_a_shadow():
    # k a >> 1: the weather side stands twice the incident wave; the lee side is sheltered
    ka = 60.0
    assert abs(abs(mf.runup(1.0, ka, np.pi)) - 2.0) < 0.05
    assert abs(mf.runup(1.0, ka, 0.0)) < 0.5


def test_long_waves_double_the_first_order_term_on_the_wall():
    # k a -> 0: eta = 1 + 2 i k a cos(theta) + O((k a)^2 log k a) on the wall (the scattered dipole
    # doubles the incident wave's first-order term, as the wall doubles a uniform flow past it)
    ka = 1e-3
    theta = np.linspace(0, 2 * np.pi, 9)
    assert np.abs(mf.runup(1.0, ka, theta) - (1 + 2j * ka * np.cos(theta))).max() < 1e-5
