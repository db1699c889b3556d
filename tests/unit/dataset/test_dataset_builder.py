"""Tests of build_dataset: coordinates, variables, attributes, limits omega = 0 and inf."""

from __future__ import annotations

import numpy as np
import pytest

import wavebody
from wavebody.bem.results import RawResults
from wavebody.dataset.builder import build_dataset, netcdf_safe_attrs
from wavebody.dataset.schema import SCHEMA, validate_dataset
from wavebody.waves.dispersion import wavenumber


def test_built_dataset_is_valid(raw_factory):
    validate_dataset(build_dataset(raw_factory()))


def test_coordinates_and_limits(raw_factory):
    ds = build_dataset(raw_factory(), length_scale=2.0)
    omega = ds.omega.values
    np.testing.assert_array_equal(omega, [0.0, 0.5, 1.0, np.inf])
    np.testing.assert_allclose(ds.period.values[1:3], 2 * np.pi / omega[1:3])
    assert ds.period.values[0] == np.inf and ds.period.values[-1] == 0.0
    np.testing.assert_array_equal(ds.wavenumber.values, omega**2 / 9.81)
    assert ds.wavelength.values[0] == np.inf and ds.wavelength.values[-1] == 0.0
    np.testing.assert_allclose(ds.wavelength.values[1:3], 2 * np.pi * 9.81 / omega[1:3] ** 2)
    np.testing.assert_array_equal(ds.nu.values, omega**2 * 2.0 / 9.81)
    for name in ("period", "wavenumber", "wavelength", "nu"):
        assert ds[name].dims == ("omega",)
    assert list(ds.radiating_dof.values) == ["Surge", "Heave", "Pitch"]
    assert list(ds.influenced_dof.values) == ["Surge", "Heave", "Pitch"]
    assert ds.radiating_dof.dtype.kind == "U"
    assert list(ds.space_coordinate.values) == ["x", "y", "z"]
    np.testing.assert_array_equal(ds.wave_direction.values, [0.0, np.pi / 2])
    assert float(ds.g) == 9.81 and float(ds.rho) == 1025.0 and float(ds.water_depth) == np.inf
    np.testing.assert_array_equal(ds.rotation_center.values, [0.0, 0.0, -0.2])
    assert ds.rotation_center.dims == ("space_coordinate",)
    for name in ("g", "rho", "water_depth", "rotation_center"):
        assert name in ds.coords


def test_finite_depth_wavenumber(raw_factory):
    ds = build_dataset(raw_factory(omega=(0.3, 0.8), water_depth=5.0))
    np.testing.assert_array_equal(ds.wavenumber.values, wavenumber(np.array([0.3, 0.8]), 5.0, 9.81))
    assert float(ds.water_depth) == 5.0


def test_variables(raw_factory):
    raw = raw_factory()
    ds = build_dataset(raw)
    np.testing.assert_array_equal(ds.added_mass.values, raw.added_mass)
    np.testing.assert_array_equal(ds.radiation_damping.values, raw.radiation_damping)
    np.testing.assert_array_equal(ds.Froude_Krylov_force.values, raw.froude_krylov_force)
    np.testing.assert_array_equal(ds.diffraction_force.values, raw.diffraction_force)
    np.testing.assert_array_equal(ds.excitation_force.values, raw.excitation_force)
    np.testing.assert_array_equal(ds.haskind_excitation_force.values, raw.haskind_excitation_force)
    assert ds.added_mass.dims == ("omega", "influenced_dof", "radiating_dof")
    assert ds.excitation_force.dims == ("omega", "wave_direction", "influenced_dof")
    assert ds.excitation_force.dtype.kind == "c"
    assert np.all(np.isnan(ds.excitation_force.values[[0, -1]]))
    # entry (i, j): load in DOF i due to motion in DOF j
    assert ds.added_mass.sel(influenced_dof="Heave", radiating_dof="Pitch").values[1] == raw.added_mass[1, 1, 2]


def test_every_entry_has_units_and_long_name(raw_factory):
    ds = build_dataset(raw_factory())
    by_name = {e.name: e for e in SCHEMA}
    for name, var in ds.variables.items():
        assert var.attrs["units"] == by_name[name].units
        assert var.attrs["long_name"] == by_name[name].long_name


def test_global_attributes(raw_factory):
    settings = {"formulation": "source", "quadrature": {"order": 2, "adaptive": True}, "tolerances": (1e-3, 1e-4),
                "method": None, "names": ["a", "b"]}
    ds = build_dataset(raw_factory(settings=settings), length_scale=1.5)
    assert ds.attrs["nb_panels"] == 123
    assert ds.attrs["wavebody_version"] == wavebody.__version__
    assert ds.attrs["convention"] == "exp(-i omega t)"
    assert ds.attrs["length_scale"] == 1.5
    assert ds.attrs["solver_formulation"] == "source"
    assert ds.attrs["solver_quadrature_order"] == 2
    assert ds.attrs["solver_quadrature_adaptive"] == "true"
    np.testing.assert_array_equal(ds.attrs["solver_tolerances"], [1e-3, 1e-4])
    assert ds.attrs["solver_method"] == "none"
    assert ds.attrs["solver_names"] == "a, b"
    for value in ds.attrs.values():
        assert isinstance(value, (str, int, float, np.ndarray))


def test_netcdf_safe_attrs():
    out = netcdf_safe_attrs({"a": True, "b": {"c": np.float32(2.5), "d": [1, 2]}, "e": object.__class__},
                            prefix="p_")
    assert out["p_a"] == "true"
    assert out["p_b_c"] == 2.5 and isinstance(out["p_b_c"], float)
    assert out["p_b_d"].dtype == np.int64
    assert isinstance(out["p_e"], str)


def test_single_dof_single_frequency(raw_factory):
    ds = build_dataset(raw_factory(omega=(1.0,), directions=(0.0,), dofs=("Heave",)))
    validate_dataset(ds)
    assert ds.added_mass.shape == (1, 1, 1)


def test_bad_shapes_and_length_scale(raw_factory):
    raw = raw_factory()
    bad = RawResults(**{**raw.__dict__, "added_mass": raw.added_mass[:, :2]})
    with pytest.raises(ValueError, match="added_mass has shape"):
        build_dataset(bad)
    with pytest.raises(ValueError, match="length_scale"):
        build_dataset(raw, length_scale=0.0)
