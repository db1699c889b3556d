"""Run a case: build the mesh, solve the sweep, build the dataset, write the results.

The sweep runs through :func:`wavebody.sweep.runner.run_sweep` (in this process, on local
processes or on a dask cluster), keeping each solved frequency in ``<output>/results.partial``
so that an interrupted run resumes. Then ``results.nc`` and, as ``[output]`` asks, the
dimensionless CSV table, the WAMIT files (``results.1`` ... ``results.hst``) and the PNG plots in
``<output>/plots``; the ``.partial`` folder is removed once the results files are written.

Example
-------
>>> from wavebody.cli.case import loads_case
>>> from wavebody.cli.run import run_case
>>> case = loads_case('[body]\\nmesh = { shape = "sphere", radius = 1.0, panels = 200 }\\n'
...                   '[waves]\\nomega = [1.0]\\n', source="case.toml")
>>> run_case(case, "results", quiet=True)
PosixPath('results/results.nc')
"""

from __future__ import annotations

import dataclasses
import logging
import os
import time
import warnings
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from wavebody.cli.case import BodySpec, Case, ShapeSpec
from wavebody.dofs import is_rotation
from wavebody.errors import WavebodyError, WavebodyWarning
from wavebody.mesh.mesh import Mesh

if TYPE_CHECKING:
    from wavebody.sweep.store import FrequencyStore

logger = logging.getLogger(__name__)

RESULTS_FILE = "results.nc"
#: Folder (next to the results, ``<stem>.partial``) where each solved frequency is kept until the end.
PARTIAL_SUFFIX = ".partial"
#: Subfolder of the output directory for the PNG plots.
PLOTS_DIR = "plots"
#: A coefficient or response is plotted when it reaches this fraction of the largest of its kind.
PLOT_RELATIVE_FLOOR = 1e-3


def build_mesh(body: BodySpec, environment=None) -> Mesh:
    """The immersed hull of a case's body, cut at z = 0 (see :func:`wavebody.cli.hull.build_hull`,
    which also returns the lid and the mesh file's header values).

    Raises
    ------
    MeshError
        When the mesh file has defects that spoil the solve (every one listed in one message);
        lesser defects give one grouped warning.
    """
    from wavebody.cli.hull import build_hull

    return build_hull(body, environment).mesh


def _solve_kwargs(case: Case, *, lid: Mesh | None = None) -> dict:
    """The keyword arguments of the solver's ``solve`` for the whole sweep of ``case``: its waves,
    environment and body, and its ``[solver]`` options
    (:meth:`wavebody.options.SolverOptions.solver_kwargs`); a lid given with the mesh goes as
    plain arrays (see :func:`wavebody.sweep.parts.portable_mesh`)."""
    kwargs = dict(
        omega=np.asarray(case.waves.omega, dtype=float),
        wave_direction=np.asarray(case.waves.directions, dtype=float),
        rho=case.environment.rho,
        g=case.environment.g,
        water_depth=case.environment.depth,
        rotation_center=tuple(case.body.effective_rotation_center),
        dofs=case.body.dofs,
        **case.solver.solver_kwargs(),
    )
    if case.field is not None:
        kwargs["field"] = case.field.request()
    if lid is not None and case.solver.irregular_frequency_removal:
        from wavebody.sweep.parts import portable_mesh

        kwargs["lid"] = portable_mesh(lid)
    return kwargs


def _solve(mesh: Mesh, case: Case, *, quiet: bool, store: FrequencyStore | None = None, lid: Mesh | None = None):
    """The sweep of ``case``: in this process, on ``[solver] processes`` local processes or on the
    dask cluster at ``[solver] scheduler``; each frequency kept in ``store`` once solved."""
    from wavebody.sweep.runner import run_sweep

    return run_sweep(mesh, _solve_kwargs(case, lid=lid), store=store, scheduler=case.solver.scheduler,
                     processes=case.solver.processes, progress=not quiet)


