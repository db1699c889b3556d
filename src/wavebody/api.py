"""``wavebody.solve``: hydrodynamic coefficients, hydrostatics and RAOs of a body in one call.

Example
-------
>>> import numpy as np
>>> import wavebody as wb
>>> body = wb.FloatingBody(wb.shapes.sphere(radius=1.0, panels=300), mass="displaced",
...                        center_of_mass=(0, 0, 0), radii_of_gyration=(0.6, 0.6, 0.6))
>>> ds = wb.solve(body, omega=[1.0, 2.0], wave_direction=[0.0], water_depth=10.0)
>>> sorted(str(dof) for dof in ds.radiating_dof.values)[:2]
['Heave', 'Pitch']
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from wavebody import validation
from wavebody.bodies import Connection
from wavebody.errors import InputError
from wavebody.field import Field, check_field_points, field_entries
from wavebody.floating_body import FloatingBody
from wavebody.front_steps import hydrodynamics, report_doubts
from wavebody.options import SolverOptions

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["solve"]

log = logging.getLogger(__name__)


def solve(body: FloatingBody | Sequence[FloatingBody], *, omega: Any, wave_direction: Any = (0.0,),
          water_depth: float = np.inf, rho: float = 1025.0, g: float = 9.81, options: SolverOptions | None = None,
          length_scale: float = 1.0, progress: bool = False, connections: Sequence[Connection] = (),
          external_mass: Any = None, external_damping: Any = None, external_stiffness: Any = None,
          field: Field | None = None) -> xr.Dataset:
    """Solve the radiation and diffraction problems of ``body`` and return the results dataset.

    Parameters
    ----------
    body : FloatingBody or sequence of FloatingBody
        The body: wetted mesh, mass properties, rotation centre, DOFs and generalized modes; or
        several bodies, solved together (one integral equation over all their hulls, so every
        interaction is in the results). With several bodies the DOF labels are
        ``"<body>__<dof>"`` in body order; each body's rotations are about its own rotation
        centre.
    omega : float or sequence of float
        Angular frequencies (rad/s), >= 0; 0 and inf (deep water only) give the added-mass limits.
    wave_direction : float or sequence of float
        Directions the waves travel to (rad, from +x towards +y); a value beyond 2 pi warns (it
        is most likely in degrees).
    water_depth : float
        Depth h (m) or inf.
    rho, g : float
        Water density (kg/m^3) and gravity (m/s^2).
    options : SolverOptions, optional
        The solver's tunables (formulation, linear solver, symmetry, irregular-frequency removal,
        local processes or a dask scheduler).
    length_scale : float
        The length a (m) of the dimensionless frequency nu = omega^2 a / g in the dataset.
    progress : bool
        Show a progress bar over the frequencies.
    connections : sequence of Connection
        Springs and dampers on the relative motion of two bodies (:class:`wavebody.bodies.Connection`).
    external_mass, external_damping, external_stiffness : (n_dof, n_dof) float, optional
        Extra matrices over all the DOFs (in the order of the dataset's labels), added to each
        body's own.
    field : Field, optional
        The wave field to compute (:class:`wavebody.Field`): elevation, pressure and velocity at
        points of the fluid, the run-up, the hull's panel pressures (docs/field.md).

    Returns
    -------
    xarray.Dataset
        The dataset of docs/dataset.md: added mass, damping, excitation and the validity
        diagnostics; the hydrostatics (a closed hull) and, when the mass properties allow, the
        RAOs (``rao``). Why the RAOs are missing, if they are, is in the attribute ``rao_note``.

    Raises
    ------
    InputError
        On a bad argument or a mesh that would give wrong coefficients (the message names it).
    """
    bodies = _as_bodies(body)
    options = SolverOptions() if options is None else options
    if not isinstance(options, SolverOptions):
        raise InputError(f"options = {type(options).__name__}: must be a wavebody.SolverOptions or None")
    if field is not None and not isinstance(field, Field):
        raise InputError(f"field = {type(field).__name__}: must be a wavebody.Field or None")
    system = dict(connections=tuple(connections), external_mass=external_mass, external_damping=external_damping,
                  external_stiffness=external_stiffness, field=field)
    if len(bodies) > 1 or bodies[0].modes or connections or any(
            m is not None for m in (external_mass, external_damping, external_stiffness)):
        from wavebody.api_bodies import solve_system

        return solve_system(bodies, omega=omega, wave_direction=wave_direction, water_depth=water_depth, rho=rho,
                            g=g, options=options, length_scale=length_scale, progress=progress, **system)
    body = bodies[0]
    # the solver warns about the directions itself: checked here without the warning
    args = validation.solve_arguments(body.mesh, omega=omega, wave_direction=wave_direction, rho=rho, g=g,
                                      water_depth=water_depth, rotation_center=body.rotation_center,
                                      dofs=body.dofs, warn=False)
    length_scale = validation.positive("length_scale", length_scale, unit="m")
    report_doubts(body.mesh.name, validation.mesh_for_solve(body.mesh, mesh_check=body.mesh_check,
                                                               water_depth=args.water_depth))
    statics, note = _statics(body, args.rho, args.g)  # before the solve: a body out of equilibrium stops here
    if field is not None:
        check_field_points(field, body.mesh)
    raw = hydrodynamics(body.mesh, body.lid, args, options, progress,
                        field=field.request() if field is not None else None)
    rao = None
    if statics is not None and note is None:
        from wavebody.motion import rao_from_results

        rao = rao_from_results(raw, statics, external_mass=body.external_mass,
                               external_damping=body.external_damping, external_stiffness=body.external_stiffness)
    from wavebody.dataset.builder import build_dataset

    entries, field_attrs = {}, {}
    if field is not None:
        entries, field_attrs = field_entries(raw, rao, field, rotation_center=body.rotation_center,
                                             body_names=[body.name])
    ds = build_dataset(raw, length_scale=length_scale, statics=statics, rao=rao, fields=entries)
    ds.attrs.update(field_attrs)
    ds.attrs["body_name"] = body.name
    if note is not None:
        ds.attrs["rao_note"] = note
        log.info("body '%s': %s", body.name, note)
    return ds


def _as_bodies(body) -> list[FloatingBody]:
    """The bodies of a solve, checked: one FloatingBody or a non-empty sequence of them."""
    bodies = [body] if isinstance(body, FloatingBody) else body
    if isinstance(bodies, (str, bytes)) or not isinstance(bodies, Sequence) or not bodies:
        raise InputError(f"body = {type(body).__name__}: must be a wavebody.FloatingBody or a list of them")
    for i, b in enumerate(bodies):
        if not isinstance(b, FloatingBody):
            raise InputError(f"body {i} = {type(b).__name__}: must be a wavebody.FloatingBody")
    return list(bodies)


def _statics(body: FloatingBody, rho: float, g: float):
    """The statics of ``body`` (None for an open hull, which has no volume) and why the RAOs
    cannot be computed (None when they can)."""
    if not body.mesh.volume > 0.0:
        return None, "no hydrostatics and no RAOs: the hull is open (its enclosed volume is not positive)"
    return body.statics(rho=rho, g=g), body.missing_for_rao
