"""The front door: ``import wavebody as wb``, FloatingBody, SolverOptions and wb.solve.

wb.solve is checked against the pieces it is built from (the solver, the statics, the RAOs and
the dataset builder called one by one), against exact values of the floating hemisphere (its
displaced mass and waterplane stiffness, its heave added mass at zero and infinite frequency,
Hulme 1982) and against the equations of motion its RAOs must satisfy.
"""

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import wavebody as wb
from wavebody.errors import CaseError, InputError

RHO, G = 1025.0, 9.81
RADIUS = 1.0
FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "meshes"


@pytest.fixture(scope="module")
def hemisphere():
    return wb.shapes.sphere(radius=RADIUS, center=(0, 0, 0), panels=300)


@pytest.fixture(scope="module")
def body(hemisphere):
    return wb.FloatingBody(hemisphere, mass="displaced", center_of_mass=(0, 0, -0.1),
                           radii_of_gyration=(0.6, 0.6, 0.6), name="hemisphere")


@pytest.fixture(scope="module")
def solved(body):
    omega = np.array([0.0, 1.0, 2.5, np.inf])
    return wb.solve(body, omega=omega, wave_direction=[0.0, 0.7], rho=RHO, g=G,
                    options=wb.SolverOptions(diagnostics=False))


def test_import_is_light_and_exports_the_front_door():
    code = ("import sys, wavebody as wb\n"
            "assert 'numba' not in sys.modules and 'xarray' not in sys.modules, 'heavy import'\n"
            "names = [getattr(wb, n) for n in wb.__all__]\n"
            "assert 'numba' not in sys.modules, 'numba imported by an export'\n"
            "print(' '.join(sorted(wb.__all__)))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == sorted(["FloatingBody", "solve", "read_mesh", "write_mesh", "shapes", "read_results",
                                         "Connection", "TabulatedMode", "FunctionMode", "Field",
                                         "write_results", "SolverOptions", "InputError"])
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        wb.nope  # noqa: B018


def test_input_error_is_a_value_error_and_case_error_an_input_error():
    assert issubclass(InputError, ValueError) and issubclass(CaseError, InputError)
    assert wb.InputError is InputError


def test_floating_body_defaults_and_frozen(hemisphere):
    b = wb.FloatingBody(hemisphere)
    assert b.rotation_center == (0.0, 0.0, 0.0) and b.name == "sphere" and b.mass is None
    assert b.dofs == ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
    assert "mass" in b.missing_for_rao
    b = wb.FloatingBody(hemisphere, mass=2000.0, center_of_mass=[0, 0, -0.2], dofs=["Heave", "Surge"],
                        free_floating=False)
    assert b.rotation_center == (0.0, 0.0, -0.2) and b.dofs == ("Surge", "Heave") and b.missing_for_rao is None
    b = wb.FloatingBody(hemisphere, mass=2000.0, center_of_mass=(0, 0, -0.2), rotation_center=(0, 0, 0))
    assert b.rotation_center == (0.0, 0.0, 0.0)
    assert "Roll, Pitch, Yaw need inertia" in b.missing_for_rao
    with pytest.raises(dataclasses.FrozenInstanceError):
        b.mass = 1.0
    inertia = np.diag([1.0, 2.0, 3.0])
    b = wb.FloatingBody(hemisphere, mass=1.0, center_of_mass=(0, 0, 0), inertia=inertia)
    inertia[0, 0] = 5.0  # the body keeps its own read-only copy
    assert b.inertia[0, 0] == 1.0 and not b.inertia.flags.writeable


def test_floating_body_takes_a_mesh_file_whole(tmp_path):
    meshfile = wb.read_mesh(FIXTURES / "hemisphere" / "hemisphere.gdf")
    b = wb.FloatingBody(meshfile, mass="displaced", center_of_mass=(0, 0, 0))
    assert b.mesh.nb_faces == meshfile.full_mesh().nb_faces
    assert b.statics(rho=RHO).volume == pytest.approx(2 / 3 * np.pi, rel=2e-2)


def test_solver_options_validated_and_shared_with_the_case_file():
    from wavebody.cli import case

    assert case.SolverOptions is wb.SolverOptions
    assert wb.SolverOptions(symmetry=["yz", "xz"]).symmetry == ("xz", "yz")
    assert wb.SolverOptions(symmetry=[]).symmetry == "none"
    for kwargs, text in [({"formulation": "sourc"}, "formulation = 'sourc': must be one of 'direct', 'source'"),
                         ({"linear_solver": "qr"}, "linear_solver = 'qr'"),
                         ({"symmetry": "rotation:1"}, "symmetry = 'rotation:1'"),
                         ({"irregular_frequency_removal": 1}, "irregular_frequency_removal = 1: must be True or False"),
                         ({"processes": 0}, "processes = 0: must be a positive integer"),
                         ({"processes": 2, "scheduler": "tcp://a:1"}, "not both")]:
        with pytest.raises(InputError, match=text.replace("(", r"\(")):
            wb.SolverOptions(**kwargs)
    assert wb.SolverOptions().solver_kwargs()["linear_solver"] == "auto"


