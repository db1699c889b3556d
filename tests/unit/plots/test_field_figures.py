"""Tests of the wave-field figures: the free-surface maps (labels, colour limits, masked body, the
waterlines, the direction arrow), the GIF animation (frames read back with PIL) and the run-up polar
plot, on the exact diffraction of a plane wave by a column (:mod:`field_helpers`)."""

from __future__ import annotations

import numpy as np
import pytest
from field_helpers import DIRECTIONS, N_WATERLINE, NX, NY, OMEGA, RADIUS, X, Y, make_field_dataset

from wavebody.errors import InputError
from wavebody.mesh.shapes import vertical_cylinder
from wavebody.plots import _field_data as fd
from wavebody.plots.field import animate_free_surface, plot_free_surface, plot_runup

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def field():
    return make_field_dataset()


@pytest.fixture(scope="module")
def column():
    return vertical_cylinder(radius=RADIUS, draft=2.0, panels=200)


def _maps(fig):
    """The map axes (those holding a QuadMesh) and their QuadMesh."""
    from matplotlib.collections import QuadMesh

    out = []
    for ax in fig.axes:
        if ax.get_label() == "<colorbar>":
            continue
        quads = [c for c in ax.collections if isinstance(c, QuadMesh)]
        if quads:
            out.append((ax, quads))
    return out


def _waterline_collections(ax):
    from matplotlib.collections import LineCollection

    return [c for c in ax.collections if isinstance(c, LineCollection)]


def test_map_content(field, column):
    beta = DIRECTIONS[1]
    fig = plot_free_surface(field, omega=OMEGA[1], wave_direction=beta, meshes=column)
    maps = _maps(fig)
    assert len(maps) == 2
    eta = np.asarray(field["free_surface_elevation"].values[1, 1, : NX * NY]).reshape(NY, NX)
    peak = np.nanmax(np.abs(eta))
    (ax_a, (qa,)), (ax_s, (qs,)) = maps
    for ax in (ax_a, ax_s):
        assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)"
        assert ax.get_aspect() == 1.0
        assert len(_waterline_collections(ax)) == 1
        texts = [t.get_text() for t in ax.texts]
        assert any(t.startswith("waves, \u03b2 = 30\u00b0") for t in texts)
    np.testing.assert_allclose(np.ma.filled(qa.get_array(), np.nan).reshape(NY, NX), np.abs(eta))
    np.testing.assert_allclose(np.ma.filled(qs.get_array(), np.nan).reshape(NY, NX), eta.real)
    assert qa.get_clim() == pytest.approx((0.0, peak))
    assert qs.get_clim() == pytest.approx((-peak, peak))
    labels = [ax.get_ylabel() for ax in fig.axes if ax not in (ax_a, ax_s)]
    assert "|\u03b7| / A (m/m)" in labels and "Re[\u03b7] / A at t = 0 (m/m)" in labels
    title = fig.get_suptitle()
    assert "T = 2.51 s" in title and "\u03c9 = 2.5 rad/s" in title and "\u03b2 = 30\u00b0" in title


def test_points_inside_the_body_are_masked(field, column):
    fig = plot_free_surface(field, omega=OMEGA[0], wave_direction=0.0, meshes=column)
    gx, gy = np.meshgrid(X, Y)
    inside = np.hypot(gx, gy) < RADIUS
    assert inside.sum() > 4
    for _, (quad,) in _maps(fig):
        mask = np.ma.getmaskarray(quad.get_array()).reshape(NY, NX)
        np.testing.assert_array_equal(mask, inside)


def test_waterline_is_the_mesh_edges_on_the_surface(field, column):
    fig = plot_free_surface(field, omega=OMEGA[0], meshes=column)
    (segments,) = [c.get_segments() for c in _waterline_collections(fig.axes[0])]
    points = np.concatenate(segments)
    # the column's polygon keeps the circle's area: its corners lie slightly outside the circle
    np.testing.assert_allclose(np.hypot(points[:, 0], points[:, 1]), RADIUS, rtol=1e-2)
    surface = column.vertices[np.abs(column.vertices[:, 2]) < 1e-12, :2]
    assert all(np.min(np.linalg.norm(surface - q, axis=1)) < 1e-12 for q in points)
    # one closed loop: as many segments as waterline vertices
    assert len(segments) == len(np.unique(np.round(points, 9), axis=0))


def test_every_body_waterline_is_drawn(field, column):
    other = column.translated((4.0, 2.5, 0.0))
    fig = plot_free_surface(field, omega=OMEGA[0], meshes={"a": column, "b": other})
    assert [c.get_label() for c in _waterline_collections(fig.axes[0])] == ["waterline a", "waterline b"]


def test_incident_elevation_map(field):
    fig = plot_free_surface(field, omega=OMEGA[0], wave_direction=0.0, variable="incident_elevation")
    (_, (quad,)), _ = _maps(fig)
    values = np.ma.filled(quad.get_array(), np.nan)
    assert np.nanmax(np.abs(values - 1.0)) < 1e-12  # |exp(i k x)| = 1 away from the body
    assert fig.get_suptitle().startswith("Incident wave elevation")


def test_map_selection_and_errors(field):
    with pytest.raises(InputError, match="pass omega="):
        plot_free_surface(field)
    with pytest.raises(InputError, match="field_grid"):
        plot_free_surface(make_field_dataset(grid=False), omega=1.5)
    with pytest.raises(InputError, match="no 'field_pressure'"):
        plot_free_surface(field, omega=1.5, variable="field_pressure")
    # the nearest heading, modulo 2 pi
    assert fd.selection(field, 1.4, 2 * np.pi + 0.5) == (0, 1)


