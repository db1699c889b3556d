"""Tests of the hull-pressure files (.vtu per frequency, time series, .pvd): values read back with
meshio, cell types and order, field data, point data, the collection's XML, errors and atomicity."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from wavebody.errors import InputError
from wavebody.io.results import vtu
from wavebody.mesh.mesh import Mesh
from wavebody.mesh.shapes import sphere

meshio = pytest.importorskip("meshio")


def _interleaved() -> Mesh:
    """Quad, triangle (repeated last vertex), quad, degenerate quad (repeated first vertex): a strip
    along x of unit squares and half squares."""
    v = np.array([[x, y, -1.0] for x in range(5) for y in (0.0, 1.0)])  # vertex 2x + (y)
    faces = [
        [0, 2, 3, 1],        # quad
        [2, 4, 5, 5],        # triangle, WAMIT style
        [4, 6, 7, 5],        # quad
        [6, 6, 8, 9],        # degenerate quad: a triangle 6, 8, 9
    ]
    return Mesh(v, np.array(faces), name="strip")


def _pressures(n_omega: int, n_panels: int, seed: int = 3) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)

    def one():
        return rng.normal(size=(n_omega, n_panels)) + 1j * rng.normal(size=(n_omega, n_panels))

    return {"pressure_total_beta0": one(), "pressure_radiation_Heave": one()}


def _cell_values(m, name: str) -> np.ndarray:
    return np.concatenate(m.cell_data[name])


def test_one_file_per_frequency_with_parts_and_field_data(tmp_path):
    hull = sphere(radius=1.0, panels=100)
    omega = np.array([0.0, 0.7, np.inf])
    p = _pressures(omega.size, hull.nb_faces)
    paths = vtu.write_hull_pressure(tmp_path, hull, p, omega)
    assert [f.name for f in paths] == ["hull_pressure_000.vtu", "hull_pressure_001.vtu", "hull_pressure_002.vtu",
                                       "hull_pressure.pvd"]
    for k, path in enumerate(paths[:-1]):
        m = meshio.read(path)
        np.testing.assert_allclose(m.points, hull.vertices)
        assert float(m.field_data["omega"][0]) == omega[k]
        assert float(m.field_data["period"][0]) == [np.inf, 2 * np.pi / 0.7, 0.0][k]
        order = _cell_values(m, "panel_index")
        np.testing.assert_array_equal(order, np.arange(hull.nb_faces))
        for name, value in p.items():
            np.testing.assert_allclose(_cell_values(m, f"{name}_re"), value[k].real)
            np.testing.assert_allclose(_cell_values(m, f"{name}_im"), value[k].imag)
            np.testing.assert_allclose(_cell_values(m, f"{name}_abs"), np.abs(value[k]))
        assert not m.point_data


def test_cell_types_counts_and_panel_order(tmp_path):
    hull = sphere(radius=1.0, panels=100)
    n_tri = int(np.count_nonzero(hull.is_triangle))
    assert 0 < n_tri < hull.nb_faces
    m = meshio.read(vtu.write_hull_pressure(tmp_path, hull, _pressures(1, hull.nb_faces), 1.0)[0])
    counts = {}
    for block in m.cells:
        counts[block.type] = counts.get(block.type, 0) + len(block.data)
    assert counts == {"triangle": n_tri, "quad": hull.nb_faces - n_tri}


def test_interleaved_and_degenerate_panels_keep_their_order(tmp_path):
    strip = _interleaved()
    p = {"p": np.array([[1.0, 2.0, 3.0, 4.0]]) + 0j}
    m = meshio.read(vtu.write_hull_pressure(tmp_path, strip, p, [1.0])[0])
    assert [b.type for b in m.cells] == ["quad", "triangle", "quad", "triangle"]
    assert m.cells[1].data.tolist() == [[2, 4, 5]]
    assert m.cells[3].data.tolist() == [[6, 8, 9]]
    np.testing.assert_array_equal(_cell_values(m, "p_re"), [1.0, 2.0, 3.0, 4.0])
    np.testing.assert_array_equal(_cell_values(m, "panel_index"), [0, 1, 2, 3])


def test_point_data_is_the_area_weighted_average():
    strip = _interleaved()
    values = np.array([1.0, 2.0, 3.0, 4.0])
    avg = vtu.vertex_average(strip, values)
    # vertex 4 is shared by the triangle (area 0.5) and the quad at x = 2 (area 1)
    assert avg[4] == pytest.approx((0.5 * 2.0 + 1.0 * 3.0) / 1.5)
    assert avg[5] == pytest.approx((0.5 * 2.0 + 1.0 * 3.0) / 1.5)
    assert avg[0] == pytest.approx(1.0)
    assert avg[2] == pytest.approx((1.0 * 1.0 + 0.5 * 2.0) / 1.5)
    assert avg[6] == pytest.approx((1.0 * 3.0 + 0.5 * 4.0) / 1.5)
    assert avg[8] == pytest.approx(4.0)
    # columns are averaged independently, complex values too
    two = vtu.vertex_average(strip, np.stack([values, 1j * values], axis=1))
    np.testing.assert_allclose(two[:, 1], 1j * avg)


def test_vertex_without_panel_is_nan():
    v = np.array([[0, 0, -1], [1, 0, -1], [1, 1, -1], [0, 1, -1], [5, 5, -1.0]])
    m = Mesh(v, np.array([[0, 1, 2, 3]]))
    avg = vtu.vertex_average(m, np.array([2.0]))
    assert np.isnan(avg[4]) and np.all(avg[:4] == 2.0)


def test_point_data_written_on_request(tmp_path):
    hull = sphere(radius=1.0, panels=100)
    p = _pressures(1, hull.nb_faces)
    m = meshio.read(vtu.write_hull_pressure(tmp_path, hull, p, 1.0, point_data=True)[0])
    name = "pressure_total_beta0"
    expected = vtu.vertex_average(hull, p[name][0])
    np.testing.assert_allclose(m.point_data[f"{name}_re"], expected.real)
    np.testing.assert_allclose(m.point_data[f"{name}_im"], expected.imag)
    # |p| averaged, not |average of p|
    np.testing.assert_allclose(m.point_data[f"{name}_abs"], vtu.vertex_average(hull, np.abs(p[name][0])))
    assert "panel_index" not in m.point_data


def _pvd(path) -> list[tuple[float, str]]:
    root = ET.parse(path).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection"
    (collection,) = list(root)
    assert collection.tag == "Collection"
    return [(float(d.get("timestep")), d.get("file")) for d in collection.findall("DataSet")]


def test_frequency_collection_names_the_files(tmp_path):
    hull = sphere(radius=1.0, panels=60)
    paths = vtu.write_hull_pressure(tmp_path / "out", hull, _pressures(2, hull.nb_faces), [0.5, 1.0],
                                    stem="hp")
    entries = _pvd(paths[-1])
    assert entries == [(0.0, "hp_000.vtu"), (1.0, "hp_001.vtu")]
    for _, name in entries:
        assert (tmp_path / "out" / name).is_file()


def test_time_series_over_one_period(tmp_path):
    hull = sphere(radius=1.0, panels=60)
    omega = np.array([0.5, 2.0])
    p = _pressures(2, hull.nb_faces)
    n = 8
    paths = vtu.write_hull_pressure_time_series(tmp_path, hull, p, omega, index=1, n_steps=n, point_data=True)
    assert len(paths) == n + 1 and paths[-1].name == "hull_pressure_time.pvd"
    period = 2 * np.pi / 2.0
    entries = _pvd(paths[-1])
    np.testing.assert_allclose([t for t, _ in entries], np.arange(n) * period / n)
    assert [f for _, f in entries] == [f"hull_pressure_time_{j:03d}.vtu" for j in range(n)]
    for t, name in entries:
        m = meshio.read(tmp_path / name)
        assert float(m.field_data["time"][0]) == pytest.approx(t)
        assert float(m.field_data["omega"][0]) == 2.0
        assert float(m.field_data["period"][0]) == pytest.approx(period)
        for key, value in p.items():
            expected = (value[1] * np.exp(-1j * 2.0 * t)).real
            np.testing.assert_allclose(_cell_values(m, key), expected, atol=1e-12)
            np.testing.assert_allclose(m.point_data[key], vtu.vertex_average(hull, expected), atol=1e-12)
    # a quarter period on: Re[p exp(-i pi/2)] = Im p
    m = meshio.read(tmp_path / entries[2][1])
    np.testing.assert_allclose(_cell_values(m, "pressure_total_beta0"), p["pressure_total_beta0"][1].imag,
                               atol=1e-12)


def test_time_series_of_a_single_frequency_needs_no_index(tmp_path):
    hull = sphere(radius=1.0, panels=60)
    p = {"p": np.ones(hull.nb_faces, dtype=complex)}
    paths = vtu.write_hull_pressure_time_series(tmp_path, hull, p, 1.0, n_steps=2)
    m = meshio.read(paths[1])
    np.testing.assert_allclose(_cell_values(m, "p"), np.cos(np.pi))  # half a period


@pytest.mark.parametrize("shape", [(2, 5), (3, 60), (60,)])
def test_mismatched_shape_is_an_input_error(tmp_path, shape):
    hull = sphere(radius=1.0, panels=60)
    n = hull.nb_faces
    shape = tuple(n if s == 60 else s for s in shape)
    with pytest.raises(InputError, match=r"pressure 'bad' has shape .* expected \(n_omega, n_panels\)"):
        vtu.write_hull_pressure(tmp_path, hull, {"bad": np.zeros(shape, dtype=complex)}, [0.5, 1.0])
    assert not list(tmp_path.iterdir())


def test_argument_errors(tmp_path):
    hull = sphere(radius=1.0, panels=60)
    p = _pressures(2, hull.nb_faces)
    with pytest.raises(InputError, match="pass index="):
        vtu.write_hull_pressure_time_series(tmp_path, hull, p, [0.5, 1.0])
    with pytest.raises(InputError, match="index = 2"):
        vtu.write_hull_pressure_time_series(tmp_path, hull, p, [0.5, 1.0], index=2)
    with pytest.raises(InputError, match="finite frequency"):
        vtu.write_hull_pressure_time_series(tmp_path, hull, p, [0.0, 1.0], index=0)
    with pytest.raises(InputError, match="n_steps"):
        vtu.write_hull_pressure_time_series(tmp_path, hull, p, [0.5, 1.0], index=0, n_steps=0)
    with pytest.raises(InputError, match="omega"):
        vtu.write_hull_pressure(tmp_path, hull, p, [-1.0, 1.0])
    with pytest.raises(InputError, match="non-empty mapping"):
        vtu.write_hull_pressure(tmp_path, hull, {}, [0.5, 1.0])
    with pytest.raises(InputError, match="Mesh"):
        vtu.write_hull_pressure(tmp_path, hull.vertices, p, [0.5, 1.0])
    with pytest.raises(InputError, match="stem"):
        vtu.write_hull_pressure(tmp_path, hull, p, [0.5, 1.0], stem="a/b")
    with pytest.raises(InputError, match="panel_index"):
        vtu.write_hull_pressure_time_series(tmp_path, hull, {"panel_index": p["pressure_total_beta0"]},
                                            [0.5, 1.0], index=1)
    assert not list(tmp_path.iterdir())


def test_panel_that_is_no_polygon_is_refused():
    v = np.array([[0, 0, -1], [1, 0, -1], [1, 1, -1], [0, 1, -1.0]])
    bowtie = Mesh(v, np.array([[0, 1, 0, 2]]), name="odd")
    with pytest.raises(InputError, match="mesh 'odd': panel 0"):
        vtu.panel_cells(bowtie)


def test_failed_write_leaves_no_partial_set(tmp_path, monkeypatch):
    hull = sphere(radius=1.0, panels=60)
    p = _pressures(3, hull.nb_faces)
    old = tmp_path / "hull_pressure_000.vtu"
    old.write_text("previous run")
    calls = {"n": 0}
    real = meshio.write

    def failing(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 2:
            raise OSError("disk full")
        return real(*args, **kwargs)

    monkeypatch.setattr(meshio, "write", failing)
    with pytest.raises(OSError, match="disk full"):
        vtu.write_hull_pressure(tmp_path, hull, p, [0.5, 1.0, 1.5])
    assert sorted(os.listdir(tmp_path)) == ["hull_pressure_000.vtu"]  # no temporary file, no .pvd
    assert old.read_text() == "previous run"


def test_files_open_in_vtk(tmp_path):
    """VTK's own XML readers (those ParaView uses) read the cells, arrays and field data."""
    vtk = pytest.importorskip("vtkmodules.vtkIOXML")
    hull = sphere(radius=1.0, panels=100)
    p = _pressures(1, hull.nb_faces)
    path = vtu.write_hull_pressure(tmp_path, hull, p, [0.0], point_data=True)[0]
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    assert grid.GetNumberOfCells() == hull.nb_faces
    assert grid.GetNumberOfPoints() == hull.nb_vertices
    cells = grid.GetCellData()
    values = cells.GetArray("pressure_total_beta0_im")
    got = np.array([values.GetValue(i) for i in range(hull.nb_faces)])
    np.testing.assert_allclose(got, p["pressure_total_beta0"][0].imag)
    types = {grid.GetCellType(i) for i in range(hull.nb_faces)}
    assert types == {5, 9}  # VTK_TRIANGLE, VTK_QUAD
    field = grid.GetFieldData()
    assert field.GetArray("period").GetValue(0) == np.inf
    assert field.GetArray("omega").GetValue(0) == 0.0
    assert grid.GetPointData().GetArray("pressure_total_beta0_re") is not None
