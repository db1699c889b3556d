"""Automatic lids on the interior waterplane: several waterlines, holes, coverage."""

from __future__ import annotations

import numpy as np
import pytest

from wavebody.mesh.lid import lid_mesh, waterline_loops
from wavebody.mesh.shapes import box, sphere, vertical_cylinder


def _waterplane_area(hull) -> float:
    return float(-np.sum(hull.normals[:, 2] * hull.areas))


def _all_on_the_surface_and_up(lid):
    assert np.allclose(lid.vertices[:, 2], 0.0)
    assert np.all(lid.areas > 0)


@pytest.mark.parametrize("hull", [vertical_cylinder(1.0, draft=0.5, panels=600), box((2.0, 1.0, 0.5), panels=600),
                                  sphere(1.0, center=(0.0, 0.0, 0.0), panels=600)], ids=["cylinder", "box", "sphere"])
def test_without_margin_the_lid_covers_the_waterplane(hull):
    lid = lid_mesh(hull, margin=0.0)
    _all_on_the_surface_and_up(lid)
    # convex waterlines: cells clipped to the waterline polygon (pieces under 1e-3 of a cell,
    # which would be slivers, are dropped)
    assert lid.areas.sum() == pytest.approx(_waterplane_area(hull), rel=1e-4)


def test_a_catamaran_gets_a_lid_in_each_hull():
    one = vertical_cylinder(1.0, draft=0.5, panels=400)
    cat = one.translated((-2.0, 0.0, 0.0)).joined(one.translated((2.0, 0.0, 0.0)))
    assert len(waterline_loops(cat)) == 2
    lid = lid_mesh(cat, margin=0.0)
    _all_on_the_surface_and_up(lid)
    assert lid.areas.sum() == pytest.approx(_waterplane_area(cat), rel=1e-4)
    left = lid.centers[:, 0] < 0
    assert np.all(np.hypot(lid.centers[:, 0] + 2.0 * np.where(left, 1, -1), lid.centers[:, 1]) < 1.0)
    assert lid.areas[left].sum() == pytest.approx(lid.areas[~left].sum(), rel=1e-9)


def test_a_moonpool_stays_open():
    outer = vertical_cylinder(1.0, draft=0.5, panels=600, bottom=False)
    inner = vertical_cylinder(0.4, draft=0.5, panels=200, bottom=False).flipped()
    ring = outer.joined(inner)
    lid = lid_mesh(ring, margin=0.0)
    _all_on_the_surface_and_up(lid)
    r = np.hypot(lid.vertices[:, 0], lid.vertices[:, 1])
    assert r.min() >= 0.4 - 1e-9  # nothing over the moonpool's free surface
    annulus = np.pi * (1.0 - 0.4 ** 2)
    assert 0.8 * annulus < lid.areas.sum() <= annulus * (1 + 1e-9)


def test_the_default_margin_keeps_the_lid_clear_of_the_waterline():
    hull = vertical_cylinder(1.0, draft=0.5, panels=600)
    lid = lid_mesh(hull)
    r = np.hypot(lid.centers[:, 0], lid.centers[:, 1])
    assert r.max() < 1.0 - 0.5 * np.sqrt(lid.areas.max())


def test_a_submerged_body_has_no_lid():
    assert lid_mesh(sphere(0.5, center=(0.0, 0.0, -1.0), panels=200)) is None


def test_cells_holding_agrees_with_the_point_in_polygon_test():
    """The vectorised test of which grid cells hold a waterline vertex equals the even-odd test of
    each cell, points on the grid lines included (left and bottom edges in, right and top out)."""
    from wavebody.mesh.lid import _cells_holding, _inside

    rng = np.random.default_rng(5)
    xs = np.linspace(-1.0, 1.0, 7)
    ys = np.linspace(-0.5, 0.5, 5)
    on_lines = np.array([[x, y] for x in xs for y in ys])  # every grid node
    mixed = np.array([[xs[2], 0.1], [0.13, ys[3]], [xs[-1], 0.0], [0.0, ys[-1]], [-1.2, 0.0]])
    for pts in (rng.uniform(-1.1, 1.1, (40, 2)), on_lines, mixed):
        held = _cells_holding(pts, xs, ys)
        for i in range(len(xs) - 1):
            for j in range(len(ys) - 1):
                cell = np.array([[xs[i], ys[j]], [xs[i + 1], ys[j]], [xs[i + 1], ys[j + 1]], [xs[i], ys[j + 1]]])
                assert held[i, j] == bool(np.any(_inside(pts, cell))), (i, j)


def test_collinear_waterline_vertices_are_dropped_for_the_clipping():
    from wavebody.mesh.lid import _without_collinear

    t = np.linspace(0.0, 1.0, 7)[:-1]
    side = np.stack([t, np.zeros_like(t)], axis=1)  # a unit square, 6 edges per side
    square = np.concatenate([side, side[:, ::-1] * [0, 1] + [1, 0], 1 - side, (1 - side[:, ::-1]) * [0, 1]])
    corners = _without_collinear(square)
    assert corners.tolist() == [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    phi = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    circle = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    assert _without_collinear(circle).shape == circle.shape
    # the rotated box's lid is the same with and without the merge: its area is the waterplane's
    barge = box(size=(4.0, 1.5, 1.0), center=(0.0, 0.0, -0.25), panels=600).rotated_z(0.3)
    assert lid_mesh(barge, margin=0.0).areas.sum() == pytest.approx(6.0, rel=1e-12)
