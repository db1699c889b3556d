"""The wave field around the body (issue: field values, run-up) against exact solutions.

- MacCamy & Fuchs (``tests/oracles/maccamy_fuchs.py``): a bottom-mounted column of radius a in
  depth h = 2 a, 1520 panels, k a = 0.1 ... 3: the free-surface elevation at r / a = 1.5, 2 and 5
  every 15 degrees, and the run-up (r / a = 1, the waterline points interpolated to every 15
  degrees), within 1 % of the largest (measured 0.003 - 0.45 %).
- far field: the radiated wave far away has the amplitude the Kochin function predicts; the
  energy flux of the radiated wave through a control cylinder (the field velocity) equals the
  damping;
- continuity: points just off the hull give the potential of the panel beside them.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

import wavebody as wb
from tests.oracles import maccamy_fuchs as mf
from wavebody.mesh.shapes import sphere, vertical_cylinder
from wavebody.post.field import field_potentials
from wavebody.sweep.driver import frequency_results

G, RHO, H = 9.81, 1025.0, 2.0
KA = np.array([0.1, 0.5, 1.0, 2.0, 3.0])
THETA = np.radians(np.arange(0.0, 360.0, 15.0))
RADII = (1.5, 2.0, 5.0)


@pytest.fixture(scope="module")
def column_field():
    column = vertical_cylinder(1.0, draft=H, panels=1500, bottom=False)
    points = np.concatenate([np.stack([r * np.cos(THETA), r * np.sin(THETA), 0 * THETA], axis=1) for r in RADII])
    omega = np.sqrt(G * KA * np.tanh(KA * H))
    body = wb.FloatingBody(column, name="column", dofs=["Surge"])
    return wb.solve(body, omega=omega, wave_direction=[0.0], water_depth=H, rho=RHO, g=G,
                    field=wb.Field(points=points))


def test_elevation_around_a_column_is_maccamy_fuchs(column_field):
    ds = column_field
    assert ds.sizes["field_point"] == len(RADII) * THETA.size and not ds.field_point_inside.values.any()
    eta = ds.free_surface_elevation.values[:, 0].reshape(KA.size, len(RADII), THETA.size)
    for i, ka in enumerate(KA):
        for j, r in enumerate(RADII):
            exact = mf.elevation(1.0, ka, r, THETA)
            error = np.abs(eta[i, j] - exact).max() / np.abs(exact).max()
            assert error < 0.01, f"k a = {ka}, r / a = {r}: elevation off by {100 * error:.2f} %"


def test_runup_on_a_column_is_maccamy_fuchs(column_field):
    ds = column_field
    angle = np.arctan2(ds.waterline_y.values, ds.waterline_x.values)
    order = np.argsort(angle)
    angle = angle[order]
    assert angle.size >= 48 and set(ds.waterline_body.values) == {"column"}
    for i, ka in enumerate(KA):
        values = ds.runup.values[i, 0, order]
        closed = np.r_[angle, angle[0] + 2 * np.pi]
        spline = CubicSpline(closed, np.r_[values, values[0]], bc_type="periodic")
        exact = mf.runup(1.0, ka, THETA)
        error = np.abs(spline(np.mod(THETA - angle[0], 2 * np.pi) + angle[0]) - exact).max() / np.abs(exact).max()
        assert error < 0.01, f"k a = {ka}: run-up off by {100 * error:.2f} %"


@pytest.fixture(scope="module")
def hemisphere_solution():
    hull = sphere(1.0, center=(0.0, 0.0, 0.0), panels=1200)
    omega = np.sqrt(G * 1.0)  # K a = 1
    [(_, raw, result)] = frequency_results(hull, omega=[omega], dofs=["Surge", "Heave"], g=G, rho=RHO)
    return raw, result


def test_radiated_wave_far_away_has_the_kochin_amplitude(hemisphere_solution):
    raw, result = hemisphere_solution
    k = float(result.k)
    radius = 120.0 / k
    theta = np.asarray(raw.kochin_theta)
    pts = np.stack([radius * np.cos(theta), radius * np.sin(theta), np.full(theta.size, -0.3)], axis=1)
    fp = field_potentials(result, pts)
    predicted = np.sqrt(k / (2 * np.pi)) * np.abs(raw.kochin_radiation[0]) * np.exp(k * -0.3) / np.sqrt(radius)
    got = np.abs(fp.radiation)
    for j, dof in enumerate(raw.dofs):
        error = np.abs(got[j] - predicted[j]).max() / predicted[j].max()
        assert error < 0.01, f"{dof}: the far wave differs from the Kochin function's by {100 * error:.2f} %"


def test_energy_flux_through_a_control_cylinder_equals_the_damping(hemisphere_solution):
    raw, result = hemisphere_solution
    k = float(result.k)
    radius = 3.0
    n_theta = 48
    theta = 2 * np.pi * np.arange(n_theta) / n_theta
    # Gauss-Laguerre in depth for the exp(2 k z) decay of the flux density
    t, w = np.polynomial.laguerre.laggauss(10)
    z = -t / (2 * k)
    wz = w / (2 * k) * np.exp(t)  # the integrand carries its own decay
    tt, zz = np.meshgrid(theta, z)
    pts = np.stack([radius * np.cos(tt.ravel()), radius * np.sin(tt.ravel()), zz.ravel()], axis=1)
    fp = field_potentials(result, pts, gradient=True)
    normal = np.stack([np.cos(tt.ravel()), np.sin(tt.ravel()), np.zeros(tt.size)], axis=1)
    omega = float(result.omega)
    weights = (np.repeat(wz, n_theta) * radius * 2 * np.pi / n_theta)
    for j, dof in enumerate(raw.dofs):
        u_r = np.einsum("mk,mk->m", fp.radiation_gradient[j], normal)
        # mean power radiated by unit velocity amplitude: (1/2) Re int p conj(u_r) dS = B / 2
        flux = np.sum(weights * np.real(1j * omega * RHO * fp.radiation[j] * np.conj(u_r)))
        damping = raw.radiation_damping[0, j, j]
        assert abs(flux - damping) < 0.01 * damping, f"{dof}: flux {flux:.6g} against the damping {damping:.6g}"


def test_points_just_off_the_hull_see_the_panel_beside_them(hemisphere_solution):
    _, result = hemisphere_solution
    panels = result.prepared.panels
    pick = np.arange(0, panels.n, max(1, panels.n // 40))
    pick = pick[panels.centers[pick, 2] < -0.1]  # away from the waterline's free-surface term
    off = panels.centers[pick] + 0.02 * panels.radii[pick, None] * panels.normals[pick]
    fp = field_potentials(result, off)
    scale = np.abs(result.potentials[:, :2]).max(axis=0)
    for j in range(2):
        error = np.abs(fp.radiation[j] - result.potentials[pick, j]).max() / scale[j]
        assert error < 0.01, f"DOF {j}: the field beside the hull differs from the panels by {100 * error:.2f} %"


def test_field_beside_the_hull_at_an_irregular_frequency_solved_with_the_lid():
    # a floating column at its first irregular frequency, solved with the lid (the extended integral
    # equation): the field beside the hull is still the panels' potential
    hull = vertical_cylinder(1.0, draft=1.0, panels=600)
    [(_, raw, result)] = frequency_results(hull, omega=[4.88], dofs=["Heave"], g=G, rho=RHO)
    assert result.lid_used
    panels = result.prepared.panels
    pick = np.flatnonzero((panels.centers[:, 2] < -0.2) & (np.abs(panels.normals[:, 2]) < 0.1))[::7]
    off = panels.centers[pick] + 0.02 * panels.radii[pick, None] * panels.normals[pick]
    fp = field_potentials(result, off)
    phi = np.concatenate([result.potentials[pick, :1].T, result.potentials[pick, 1:2].T])
    got = np.concatenate([fp.radiation, fp.diffraction])
    error = np.abs(got - phi).max() / np.abs(phi).max()
    assert error < 0.01, f"beside the hull the field differs from the panels by {100 * error:.2f} %"
