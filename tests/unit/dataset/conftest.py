"""Fixtures of the dataset tests: synthetic solver results."""

from __future__ import annotations

import numpy as np
import pytest

from wavebody.bem.results import RawResults


def make_raw(omega=(0.0, 0.5, 1.0, np.inf), directions=(0.0, np.pi / 2), dofs=("Surge", "Heave", "Pitch"),
             water_depth=np.inf, settings=None, seed=0) -> RawResults:
    rng = np.random.default_rng(seed)
    omega = np.asarray(omega, dtype=float)
    n_o, n_b, n_d = omega.size, len(directions), len(dofs)

    def load():
        out = rng.normal(size=(n_o, n_b, n_d)) + 1j * rng.normal(size=(n_o, n_b, n_d))
        out[~np.isfinite(omega) | (omega == 0.0)] = np.nan
        return out

    damping = rng.normal(size=(n_o, n_d, n_d))
    damping[~np.isfinite(omega) | (omega == 0.0)] = 0.0
    return RawResults(
        omega=omega, wave_direction=np.asarray(directions, dtype=float), dofs=tuple(dofs),
        added_mass=rng.normal(size=(n_o, n_d, n_d)), radiation_damping=damping,
        froude_krylov_force=load(), diffraction_force=load(), haskind_excitation_force=load(),
        rho=1025.0, g=9.81, water_depth=water_depth, rotation_center=np.array([0.0, 0.0, -0.2]), nb_panels=123,
        settings={"formulation": "direct"} if settings is None else settings,
    )


@pytest.fixture
def raw_factory():
    """The factory :func:`make_raw` of synthetic :class:`RawResults` (NaN loads at omega = 0, inf)."""
    return make_raw
