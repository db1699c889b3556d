"""Estimated irregular frequencies against the exact interior eigenvalues of a truncated cylinder."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import jn_zeros

from wavebody.bem.irregular import irregular_wavenumbers
from wavebody.mesh.lid import lowest_irregular_wavenumber
from wavebody.mesh.shapes import sphere, vertical_cylinder


def _exact_cylinder(a: float, draft: float, k_max: float) -> np.ndarray:
    """nu = j_mn coth(j_mn T / a) / a, each m >= 1 twice (cos and sin modes)."""
    out = []
    for m in range(0, 6):
        for j in jn_zeros(m, 4):
            k = j / np.tanh(j * draft / a) / a
            if k <= k_max:
                out += [k] * (1 if m == 0 else 2)
    return np.sort(out)


@pytest.mark.parametrize("draft", [0.5, 1.0])
def test_cylinder_eigenvalues_within_four_percent(draft):
    """The estimates converge from above (the discrete Dirichlet region is slightly smaller), at
    1-1.5 % for the first mode and 2-3.5 % for the m = 2 modes on 800 panels: inside the 5 % band
    that is flagged and the 8 % band where the lid is used."""
    hull = vertical_cylinder(1.0, draft=draft, panels=800, clustering=True)
    exact = _exact_cylinder(1.0, draft, 5.4)
    got = irregular_wavenumbers(hull, k_max=5.4 * 1.03)[: exact.size]
    assert got.size == exact.size
    np.testing.assert_allclose(got, exact, rtol=0.04)
    assert np.all(got >= exact * (1 - 2e-3))
    assert abs(got[0] / exact[0] - 1) < 0.02
    assert got[0] >= lowest_irregular_wavenumber(hull)  # above the Faber-Krahn bound


def test_column_on_the_sea_bed_uses_the_bed_image():
    """A bottomless column standing on the bed: interior region closed by the bed (dphi/dz = 0),
    eigenvalues j_0n tanh(j_0n h / a) / a for the axisymmetric modes."""
    h = 0.6
    hull = vertical_cylinder(1.0, draft=h, panels=800, bottom=False)
    got = irregular_wavenumbers(hull, water_depth=h, k_max=3.0)
    j = jn_zeros(0, 1)[0]
    assert got[0] == pytest.approx(j * np.tanh(j * h), rel=0.01)
    j1 = jn_zeros(1, 1)[0]
    np.testing.assert_allclose(got[1:3], j1 * np.tanh(j1 * h), rtol=0.01)


def test_submerged_body_has_none():
    hull = sphere(0.5, center=(0.0, 0.0, -1.0), panels=200)
    assert irregular_wavenumbers(hull).size == 0


@pytest.mark.parametrize("diagnostics", [True, False])
def test_haskind_calls_for_the_lid_only_near_an_estimate(monkeypatch, diagnostics):
    """A box 4 x 1.5 x 0.75 m (first irregular K = 2.40 1/m: kappa coth(kappa T), kappa = pi
    sqrt(1/16 + 1/2.25)): with Haskind's check failing at every frequency, the lid is used at
    K = 2.2 (8 % below, inside the 15 % safety band) and not at 1.8 (25 % below: a residual there
    is the mesh's), with or without the diagnostics (the estimate is made whenever the lid may be
    needed)."""
    from wavebody.bem import solver
    from wavebody.mesh.shapes import box

    monkeypatch.setattr(solver, "_haskind_flag", lambda *args, **kwargs: True)
    hull = box(size=(4.0, 1.5, 1.0), center=(0.0, 0.0, -0.25), panels=300)
    res = solver.solve(hull, omega=np.sqrt(np.array([1.8, 2.2]) * 9.81), check=False, diagnostics=diagnostics)
    assert res.settings["lid_from_wavenumber"] < 1.8
    first = res.irregular_wavenumbers[0]
    assert 2.3 < first < 2.6 and abs(2.2 / first - 1) < 0.15 < abs(1.8 / first - 1)
    assert res.lid_used.tolist() == [False, True]