def _prepare_store(store: FrequencyStore, resume: bool) -> tuple[int, str | None]:
    """Check the store of an earlier run against ``resume``: the number of frequencies it holds
    for this sweep, and a line for the summary."""
    if not store.exists():
        if resume:
            return 0, f"Nothing to resume in {store.directory}: all frequencies were solved."
        return 0, None
    changed = store.differences()
    kept = len(store.completed())
    if resume:
        store.check()
        return kept, None
    if changed:
        raise WavebodyError(f"{store.directory} holds an unfinished run of a different case (changed: "
                            f"{', '.join(changed)}); delete that folder to start the sweep again")
    raise WavebodyError(f"{store.directory} holds {kept} solved frequenc{'y' if kept == 1 else 'ies'} of an "
                        f"unfinished run of this case: continue it with --resume, or delete that folder to start "
                        f"again")


def run_case(case: Case, output_dir: str | os.PathLike[str] | None = None, *, quiet: bool = False,
             results_name: str = RESULTS_FILE, resume: bool = False, scheduler: str | None = None,
             force: bool = False) -> Path:
    """Solve a case and write its results: netCDF, and as the case asks CSV, WAMIT files and plots.

    Before any work the output is checked (:func:`wavebody.cli.output_dir.check_output`: a
    directory that is a file or cannot be written, a folder in the way of a results file, a
    symbolic link as the ``.partial`` folder) and locked for this run
    (:class:`wavebody.cli.output_dir.OutputLock`: a second run into the same directory refuses,
    naming this one); frequencies out of order are sorted (and repeats dropped), with a warning;
    a solve whose estimated memory exceeds the machine's is refused unless ``force``. Each
    frequency's results are kept in ``<output>/<stem>.partial/`` as soon as they are solved
    (``<stem>`` the stem of ``results_name``); that folder is removed once the results files are
    written.

    Parameters
    ----------
    case : Case
        The validated case.
    output_dir : path-like, optional
        Output directory (created if needed); overrides ``case.output.directory``.
    quiet : bool
        No progress bar and no closing summary on stdout.
    results_name : str
        File name of the netCDF results; the other files share its stem.
    resume : bool
        Continue an interrupted run: solve only the frequencies missing from the ``.partial``
        folder (which must have been written for this very case).
    scheduler : str, optional
        Address of a dask.distributed scheduler; overrides ``[solver] scheduler``.
    force : bool
        Solve even when the estimated memory (:func:`wavebody.checks.preflight.memory_refusal`)
        exceeds this machine's.

    Returns
    -------
    pathlib.Path
        The ``results.nc`` file written.

    Raises
    ------
    WavebodyError
        On a bad mesh, a failed solve, a ``.partial`` folder that does not fit (``resume``
        with a changed case, or an unfinished run without ``resume``), an output that cannot be
        written or is in use by another run, a solve too large for the memory (without
        ``force``) or one that ran out of memory.
    KeyboardInterrupt
        When interrupted; its message says how many frequencies are kept for ``resume``.
    """
    from wavebody.cli.output_dir import OutputLock, check_output, remove_if_empty
    from wavebody.sweep.frequencies import ordered_frequencies

    directory = Path(output_dir) if output_dir is not None else case.output.directory
    omega, order_note = ordered_frequencies(case.waves.omega)
    if order_note:
        warnings.warn(f"[waves] omega: {order_note}", WavebodyWarning, stacklevel=2)
        case = dataclasses.replace(case, waves=dataclasses.replace(case.waves, omega=omega))
    created = check_output(directory, results_name=results_name, formats=case.output.formats,
                           plots=case.output.plots, partial_suffix=PARTIAL_SUFFIX, plots_dir=PLOTS_DIR)
    try:
        with OutputLock(directory, case=str(case.source) if case.source is not None else None):
            return _run_locked(case, directory, quiet=quiet, results_name=results_name, resume=resume,
                               scheduler=scheduler, force=force)
    finally:
        remove_if_empty(created, directory)


