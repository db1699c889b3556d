"""The source-only Rankine matrix against the source part of the full one (same rules)."""

import numpy as np
import pytest

from wavebody.bem.panels import PanelArrays
from wavebody.bem.rankine_matrices import rankine_influence, rankine_sources
from wavebody.mesh.shapes import sphere


@pytest.mark.parametrize("mirror, z_plane", [(False, 0.0), (True, 0.0), (True, -2.5)])
def test_sources_equal_the_source_part_of_the_full_matrices(mirror, z_plane):
    p = PanelArrays.from_mesh(sphere(radius=1.0, center=(0.0, 0.0, -0.2), panels=200))
    geometry = (p.centers, p.normals, p.corners, p.radii, p.qpoints, p.qweights)
    full, _ = rankine_influence(p.centers, p.normals, *geometry, mirror, z_plane, True)
    alone = rankine_sources(p.centers, *geometry, mirror, z_plane)
    # both the exact (near) and the Gauss (far) pairs occur
    d = np.linalg.norm(p.centers[:, None] - p.centers[None], axis=2)
    assert np.any(d > 8 * p.radii[None]) and np.any(d < 8 * p.radii[None])
    assert np.all(np.isfinite(alone))
    np.testing.assert_allclose(alone, full, rtol=1e-14, atol=0.0)
