"""Build the output :class:`xarray.Dataset` from the solver's :class:`~wavebody.bem.results.RawResults`.

Example
-------
>>> import numpy as np
>>> from wavebody.bem.results import RawResults
>>> from wavebody.dataset.builder import build_dataset
>>> n = np.full((1, 1, 1), np.nan + 0j)
>>> raw = RawResults(omega=np.array([0.0]), wave_direction=np.array([0.0]), dofs=("Heave",),
...                  added_mass=np.ones((1, 1, 1)), radiation_damping=np.zeros((1, 1, 1)),
...                  froude_krylov_force=n, diffraction_force=n, haskind_excitation_force=n,
...                  rho=1025.0, g=9.81, water_depth=np.inf, rotation_center=np.zeros(3), nb_panels=10)
>>> ds = build_dataset(raw)
>>> float(ds.period[0]), str(ds.radiating_dof[0].values)
(inf, 'Heave')
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

import wavebody
from wavebody.bem.results import RawResults
from wavebody.dataset.schema import schema_entry
from wavebody.dofs import DOF_INDEX
from wavebody.waves.dispersion import wavenumber

logger = logging.getLogger(__name__)


def netcdf_safe_attrs(attrs: Mapping[str, Any], *, prefix: str = "") -> dict[str, Any]:
    """Flatten a mapping into attributes that netCDF files can hold.

    Nested mappings become ``<prefix><key>_<subkey>`` entries; booleans and ``None`` become the
    strings ``"true"``, ``"false"`` and ``"none"``; numeric sequences become float or integer
    arrays; other sequences and objects become strings.

    Parameters
    ----------
    attrs : mapping
        The attributes (for instance solver settings).
    prefix : str
        Prepended to every key.

    Returns
    -------
    dict
        Keys are strings; values are str, int, float, or 1-D numpy arrays of numbers.
    """
    out: dict[str, Any] = {}
    for key, value in attrs.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(netcdf_safe_attrs(value, prefix=f"{name}_"))
        else:
            out[name] = _safe_value(value)
    return out


def _safe_value(value: Any) -> Any:
    if value is None:
        return "none"
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple, np.ndarray)):
        arr = np.asarray(value)
        if arr.ndim == 1 and arr.size > 0 and arr.dtype.kind in "iu":
            return arr.astype(np.int64)
        if arr.ndim == 1 and arr.size > 0 and arr.dtype.kind == "f":
            return arr.astype(np.float64)
        if arr.ndim == 1 and all(isinstance(v, str) for v in arr.tolist()):
            return ", ".join(arr.tolist())
    return str(value)


def _attrs(name: str) -> dict[str, str]:
    entry = schema_entry(name)
    return {"units": entry.units, "long_name": entry.long_name}


def _check_shapes(raw: RawResults) -> tuple[np.ndarray, np.ndarray]:
    omega = np.asarray(raw.omega, dtype=np.float64).reshape(-1)
    beta = np.asarray(raw.wave_direction, dtype=np.float64).reshape(-1)
    n_o, n_b, n_d = omega.size, beta.size, len(raw.dofs)
    expected = {
        "added_mass": (n_o, n_d, n_d),
        "radiation_damping": (n_o, n_d, n_d),
        "froude_krylov_force": (n_o, n_b, n_d),
        "diffraction_force": (n_o, n_b, n_d),
        "haskind_excitation_force": (n_o, n_b, n_d),
    }
    for field_name, shape in expected.items():
        got = np.shape(getattr(raw, field_name))
        if got != shape:
            raise ValueError(f"RawResults.{field_name} has shape {got}, expected {shape} "
                             f"(n_omega={n_o}, n_dir={n_b}, n_dof={n_d})")
    if np.shape(raw.rotation_center) != (3,):
        raise ValueError(f"RawResults.rotation_center has shape {np.shape(raw.rotation_center)}, expected (3,)")
    return omega, beta


def _add_diagnostics(raw: RawResults, coords: dict[str, Any], data_vars: dict[str, Any]) -> None:
    """Kochin functions, far-field damping, residuals, flags and estimated irregular frequencies."""
    from wavebody.checks.consistency import THRESHOLDS, diagnostics

    irregular = np.sqrt(np.asarray(raw.irregular_wavenumbers, dtype=np.float64) * float(raw.g))
    coords["irregular_frequency"] = ("irregular_frequency", irregular, _attrs("irregular_frequency"))
    if raw.kochin_radiation is not None and np.size(raw.kochin_theta) > 0:
        coords["theta"] = ("theta", np.asarray(raw.kochin_theta, dtype=np.float64), _attrs("theta"))
        data_vars["kochin"] = (("omega", "radiating_dof", "theta"),
                               np.asarray(raw.kochin_radiation, dtype=np.complex128), _attrs("kochin"))
        data_vars["kochin_diffraction"] = (("omega", "wave_direction", "theta"),
                                           np.asarray(raw.kochin_diffraction, dtype=np.complex128),
                                           _attrs("kochin_diffraction"))
    if raw.far_field_damping is not None:
        data_vars["far_field_damping"] = (("omega", "influenced_dof", "radiating_dof"),
                                          np.asarray(raw.far_field_damping, dtype=np.float64),
                                          _attrs("far_field_damping"))
    dims = {"haskind_residual": ("omega", "wave_direction", "influenced_dof"),
            "energy_balance_residual": ("omega", "radiating_dof"), "newman_residual": ("omega", "radiating_dof")}
    for name, values in diagnostics(raw).items():
        attrs = _attrs(name)
        if name in THRESHOLDS:
            attrs["threshold"] = THRESHOLDS[name]
        data_vars[name] = (dims.get(name, ("omega",)), values, attrs)
    lid = np.zeros(len(raw.omega), dtype=bool) if raw.lid_used is None else np.asarray(raw.lid_used, dtype=bool)
    data_vars["lid_used"] = (("omega",), lid, _attrs("lid_used"))


def _coordinates(raw: RawResults, omega: np.ndarray, beta: np.ndarray, length_scale: float) -> dict[str, Any]:
    """The dataset's coordinates (see :func:`build_dataset`): along omega, the wave directions,
    the DOFs, and the scalars."""
    g = float(raw.g)
    depth = float(raw.water_depth)
    k = np.asarray(wavenumber(omega, depth, g), dtype=np.float64).reshape(-1)
    with np.errstate(divide="ignore"):
        period = 2.0 * np.pi / omega
        wavelength = 2.0 * np.pi / k
    with np.errstate(over="ignore"):
        nu = omega * omega * float(length_scale) / g
    dofs = np.array([str(d) for d in raw.dofs], dtype=str)
    return {
        "omega": ("omega", omega, _attrs("omega")),
        "period": ("omega", period, _attrs("period")),
        "wavenumber": ("omega", k, _attrs("wavenumber")),
        "wavelength": ("omega", wavelength, _attrs("wavelength")),
        "nu": ("omega", nu, _attrs("nu")),
        "wave_direction": ("wave_direction", beta, _attrs("wave_direction")),
        "radiating_dof": ("radiating_dof", dofs, _attrs("radiating_dof")),
        "influenced_dof": ("influenced_dof", dofs.copy(), _attrs("influenced_dof")),
        "space_coordinate": ("space_coordinate", np.array(["x", "y", "z"], dtype=str), _attrs("space_coordinate")),
        "g": ((), g, _attrs("g")),
        "rho": ((), float(raw.rho), _attrs("rho")),
        "water_depth": ((), depth, _attrs("water_depth")),
        "forward_speed": ((), 0.0, _attrs("forward_speed")),
        "rotation_center": ("space_coordinate", np.asarray(raw.rotation_center, dtype=np.float64),
                            _attrs("rotation_center")),
    }


def _add_system(system, coords: dict[str, Any], data_vars: dict[str, Any]) -> None:
    """Add the mass and stiffness of a :class:`~wavebody.bodies.SystemStatics` (several bodies or
    generalized modes): the matrices over all DOFs, each body's statics along ``body`` (one
    body's as scalars, as for a rigid body)."""
    static = ("influenced_dof", "radiating_dof")
    data_vars["hydrostatic_stiffness"] = (static, np.asarray(system.hydrostatic_stiffness, float),
                                          _attrs("hydrostatic_stiffness"))
    if system.inertia_matrix is not None:
        data_vars["inertia_matrix"] = (static, np.asarray(system.inertia_matrix, float), _attrs("inertia_matrix"))
    bodies = system.bodies
    statics = [b.statics for b in bodies]
    if len(bodies) == 1:
        if statics[0] is not None:
            s = statics[0]
            data_vars["center_of_buoyancy"] = ("space_coordinate", np.asarray(s.center_of_buoyancy, float),
                                               _attrs("center_of_buoyancy"))
            data_vars["disp_mass"] = ((), float(s.disp_mass), _attrs("disp_mass"))
            data_vars["draught"] = ((), float(s.draught), _attrs("draught"))
            if s.center_of_mass is not None:
                coords["center_of_mass"] = ("space_coordinate", np.asarray(s.center_of_mass, float),
                                            _attrs("center_of_mass"))
        return
    nan3 = np.full(3, np.nan)
    xyz = ("body", "space_coordinate")
    coords["body"] = ("body", np.array([b.name for b in bodies], dtype=str), _attrs("body"))
    coords["body_rotation_center"] = (xyz, np.array([s.rotation_center if s is not None else nan3 for s in statics],
                                                    dtype=float), _attrs("body_rotation_center"))
    coords["body_center_of_mass"] = (xyz, np.array([s.center_of_mass if s is not None and s.center_of_mass is not None
                                                    else nan3 for s in statics], dtype=float),
                                     _attrs("body_center_of_mass"))
    data_vars["body_center_of_buoyancy"] = (xyz, np.array([s.center_of_buoyancy if s is not None else nan3
                                                           for s in statics], dtype=float),
                                            _attrs("body_center_of_buoyancy"))
    data_vars["body_disp_mass"] = (("body",), np.array([s.disp_mass if s is not None else np.nan for s in statics],
                                                       dtype=float), _attrs("body_disp_mass"))
    data_vars["body_draught"] = (("body",), np.array([s.draught if s is not None else np.nan for s in statics],
                                                     dtype=float), _attrs("body_draught"))