def _run_locked(case: Case, directory: Path, *, quiet: bool, results_name: str, resume: bool,
                scheduler: str | None, force: bool) -> Path:
    """:func:`run_case` once the output is checked and locked."""
    from wavebody.checks.preflight import check_memory, memory_refusal
    from wavebody.cli.hull import build_hull
    from wavebody.dataset.builder import build_dataset
    from wavebody.sweep.store import FrequencyStore, sweep_fingerprint

    start = time.perf_counter()
    if scheduler:
        case = dataclasses.replace(case, solver=dataclasses.replace(case.solver, scheduler=scheduler, processes=None))
    if case.system:
        return _run_system(case, directory, quiet=quiet, results_name=results_name, resume=resume)
    stem = Path(results_name).stem
    hull = build_hull(case.body, case.environment)
    mesh, lid = hull.mesh, hull.lid
    case = _with_file_length_scale(case, hull.metadata)
    logger.info("mesh: %d panels below the free surface", mesh.nb_faces)
    if not force and memory_refusal(mesh.nb_faces) is not None:  # the symmetry found only when it matters
        check_memory(mesh, symmetry_order=_symmetry_order(mesh, case))
    fingerprint = _solve_kwargs(case)
    if lid is not None:
        from wavebody.sweep.store import mesh_digest

        fingerprint["lid"] = mesh_digest(lid)
    store = FrequencyStore(directory / f"{stem}{PARTIAL_SUFFIX}", sweep_fingerprint(mesh, fingerprint))
    resumed, store_note = _prepare_store(store, resume)
    statics, motion_note = _statics(mesh, case)
    if case.field is not None:
        from wavebody.field import check_field_points

        check_field_points(case.field, mesh)
    raw = _solve_keeping(mesh, case, quiet=quiet, store=store, lid=lid)
    rao = _rao(case, raw, statics, motion_note)
    entries, field_attrs = {}, {}
    if case.field is not None:
        from wavebody.field import field_entries

        entries, field_attrs = field_entries(raw, rao, case.field, rotation_center=case.body.effective_rotation_center,
                                             body_names=[case.body.name or mesh.name])
    ds = build_dataset(raw, length_scale=case.waves.length_scale, statics=statics, rao=rao, fields=entries)
    ds.attrs.update(field_attrs)
    path, written, notes = _write_outputs(ds, mesh, case, directory, results_name, motion_note)
    store.remove()
    if not quiet:
        print("\n".join(_report_lines(case, ds, int(raw.nb_panels), time.perf_counter() - start, resumed=resumed,
                                       store_note=store_note, motion_note=motion_note, written=written,
                                       notes=notes)))
    return path


def _write_outputs(ds, mesh: Mesh, case: Case, directory: Path, results_name: str,
                   motion_note: str | None, meshes: list[Mesh] | None = None) -> tuple[Path, list[Path], list[str]]:
    """Write the results as ``[output]`` asks: netCDF, CSV, WAMIT files, the hull pressures and
    plots; (the netCDF file, every file written, notes on what was not). ``meshes`` are the
    bodies' hulls (their waterlines drawn on the field's pictures; by default ``mesh``)."""
    from wavebody.io.results.netcdf import write_results

    stem = Path(results_name).stem
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise WavebodyError(f"cannot create the output directory {directory}: {exc.strerror or exc}") from None
    from wavebody.cli.field_outputs import PANEL_VARIABLES, hull_pressure_files

    pressures = case.output.hull_pressure
    kept = ds if "netcdf" in pressures else ds.drop_vars([v for v in PANEL_VARIABLES if v in ds.variables])
    path = write_results(directory / results_name, kept)
    written = [path]
    notes: list[str] = []
    if ("vtu" in pressures or "vtu_time" in pressures) and "panel_pressure" in ds:
        written += hull_pressure_files(ds, directory / f"{stem}_hull_pressure", pressures)
    if "csv" in case.output.formats:
        from wavebody.io.results.csv_tables import write_dimensionless_csv

        written.append(write_dimensionless_csv(directory / f"{stem}_dimensionless.csv", ds))
    if "wamit" in case.output.formats:
        files, wamit_notes = _write_wamit(ds, directory / stem, case, motion_note)
        written += files
        notes += wamit_notes
    if case.output.plots:
        files, plot_note = _write_plots(ds, mesh, directory / PLOTS_DIR, "" if stem == "results" else f"{stem}_",
                                        meshes or [mesh])
        written += files
        if plot_note:
            notes.append(plot_note)
    return path, written, notes


