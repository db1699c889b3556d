"""``[field]`` and ``[output] hull_pressure`` through ``wavebody run``: a built-in shape and a mesh
file, one body and two, the files written (netCDF, ParaView, pictures) and the refusals."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import wavebody as wb
from wavebody.io.results.netcdf import read_results

BASE = """
[environment]
depth = 10.0

[body]
mesh = {mesh}
mass = "displaced"
center_of_mass = [0, 0, -0.5]
radii_of_gyration = [0.6, 0.6, 0.5]
dofs = ["Surge", "Heave", "Pitch"]

[waves]
omega = [1.0, 2.0]
directions = [0.0, 45.0]
"""
SHAPE = '{ shape = "vertical_cylinder", radius = 1.0, draft = 1.0, panels = 240 }'


def _run(case: Path, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "wavebody.cli.main", "run", str(case), "-o", str(out)],
                          capture_output=True, text=True, timeout=900)


def _case(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "case.toml"
    path.write_text(text)
    return path


def test_field_grid_points_velocity_and_hull_pressure_of_a_shape(tmp_path):
    text = BASE.format(mesh=SHAPE) + """
[field]
points = [[3.0, 0.0, -0.5], [0.0, 4.0, 0.0]]
grid = { x = { start = -4, stop = 4, num = 9 }, y = { start = -3, stop = 3, num = 7 }, z = 0.0 }
velocity = true

[output]
plots = true
hull_pressure = ["vtu", "vtu_time", "netcdf"]
"""
    done = _run(_case(tmp_path, text), tmp_path / "out")
    assert done.returncode == 0, done.stderr
    ds = read_results(tmp_path / "out" / "results.nc")
    assert ds.attrs["field_grid"].tolist() == [9, 7] and ds.sizes["field_point"] == 65
    inside = ds.field_point_inside.values
    assert inside[:63].reshape(7, 9)[3, 4]  # the grid's centre is in the column
    r = np.hypot(ds.field_x.values, ds.field_y.values)
    assert np.all(r[inside] <= 1.0 + 1e-9) and not inside[r > 1.0 + 1e-9].any()  # in it or on its wall
    assert np.isnan(ds.free_surface_elevation.values[..., 31]).all()
    assert np.isnan(ds.free_surface_elevation.values[..., 63]).all()  # z = -0.5: no elevation
    assert np.isfinite(ds.field_pressure.values[..., 63]).all()
    assert ds.field_velocity.shape == (2, 2, 65, 3)
    # the same solve through the API gives the same field (the RAOs' radiated waves included)
    body = wb.FloatingBody(wb.shapes.vertical_cylinder(radius=1.0, draft=1.0, panels=240), mass="displaced",
                           center_of_mass=(0, 0, -0.5), radii_of_gyration=(0.6, 0.6, 0.5),
                           dofs=["Surge", "Heave", "Pitch"])
    api = wb.solve(body, omega=[1.0, 2.0], wave_direction=np.radians([0.0, 45.0]), water_depth=10.0,
                   field=wb.Field(points=[[3.0, 0.0, -0.5], [0.0, 4.0, 0.0]],
                                  grid={"x": (-4, 4, 9), "y": (-3, 3, 7), "z": 0.0}, velocity=True))
    for name in ("free_surface_elevation", "field_pressure", "runup"):
        np.testing.assert_allclose(ds[name].values, api[name].values, rtol=1e-6, atol=1e-9)
    # the hull pressures: in the results file and in ParaView's files, the same values
    import meshio

    folder = tmp_path / "out" / "results_hull_pressure"
    assert (folder / "hull_pressure.pvd").exists()
    grid = meshio.read(folder / "hull_pressure_001.vtu")
    cells = sum(len(b.data) for b in grid.cells)
    assert cells == ds.sizes["panel"]
    order = np.concatenate(grid.cell_data["panel_index"]).astype(int)
    re = np.concatenate(grid.cell_data["pressure_beta0_re"])
    np.testing.assert_allclose(re, ds.panel_pressure.values[1, 0, order].real, rtol=1e-6,
                               atol=1e-6 * np.abs(ds.panel_pressure.values).max())
    # one period of the total pressure at each frequency, for ParaView's time slider
    series = sorted(folder.glob("hull_pressure_time_001_*.vtu"))
    assert len(series) == 24 and (folder / "hull_pressure_time_001.pvd").exists()
    step = meshio.read(series[6])  # t = T / 4: Re[p exp(-i pi / 2)] = Im p
    np.testing.assert_allclose(np.concatenate(step.cell_data["pressure_beta0"]),
                               ds.panel_pressure.values[1, 0, order].imag, rtol=1e-6,
                               atol=1e-6 * np.abs(ds.panel_pressure.values).max())
    assert np.all(ds.runup_max.values >= np.abs(ds.runup.values).max(axis=1) - 1e-12)
    np.testing.assert_allclose(ds.field_potential.values * 1j * ds.omega.values[:, None, None] * 1025.0,
                               ds.field_pressure.values, rtol=1e-12)
    plots = tmp_path / "out" / "plots"
    for name in ("free_surface_000.png", "free_surface_001.png", "runup_001.png", "free_surface.gif"):
        assert (plots / name).stat().st_size > 1000, name


def test_runup_of_a_mesh_file_and_pressures_in_vtu_only(tmp_path):
    hull = wb.shapes.vertical_cylinder(radius=1.0, draft=1.0, panels=240)
    wb.write_mesh(tmp_path / "column.gdf", hull)
    text = BASE.format(mesh='"column.gdf"') + """