def _add_statics(statics, dofs, coords: dict[str, Any], data_vars: dict[str, Any]) -> None:
    """Add the hydrostatics and inertia of ``statics`` (rows and columns of ``dofs``) to the
    dataset's coordinates and variables (see :func:`build_dataset`)."""
    if hasattr(statics, "labels"):
        _add_system(statics, coords, data_vars)
        return
    idx = [DOF_INDEX[d] for d in dofs]
    static = ("influenced_dof", "radiating_dof")
    data_vars["hydrostatic_stiffness"] = (static, np.asarray(statics.hydrostatic_stiffness)[np.ix_(idx, idx)],
                                          _attrs("hydrostatic_stiffness"))
    data_vars["center_of_buoyancy"] = ("space_coordinate", np.asarray(statics.center_of_buoyancy, float),
                                       _attrs("center_of_buoyancy"))
    data_vars["disp_mass"] = ((), float(statics.disp_mass), _attrs("disp_mass"))
    data_vars["draught"] = ((), float(statics.draught), _attrs("draught"))
    if statics.inertia_matrix is not None:
        data_vars["inertia_matrix"] = (static, np.asarray(statics.inertia_matrix)[np.ix_(idx, idx)],
                                       _attrs("inertia_matrix"))
    if statics.center_of_mass is not None:
        coords["center_of_mass"] = ("space_coordinate", np.asarray(statics.center_of_mass, float),
                                    _attrs("center_of_mass"))


