"""The ``[solver]`` and ``[output]`` sections of a case file: how the case is solved (read
into the :class:`~wavebody.options.SolverOptions` the API shares) and what is written, and where
(an :class:`~wavebody.cli.case_records.Output`).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from wavebody.cli._case_keys import _SECTIONS, _bool, _Ctx, _fmt, _int_positive, _list, _suggest
from wavebody.cli.case_records import Output
from wavebody.errors import CaseError
from wavebody.options import SolverOptions  # the one record of the solver options (API and case file)

_FORMULATIONS = ("direct", "source")
_LINEAR_SOLVERS = ("auto", "lu", "gmres")
_FORMATS = ("netcdf", "wamit", "csv")
_HULL_PRESSURE = ("vtu", "vtu_time", "netcdf")
_PLANES = ("xz", "yz")
_ROTATION = "rotation"


def _is_rotation_order(value: str) -> bool:
    """True for ``"rotation:N"`` with N an integer >= 2."""
    head, _, tail = value.partition(":")
    return head == _ROTATION and tail.isdigit() and int(tail) >= 2


def _solver(source: str, table: Mapping[str, Any]) -> SolverOptions:
    ctx = _Ctx(source, "solver")
    ctx.check_keys(table, _SECTIONS["solver"])
    opts = SolverOptions()
    formulation = table.get("formulation", opts.formulation)
    if formulation not in _FORMULATIONS:
        hint = _suggest(formulation, _FORMULATIONS) if isinstance(formulation, str) else ""
        raise ctx.bad("formulation", formulation, f"must be one of: {', '.join(_FORMULATIONS)}{hint}")
    ifr = (_bool(ctx, "irregular_frequency_removal", table["irregular_frequency_removal"])
           if "irregular_frequency_removal" in table else opts.irregular_frequency_removal)
    symmetry: str | tuple[str, ...] = opts.symmetry
    if "symmetry" in table:
        value = table["symmetry"]
        message = ('must be "auto", "none", or a list of mirror planes among "xz", "yz", or "rotation" / '
                   '"rotation:N" (N-fold rotation about the z axis, N an integer >= 2)')
        if isinstance(value, str):
            if value not in ("auto", "none", _ROTATION) and not _is_rotation_order(value):
                raise ctx.bad("symmetry", value, message)
            symmetry = value
        elif isinstance(value, list):
            if not all(isinstance(p, str) and p in _PLANES for p in value) or len(set(value)) != len(value):
                raise ctx.bad("symmetry", value, message)
            symmetry = tuple(p for p in _PLANES if p in value) if value else "none"
        else:
            raise ctx.bad("symmetry", value, message)
    scheduler = None
    if "scheduler" in table:
        value = table["scheduler"]
        if not isinstance(value, str) or not value.strip():
            raise ctx.bad("scheduler", value, 'must be the address of a dask scheduler, e.g. "tcp://10.0.0.5:8786"')
        scheduler = value.strip()
    processes = _int_positive(ctx, "processes", table["processes"]) if "processes" in table else None
    if scheduler is not None and processes is not None:
        raise CaseError(f"{source}: [solver] give either 'scheduler' (a dask cluster) or 'processes' (local "
                        f"processes), not both")
    linear_solver = table.get("linear_solver", opts.linear_solver)
    if linear_solver not in _LINEAR_SOLVERS:
        hint = _suggest(linear_solver, _LINEAR_SOLVERS) if isinstance(linear_solver, str) else ""
        raise ctx.bad("linear_solver", linear_solver, f"must be one of: {', '.join(_LINEAR_SOLVERS)}{hint}")
    return SolverOptions(formulation=formulation, irregular_frequency_removal=ifr, symmetry=symmetry,
                         scheduler=scheduler, processes=processes, linear_solver=linear_solver)


def _output(source: str, table: Mapping[str, Any], base_dir: Path) -> Output:
    ctx = _Ctx(source, "output")
    ctx.check_keys(table, _SECTIONS["output"])
    out = Output()
    directory = base_dir / out.directory
    if "directory" in table:
        value = table["directory"]
        if not isinstance(value, str) or not value:
            raise ctx.bad("directory", value, "must be a directory name")
        if "\x00" in value:
            raise ctx.bad("directory", value, "a directory name cannot contain the NUL character \\u0000")
        directory = Path(value) if Path(value).is_absolute() else base_dir / value
    formats = out.formats
    if "formats" in table:
        value = table["formats"]
        items = _list(ctx, "formats", value, what=f"formats ({', '.join(_FORMATS)})")
        for item in items:
            if item not in _FORMATS:
                hint = _suggest(item, _FORMATS) if isinstance(item, str) else ""
                raise ctx.bad("formats", value, f"unknown format {_fmt(item)} (allowed: {', '.join(_FORMATS)}){hint}")
        formats = tuple(f for f in _FORMATS if f in items)
    plots = _bool(ctx, "plots", table["plots"]) if "plots" in table else out.plots
    hull_pressure = out.hull_pressure
    if "hull_pressure" in table:
        value = table["hull_pressure"]
        items = [value] if isinstance(value, str) else value
        if not isinstance(items, list) or not items or not all(v in _HULL_PRESSURE for v in items):
            raise ctx.bad("hull_pressure", value, f"must be one of {', '.join(map(repr, _HULL_PRESSURE))} or a list "
                          "of them (VTU files for ParaView per frequency, or over one period of each; the results "
                          "file)")
        hull_pressure = tuple(v for v in _HULL_PRESSURE if v in items)
    return Output(directory=directory, formats=formats, plots=plots, hull_pressure=hull_pressure)
