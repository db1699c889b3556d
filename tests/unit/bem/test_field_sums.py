"""The field sums (wavebody.bem.field_sums, field_blocks, field_kernels) against the influence
matrices the solver assembles (an independent path: the hull's Block with the points as collocation points), every
route of the compressed evaluation (near blocks, cross-approximated far blocks, the skeleton of
the whole hull), the block partition and the solid angles."""

from __future__ import annotations

import numpy as np
import pytest

import wavebody.bem.field_blocks as fb
import wavebody.bem.field_kernels as fk
import wavebody.bem.field_sums as fs
from wavebody.bem.assembly import Block
from wavebody.bem.panels import PanelArrays
from wavebody.bem.wave_matrices import placeholder_finite_depth_table
from wavebody.green.infinite_depth import load_deep_water_table
from wavebody.mesh.shapes import sphere, vertical_cylinder


def _tables(omega, depth, g=9.81):
    t = load_deep_water_table()
    tab = (t.meta, t.lut, t.rings, t.coef)
    if np.isfinite(depth):
        from wavebody.green.finite_depth import prepare_finite_depth
        from wavebody.waves.dispersion import wavenumber

        k = max(float(wavenumber(omega, depth, g)), omega ** 2 / g)
        return k, tab, tuple(prepare_finite_depth(omega, depth, g))
    return omega ** 2 / g, tab, placeholder_finite_depth_table()


def _reference(points, panels, src, dip, k, depth, tab, ftab):
    field = PanelArrays(np.ascontiguousarray(points), np.zeros_like(points), np.ones(len(points)),
                        np.ones(len(points)), np.zeros((len(points), 4, 3)), np.zeros((len(points), 4, 3)),
                        np.zeros((len(points), 4)))
    s, d = Block(field, panels, True, depth).matrices(k, tab, ftab)
    return s @ src - d @ dip