def build_dataset(raw: RawResults, *, length_scale: float = 1.0, statics=None, rao=None,
                  fields: dict | None = None) -> xr.Dataset:
    """Assemble the results dataset (docs/dataset.md) from the solver's raw arrays.

    Parameters
    ----------
    raw : RawResults
        Coefficients of one body for a sweep of frequencies and headings (SI units).
    length_scale : float
        The length a (m) of the dimensionless frequency nu = omega^2 a / g; > 0.
    statics : wavebody.body.Statics or wavebody.bodies.SystemStatics, optional
        Adds ``hydrostatic_stiffness``, ``center_of_buoyancy``, ``disp_mass``, ``draught`` and,
        when the mass is known, ``inertia_matrix`` and the scalar coordinate ``center_of_mass``.
        With several bodies (a SystemStatics of more than one) the matrices are over all the
        DOFs, the rest is along the dimension ``body`` (``body_center_of_buoyancy``,
        ``body_disp_mass``, ``body_draught``, ``body_rotation_center``, ``body_center_of_mass``)
        and the scalar ``rotation_center`` is left out.
    rao : (n_omega, n_dir, n_dof) complex, optional
        Adds ``rao`` (omega, wave_direction, radiating_dof).
    fields : dict, optional
        The wave field's entries ``{name: (dims, values)}`` (:func:`wavebody.post.field_totals.field_totals`),
        added as the schema lists them (coordinates or variables).

    Returns
    -------
    xarray.Dataset
        Coordinates ``omega`` (rad/s) with ``period`` (s; inf at omega = 0, 0 at omega = inf),
        ``wavenumber`` (rad/m), ``wavelength`` (m) and ``nu`` along it; ``wave_direction`` (rad),
        ``radiating_dof``, ``influenced_dof``, ``space_coordinate``; scalars ``g``, ``rho``,
        ``water_depth``, ``forward_speed`` (0 m/s: the body is at rest) and ``rotation_center``
        (m). Variables ``added_mass``, ``radiation_damping`` (omega, influenced_dof,
        radiating_dof), float, and ``Froude_Krylov_force``, ``diffraction_force``, ``excitation_force``,
        ``haskind_excitation_force`` (omega, wave_direction, influenced_dof), complex. Every
        entry has ``units`` and ``long_name`` attributes; global attributes hold the number of
        panels, the solver settings (prefixed ``solver_``), the package version, the time
        convention and the length scale.

    Raises
    ------
    ValueError
        If the arrays of ``raw`` do not have consistent shapes or ``length_scale`` is not positive.
    """
    if not (np.isfinite(length_scale) and length_scale > 0.0):
        raise ValueError(f"length_scale = {length_scale} m must be positive and finite")
    omega, beta = _check_shapes(raw)
    coords = _coordinates(raw, omega, beta, length_scale)
    mat = ("omega", "influenced_dof", "radiating_dof")
    load = ("omega", "wave_direction", "influenced_dof")
    fk = np.asarray(raw.froude_krylov_force, dtype=np.complex128)
    diff = np.asarray(raw.diffraction_force, dtype=np.complex128)
    data_vars: dict[str, Any] = {
        "added_mass": (mat, np.asarray(raw.added_mass, dtype=np.float64), _attrs("added_mass")),
        "radiation_damping": (mat, np.asarray(raw.radiation_damping, dtype=np.float64),
                              _attrs("radiation_damping")),
        "Froude_Krylov_force": (load, fk, _attrs("Froude_Krylov_force")),
        "diffraction_force": (load, diff, _attrs("diffraction_force")),
        "excitation_force": (load, fk + diff, _attrs("excitation_force")),
        "haskind_excitation_force": (load, np.asarray(raw.haskind_excitation_force, dtype=np.complex128),
                                     _attrs("haskind_excitation_force")),
    }
    if statics is not None:
        _add_statics(statics, raw.dofs, coords, data_vars)
        if hasattr(statics, "labels") and len(statics.bodies) > 1:
            del coords["rotation_center"]
    if rao is not None:
        data_vars["rao"] = (("omega", "wave_direction", "radiating_dof"), np.asarray(rao, dtype=np.complex128),
                            _attrs("rao"))
    _add_diagnostics(raw, coords, data_vars)
    for name, (dims, values) in (fields or {}).items():
        target = coords if schema_entry(name).kind == "coordinate" else data_vars
        target[name] = (dims, values, _attrs(name))
    attrs: dict[str, Any] = {
        "nb_panels": int(raw.nb_panels),
        "length_scale": float(length_scale),
        "convention": "exp(-i omega t)",
        "software": "wavebody",
        "wavebody_version": str(wavebody.__version__),
    }
    attrs.update(netcdf_safe_attrs(dict(raw.settings), prefix="solver_"))
    ds = xr.Dataset(data_vars=data_vars, coords=coords, attrs=attrs)
    logger.debug("built dataset: %d frequencies, %d directions, %d dofs", omega.size, beta.size, len(raw.dofs))
    return ds
