"""Fixtures of the sweep tests: a small hull, synthetic results and a field-by-field comparison."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from wavebody.bem.results import RawResults


def synthetic(omega=(0.5, 1.0, 1.5), *, theta=8, seed=0, dofs=("Surge", "Heave")) -> RawResults:
    """Synthetic RawResults with every optional array, NaN where the solver puts NaN."""
    rng = np.random.default_rng(seed)
    omega = np.asarray(omega, dtype=float)
    n_o, n_b, n_d, n_t = omega.size, 2, len(dofs), theta

    def cplx(*shape):
        return rng.normal(size=shape) + 1j * rng.normal(size=shape)

    return RawResults(
        omega=omega, wave_direction=np.array([0.0, np.pi / 3]), dofs=tuple(dofs),
        added_mass=rng.normal(size=(n_o, n_d, n_d)), radiation_damping=rng.normal(size=(n_o, n_d, n_d)),
        froude_krylov_force=cplx(n_o, n_b, n_d), diffraction_force=cplx(n_o, n_b, n_d),
        haskind_excitation_force=cplx(n_o, n_b, n_d) * np.nan, rho=1025.0, g=9.81, water_depth=np.inf,
        rotation_center=np.array([0.0, 0.0, -0.1]), nb_panels=42,
        settings={"formulation": "direct", "lid_panels": 7, "lid_used": [i % 2 for i in range(n_o)]},
        body_size=2.0, panel_size=0.3, kochin_theta=np.linspace(0, 2 * np.pi, n_t, endpoint=False),
        kochin_radiation=cplx(n_o, n_d, n_t), kochin_diffraction=cplx(n_o, n_b, n_t),
        far_field_damping=rng.normal(size=(n_o, n_d, n_d)), newman_damping=rng.normal(size=(n_o, n_d)),
        irregular_wavenumbers=np.array([2.5, 4.0]), lid_used=np.arange(n_o) % 2 == 1,
    )


def differences(a: RawResults, b: RawResults, *, rtol: float = 0.0) -> list[str]:
    """Fields of two RawResults that differ (bit for bit when ``rtol`` is 0; NaN equals NaN)."""
    out = []
    for f in dataclasses.fields(RawResults):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            if x is None or y is None:
                out.append(f.name)
                continue
            x, y = np.asarray(x), np.asarray(y)
            if x.shape != y.shape:
                out.append(f.name)
            elif rtol == 0.0:
                if not np.array_equal(x, y, equal_nan=x.dtype.kind in "fc"):
                    out.append(f.name)
            else:
                finite = np.abs(x[np.isfinite(x)]) if x.dtype.kind in "fc" else np.zeros(0)
                scale = float(finite.max()) if finite.size else 1.0
                if x.dtype.kind == "b" or x.dtype.kind in "iu":
                    if not np.array_equal(x, y):
                        out.append(f.name)
                elif not np.allclose(x, y, rtol=rtol, atol=rtol * scale, equal_nan=True):
                    out.append(f.name)
        elif f.name == "settings":
            if dict(x) != dict(y):
                out.append(f.name)
        elif isinstance(x, float) and np.isnan(x) and isinstance(y, float) and np.isnan(y):
            continue
        elif x != y:
            out.append(f.name)
    return out


@pytest.fixture
def synthetic_results():
    """The factory :func:`synthetic` of RawResults with all optional arrays."""
    return synthetic


@pytest.fixture
def result_differences():
    """:func:`differences`: the fields in which two RawResults differ."""
    return differences


@pytest.fixture(scope="session")
def small_hull():
    """A truncated vertical cylinder (radius 1 m, draft 0.5 m) of about 120 panels: it has
    irregular frequencies in the range of the sweeps below, so the lid is used."""
    from wavebody.mesh.shapes import vertical_cylinder

    return vertical_cylinder(1.0, draft=0.5, panels=120)
