"""Panel averages of the incident wave against the point-wise potential and gradient."""

from __future__ import annotations

import numpy as np
import pytest

from wavebody.bem.panels import PanelArrays
from wavebody.mesh.shapes import box
from wavebody.waves.dispersion import wavenumber
from wavebody.waves.incident import incident_gradient, incident_potential, panel_incident_fields


@pytest.mark.parametrize("depth", [np.inf, 3.0, 200.0])
def test_panel_averages_equal_the_quadrature_of_the_point_values(depth):
    p = PanelArrays.from_mesh(box(size=(3.0, 1.6, 1.2), center=(0.4, 0.1, -0.6), panels=200))
    omega = 2.2
    k = float(wavenumber(omega, depth, 9.81))
    heads = np.array([0.0, 0.7, np.pi, 4.0])
    phi_mean, dphi_dn = panel_incident_fields(p.qpoints, p.qweights, p.normals, p.areas, omega, k, heads, g=9.81,
                                              water_depth=depth)
    for ib, beta in enumerate(heads):
        phi = incident_potential(p.qpoints, omega, k, beta, g=9.81, water_depth=depth)
        grad = incident_gradient(p.qpoints, omega, k, beta, g=9.81, water_depth=depth)
        ref_phi = (phi * p.qweights).sum(axis=1) / p.areas
        ref_dn = (np.einsum("nqk,nk->nq", grad, p.normals) * p.qweights).sum(axis=1) / p.areas
        assert np.abs(phi_mean[ib] - ref_phi).max() <= 1e-13 * np.abs(ref_phi).max()
        assert np.abs(dphi_dn[ib] - ref_dn).max() <= 1e-13 * np.abs(ref_dn).max()