def _run_system(case: Case, directory: Path, *, quiet: bool, results_name: str, resume: bool) -> Path:
    """:func:`run_case` for several bodies or generalized modes: the bodies checked and joined
    (:func:`wavebody.api_bodies.prepare_system`), the sweep solved and kept frequency by frequency
    as for one body (``--resume``, processes, a cluster), then the coupled statics and RAOs."""
    from wavebody.api_bodies import prepare_system, system_dataset
    from wavebody.sweep.runner import run_sweep
    from wavebody.sweep.store import FrequencyStore, sweep_fingerprint

    start = time.perf_counter()
    bodies = [_floating_body(spec, case) for spec in case.bodies]
    prepared = prepare_system(bodies, omega=case.waves.omega, wave_direction=case.waves.directions,
                              water_depth=case.environment.depth, rho=case.environment.rho, g=case.environment.g,
                              length_scale=case.waves.length_scale, connections=case.connections,
                              **{key: np.asarray(value, float) for key, value in case.system_matrices.items()})
    kwargs = prepared.solve_kwargs(case.solver, case.field)
    if case.field is not None:
        from wavebody.field import check_field_points

        check_field_points(case.field, prepared.hull, [b.name for b in bodies])
    if kwargs["lid"] is not None:
        from wavebody.sweep.parts import portable_mesh

        kwargs["lid"] = portable_mesh(kwargs["lid"])
    plain = {k: v for k, v in kwargs.items() if k not in ("modes", "lid")}
    fingerprint = sweep_fingerprint(prepared.hull, {**plain, **prepared.fingerprint()})
    store = FrequencyStore(directory / f"{Path(results_name).stem}{PARTIAL_SUFFIX}", fingerprint)
    resumed, store_note = _prepare_store(store, resume)
    try:
        raw = run_sweep(prepared.hull, kwargs, store=store, scheduler=case.solver.scheduler,
                        processes=case.solver.processes, progress=not quiet)
    except KeyboardInterrupt:
        kept = len(store.completed())
        if kept:
            raise KeyboardInterrupt(f"{kept} of {len(case.waves.omega)} frequencies are kept in {store.directory}; "
                                    "continue with --resume") from None
        raise
    ds = system_dataset(prepared, raw, case.field)
    motion_note = ds.attrs.get("rao_note")
    path, written, notes = _write_outputs(ds, prepared.hull, case, directory, results_name, motion_note,
                                          meshes=[b.mesh for b in bodies])
    store.remove()
    if not quiet:
        print("\n".join(_report_lines(case, ds, int(ds.attrs["nb_panels"]), time.perf_counter() - start,
                                       resumed=resumed, store_note=store_note, motion_note=motion_note,
                                       written=written, notes=notes)))
    return path


