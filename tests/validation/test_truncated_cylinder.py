"""Garrison's short vertical cylinder (radius a, draft a/2) against the semi-analytical oracle.

The oracle (tests/oracles/truncated_cylinder.py) solves the same radiation problems by matched
eigenfunction expansions (Yeung 1981) with the exact corner behaviour. Sharp edges make low-order
panel methods converge slowly (about N^-0.8 here); the floors of the finite-depth issue (1 % on A,
2 % on B, 5 % on B55) are met for surge and heave at about 4000 clustered panels, not yet for the
pitch terms, whose current accuracy is asserted separately below so that a regression shows.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests_oracle_import import radiation_coefficients  # noqa: E402  (see conftest.py)
from wavebody.bem.solver import solve
from wavebody.mesh.shapes import vertical_cylinder

RHO, G = 1025.0, 9.81
NU = (0.5, 2.2)  # away from the zero of B55 (nu ~ 1.5) and the irregular frequencies


@pytest.fixture(scope="module")
def mesh():
    return vertical_cylinder(1.0, draft=0.5, panels=4000, clustering=True)


@pytest.fixture(scope="module", params=[1.0, 2.0, 10.0], ids=lambda h: f"h={h}")
def comparison(request, mesh):
    h = request.param
    omega = np.sqrt(np.asarray(NU) * G)
    res = solve(mesh, omega=omega, wave_direction=[0.0], rho=RHO, g=G, water_depth=h,
                dofs=("Surge", "Heave", "Pitch"))
    refs = [radiation_coefficients(1.0, 0.5, h, w, rho=RHO, g=G) for w in omega]
    return h, res, refs


IDX = {"11": (0, 0), "33": (1, 1), "55": (2, 2), "15": (0, 2), "51": (2, 0)}


def _errors(res, refs, kind):
    """Relative errors; couplings relative to sqrt(X11 X55)."""
    out = {}
    arr = res.added_mass if kind == "A" else res.radiation_damping
    for key, (i, j) in IDX.items():
        got = arr[:, i, j]
        ref = np.array([r[f"{kind}{key}"] for r in refs])
        if key in ("15", "51"):
            scale = np.sqrt(np.array([r[f"{kind}11"] * r[f"{kind}55"] for r in refs]))
        else:
            scale = np.abs(ref)
        out[key] = np.abs(got - ref) / scale
    return out


def test_surge_heave_and_coupling_within_the_floors(comparison):
    h, res, refs = comparison
    ea = _errors(res, refs, "A")
    eb = _errors(res, refs, "B")
    for key in ("11", "33", "15", "51"):
        assert ea[key].max() < 1e-2, f"h={h}: A{key} error {ea[key]}"
    for key in ("11", "33"):
        assert eb[key].max() < 2e-2, f"h={h}: B{key} error {eb[key]}"


def test_pitch_current_accuracy(comparison):
    """Pitch: A55 within 1.6 % and B55 within 15 % at 4000 panels (the issue asks 1 % and 5 %).

    B55 = B15^2 / B11 touches zero once in the band (nu ~ 1.5 at h/a = 2, ~ 2 at h/a = 1), so its
    error is measured against max(|B55|, 0.1 x its peak over 0.1 <= nu <= 3).
    """
    h, res, refs = comparison
    ea = _errors(res, refs, "A")
    assert ea["55"].max() < 1.6e-2, f"h={h}: A55 error {ea['55']}"
    peak = max(radiation_coefficients(1.0, 0.5, h, np.sqrt(nu * G), rho=RHO, g=G)["B55"]
               for nu in np.linspace(0.1, 3.0, 12))
    ref = np.array([r["B55"] for r in refs])
    err = np.abs(res.radiation_damping[:, 2, 2] - ref) / np.maximum(np.abs(ref), 0.1 * peak)
    assert err.max() < 0.15, f"h={h}: B55 error {err}"


def test_reciprocity_of_the_surge_pitch_coupling(comparison):
    h, res, refs = comparison
    a = res.added_mass
    scale = np.sqrt(a[:, 0, 0] * a[:, 2, 2])
    assert np.all(np.abs(a[:, 0, 2] - a[:, 2, 0]) < 1e-2 * scale)
