"""The one table of the output dataset's coordinates and variables, and a validator.

Names, dimensions and units follow Capytaine 3's datasets (docs/dataset.md) so that tools
built on them read ours. Every coordinate and variable wavebody writes is listed in
:data:`SCHEMA`; a new output is added here first, and :func:`validate_dataset` then accepts it.

Example
-------
>>> from wavebody.dataset.schema import schema_entry
>>> e = schema_entry("excitation_force")
>>> e.dims, e.dtype, e.units
(('omega', 'wave_direction', 'influenced_dof'), 'complex', 'N/m or N m/m')
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import xarray as xr

from wavebody.errors import WavebodyError

Kind = Literal["coordinate", "variable"]
DType = Literal["float", "complex", "str", "bool", "int"]


@dataclass(frozen=True)
class SchemaEntry:
    """One coordinate or data variable of the output dataset.

    Attributes
    ----------
    name : str
        Name in the dataset (Capytaine-compatible).
    dims : tuple of str
        Dimensions, in order.
    units : str
        The ``units`` attribute ("1" for dimensionless, "" for labels).
    long_name : str
        The ``long_name`` attribute.
    kind : {"coordinate", "variable"}
        Whether it is a coordinate or a data variable.
    dtype : {"float", "complex", "str", "bool", "int"}
        The kind of values.
    required : bool
        Whether every dataset built by :func:`~wavebody.dataset.builder.build_dataset` has it.
    """

    name: str
    dims: tuple[str, ...]
    units: str
    long_name: str
    kind: Kind
    dtype: DType
    required: bool = True


_O = ("omega",)
_MAT = ("omega", "influenced_dof", "radiating_dof")
_LOAD = ("omega", "wave_direction", "influenced_dof")
_MOTION = ("omega", "wave_direction", "radiating_dof")
_STATIC = ("influenced_dof", "radiating_dof")
_XYZ = ("space_coordinate",)
_FP = ("field_point",)
_FIELD = ("omega", "wave_direction", "field_point")

SCHEMA: tuple[SchemaEntry, ...] = (
    # ---------------------------------------------------------------- coordinates
    SchemaEntry("omega", _O, "rad/s", "Angular frequency", "coordinate", "float"),
    SchemaEntry("period", _O, "s", "Wave period", "coordinate", "float"),
    SchemaEntry("wavenumber", _O, "rad/m", "Angular wavenumber", "coordinate", "float"),
    SchemaEntry("wavelength", _O, "m", "Wave length", "coordinate", "float"),
    SchemaEntry("nu", _O, "1", "Dimensionless frequency omega^2 a / g (Garrison)", "coordinate", "float"),
    SchemaEntry("wave_direction", ("wave_direction",), "rad", "Direction the waves travel to, from +x towards +y",
                "coordinate", "float"),
    SchemaEntry("radiating_dof", ("radiating_dof",), "", "Radiating degree of freedom", "coordinate", "str"),
    SchemaEntry("influenced_dof", ("influenced_dof",), "", "Influenced degree of freedom", "coordinate", "str"),
    SchemaEntry("space_coordinate", _XYZ, "", "Cartesian coordinate", "coordinate", "str"),
    SchemaEntry("g", (), "m/s^2", "Acceleration of gravity", "coordinate", "float"),
    SchemaEntry("rho", (), "kg/m^3", "Water density", "coordinate", "float"),
    SchemaEntry("water_depth", (), "m", "Water depth", "coordinate", "float"),
    # always 0 (a body at rest): Capytaine's datasets carry it and its WAMIT export needs it
    SchemaEntry("forward_speed", (), "m/s", "Forward speed of the body", "coordinate", "float"),
    # one body's; with several bodies each has its own (body_rotation_center)
    SchemaEntry("rotation_center", _XYZ, "m", "Centre of the rotations and moments", "coordinate", "float",
                required=False),
    SchemaEntry("body", ("body",), "", "Body (several bodies: DOF labels are body__dof)", "coordinate", "str",
                required=False),
    SchemaEntry("body_rotation_center", ("body", "space_coordinate"), "m",
                "Centre of each body's rotations and moments", "coordinate", "float", required=False),
    SchemaEntry("body_center_of_mass", ("body", "space_coordinate"), "m", "Centre of mass of each body",
                "coordinate", "float", required=False),
    SchemaEntry("center_of_mass", _XYZ, "m", "Centre of mass", "coordinate", "float", required=False),
    # ---------------------------------------------------------------- hydrodynamic coefficients
    SchemaEntry("added_mass", _MAT, "kg, kg m or kg m^2", "Added mass", "variable", "float"),
    SchemaEntry("radiation_damping", _MAT, "kg/s, kg m/s or kg m^2/s", "Radiation damping", "variable", "float"),
    SchemaEntry("Froude_Krylov_force", _LOAD, "N/m or N m/m", "Froude-Krylov force", "variable", "complex"),
    SchemaEntry("diffraction_force", _LOAD, "N/m or N m/m", "Diffraction force", "variable", "complex"),
    SchemaEntry("excitation_force", _LOAD, "N/m or N m/m", "Excitation force", "variable", "complex"),
    SchemaEntry("haskind_excitation_force", _LOAD, "N/m or N m/m", "Excitation force from Haskind's relation",
                "variable", "complex"),
    # ---------------------------------------------------------------- hydrostatics and motion
    SchemaEntry("hydrostatic_stiffness", _STATIC, "N/m, N or N m", "Hydrostatic stiffness", "variable", "float",
                required=False),
    SchemaEntry("inertia_matrix", _STATIC, "kg, kg m or kg m^2", "Rigid-body inertia matrix", "variable", "float",
                required=False),
    SchemaEntry("center_of_buoyancy", _XYZ, "m", "Centre of buoyancy", "variable", "float", required=False),
    SchemaEntry("disp_mass", (), "kg", "Displaced mass", "variable", "float", required=False),
    SchemaEntry("body_center_of_buoyancy", ("body", "space_coordinate"), "m", "Centre of buoyancy of each body",
                "variable", "float", required=False),
    SchemaEntry("body_disp_mass", ("body",), "kg", "Displaced mass of each body", "variable", "float",
                required=False),
    SchemaEntry("body_draught", ("body",), "m", "Depth of each body's lowest wetted point below z = 0", "variable",
                "float", required=False),
    SchemaEntry("draught", (), "m", "Depth of the lowest wetted point below z = 0", "variable", "float",
                required=False),
    SchemaEntry("rao", _MOTION, "m/m or rad/m", "Response amplitude operator", "variable", "complex",
                required=False),
    # ---------------------------------------------------------------- validity diagnostics
    SchemaEntry("theta", ("theta",), "rad", "Direction of the Kochin functions, from +x towards +y", "coordinate",
                "float", required=False),
    SchemaEntry("irregular_frequency", ("irregular_frequency",), "rad/s",
                "Estimated irregular frequencies of the hull (interior eigenvalues)", "coordinate", "float",
                required=False),
    SchemaEntry("kochin", ("omega", "radiating_dof", "theta"), "m^2 or m^3",
                "Kochin function of the radiation potential (unit velocity; divided by cosh kh in finite depth)",
                "variable", "complex", required=False),
    SchemaEntry("kochin_diffraction", ("omega", "wave_direction", "theta"), "m^2/s",
                "Kochin function of the diffraction potential (unit wave amplitude; divided by cosh kh in finite "
                "depth)", "variable", "complex", required=False),
    SchemaEntry("far_field_damping", _MAT, "kg/s, kg m/s or kg m^2/s",
                "Radiation damping from the far-field energy flux (Kochin functions)", "variable", "float",
                required=False),
    SchemaEntry("haskind_residual", _LOAD, "1", "Relative difference of Haskind's and the direct excitation",
                "variable", "float", required=False),
    SchemaEntry("energy_balance_residual", ("omega", "radiating_dof"), "1",
                "Relative difference of the far-field and the pressure damping B_jj", "variable", "float",
                required=False),
    SchemaEntry("newman_residual", ("omega", "radiating_dof"), "1",
                "Relative difference of B_jj from Newman's relation and from the pressure", "variable", "float",
                required=False),
    SchemaEntry("reciprocity_residual", _O, "1", "Largest relative asymmetry of the added mass and damping",
                "variable", "float", required=False),
    SchemaEntry("near_irregular_frequency", _O, "",
                "True within the band of an estimated irregular frequency", "variable", "bool", required=False),
    SchemaEntry("lid_used", _O, "", "True where the frequency was solved with the lid (irregular-frequency "
                "removal)", "variable", "bool", required=False),
    SchemaEntry("panels_per_wavelength", _O, "1", "Wavelength over the largest panel size", "variable", "float",
                required=False),
    SchemaEntry("validity_flag", _O, "", "True where a check fails or an irregular frequency is near",
                "variable", "bool", required=False),
    # ---------------------------------------------------------------- the wave field ([field])
    SchemaEntry("field_point", _FP, "", "Index of the field point", "coordinate", "int", required=False),
    SchemaEntry("waterline_point", ("waterline_point",), "", "Index of the waterline point", "coordinate", "int",
                required=False),
    SchemaEntry("panel", ("panel",), "", "Index of the hull panel (as solved)", "coordinate", "int",
                required=False),
    SchemaEntry("corner", ("corner",), "", "Index of the panel corner", "coordinate", "int", required=False),
    SchemaEntry("field_x", _FP, "m", "x of the field point", "coordinate", "float", required=False),
    SchemaEntry("field_y", _FP, "m", "y of the field point", "coordinate", "float", required=False),
    SchemaEntry("field_z", _FP, "m", "z of the field point", "coordinate", "float", required=False),
    SchemaEntry("field_point_inside", _FP, "", "True where the point is inside a body (its values are NaN)",
                "variable", "bool", required=False),
    SchemaEntry("free_surface_elevation", _FIELD, "m/m",
                "Free-surface elevation (incident, diffracted and radiated by the motions; the body fixed "
                "without RAOs) per metre of wave amplitude; NaN off z = 0", "variable", "complex", required=False),
    SchemaEntry("incident_elevation", _FIELD, "m/m", "Elevation of the incident wave per metre of amplitude",
                "variable", "complex", required=False),
    SchemaEntry("field_pressure", _FIELD, "Pa/m",
                "Linear dynamic pressure i omega rho phi of the total wave per metre of wave amplitude",
                "variable", "complex", required=False),
    SchemaEntry("field_velocity", _FIELD + _XYZ, "m/s/m", "Fluid velocity of the total wave per metre of wave "
                "amplitude", "variable", "complex", required=False),
    SchemaEntry("field_potential", _FIELD, "m^2/s/m", "Velocity potential of the total wave per metre of wave "
                "amplitude", "variable", "complex", required=False),
    SchemaEntry("field_potential_incident", _FIELD, "m^2/s/m", "Velocity potential of the incident wave per metre "
                "of amplitude", "variable", "complex", required=False),
    SchemaEntry("field_potential_diffraction", _FIELD, "m^2/s/m", "Diffraction potential (the fixed body's "
                "scattered wave) per metre of wave amplitude", "variable", "complex", required=False),
    SchemaEntry("field_potential_radiation", ("omega", "radiating_dof", "field_point"), "m^2/s per m/s or rad/s",
                "Radiation potential per unit velocity of the DOF", "variable", "complex", required=False),
    SchemaEntry("runup_max", ("omega", "waterline_point"), "m/m", "Largest run-up amplitude over the headings, per "
                "metre of wave amplitude", "variable", "float", required=False),
    SchemaEntry("waterline_x", ("waterline_point",), "m", "x of the waterline point", "coordinate", "float",
                required=False),
    SchemaEntry("waterline_y", ("waterline_point",), "m", "y of the waterline point", "coordinate", "float",
                required=False),
    SchemaEntry("waterline_body", ("waterline_point",), "", "Body whose waterline the point is on", "coordinate",
                "str", required=False),
    SchemaEntry("runup", ("omega", "wave_direction", "waterline_point"), "m/m",
                "Free-surface elevation at the waterline relative to the hull's vertical motion there, per "
                "metre of wave amplitude", "variable", "complex", required=False),
    SchemaEntry("panel_center", ("panel",) + _XYZ, "m", "Centre of the hull panel (as solved)", "coordinate",
                "float", required=False),
    SchemaEntry("panel_corners", ("panel", "corner") + _XYZ, "m",
                "Corners of the hull panel (a triangle repeats its last)", "variable", "float", required=False),
    SchemaEntry("panel_pressure", ("omega", "wave_direction", "panel"), "Pa/m",
                "Pressure on the hull panel (incident, diffraction and radiation by the motions; the body fixed "
                "without RAOs) per metre of wave amplitude", "variable", "complex", required=False),
    SchemaEntry("panel_pressure_diffraction", ("omega", "wave_direction", "panel"), "Pa/m",
                "Pressure of the incident and diffracted waves on the fixed hull per metre of wave amplitude",
                "variable", "complex", required=False),
    SchemaEntry("panel_pressure_radiation", ("omega", "radiating_dof", "panel"), "Pa s/m or Pa s/rad",
                "Radiation pressure on the hull panel per unit velocity of the DOF", "variable", "complex",
                required=False),
)


def schema_entry(name: str) -> SchemaEntry:
    """The :class:`SchemaEntry` called ``name``.

    Raises
    ------
    KeyError
        If no entry has that name.
    """
    for entry in SCHEMA:
        if entry.name == name:
            return entry
    raise KeyError(f"no dataset entry named {name!r}")


def _dtype_matches(values: np.ndarray, dtype: DType) -> bool:
    kind = values.dtype.kind
    if dtype == "float":
        return kind == "f"
    if dtype == "complex":
        return kind == "c"
    if dtype == "str":
        return kind in "UO" and all(isinstance(v, str) for v in values.ravel().tolist())
    if dtype == "bool":
        return kind == "b"
    return kind in "iu"


def validate_dataset(ds: xr.Dataset) -> None:
    """Check a dataset's names, dimensions and value types against :data:`SCHEMA`.

    Every required entry must be present; every coordinate and variable must be in the schema, as
    a coordinate or a variable as listed, with the listed dimensions and kind of values, and carry
    ``units`` and ``long_name`` attributes. The dimension ``complex`` of the on-disk encoding is
    not accepted: read files with :func:`wavebody.io.results.netcdf.read_results`.

    Parameters
    ----------
    ds : xarray.Dataset
        An in-memory results dataset.

    Raises
    ------
    WavebodyError
        Listing every problem found.
    """
    problems: list[str] = []
    for entry in SCHEMA:
        if entry.required and entry.name not in ds.variables:
            problems.append(f"missing {entry.kind} '{entry.name}'")
    known = {e.name: e for e in SCHEMA}
    for name, var in ds.variables.items():
        name = str(name)
        entry = known.get(name)
        if entry is None:
            problems.append(f"unknown {'coordinate' if name in ds.coords else 'variable'} '{name}'")
            continue
        is_coord = name in ds.coords
        if is_coord != (entry.kind == "coordinate"):
            problems.append(f"'{name}' must be a {entry.kind}, not a {'coordinate' if is_coord else 'variable'}")
        if tuple(var.dims) != entry.dims:
            problems.append(f"'{name}' has dims {tuple(var.dims)}, expected {entry.dims}")
        if not _dtype_matches(np.asarray(var.values), entry.dtype):
            problems.append(f"'{name}' has values of type {var.dtype}, expected {entry.dtype}")
        for attr in ("units", "long_name"):
            if attr not in var.attrs:
                problems.append(f"'{name}' has no '{attr}' attribute")
    if problems:
        raise WavebodyError("invalid results dataset: " + "; ".join(problems))