def _floating_body(spec: BodySpec, case: Case):
    """The FloatingBody of a case's body: its hull built as for one body, its tabulated modes
    spread over the hull's length along their axis, the neutral axis through the rotation centre."""
    from wavebody.cli.hull import build_hull
    from wavebody.floating_body import FloatingBody
    from wavebody.modes import AXES, TabulatedMode

    hull = build_hull(spec, case.environment)
    mesh = hull.mesh
    rc = spec.effective_rotation_center
    modes = []
    for m in spec.modes:
        along = mesh.vertices[:, AXES[m.axis]]
        modes.append(TabulatedMode(m.name, positions=m.positions, values=m.values, axis=m.axis, direction=m.direction,
                                   start=float(along.min()), length=float(np.ptp(along)),
                                   neutral=float(rc[AXES[m.direction]])))
    body = FloatingBody(
        mesh, mass=spec.mass, center_of_mass=spec.center_of_mass, rotation_center=spec.rotation_center,
        inertia=None if spec.inertia is None else np.asarray(spec.inertia, float),
        radii_of_gyration=spec.radii_of_gyration, dofs=spec.dofs, name=spec.name or mesh.name,
        lid=hull.lid if case.solver.irregular_frequency_removal else None, free_floating=spec.free_floating,
        external_mass=spec.external_mass, external_damping=spec.external_damping,
        external_stiffness=spec.external_stiffness, mesh_check=spec.mesh_check, modes=tuple(modes),
        generalized_mass=spec.generalized_mass, generalized_stiffness=spec.generalized_stiffness,
        mass_distribution=spec.mass_distribution)
    return body


def _solve_keeping(mesh: Mesh, case: Case, *, quiet: bool, store: FrequencyStore, lid: Mesh | None):
    """:func:`_solve`; on running out of memory or an interrupt, the error says how many solved
    frequencies ``store`` keeps for ``--resume``."""
    from wavebody.checks.preflight import out_of_memory_message

    try:
        return _solve(mesh, case, quiet=quiet, store=store, lid=lid)
    except MemoryError:
        kept = len(store.completed())
        note = (f"; {kept} solved frequenc{'y is' if kept == 1 else 'ies are'} kept in {store.directory} "
                f"(--resume)") if kept else ""
        raise WavebodyError(out_of_memory_message(mesh.nb_faces, symmetry_order=_symmetry_order(mesh, case))
                            + note) from None
    except KeyboardInterrupt:
        kept = len(store.completed())
        if kept:
            n = len(case.waves.omega)
            raise KeyboardInterrupt(f"{kept} of {n} frequencies are kept in {store.directory}; continue with "
                                    f"--resume") from None
        raise


def _report_lines(case: Case, ds, nb_panels: int, elapsed: float, *, resumed: int, store_note: str | None,
                  motion_note: str | None, written: list[Path], notes: list[str]) -> list[str]:
    """What a run prints at the end: the summary, the validity report, the files written."""
    from wavebody.dataset.report import validity_report

    lines = [_summary(case, ds.sizes, nb_panels, elapsed)]
    if resumed:
        lines.append(f"  ({resumed} of them kept from the interrupted run, solved before this one)")
    if store_note:
        lines.append(store_note)
    report = validity_report(ds)
    lines += report if report else ["No frequency flagged by the validity checks."]
    if motion_note:
        lines.append(motion_note)
    lines.append(f"Files written ({len(written)}):")
    lines += [f"  {p}" for p in written]
    lines += notes
    return lines


def _with_file_length_scale(case: Case, metadata: dict) -> Case:
    """The case with the mesh file's length scale (a GDF's ULEN) where the case gives none; a
    warning when both are given and differ."""
    from wavebody.cli.hull import length_scale_of

    ulen = length_scale_of(metadata)
    if ulen is None or abs(ulen - case.waves.length_scale) <= 1e-9 * ulen:
        return case
    if case.waves.length_scale_given:
        warnings.warn(f"{case.body.mesh}: the file gives ULEN = {ulen:g} m but [waves] length_scale = "
                      f"{case.waves.length_scale:g} m; the case's value scales the dimensionless and WAMIT outputs",
                      WavebodyWarning, stacklevel=3)
        return case
    logger.info("length scale of the dimensionless and WAMIT outputs: ULEN = %g m of %s", ulen, case.body.mesh)
    return dataclasses.replace(case, waves=dataclasses.replace(case.waves, length_scale=ulen))


