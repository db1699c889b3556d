"""Tests of the case-file parser: every bad input gives a CaseError naming file, key and value."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from wavebody.cli.case import BodySpec, Case, ShapeSpec, load_case, loads_case
from wavebody.errors import CaseError

BODY = '[body]\nmesh = { shape = "sphere", radius = 1.0, panels = 100 }\n'
WAVES = "[waves]\nomega = [0.5, 1.0]\n"
BASE = BODY + WAVES


def write(tmp_path: Path, text: str, name: str = "case.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def shape_case(mesh: str, env: str = "") -> str:
    return env + f"[body]\nmesh = {mesh}\n" + WAVES


def waves_case(lines: str) -> str:
    return BODY + "[waves]\n" + lines + "\n"


# (case-file text, message it must produce: "case.toml: " + this)
BAD_CASES = [
    ("[environment]\ndepth = -3.0\n" + BASE, "[environment] depth = -3.0: must be positive or inf"),
    ("[environment]\ndepth = nan\n" + BASE, "[environment] depth = nan: must be a number, not nan"),
    ("[environment]\nrho = 0\n" + BASE, "[environment] rho = 0: must be positive and finite"),
    ('[environment]\ng = "9.81"\n' + BASE, '[environment] g = "9.81": must be a number'),
    ("[environment]\ndept = 3.0\n" + BASE,
     "[environment] unknown key 'dept' (allowed: depth, rho, g); did you mean 'depth'?"),
    ("[envronment]\ndepth = 3.0\n" + BASE,
     "unknown section [envronment] (allowed: [environment], [body], [waves], [solver], [output], [field], "
     "[connection], [system]); did you mean [environment]?"),
    ("depth = 3.0\n" + BASE, "unknown top-level key 'depth' = 3.0 (keys belong in one of the sections"),
    (BODY, "missing section [waves]"),
    (WAVES, "missing section [body]"),
    ("[body]\n" + WAVES, "[body] missing key 'mesh' (a mesh file name, or a built-in shape"),
    ('[body]\nmesh = "missing.gdf"\n' + WAVES, '[body] mesh = "missing.gdf": file not found (looked for '),
    ("[body]\nmesh = 3\n" + WAVES, "[body] mesh = 3: must be a mesh file name or a built-in shape table"),
    (shape_case('{ shape = "spehre", radius = 1.0 }'),
     "[body] mesh.shape = \"spehre\": unknown shape (allowed: sphere, vertical_cylinder, box); "
     "did you mean 'sphere'?"),
    (shape_case("{ radius = 1.0 }"), "[body] mesh = { radius = 1.0 }: a built-in shape needs a key 'shape'"),
    (shape_case('{ shape = "sphere", radius = 1.0, height = 2.0 }'),
     "[body] unknown key 'mesh.height' (allowed: shape, radius, center, panels, clustering)"),
    (shape_case('{ shape = "sphere" }'), "[body] missing key 'mesh.radius' (a sphere needs: radius)"),
    (shape_case('{ shape = "sphere", radius = -1 }'), "[body] mesh.radius = -1: must be positive and finite"),
    (shape_case('{ shape = "sphere", radius = 1.0, panels = 10.5 }'),
     "[body] mesh.panels = 10.5: must be a positive integer"),
    (shape_case('{ shape = "sphere", radius = 1.0, panels = 0 }'),
     "[body] mesh.panels = 0: must be a positive integer"),
    (shape_case('{ shape = "sphere", radius = 1.0, center = [0, 0] }'),
     "[body] mesh.center = [0, 0]: must be a list of 3 numbers (m)"),
    (shape_case('{ shape = "sphere", radius = 1.0, clustering = "yes" }'),
     '[body] mesh.clustering = "yes": must be true or false'),
    (shape_case('{ shape = "box", size = [1.0, -2.0, 1.0] }'),
     "[body] mesh.size = [1.0, -2.0, 1.0]: must be a list of 3 positive numbers (m)"),
    (shape_case('{ shape = "vertical_cylinder", radius = 1.0, length = 2.0, draft = 1.0 }'),
     "a vertical_cylinder needs either 'length' (with 'center') or 'draft', not both"),
    (shape_case('{ shape = "vertical_cylinder", radius = 1.0 }'),
     "a vertical_cylinder needs either 'length' (with 'center') or 'draft'"),
    (shape_case('{ shape = "vertical_cylinder", radius = 1.0, draft = 2.0, bottom = false }'),
     "[body] mesh.bottom = false: an open column (bottom = false) needs 'draft' equal to the water depth "
     "([environment] depth = inf)"),
    (shape_case('{ shape = "sphere", radius = 1.0, center = [0, 0, 2] }'),
     "the body lies entirely above the free surface z = 0"),
    (shape_case('{ shape = "sphere", radius = 2.0 }', env="[environment]\ndepth = 1.0\n"),
     "the body reaches z = -2 m, below the sea bed (z = -1 m)"),
    (BODY + 'dofs = ["Surge", "heave"]\n' + WAVES,
     '[body] dofs = ["Surge", "heave"]: unknown DOF "heave" (allowed: Surge, Sway, Heave, Roll, Pitch, Yaw); '
     "did you mean 'Heave'?"),
    (BODY + 'dofs = ["Yawn"]\n' + WAVES, "unknown DOF \"Yawn\" (allowed: Surge, Sway, Heave, Roll, Pitch, Yaw); "
                                          "did you mean 'Yaw'?"),
    (BODY + 'dofs = ["Roll", "Roll"]\n' + WAVES, "[body] dofs = [\"Roll\", \"Roll\"]: DOF 'Roll' appears twice"),
    (BODY + "dofs = []\n" + WAVES, "[body] dofs = []: must be a non-empty list of DOF names"),
    (BODY + 'mass = "heavy"\n' + WAVES, '[body] mass = "heavy": must be a mass in kg or "displaced"'),
    (BODY + "mass = true\n" + WAVES, '[body] mass = true: must be a mass in kg or "displaced"'),
    (BODY + "mass = -5\n" + WAVES, "[body] mass = -5: must be positive and finite"),
    (BODY + "center_of_mass = [0, 0, inf]\n" + WAVES,
     "[body] center_of_mass = [0, 0, inf]: must be a list of 3 numbers, all finite (m)"),
    (BODY + "inertia = [1, 2, 3]\n" + WAVES, "[body] inertia = [1, 2, 3]: must be a 3 x 3 matrix of numbers"),
    (BODY + "inertia = [[1, 2, 0], [0, 1, 0], [0, 0, 1]]\n" + WAVES, "must be symmetric"),
    (BODY + "inertia = [[-1, 0, 0], [0, 1, 0], [0, 0, 1]]\n" + WAVES,
     "diagonal entries (kg m^2) must be non-negative"),
    (BODY + "inertia = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\nradii_of_gyration = [1, 1, 1]\n" + WAVES,
     "[body] give either 'inertia' or 'radii_of_gyration', not both"),
    (BODY + "radii_of_gyration = [1, -1, 1]\n" + WAVES,
     "[body] radii_of_gyration = [1, -1, 1]: must be a list of 3 non-negative numbers (m)"),
    (BODY + "[waves]\ndirections = [0.0]\n",
     "[waves] missing key 'omega' (give the frequencies as one of: omega (rad/s), period (s), nu)"),
    (waves_case("omega = [1.0]\nperiod = [6.0]"),
     "[waves] give the frequencies as only one of omega, period, nu (got omega, period)"),
    (waves_case("omega = [-1.0]"), "[waves] omega = [-1.0]: values must be >= 0 (rad/s); got -1.0"),
    (waves_case('omega = "fast"'), '[waves] omega = "fast": must be a list of numbers (rad/s)'),
    (waves_case('omega = [1.0, "2"]'), '[waves] omega = [1.0, "2"]: must be a list of numbers (rad/s), '
                                       'or { start, stop, num }; got "2"'),
    (waves_case("omega = [1.0, 1.0]"), "[waves] omega = [1.0, 1.0]: values must be distinct (1 rad/s appears twice)"),
    (waves_case("omega = { start = 0.1, stop = 1.0 }"),
     "[waves] missing key 'omega.num' (a range needs: start, stop, num)"),
    (waves_case("omega = { start = 0.1, stop = 1.0, num = 0 }"), "[waves] omega.num = 0: must be a positive integer"),
    (waves_case("omega = { start = 0.1, stop = 1.0, num = 3, step = 2 }"),
     "[waves] unknown key 'omega.step' (allowed: start, stop, num)"),
    (waves_case("omega = { start = 0.1, stop = inf, num = 3 }"), "[waves] omega.stop = inf: must be finite"),
    (waves_case("period = [-2.0]"), "[waves] period = [-2.0]: values must be >= 0 (s); got -2.0"),
    (waves_case("nu = { start = 0.1, stop = 3.0, num = 10 }"),
     "[waves] missing key 'length_scale' (nu = omega^2 a / g needs the length a, in m)"),
    (waves_case("nu = [0.5]\nlength_scale = 0.0"), "[waves] length_scale = 0.0: must be positive and finite"),
    (waves_case('omega = [1.0]\ndirections = ["north"]'),
     '[waves] directions = ["north"]: must be a list of finite numbers (degrees); got "north"'),
    (waves_case("omega = [1.0]\ndirections = [0, 0]"),
     "[waves] directions = [0, 0]: values must be distinct (0 degrees appears twice)"),
    (waves_case("omega = [1.0]\nheading = [0]"),
     "[waves] unknown key 'heading' (allowed: omega, period, nu, directions, length_scale)"),
    (BASE + '[solver]\nformulation = "sauce"\n',
     "[solver] formulation = \"sauce\": must be one of: direct, source; did you mean 'source'?"),
    (BASE + '[solver]\nirregular_frequency_removal = "yes"\n',
     '[solver] irregular_frequency_removal = "yes": must be true or false'),
    (BASE + '[solver]\nsymmetry = ["xy"]\n',
     '[solver] symmetry = ["xy"]: must be "auto", "none", or a list of mirror planes among "xz", "yz"'),
    (BASE + "[solver]\nsymetry = \"auto\"\n",
     "[solver] unknown key 'symetry' (allowed: formulation, irregular_frequency_removal, symmetry, scheduler, "
     "processes, linear_solver); "
     "did you mean 'symmetry'?"),
    (BASE + '[solver]\nlinear_solver = "gmress"\n',
     "[solver] linear_solver = \"gmress\": must be one of: auto, lu, gmres; did you mean 'gmres'?"),
    (BASE + '[output]\nformats = ["hdf5"]\n',
     '[output] formats = ["hdf5"]: unknown format "hdf5" (allowed: netcdf, wamit, csv)'),
    (BASE + '[output]\nformats = ["netCDF"]\n', "did you mean 'netcdf'?"),
    (BASE + "[output]\nplots = 1\n", "[output] plots = 1: must be true or false"),
    (BASE + "[output]\ndirectory = 3\n", "[output] directory = 3: must be a directory name"),
    ("[body\nmesh = 3\n", "invalid TOML: "),
]


@pytest.mark.parametrize("text, message", BAD_CASES, ids=[f"bad{i:02d}" for i in range(len(BAD_CASES))])
def test_bad_case(tmp_path, monkeypatch, text, message):
    monkeypatch.chdir(tmp_path)
    write(tmp_path, text)
    with pytest.raises(CaseError) as info:
        load_case("case.toml")
    assert str(info.value).startswith("case.toml: ")
    assert message in str(info.value), str(info.value)


def test_many_bad_cases():
    assert len(BAD_CASES) >= 15


def test_missing_file_and_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(CaseError, match=r"^nope\.toml: no such case file$"):
        load_case("nope.toml")
    (tmp_path / "dir.toml").mkdir()
    with pytest.raises(CaseError, match="is a directory"):
        load_case("dir.toml")


def test_defaults(tmp_path):
    case = load_case(write(tmp_path, BASE))
    assert case.environment.depth == math.inf
    assert case.environment.rho == 1025.0 and case.environment.g == 9.81
    assert case.body.dofs == ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
    assert case.body.mass is None and case.body.center_of_mass is None and case.body.inertia is None
    assert case.body.effective_rotation_center == (0.0, 0.0, 0.0)
    assert case.waves.directions == (0.0,) and case.waves.length_scale == 1.0
    assert case.solver.formulation == "direct"
    assert case.solver.irregular_frequency_removal is True and case.solver.symmetry == "auto"
    assert case.output.directory == tmp_path / "results"
    assert case.output.formats == ("netcdf",) and case.output.plots is False
    assert case.source == tmp_path / "case.toml"
    assert case.body.mesh == ShapeSpec("sphere", (("radius", 1.0), ("panels", 100)))
    assert case.body.mesh.kwargs == {"radius": 1.0, "panels": 100}


def test_full_case(tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "hull.gdf").write_text("dummy")
    text = """