def _cloud(rng, n):
    """Points on the surface z = 0 and below it, near the hull and far from it (outside it)."""
    r = np.concatenate([rng.uniform(1.05, 1.6, n // 3), rng.uniform(1.6, 9.0, n - n // 3)])
    t = rng.uniform(0, 2 * np.pi, n)
    z = np.where(rng.uniform(size=n) < 0.5, 0.0, -rng.uniform(0.0, 1.5, n))
    return np.stack([r * np.cos(t), r * np.sin(t), z], axis=1)


@pytest.mark.parametrize("depth", [np.inf, 3.0])
def test_sums_equal_the_solver_influence_matrices(depth):
    rng = np.random.default_rng(1)
    hull = vertical_cylinder(1.0, draft=1.0, panels=500) if np.isfinite(depth) else sphere(1.0, panels=500)
    panels = PanelArrays.from_mesh(hull)
    points = _cloud(rng, 1500)  # enough far points for the skeleton route
    src = rng.normal(size=(panels.n, 3)) + 1j * rng.normal(size=(panels.n, 3))
    dip = rng.normal(size=(panels.n, 3)) + 1j * rng.normal(size=(panels.n, 3))
    k, tab, ftab = _tables(1.8, depth)
    got, _ = fs.layer_potentials(points, panels, src, dip, k, depth, tab, ftab)
    want = _reference(points, panels, src, dip, k, depth, tab, ftab)
    # the imaginary part's rule differs from the matrices' only within a few panels of the
    # free-surface image (their finer rule there); elsewhere the two agree to the compression
    assert np.abs(got - want).max() < 2e-5 * np.abs(want).max()
    remote = fb.remote_points(points, panels)
    assert remote.sum() >= fs.SKELETON_MIN_POINTS and (~remote).sum() > 100  # both routes taken


def test_direct_route_alone_equals_the_compressed(monkeypatch):
    rng = np.random.default_rng(2)
    panels = PanelArrays.from_mesh(sphere(1.0, panels=300))
    points = _cloud(rng, 900)
    src = rng.normal(size=(panels.n, 2)) + 0j
    k, tab, ftab = _tables(2.5, np.inf)
    compressed, _ = fs.layer_potentials(points, panels, src, None, k, np.inf, tab, ftab)
    monkeypatch.setattr(fs, "SKELETON_MIN_POINTS", 10 ** 9)
    monkeypatch.setattr(fb, "ADMISSIBLE", 1e9)  # every block near: entry by entry
    direct, _ = fs.layer_potentials(points, panels, src, None, k, np.inf, tab, ftab)
    assert np.abs(compressed - direct).max() < 1e-5 * np.abs(direct).max()


def test_blocks_cover_every_pair_once():
    rng = np.random.default_rng(3)
    panels = PanelArrays.from_mesh(sphere(1.0, panels=400))
    points = _cloud(rng, 3000)
    count = np.zeros((len(points), panels.n), dtype=int)
    near, far = fb.cluster_pairs(points, panels)
    for blocks in (near, far):
        for c, d in blocks.pairs:
            rows = blocks.points[blocks.point_start[c]:blocks.point_end[c]]
            cols = blocks.panels[blocks.panel_start[d]:blocks.panel_end[d]]
            count[np.ix_(rows, cols)] += 1
    assert np.all(count == 1) and len(far.pairs) > 0 and len(near.pairs) > 0


def test_solid_angle_tells_inside_from_outside():
    panels = PanelArrays.from_mesh(vertical_cylinder(1.0, draft=2.0, panels=400))
    points = np.array([[0.0, 0.0, -1.0], [0.3, 0.2, 0.0], [1.5, 0.0, -1.0], [0.0, 3.0, 0.0], [0.0, 0.0, -2.5]])
    angle = fs.solid_angles(points, panels)
    np.testing.assert_allclose(np.abs(angle), [4 * np.pi, 4 * np.pi, 0, 0, 0], atol=1e-4)  # the far panels by Gauss


def test_quadrupole_expansion_equals_the_panel_integrals_far_away():
    from numba import njit

    from wavebody.green.rankine import panel_integrals_py

    hull = sphere(1.0, panels=200)
    panels = PanelArrays.from_mesh(hull)
    moments = fk.panel_moments(panels)
    quad = njit(lambda p, j, c, n, a, m: fk.quadrupole(p[0], p[1], p[2], j, c, n, a, m))
    rng = np.random.default_rng(4)
    worst = 0.0
    for j in rng.choice(panels.n, 20, replace=False):
        direction = rng.normal(size=3)
        direction[2] = -abs(direction[2])
        for ratio in (fk.QUADRUPOLE_RADII, 30.0, 100.0):
            point = panels.centers[j] + ratio * panels.radii[j] * direction / np.linalg.norm(direction)
            exact = panel_integrals_py(point, panels.corners[j], panels.normals[j], panels.centers[j],
                                       1e9, panels.qpoints[j], panels.qweights[j])  # the exact formulas
            s, d = quad(point, j, panels.centers, panels.normals, panels.areas, moments)
            worst = max(worst, abs(s - exact[0]) / abs(exact[0]),
                        abs(d - exact[4]) / (panels.areas[j] / (ratio * panels.radii[j]) ** 2))
    assert worst < 2e-5


def test_finite_depth_table_equals_the_kernel():
    """The free-surface table of the finite-depth wave term against the kernel itself at random
    pairs beyond its lower limit (the kernel evaluated independently, pair by pair)."""
    from numba import njit

    from wavebody.bem.wave_quadrature import _kernel_real

    depth = 3.0
    k, tab, ftab = _tables(1.7, depth)
    table, step = fk.finite_depth_table(k, depth, 30.0, tab, ftab)
    interpolate = njit(lambda t, x, y: fk._from_table(t, x, y))
    kernel = njit(lambda r, z, tb, ft: _kernel_real(r, 0.0, z, 1.0, True, tb, ft))
    rng = np.random.default_rng(5)
    worst = 0.0
    for _ in range(2000):
        r, zeta = rng.uniform(0.0, 29.0), -rng.uniform(0.0, depth)
        rho = np.hypot(r, zeta)
        if rho < fk.TABLE_MIN_STEPS * step:
            continue
        got = interpolate(table, r / step, -zeta / step)
        want = kernel(r, zeta, tab, ftab)
        # each against its scale: the value's, and for the derivatives the value over the distance
        scales = (abs(want[0]), abs(want[0]) / rho + abs(want[1]), abs(want[0]) / rho + abs(want[3]))
        for a, b, scale in zip(got, (want[0], want[1], want[3]), scales):
            worst = max(worst, abs(a - b) / (scale + 1e-3))
    assert worst < 2e-5  # measured 9e-6