def _symmetry_order(mesh: Mesh, case: Case) -> int:
    """Order of the symmetry group the solver will use on ``mesh`` (1: none)."""
    from wavebody.bem.symmetry import resolve_symmetry

    sym = resolve_symmetry(mesh, case.solver.symmetry)
    return sym.order if sym is not None else 1


def _write_wamit(ds, stem: Path, case: Case, motion_note: str | None) -> tuple[list[Path], list[str]]:
    """WAMIT .1 .2 .3 .3fk .3sc .4 .hst files (those the dataset allows), with notes on the missing."""
    from wavebody.io.results.wamit import WAMIT_FILES, write_wamit

    files = write_wamit(ds, stem, length_scale=case.waves.length_scale)
    written = {p.name[len(stem.name) + 1:] for p in files}
    notes = []
    if "4" not in written:
        why = "no RAOs, see above" if motion_note else "the results have no RAOs"
        notes.append(f"Not written: {stem.name}.4 ({why}).")
    if "hst" not in written:
        notes.append(f"Not written: {stem.name}.hst (the results have no hydrostatic stiffness).")
    others = [k for k in WAMIT_FILES if k not in written and k not in ("4", "hst")]
    if others:
        names = ", ".join(f"{stem.name}.{k}" for k in others)
        notes.append(f"Not written: {names} (not in the results).")
    return files, notes


