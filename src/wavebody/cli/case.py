"""The case file (TOML, docs/case-file.md) parsed into frozen, validated dataclasses.

Every problem is a :class:`~wavebody.errors.CaseError` whose message names the file, the
section and key, the value given and what is allowed, e.g.
``case.toml: [environment] depth = -3.0: must be positive or inf``.

This module is the parser's door: :func:`load_case`, :func:`loads_case`, :func:`parse_case` and
the :class:`Case` they return; every public name of the parts below is re-exported here. The
parts, lowest first:

- :mod:`~wavebody.cli.case_records`: the records of the sections (:class:`Environment`,
  :class:`BodySpec`, :class:`ShapeSpec`, :class:`Waves`, :class:`Output`);
- :mod:`~wavebody.cli._case_keys`: the table of sections and keys, and the key readers the
  sections share (the messages are made there);
- :mod:`~wavebody.cli.case_body` (``[body]``), :mod:`~wavebody.cli.case_waves`
  (``[environment]``, ``[waves]``) and :mod:`~wavebody.cli.case_settings` (``[solver]``,
  ``[output]``): one module per group of sections.

Example
-------
>>> from wavebody.cli.case import loads_case
>>> case = loads_case('''
... [body]
... mesh = { shape = "sphere", radius = 1.0, panels = 200 }
... [waves]
... omega = { start = 0.5, stop = 1.5, num = 3 }
... directions = [0.0, 90.0]
... ''', source="demo.toml")
>>> case.waves.omega
(0.5, 1.0, 1.5)
>>> [round(d, 4) for d in case.waves.directions]
[0.0, 1.5708]
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

# the parser's parts (see above); their public names are re-exported, so that importers need
# only this module
from wavebody.cli._case_keys import _ARRAY_SECTIONS, _REQUIRED_SECTIONS, _SECTIONS, _fmt, _suggest
from wavebody.cli.case_bodies import body_tables, connections_of, system_matrices
from wavebody.cli.case_body import MAX_PANELS, _body
from wavebody.cli.case_field import field_section
from wavebody.cli.case_records import BodySpec, Environment, Output, ShapeSpec, Vector3, Waves
from wavebody.cli.case_settings import _output, _solver
from wavebody.cli.case_waves import MAX_DEGREES, MAX_FREQUENCIES, _environment, _waves
from wavebody.errors import CaseError
from wavebody.field import Field
from wavebody.options import SolverOptions  # the one record of the solver options (API and case file)

__all__ = [
    "MAX_DEGREES",
    "MAX_FREQUENCIES",
    "MAX_PANELS",
    "BodySpec",
    "Case",
    "CaseError",
    "Environment",
    "Output",
    "ShapeSpec",
    "SolverOptions",
    "Vector3",
    "Waves",
    "load_case",
    "loads_case",
    "parse_case",
]


@dataclass(frozen=True)
class Case:
    """A whole case file.

    Attributes
    ----------
    environment, body, waves, solver, output
        The sections (``body``: the first body).
    source : pathlib.Path or None
        The case file read, if any.
    bodies : tuple of BodySpec
        Every body of ``[[body]]`` (``(body,)`` for one).
    connections : tuple of wavebody.bodies.Connection
        The ``[[connection]]`` springs and dampers.
    system : dict
        ``[system]``: external matrices over the DOFs of all the bodies.
    field : wavebody.Field or None
        ``[field]`` (and ``[output] hull_pressure``): the wave field to compute.
    """

    environment: Environment
    body: BodySpec
    waves: Waves
    solver: SolverOptions = field(default_factory=SolverOptions)
    output: Output = field(default_factory=Output)
    source: Path | None = None
    bodies: tuple[BodySpec, ...] = ()
    connections: tuple = ()
    system_matrices: dict = field(default_factory=dict)
    field: Field | None = None

    def __post_init__(self) -> None:
        if not self.bodies:
            object.__setattr__(self, "bodies", (self.body,))

    @property
    def system(self) -> bool:
        """True when the case needs the solve of several bodies or generalized modes."""
        return (len(self.bodies) > 1 or bool(self.connections) or bool(self.system_matrices)
                or any(b.modes for b in self.bodies))


# ---------------------------------------------------------------------------------------- entry points
def parse_case(data: Mapping[str, Any], *, source: str = "<case>", base_dir: str | Path = ".") -> Case:
    """Validate an already-decoded case (the dictionary ``tomllib`` returns).

    Parameters
    ----------
    data : mapping
        Sections ``environment``, ``body`` (required), ``waves`` (required), ``solver``,
        ``output``.
    source : str
        The file name used in messages.
    base_dir : path-like
        Directory against which relative mesh and output paths are resolved.

    Returns
    -------
    Case

    Raises
    ------
    CaseError
        Naming the file, section, key and value at fault, and what is allowed.
    """
    base = Path(base_dir)
    sections = ", ".join(f"[{s}]" for s in _SECTIONS)
    if not isinstance(data, Mapping):
        raise CaseError(f"{source}: a case must be a table of sections ({sections}), got {_fmt(data)}")
    for name, value in data.items():
        if name in _ARRAY_SECTIONS and isinstance(value, list):
            continue
        if not isinstance(value, Mapping):
            raise CaseError(f"{source}: unknown top-level key '{name}' = {_fmt(value)} (keys belong in one of the "
                            f"sections {sections})")
        if name not in _SECTIONS:
            hint = _suggest(name, tuple(_SECTIONS), template="[{}]")
            raise CaseError(f"{source}: unknown section [{name}] (allowed: {sections}){hint}")
    for name in _REQUIRED_SECTIONS:
        if name not in data:
            raise CaseError(f"{source}: missing section [{name}]")
    tables: dict[str, Mapping[str, Any]] = {name: data.get(name, {}) for name in _SECTIONS}
    env = _environment(source, tables["environment"])
    body_list = body_tables(source, tables["body"])
    several = len(body_list) > 1 or isinstance(tables["body"], list)
    bodies = tuple(_body(source, t, base, env, section=f"body {t.get('name', i + 1)}" if several else "body")
                   for i, t in enumerate(body_list))
    names = [b.name or f"body{i + 1}" for i, b in enumerate(bodies)]
    connections = connections_of(source, data["connection"], names) if "connection" in data else ()
    matrices = system_matrices(source, tables["system"], _labels(bodies, names)) if "system" in data else {}
    waves = _waves(source, tables["waves"], env)
    solver = _solver(source, tables["solver"])
    output = _output(source, tables["output"], base)
    wave_field = field_section(source, data.get("field"), bool(output.hull_pressure))
    return Case(environment=env, body=bodies[0], waves=waves, solver=solver, output=output, bodies=bodies,
                connections=connections, system_matrices=matrices, field=wave_field)


def _labels(bodies: tuple[BodySpec, ...], names: list[str]) -> list[str]:
    """The DOF labels of the case's bodies, in the order of the results."""
    several = len(bodies) > 1
    return [f"{name}__{d}" if several else d for b, name in zip(bodies, names)
            for d in tuple(b.dofs) + tuple(m.name for m in b.modes)]


def loads_case(text: str, *, source: str = "<case>", base_dir: str | Path = ".") -> Case:
    """Parse the text of a case file; see :func:`parse_case`.

    Raises
    ------
    CaseError
        If the text is not valid TOML or the case is invalid.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{source}: invalid TOML: {exc}") from None
    return parse_case(data, source=source, base_dir=base_dir)


def load_case(path: str | Path) -> Case:
    """Read and validate a case file.

    Parameters
    ----------
    path : path-like
        The TOML file; relative mesh and output paths in it are relative to its directory.

    Returns
    -------
    Case
        With ``source`` set to ``path``.

    Raises
    ------
    CaseError
        If the file is missing or unreadable, is not valid TOML, or the case is invalid.
    """
    path = Path(path)
    label = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise CaseError(f"{label}: no such case file") from None
    except IsADirectoryError:
        raise CaseError(f"{label}: is a directory, not a case file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseError(f"{label}: cannot read the case file ({exc})") from None
    case = loads_case(text, source=label, base_dir=path.resolve().parent)
    return dataclasses.replace(case, source=path)
