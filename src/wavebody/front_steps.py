"""The steps the front door's solves share (:func:`wavebody.solve` for one body or several):
the mesh check's doubts reported, and the sweep run in this process or on processes or a cluster.
"""

from __future__ import annotations

import logging
import warnings
from typing import TYPE_CHECKING

from wavebody import validation
from wavebody.errors import InputError, WavebodyWarning
from wavebody.mesh.mesh import Mesh
from wavebody.modes import ModeSet
from wavebody.options import SolverOptions

if TYPE_CHECKING:
    from wavebody.post.field import FieldRequest

__all__ = ["report_doubts", "hydrodynamics", "sweep_kwargs"]

log = logging.getLogger(__name__)


def report_doubts(name: str, findings: list) -> None:
    """Warn about the mesh check's other errors of mesh ``name`` (a hole, panels below the sea
    bed...: the solve runs, but the user should know); its warnings (slender panels...) go to the
    log."""
    serious = [f.message for f in findings if f.severity == "error"]
    if serious:
        warnings.warn(f"mesh '{name}': {'; '.join(serious)}", WavebodyWarning, stacklevel=3)
    for finding in findings:
        if finding.severity != "error":
            log.info("mesh '%s': %s", name, finding.message)


def sweep_kwargs(args: validation.SolveArguments, lid: Mesh | None, options: SolverOptions,
                 modes: ModeSet | None = None, field: FieldRequest | None = None) -> dict:
    """The keyword arguments of :func:`wavebody.sweep.driver.solve` for the checked arguments,
    the lid, the solver options, (several bodies, generalized modes) the modes and the wave
    field asked for."""
    kwargs = dict(omega=args.omega, wave_direction=args.wave_direction, rho=args.rho, g=args.g,
                  water_depth=args.water_depth, rotation_center=args.rotation_center, dofs=args.dofs,
                  lid=lid, **options.solver_kwargs())
    if modes is not None:
        kwargs["modes"] = modes
    if field is not None and field.wanted:
        kwargs["field"] = field
    return kwargs


def hydrodynamics(mesh: Mesh, lid: Mesh | None, args: validation.SolveArguments, options: SolverOptions,
                  progress: bool, modes: ModeSet | None = None, field: FieldRequest | None = None):
    """The solver's raw results for the hull ``mesh`` (and its ``lid``): in this process, or
    through the sweep runner on local processes or a dask cluster (``modes``: the DOFs of several
    bodies or generalized modes; ``field``: the wave field's potentials)."""
    kwargs = sweep_kwargs(args, lid, options, modes, field)
    if options.scheduler is None and (options.processes is None or options.processes == 1):
        from wavebody.sweep.driver import solve as solve_bem

        return solve_bem(mesh, progress=progress, **kwargs)
    from wavebody.sweep.runner import run_sweep

    if modes is not None:
        _check_portable(modes)
    return run_sweep(mesh, kwargs, scheduler=options.scheduler, processes=options.processes, progress=progress)


def _check_portable(modes: ModeSet) -> None:
    """Refuse, naming the mode, DOFs that cannot travel to other processes (a generalized mode's
    function that is a lambda or a local function cannot be pickled)."""
    import pickle

    for mode in modes.modes:
        try:
            pickle.dumps(mode)
        except (pickle.PicklingError, AttributeError, TypeError) as exc:
            raise InputError(f"mode {mode.name!r} cannot be sent to other processes ({exc}): define its function at "
                             "a module's top level, or solve in this process (processes = 1)") from None