def _write_plots(ds, mesh: Mesh, folder: Path, prefix: str,
                meshes: list[Mesh] | None = None) -> tuple[list[Path], str | None]:
    """PNG plots of a run, with a note when matplotlib is missing: the mesh; the added mass and
    damping against omega (SI units) and against nu (Garrison's dimensionless form); per DOF, the
    excitation and the RAO against omega (nu on top), one curve per heading where they are not
    negligible; flagged frequencies shaded."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return [], "Plots not drawn: matplotlib is not installed (pip install 'wavebody[plots]')."
    from wavebody.plots.coefficients import plot_added_mass_damping, significant_entries
    from wavebody.plots.common import save_figure, significant_headings
    from wavebody.plots.excitation import plot_excitation
    from wavebody.plots.mesh import plot_mesh
    from wavebody.plots.rao import plot_rao

    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise WavebodyError(f"cannot create the plots folder {folder}: {exc.strerror or exc}") from None
    written = [_png(folder / f"{prefix}mesh.png", lambda p: plot_mesh(
        mesh, p, normals=True, title=f"{mesh.name}: {mesh.nb_faces} panels below the free surface"))]
    regular = np.isfinite(ds["omega"].values) & (ds["omega"].values > 0)
    if not regular.any():
        return written, "No coefficient, excitation or RAO plots: no frequency between 0 and inf."
    entries = significant_entries(ds, rtol=PLOT_RELATIVE_FLOOR)
    if entries:
        for name, x, nondim in (("added_mass_damping_omega", "omega", False), ("added_mass_damping_nu", "nu", True)):
            if x not in ds.variables:
                continue
            written.append(_png(folder / f"{prefix}{name}.png", lambda p, x=x, nondim=nondim: save_figure(
                plot_added_mass_damping(ds, x=x, dimensionless=nondim, entries=entries), p)))
    written += _coupled_plots(ds, folder, prefix)
    betas = ds["wave_direction"].values
    for variable, stem, draw in (("excitation_force", "excitation", plot_excitation), ("rao", "rao", plot_rao)):
        if variable not in ds:
            continue
        for dof in (str(d) for d in ds["radiating_dof"].values):
            headings = significant_headings(ds, variable, dof, rtol=PLOT_RELATIVE_FLOOR)
            if headings:
                written.append(_png(folder / f"{prefix}{stem}_{dof.lower()}.png",
                                    lambda p, draw=draw, dof=dof, h=[float(betas[i]) for i in headings]: save_figure(
                                        draw(ds, dof, headings=h, rtol=PLOT_RELATIVE_FLOOR), p)))
    if "runup" in ds or "free_surface_elevation" in ds:
        from wavebody.cli.field_outputs import field_plots

        written += field_plots(ds, meshes or [mesh], folder, prefix, _png)
    return written, None


def _coupled_plots(ds, folder: Path, prefix: str) -> list[Path]:
    """With several bodies, per rigid DOF that two or more of them have, the added mass and
    damping of that DOF of each body, and between the bodies (``coupled_heave.png``...)."""
    from wavebody.dofs import DOF_NAMES
    from wavebody.plots.coefficients import plot_added_mass_damping
    from wavebody.plots.common import save_figure

    if "body" not in ds.coords:
        return []
    labels = [str(d) for d in ds["radiating_dof"].values]
    written = []
    for dof in DOF_NAMES:
        mine = [label for label in labels if label.rpartition("__")[2] == dof]
        if len(mine) < 2:
            continue
        entries = [(a, b) for k, a in enumerate(mine) for b in mine[k:]]
        title = f"{dof} of the bodies and between them: " + ", ".join(label.rpartition("__")[0] for label in mine)
        written.append(_png(folder / f"{prefix}coupled_{dof.lower()}.png", lambda p, e=entries, t=title: save_figure(
            plot_added_mass_damping(ds, x="omega", entries=e, title=t), p)))
    return written


def _png(path: Path, draw) -> Path:
    """Draw into a hidden temporary PNG next to ``path``, then move it over ``path``."""
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp.png")
    try:
        draw(tmp)
        os.replace(tmp, path)
    except BaseException:
        try:
            tmp.unlink()
        except OSError:
            pass
        raise
    return path


def _statics(mesh: Mesh, case: Case):
    """The body's statics (None for an open column) and why there will be no RAOs (None when
    there will be), before the sweep: a body out of equilibrium stops the run before any work."""
    from wavebody.body import MassProperties, compute_statics

    body = case.body
    if isinstance(body.mesh, ShapeSpec) and body.mesh.kwargs.get("bottom", True) is False:
        return None, "Open hull (bottom = false): no hydrostatics and no RAOs."
    props = None
    if body.mass is not None and body.center_of_mass is not None:
        props = MassProperties(body.mass, body.center_of_mass,
                               inertia=None if body.inertia is None else np.asarray(body.inertia, float),
                               radii_of_gyration=body.radii_of_gyration)
    statics = compute_statics(mesh, rho=case.environment.rho, g=case.environment.g,
                              rotation_center=body.effective_rotation_center, mass_properties=props,
                              free_floating=body.free_floating)
    if props is None:
        return statics, ("No RAOs: give [body] mass and center_of_mass (and inertia or radii_of_gyration "
                         "for rotations) to get them.")
    rotational = [d for d in body.dofs if is_rotation(d)]
    if rotational and body.inertia is None and body.radii_of_gyration is None:
        return statics, (f"No RAOs: the DOFs {', '.join(rotational)} need [body] inertia or "
                         "radii_of_gyration.")
    return statics, None


def _rao(case: Case, raw, statics, note: str | None):
    """The RAOs of the solved sweep (None where ``note`` says why not)."""
    from wavebody.motion import rao_from_results

    if statics is None or note is not None:
        return None
    body = case.body
    return rao_from_results(raw, statics, external_mass=body.external_mass, external_damping=body.external_damping,
                            external_stiffness=body.external_stiffness)


def _summary(case: Case, sizes, nb_panels: int, elapsed: float) -> str:
    omega = np.asarray(case.waves.omega, dtype=float)
    n_o, n_b = int(sizes["omega"]), int(sizes["wave_direction"])
    n_d = int(sizes.get("radiating_dof", len(case.body.dofs)))
    return (f"Solved {n_o} frequenc{'y' if n_o == 1 else 'ies'} (omega {omega.min():.4g} to {omega.max():.4g} rad/s) "
            f"x {n_b} direction{'' if n_b == 1 else 's'} for {n_d} DOF{'' if n_d == 1 else 's'} "
            f"on {nb_panels} panels in {elapsed:.1f} s.")