def test_solve_equals_its_pieces(body, solved):
    """wb.solve is the solver, the statics, the RAOs and the builder called in that order."""
    from wavebody.body import compute_statics
    from wavebody.dataset.builder import build_dataset
    from wavebody.motion import rao_from_results
    from wavebody.sweep.driver import solve

    raw = solve(body.mesh, omega=solved.omega.values, wave_direction=solved.wave_direction.values, rho=RHO, g=G,
                rotation_center=body.rotation_center, diagnostics=False)
    statics = compute_statics(body.mesh, rho=RHO, g=G, rotation_center=body.rotation_center,
                              mass_properties=body.mass_properties)
    ref = build_dataset(raw, statics=statics, rao=rao_from_results(raw, statics))
    for name in ("added_mass", "radiation_damping", "excitation_force", "hydrostatic_stiffness", "inertia_matrix",
                 "rao"):
        np.testing.assert_array_equal(solved[name].values, ref[name].values, err_msg=name)
    assert solved.attrs["body_name"] == "hemisphere" and "rao_note" not in solved.attrs
    np.testing.assert_array_equal(solved.rotation_center.values, [0.0, 0.0, -0.1])


def test_solve_hemisphere_exact_values(solved):
    """Displaced mass rho 2/3 pi a^3, C33 = rho g pi a^2, and A33 at omega = 0 and inf (Hulme 1982:
    0.8310 and 0.5 of rho 2/3 pi a^3), on 288 panels: the inscribed polyhedron's volume is 1.5 % low,
    its waterplane 0.5 %, the two limits 0.6 % and 0.8 %."""
    m0 = RHO * 2 / 3 * np.pi * RADIUS**3
    assert float(solved.disp_mass) == pytest.approx(m0, rel=2e-2)
    c33 = float(solved.hydrostatic_stiffness.sel(influenced_dof="Heave", radiating_dof="Heave"))
    assert c33 == pytest.approx(RHO * G * np.pi * RADIUS**2, rel=1e-2)
    a33 = solved.added_mass.sel(influenced_dof="Heave", radiating_dof="Heave").values / m0
    assert a33[0] == pytest.approx(0.83095, rel=2e-2)
    assert a33[-1] == pytest.approx(0.5, rel=2e-2)


def test_solve_raos_satisfy_the_equations_of_motion(solved):
    """[-w^2 (M + A) - i w B + C] xi = F at each finite frequency and heading; heave 1 at omega = 0."""
    m, c = solved.inertia_matrix.values, solved.hydrostatic_stiffness.values
    for iw, w in enumerate(solved.omega.values):
        if not 0.0 < w < np.inf:
            continue
        lhs = -w * w * (m + solved.added_mass.values[iw]) - 1j * w * solved.radiation_damping.values[iw] + c
        for ib in range(solved.sizes["wave_direction"]):
            xi, f = solved.rao.values[iw, ib], solved.excitation_force.values[iw, ib]
            np.testing.assert_allclose(lhs @ xi, f, rtol=0, atol=1e-9 * np.abs(f).max())
    heave = list(solved.radiating_dof.values).index("Heave")
    assert abs(solved.rao.values[0, 0, heave]) == pytest.approx(1.0, rel=1e-9)


def test_solve_without_mass_gives_statics_and_a_note(hemisphere):
    ds = wb.solve(wb.FloatingBody(hemisphere, dofs=["Heave"]), omega=1.0, wave_direction=0.0,
                  options=wb.SolverOptions(diagnostics=False))
    assert "rao" not in ds and "hydrostatic_stiffness" in ds and "mass" in ds.attrs["rao_note"]
    assert list(ds.radiating_dof.values) == ["Heave"]


def test_the_results_carry_the_mesh_they_were_solved_on(hemisphere):
    from wavebody.sweep.driver import solve
    from wavebody.validation import mesh_digest

    raw = solve(hemisphere, omega=[1.0], dofs=["Heave"], diagnostics=False, check=False)
    assert raw.settings["mesh_digest"] == mesh_digest(hemisphere) != mesh_digest(hemisphere.translated((0.1, 0, 0)))


def test_readme_example_runs_as_pasted(tmp_path, monkeypatch):
    """The README's example, with fewer frequencies and panels (the same lines otherwise)."""
    monkeypatch.chdir(tmp_path)
    mesh = wb.shapes.sphere(radius=1.0, center=(0, 0, 0), panels=200)
    body = wb.FloatingBody(mesh, mass="displaced", center_of_mass=(0, 0, 0),
                           radii_of_gyration=(0.6, 0.6, 0.6), name="hemisphere")
    ds = wb.solve(body, omega=np.linspace(0.5, 4.0, 3), wave_direction=[0.0], water_depth=10.0)
    wb.write_results("hemisphere.nc", ds)
    back = wb.read_results("hemisphere.nc")
    heave = abs(back.rao.sel(radiating_dof="Heave")).values.ravel()
    np.testing.assert_allclose(heave, abs(ds.rao.sel(radiating_dof="Heave")).values.ravel())
    assert heave[0] > heave[-1] and np.all(np.isfinite(heave))
