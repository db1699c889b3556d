"""The pair-symmetric assembly of the wave matrices equals the entry-by-entry assembly."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from wavebody.bem.panels import PanelArrays
from wavebody.bem.solver import _Block
from wavebody.bem.wave_matrices import placeholder_finite_depth_table
from wavebody.green.finite_depth import prepare_finite_depth
from wavebody.green.infinite_depth import load_deep_water_table
from wavebody.mesh.shapes import box
from wavebody.waves.dispersion import wavenumber


def _tables(omega: float, depth: float):
    t = load_deep_water_table()
    ftab = tuple(prepare_finite_depth(omega, depth)) if np.isfinite(depth) else placeholder_finite_depth_table()
    k = max(float(wavenumber(omega, depth, 9.81)), omega * omega / 9.81)
    return k, (t.meta, t.lut, t.rings, t.coef), ftab


@pytest.mark.parametrize("depth", [np.inf, 3.0])
@pytest.mark.parametrize("want_d", [True, False])
@pytest.mark.parametrize("mirror", [False, True])
def test_pair_symmetric_assembly_equals_the_plain_one(depth, want_d, mirror):
    # a box with panels of several sizes, near the free surface and deep; long waves (centroid
    # rule for most pairs) and short ones (panel Gauss rule for many)
    p = PanelArrays.from_mesh(box(size=(3.0, 1.6, 1.2), center=(0.4, 0.0, -0.6), panels=300))
    field = p
    if mirror:  # the collocation points mirrored through x = 0 (a symmetry block)
        flip = np.array([-1.0, 1.0, 1.0])
        field = dataclasses.replace(p, centers=np.ascontiguousarray(p.centers * flip),
                                    normals=np.ascontiguousarray(p.normals * flip))
    for omega in (0.8, 4.0):
        k, tab, ftab = _tables(omega, depth)
        plain = _Block(field, p, want_d, depth, pair_symmetric=False).matrices(k, tab, ftab)
        paired = _Block(field, p, want_d, depth, pair_symmetric=True).matrices(k, tab, ftab)
        for a, b in zip(plain, paired):
            assert np.abs(a - b).max() <= 1e-13 * np.abs(a).max()


@pytest.mark.parametrize("depth", [np.inf, 3.0])
@pytest.mark.parametrize("pair_symmetric", [False, True])
def test_the_product_with_the_right_hand_sides_equals_the_stored_one(depth, pair_symmetric):
    # without storing S the assembly forms S @ vn tile by tile (diagonal and off-diagonal tiles,
    # the last one partial: 300 panels are not a multiple of the tile side)
    p = PanelArrays.from_mesh(box(size=(3.0, 1.6, 1.2), center=(0.4, 0.0, -0.6), panels=300))
    rng = np.random.default_rng(3)
    vn = rng.standard_normal((p.centers.shape[0], 5)) + 1j * rng.standard_normal((p.centers.shape[0], 5))
    for omega in (0.8, 4.0):
        k, tab, ftab = _tables(omega, depth)
        block = _Block(p, p, True, depth, pair_symmetric=pair_symmetric)
        s, x = block.matrices(k, tab, ftab)
        s_vn, x_vn = block.matrices(k, tab, ftab, vn)
        assert np.array_equal(x, x_vn)
        assert np.abs(s_vn - s @ vn).max() <= 1e-13 * np.abs(s @ vn).max()


@pytest.mark.parametrize("depth", [np.inf, 3.0])
@pytest.mark.parametrize("want_d", [True, False])
@pytest.mark.parametrize("order, panels", [(2, 100), (5, 100), (6, 150)])
def test_rotation_paired_assembly_equals_the_plain_one(depth, want_d, order, panels):
    # the centroids of a sector rotated by 2 pi p / n, p = 1 ... n - 1, stacked: the entry (p, i, j)
    # and (n - p, j, i) share one kernel evaluation; odd and even n (p = n / 2 its own partner)
    from wavebody.bem.symmetry import Rotation
    from wavebody.mesh.shapes import vertical_cylinder

    from wavebody.bem.solver import _images, _stacked
    from wavebody.bem.symmetry import rotation_symmetrized, sector_mesh

    mesh = rotation_symmetrized(vertical_cylinder(1.0, draft=0.6, panels=panels, disk="polar"), order)
    sector = PanelArrays.from_mesh(sector_mesh(mesh, order))
    field = _stacked(_images(sector, Rotation(order))[1:])
    for omega in (0.8, 4.0):
        k, tab, ftab = _tables(omega, depth)
        plain = _Block(field, sector, want_d, depth).matrices(k, tab, ftab)
        paired = _Block(field, sector, want_d, depth, rotation_order=order).matrices(k, tab, ftab)
        for a, b in zip(plain, paired):
            assert np.abs(a - b).max() <= 1e-13 * np.abs(a).max()