def test_grid_reads_the_first_points_x_fastest(field):
    x, y = fd.grid(field)
    np.testing.assert_allclose(x, X)
    np.testing.assert_allclose(y, Y)
    assert field.sizes["field_point"] == NX * NY + 1  # the user point after the grid is not mapped


def test_gif_has_the_frames_asked_for(field, column, tmp_path):
    from PIL import Image

    path = animate_free_surface(field, tmp_path / "eta.gif", omega=OMEGA[0], wave_direction=0.0, meshes=column,
                                n_frames=6, dpi=40)
    assert path == tmp_path / "eta.gif"
    with Image.open(path) as image:
        assert image.format == "GIF"
        assert image.n_frames == 6
        frames = []
        for k in range(image.n_frames):
            image.seek(k)
            frames.append(np.asarray(image.convert("RGB"), dtype=float))
    assert np.abs(frames[0] - frames[3]).mean() > 1.0  # half a period later the crests are troughs
    assert [p.name for p in tmp_path.iterdir()] == ["eta.gif"]  # no temporary file left


def test_animation_errors(field, tmp_path, monkeypatch):
    from matplotlib import animation

    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    with pytest.raises(InputError, match="needs ffmpeg"):
        animate_free_surface(field, tmp_path / "eta.mp4", omega=OMEGA[0])
    with pytest.raises(InputError, match=".gif or .mp4"):
        animate_free_surface(field, tmp_path / "eta.avi", omega=OMEGA[0])
    with pytest.raises(InputError, match="n_frames"):
        animate_free_surface(field, tmp_path / "eta.gif", omega=OMEGA[0], n_frames=1)
    assert not list(tmp_path.iterdir())


def test_runup_polar_plot(field, column):
    fig = plot_runup(field, omega=OMEGA[1], wave_direction=DIRECTIONS[1], meshes=column)
    (ax,) = fig.axes
    assert ax.name == "polar"
    assert "|run-up| / A (m/m)" in ax.get_title()
    curve, weather = ax.lines
    theta, r = curve.get_data()
    assert len(theta) == N_WATERLINE + 1 and theta[-1] == pytest.approx(theta[0] + 2 * np.pi)
    assert np.all(np.diff(theta) > 0)
    runup = np.abs(field["runup"].values[1, 1])
    angles = np.arctan2(field["waterline_y"].values, field["waterline_x"].values)
    np.testing.assert_allclose(r[:-1], runup[np.argsort(angles)])
    assert weather.get_xdata()[0] == pytest.approx(DIRECTIONS[1] + np.pi)
    # the largest run-up faces the incoming waves
    assert abs(np.angle(np.exp(1j * (theta[np.argmax(r)] - DIRECTIONS[1] - np.pi)))) < np.radians(45)


def test_runup_angles_are_about_the_waterplane_centroid(column):
    ds = make_field_dataset(center=(5.0, -2.0))
    moved = column.translated((5.0, -2.0, 0.0))
    for meshes in (moved, None):  # the mesh's waterplane centroid, or the points' mean
        theta, r = plot_runup(ds, omega=OMEGA[0], meshes=meshes).axes[0].lines[0].get_data()
        angles = np.arctan2(ds["waterline_y"].values + 2.0, ds["waterline_x"].values - 5.0)
        np.testing.assert_allclose(theta[:-1], np.sort(angles), atol=1e-9)


def test_runup_largest_over_headings(field):
    fig = plot_runup(field, omega=OMEGA[1], wave_direction=0.0, largest=True)
    curve, envelope, _ = fig.axes[0].lines
    assert envelope.get_label() == "largest over headings"
    _, r = curve.get_data()
    _, e = envelope.get_data()
    assert np.all(e >= r - 1e-12)
    expected = np.abs(field["runup"].values[1]).max(axis=0)
    angles = np.arctan2(field["waterline_y"].values, field["waterline_x"].values)
    np.testing.assert_allclose(e[:-1], expected[np.argsort(angles)])


def test_runup_one_axes_per_body(field):
    two = field.assign_coords(waterline_body=("waterline_point", np.array(["a"] * 18 + ["b"] * 18)))
    fig = plot_runup(two, omega=OMEGA[0])
    assert [ax.get_title().split(":")[0] for ax in fig.axes] == ["a", "b"]
    assert [len(ax.lines[0].get_xdata()) for ax in fig.axes] == [19, 19]


def test_waterplane_centroid_of_a_square_and_of_nothing():
    corners = np.array([[1.0, 1.0], [3.0, 1.0], [3.0, 2.0], [1.0, 2.0]])
    square = np.stack([corners, np.roll(corners, -1, axis=0)], axis=1)
    np.testing.assert_allclose(fd.waterplane_centroid(square), [2.0, 1.5])
    np.testing.assert_allclose(fd.waterplane_centroid(square[:, ::-1]), [2.0, 1.5])  # either orientation
    assert fd.waterplane_centroid(np.zeros((0, 2, 2))) is None


def test_figures_are_made_without_pyplot(field):
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    plot_free_surface(field, omega=OMEGA[0])
    plot_runup(field, omega=OMEGA[0])
    assert plt.get_fignums() == before
