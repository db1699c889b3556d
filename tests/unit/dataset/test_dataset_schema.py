"""Tests of the schema table and the dataset validator."""

from __future__ import annotations

import pytest

from wavebody.dataset.builder import build_dataset
from wavebody.dataset.schema import SCHEMA, schema_entry, validate_dataset
from wavebody.errors import WavebodyError

CAPYTAINE_NAMES = ("omega", "period", "wavenumber", "wavelength", "wave_direction", "radiating_dof",
                   "influenced_dof", "g", "rho", "water_depth", "added_mass", "radiation_damping",
                   "Froude_Krylov_force", "diffraction_force", "excitation_force", "hydrostatic_stiffness",
                   "inertia_matrix", "rao")


def test_names_unique_and_dims_known():
    names = [e.name for e in SCHEMA]
    assert len(names) == len(set(names))
    dims = {d for e in SCHEMA for d in e.dims}
    dimension_coords = {e.name for e in SCHEMA if e.kind == "coordinate" and e.dims == (e.name,)}
    assert dims <= dimension_coords
    for name in CAPYTAINE_NAMES:
        assert schema_entry(name).name == name


def test_schema_entry_unknown():
    with pytest.raises(KeyError):
        schema_entry("nope")


def test_records_are_frozen():
    with pytest.raises(AttributeError):
        SCHEMA[0].name = "other"  # type: ignore[misc]


@pytest.fixture
def ds(raw_factory):
    return build_dataset(raw_factory())


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda d: d.drop_vars("added_mass"), "missing variable 'added_mass'"),
        (lambda d: d.drop_vars("nu"), "missing coordinate 'nu'"),
        (lambda d: d.assign(foo=d.added_mass), "unknown variable 'foo'"),
        (lambda d: d.assign(added_mass=d.added_mass.transpose("omega", "radiating_dof", "influenced_dof")),
         "'added_mass' has dims"),
        (lambda d: d.assign(added_mass=d.added_mass + 0j), "'added_mass' has values of type complex128"),
        (lambda d: d.assign(excitation_force=d.excitation_force.real), "expected complex"),
        (lambda d: d.reset_coords("period"), "'period' must be a coordinate"),
        (lambda d: d.assign(rao=d.excitation_force.rename(influenced_dof="radiating_dof").drop_attrs()),
         "'rao' has no 'units' attribute"),
    ],
)
def test_validator_catches(ds, change, message):
    with pytest.raises(WavebodyError, match=message.replace("(", r"\(")):
        validate_dataset(change(ds))


def test_validator_accepts_optional_entries(ds):
    rao = ds.excitation_force.rename(influenced_dof="radiating_dof")
    rao.attrs = {"units": "m/m or rad/m", "long_name": "Response amplitude operator"}
    validate_dataset(ds.assign(rao=rao))