[environment]
depth = 20
rho = 1000.0
g = 9.80665

[body]
mesh = "meshes/hull.gdf"
mass = "displaced"
center_of_mass = [0.0, 0.0, -0.5]
inertia = [[1.0, 0, 0], [0, 2.0, 0], [0, 0, 3.0]]
dofs = ["Pitch", "Heave", "Surge"]

[waves]
period = [6.283185307179586, inf, 0.0]
directions = [0.0, 90, -45.0]
length_scale = 2.0

[solver]
formulation = "source"
irregular_frequency_removal = false
symmetry = ["yz", "xz"]
linear_solver = "gmres"

[output]
directory = "out/run1"
formats = ["csv", "netcdf"]
plots = true
"""
    case = load_case(write(tmp_path, text))
    assert case.environment.depth == 20.0 and isinstance(case.environment.depth, float)
    assert case.body.mesh == tmp_path / "meshes" / "hull.gdf"
    assert case.body.mass == "displaced"
    assert case.solver.linear_solver == "gmres"
    assert case.body.center_of_mass == (0.0, 0.0, -0.5)
    assert case.body.effective_rotation_center == (0.0, 0.0, -0.5)
    assert case.body.inertia == ((1.0, 0.0, 0.0), (0.0, 2.0, 0.0), (0.0, 0.0, 3.0))
    assert case.body.dofs == ("Surge", "Heave", "Pitch")  # canonical order
    assert case.waves.omega == pytest.approx((1.0, 0.0, math.inf))
    np.testing.assert_allclose(case.waves.directions, np.deg2rad([0.0, 90.0, -45.0]))
    assert case.waves.length_scale == 2.0
    assert case.solver.formulation == "source" and case.solver.irregular_frequency_removal is False
    assert case.solver.symmetry == ("xz", "yz")
    assert case.output.directory == tmp_path / "out" / "run1"
    assert case.output.formats == ("netcdf", "csv") and case.output.plots is True


def test_mesh_path_is_relative_to_case_file(tmp_path, monkeypatch):
    sub = tmp_path / "cases"
    sub.mkdir()
    (sub / "hull.gdf").write_text("dummy")
    write(sub, '[body]\nmesh = "hull.gdf"\n' + WAVES)
    monkeypatch.chdir(tmp_path)
    case = load_case("cases/case.toml")
    assert case.body.mesh == (sub / "hull.gdf").resolve()
    # and a path relative to the working directory only is not found
    (tmp_path / "only_here.gdf").write_text("dummy")
    write(sub, '[body]\nmesh = "only_here.gdf"\n' + WAVES)
    with pytest.raises(CaseError, match="file not found"):
        load_case("cases/case.toml")


def test_omega_forms(tmp_path):
    case = loads_case(waves_case("omega = { start = 0.2, stop = 1.0, num = 5 }"))
    assert case.waves.omega == pytest.approx((0.2, 0.4, 0.6, 0.8, 1.0))
    case = loads_case(waves_case("omega = [0.0, 1.5, inf]"))
    assert case.waves.omega == (0.0, 1.5, math.inf)
    case = loads_case(waves_case("omega = 2.0"))
    assert case.waves.omega == (2.0,)
    case = loads_case(waves_case("omega = { start = 1.0, stop = 1.0, num = 1 }"))
    assert case.waves.omega == (1.0,)


def test_nu_conversion():
    case = loads_case("[environment]\ng = 9.8\n" + waves_case("nu = { start = 0.1, stop = 3.0, num = 4 }\n"
                                                             "length_scale = 2.0"))
    nu = np.linspace(0.1, 3.0, 4)
    np.testing.assert_allclose(case.waves.omega, np.sqrt(nu * 9.8 / 2.0), rtol=1e-15)
    omega = np.array(case.waves.omega)
    np.testing.assert_allclose(omega**2 * 2.0 / 9.8, nu, rtol=1e-14)
    case = loads_case(waves_case("nu = [0.5, inf]\nlength_scale = 1.0"))
    assert case.waves.omega[1] == math.inf


def test_period_range():
    case = loads_case(waves_case("period = { start = 2.0, stop = 10.0, num = 3 }"))
    np.testing.assert_allclose(case.waves.omega, 2 * np.pi / np.array([2.0, 6.0, 10.0]))


def test_shapes_accepted():
    ok = [
        '{ shape = "sphere", radius = 1.0, center = [0, 0, -0.5], panels = 500, clustering = true }',
        '{ shape = "vertical_cylinder", radius = 1.0, center = [0, 0, -1.0], length = 1.5, panels = 300 }',
        '{ shape = "vertical_cylinder", radius = 1.0, draft = 0.5 }',
        '{ shape = "box", size = [2.0, 1.0, 1.0], center = [0, 0, 0], panels = 400 }',
    ]
    for mesh in ok:
        case = loads_case(shape_case(mesh))
        assert isinstance(case.body.mesh, ShapeSpec)
    case = loads_case(shape_case('{ shape = "vertical_cylinder", radius = 1.0, draft = 10.0, bottom = false }',
                                 env="[environment]\ndepth = 10.0\n"))
    assert case.body.mesh.kwargs == {"radius": 1.0, "draft": 10.0, "bottom": False}


def test_message_without_file():
    with pytest.raises(CaseError, match=r"^<case>: \[environment\] depth = -1: must be positive or inf$"):
        loads_case("[environment]\ndepth = -1\n" + BASE)
    with pytest.raises(CaseError, match=r"^my.toml: "):
        loads_case("[environment]\ndepth = -1\n" + BASE, source="my.toml")


def test_records_are_frozen():
    case = loads_case(BASE)
    assert isinstance(case, Case) and isinstance(case.body, BodySpec)
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.environment.depth = 1.0  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.waves = None  # type: ignore[misc]


def test_radii_of_gyration_and_rotation_center():
    case = loads_case(BODY + "mass = 1000.0\ncenter_of_mass = [0, 0, -0.3]\nrotation_center = [0, 0, 0]\n"
                             "radii_of_gyration = [0.5, 0.5, 0.7]\n" + WAVES)
    assert case.body.mass == 1000.0
    assert case.body.radii_of_gyration == (0.5, 0.5, 0.7)
    assert case.body.effective_rotation_center == (0.0, 0.0, 0.0)
