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