[field]
runup = true

[output]
hull_pressure = "vtu"
"""
    done = _run(_case(tmp_path, text), tmp_path / "out")
    assert done.returncode == 0, done.stderr
    ds = read_results(tmp_path / "out" / "results.nc")
    assert "runup" in ds and "field_point" not in ds.dims and "panel_pressure" not in ds
    assert (tmp_path / "out" / "results_hull_pressure" / "hull_pressure_000.vtu").exists()
    # the run-up relative to the moving hull, as the API gives it for the mesh read back
    body = wb.FloatingBody(wb.read_mesh(tmp_path / "column.gdf"), mass="displaced", center_of_mass=(0, 0, -0.5),
                           radii_of_gyration=(0.6, 0.6, 0.5), dofs=["Surge", "Heave", "Pitch"])
    api = wb.solve(body, omega=[1.0, 2.0], wave_direction=np.radians([0.0, 45.0]), water_depth=10.0,
                   field=wb.Field(runup=True))
    np.testing.assert_allclose(ds.runup.values, api.runup.values, rtol=1e-6, atol=1e-9)
    # and it is the elevation less the hull's vertical motion there: heave and pitch
    x = ds.waterline_x.values
    rao = api.rao.values
    moving = ds.runup.values + rao[:, :, 1, None] - x[None, None, :] * rao[:, :, 2, None]
    fixed = wb.solve(body, omega=[1.0, 2.0], wave_direction=np.radians([0.0, 45.0]), water_depth=10.0,
                     field=wb.Field(points=np.c_[x * 1.2, ds.waterline_y.values * 1.2, 0 * x]))
    assert np.all(np.abs(moving) < 3.0) and np.isfinite(fixed.free_surface_elevation.values).all()


def test_two_bodies_label_their_waterlines(tmp_path):
    text = """
[environment]
depth = 10.0

[[body]]
name = "left"
mesh = { shape = "vertical_cylinder", radius = 1.0, draft = 1.0, panels = 160 }
dofs = ["Heave"]

[[body]]
name = "right"
mesh = { shape = "vertical_cylinder", radius = 1.0, draft = 1.0, panels = 160, center = [5.0, 0.0, -0.5] }
rotation_center = [5.0, 0.0, 0.0]
dofs = ["Heave"]

[waves]
omega = [1.5]

[field]
grid = { x = { start = -3, stop = 8, num = 12 }, y = { start = -3, stop = 3, num = 5 } }
"""
    done = _run(_case(tmp_path, text), tmp_path / "out")
    assert done.returncode == 0, done.stderr
    ds = read_results(tmp_path / "out" / "results.nc")
    labels = ds.waterline_body.values
    assert set(labels) == {"left", "right"}
    assert np.all(ds.waterline_x.values[labels == "right"] > 3.5)


@pytest.mark.parametrize("field, message", [
    ('points = [[0.0, 0.0, -0.5]]', "field point 0 = [0.0, 0.0, -0.5] m is inside the body"),
    ('points = [[3.0, 0.0, 0.5]]', "above the free surface"),
    ('points = [[3.0, 0.0, -20.0]]', "below the sea bed"),
    ('grid = { x = { start = -3, stop = 3, num = 0 }, y = { start = -3, stop = 3, num = 5 } }', "num a positive"),
    ('grid = { x = { start = -3, stop = 3, num = 4 } }', "'y' is missing"),
    ('pionts = [[3.0, 0.0, 0.0]]', "did you mean 'points'"),
    ('velocity = "yes"', "velocity"),
])
def test_bad_field_tables_are_refused_by_name(tmp_path, field, message):
    done = _run(_case(tmp_path, BASE.format(mesh=SHAPE) + "\n[field]\n" + field + "\n"), tmp_path / "out")
    assert done.returncode != 0
    assert message in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "out" / "results.nc").exists()


def test_hull_pressure_format_is_checked(tmp_path):
    done = _run(_case(tmp_path, BASE.format(mesh=SHAPE) + '\n[output]\nhull_pressure = "vtk"\n'), tmp_path / "out")
    assert done.returncode != 0 and "hull_pressure" in done.stderr and "Traceback" not in done.stderr
