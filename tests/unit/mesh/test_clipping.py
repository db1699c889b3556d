"""Tests of clipping at a horizontal plane and of the waterline segments."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wavebody.errors import MeshError
from wavebody.mesh.clipping import clip_below, waterline_segments
from wavebody.mesh.mesh import Mesh
from wavebody.mesh.shapes import box, sphere


def _rotation(ax: float, ay: float, az: float) -> np.ndarray:
    cx, sx, cy, sy, cz, sz = np.cos(ax), np.sin(ax), np.cos(ay), np.sin(ay), np.cos(az), np.sin(az)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _moved(mesh: Mesh, rotation: np.ndarray, shift) -> Mesh:
    """Rotate about the centroid of the vertices, then translate."""
    c = mesh.vertices.mean(axis=0)
    return Mesh((mesh.vertices - c) @ rotation.T + c + np.asarray(shift, float), mesh.faces, name=mesh.name)


def _outward(mesh: Mesh, center) -> bool:
    d = mesh.centers - np.asarray(center, dtype=float)
    return bool(np.all(np.einsum("ij,ij->i", d, mesh.normals) > 0.0))


def test_mesh_below_the_plane_is_unchanged():
    m = sphere(1.0, (0.5, 0.0, -3.0), 400)
    out = clip_below(m)
    assert out.nb_faces == m.nb_faces
    np.testing.assert_array_equal(out.corners, m.corners)
    assert out.name == m.name
    # also through the Mesh method, and for an already clipped (floating) mesh
    wet = sphere(1.0, (0, 0, 0.2), 400)
    again = wet.clipped()
    np.testing.assert_array_equal(again.corners, wet.corners)


def test_mesh_entirely_above_raises():
    m = sphere(1.0, (0, 0, -3.0), 100).translated((0, 0, 10))
    with pytest.raises(MeshError, match="no panel below"):
        clip_below(m)


@pytest.mark.parametrize("panels", [400, 1600, 6400])
def test_clipped_sphere_keeps_only_wetted_part(panels):
    # a sphere meshed with no grid line at the waterline, then raised to centre z = 0.3
    full = sphere(1.0, (0.0, 0.0, -5.0), panels).translated((0.0, 0.0, 5.3))
    wet = clip_below(full)
    assert wet.vertices[:, 2].max() <= 0.0
    assert np.all(wet.areas > 0.0)
    assert _outward(wet, (0.0, 0.0, 0.3))
    seg = waterline_segments(wet)
    assert len(seg) > 0 and np.all(seg[:, :, 2] == 0.0)
    # the new vertices on the plane lie on the sphere's exact intersection circle up to O(h^2)
    r_exact = math.sqrt(1.0 - 0.3**2)
    r = np.linalg.norm(seg[:, :, :2], axis=2)
    assert np.all(r <= r_exact + 1e-12) and np.all(r > r_exact * (1 - 20.0 / panels))


def test_clipped_sphere_cap_area_converges_second_order():
    exact = 2.0 * math.pi * 1.0 * 0.7  # cap of height 0.7
    errors = []
    for panels in (400, 1600, 6400):
        full = sphere(1.0, (0.0, 0.0, -5.0), panels).translated((0.0, 0.0, 5.3))
        errors.append(abs(clip_below(full).areas.sum() - exact))
    assert errors[-1] / exact < 2e-3
    for coarse, fine in zip(errors, errors[1:]):
        assert 0.15 < fine / coarse < 0.35


@pytest.mark.parametrize("angles", [(0.5, 0.3, 0.0), (0.2, -0.7, 1.1), (math.pi / 4, math.atan(1 / math.sqrt(2)), 0.3)])
def test_tilted_cube_halved_exactly(angles):
    # a cube centred on the plane is cut into two congruent halves (central symmetry):
    # the wetted area and the volume are exactly half, whatever the tilt
    cube = box((1.0, 1.0, 1.0), (0.0, 0.0, -5.0), 150)
    tilted = _moved(cube, _rotation(*angles), (0.0, 0.0, 5.0))
    wet = clip_below(tilted)
    assert math.isclose(wet.areas.sum(), 3.0, rel_tol=1e-10)
    assert math.isclose(wet.volume, 0.5, rel_tol=1e-10)
    assert wet.vertices[:, 2].max() <= 0.0
    assert _outward(wet, (0.0, 0.0, 0.0))
    # orientation preserved: every piece's normal is one of the tilted cube's face normals
    face_normals = tilted.normals
    dots = wet.normals @ face_normals.T
    assert np.all(dots.max(axis=1) > 1.0 - 1e-9)
    # cut panels are quadrilaterals or triangles, made of real (non-degenerate) pieces
    assert np.all(wet.areas > 1e-12)
    # the waterline is a closed polygon in the plane
    seg = waterline_segments(wet)
    assert np.all(seg[:, :, 2] == 0.0)
    starts = {tuple(np.round(p, 9)) for p in seg[:, 0]}
    ends = {tuple(np.round(p, 9)) for p in seg[:, 1]}
    assert starts == ends


def test_pentagon_split_into_quad_and_triangle():
    # one square panel (normal +x) cut across a corner leaves a pentagon
    quad = np.array([[[0.0, 0.0, -1.0], [0.0, 1.0, -1.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]]])
    rot = _rotation(0.4, 0.0, 0.0)  # tilt about x so that the plane cuts one corner
    panel = quad @ rot.T + np.array([0.0, 0.0, -0.1])
    m = Mesh.from_panels(panel)
    out = clip_below(m)
    assert out.nb_faces == 2
    assert out.is_triangle.sum() == 1
    np.testing.assert_allclose(out.normals, np.repeat(m.normals, 2, axis=0), atol=1e-12)
    # area kept = area of the original below the plane (computed by a fine sampling check)
    u, v = np.meshgrid((np.arange(2000) + 0.5) / 2000, (np.arange(2000) + 0.5) / 2000)
    pts = panel[0, 0] + u[..., None] * (panel[0, 1] - panel[0, 0]) + v[..., None] * (panel[0, 3] - panel[0, 0])
    frac = np.mean(pts[..., 2] <= 0.0)
    assert abs(out.areas.sum() - frac * m.areas[0]) < 1e-5
    assert np.all(out.vertices[:, 2] <= 0.0)
    assert np.sum(out.vertices[:, 2] == 0.0) == 2


def test_panels_in_the_plane_and_touching_it_are_dropped():
    # a closed box raised so that its top lies exactly on z = 0 (within the snapping tolerance)
    closed = box((1.0, 2.0, 1.0), (0.0, 0.0, -3.0), 100)
    n_top = int(np.sum(closed.normals[:, 2] > 0.5))
    for eps in (0.0, 3e-10, -3e-10):
        raised = closed.translated((0.0, 0.0, 2.5 + eps))
        wet = clip_below(raised)
        assert wet.nb_faces == closed.nb_faces - n_top
        assert wet.vertices[:, 2].max() == 0.0
        assert math.isclose(wet.volume, 2.0, rel_tol=1e-8)
    # a triangle touching the plane at one vertex (the rest above) leaves nothing
    below = [[0, 0, -1.0], [1, 0, -1.0], [1, 1, -1.0], [0, 1, -1.0]]
    tri = np.array([[[0, 0, 0.0], [1, 0, 1.0], [0, 1, 1.0], [0, 1, 1.0]], below])
    out = clip_below(Mesh.from_panels(tri))
    assert out.nb_faces == 1
    # a panel with an edge on the plane and the rest above: dropped too
    edge = np.array([[[0, 0, 0.0], [1, 0, 0.0], [1, 0, 1.0], [0, 0, 1.0]], below])
    assert clip_below(Mesh.from_panels(edge)).nb_faces == 1


def test_snapping_puts_near_plane_vertices_on_it():
    m = sphere(1.0, (0.0, 0.0, 0.0), 300)
    nudged = m.translated((0.0, 0.0, -1e-11))
    out = clip_below(nudged)
    assert out.nb_faces == m.nb_faces
    assert np.sum(out.vertices[:, 2] == 0.0) == np.sum(m.vertices[:, 2] == 0.0)
    # and with tol = 0 the vertices stay where they are
    out0 = clip_below(nudged, tol=0.0)
    assert np.sum(out0.vertices[:, 2] == 0.0) == 0


def test_clip_at_another_height():
    full = sphere(2.0, (0.0, 0.0, -10.0), 2000)
    out = clip_below(full, z=-10.0)
    assert out.vertices[:, 2].max() <= -10.0
    assert abs(out.areas.sum() - 8.0 * math.pi) / (8.0 * math.pi) < 5e-3
    assert len(waterline_segments(out, z=-10.0)) > 0
    assert len(waterline_segments(out, z=0.0)) == 0


def test_bad_arguments():
    m = sphere(1.0, (0, 0, -2), 100)
    with pytest.raises(MeshError, match="tol"):
        clip_below(m, tol=-1.0)
    with pytest.raises(MeshError, match="finite"):
        clip_below(m, z=float("nan"))


def test_waterline_segments_of_a_closed_mesh_are_empty():
    m = sphere(1.0, (0.0, 0.0, -1.0), 200)  # touches z = 0 at its top pole only
    seg = waterline_segments(m)
    assert seg.shape == (0, 2, 3)


def test_waterline_segments_run_one_way_round():
    wet = sphere(1.0, (0.0, 0.0, 0.0), 800)
    seg = waterline_segments(wet)
    # signed area of the waterline polygon: all segments turn the same way about the axis
    cross = seg[:, 0, 0] * seg[:, 1, 1] - seg[:, 0, 1] * seg[:, 1, 0]
    assert np.all(cross > 0.0) or np.all(cross < 0.0)
    assert math.isclose(abs(0.5 * cross.sum()), math.pi, rel_tol=5e-3)
