"""The ``[field]`` section of a case file: the wave field to compute besides the loads, read into
the :class:`wavebody.Field` the API takes (points, a horizontal grid, velocities, the run-up; the
hull pressures come with ``[output] hull_pressure``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from wavebody.cli._case_keys import _SECTIONS, _bool, _Ctx
from wavebody.errors import InputError
from wavebody.field import Field

__all__ = ["field_section"]


def field_section(source: str, table: Mapping[str, Any] | None, hull_pressure: bool) -> Field | None:
    """The case's :class:`~wavebody.Field` (None when it asks for none).

    Parameters
    ----------
    source : str
        The case file's label for messages.
    table : mapping or None
        ``[field]``: ``points = [[x, y, z], ...]``, ``grid = { x = {start, stop, num}, y = {...},
        z = 0.0 }``, ``velocity`` (false), ``runup`` (true).
    hull_pressure : bool
        ``[output] hull_pressure`` asks for the panels' pressures.

    Raises
    ------
    CaseError
        Naming the key and value at fault.
    """
    if table is None and not hull_pressure:
        return None
    table = table or {}
    ctx = _Ctx(source, "field")
    ctx.check_keys(table, _SECTIONS["field"])
    flags = {key: _bool(ctx, key, table[key]) for key in ("velocity", "runup") if key in table}
    if table and "points" not in table and "grid" not in table and not flags.get("runup", False):
        raise _missing(source)
    points = table.get("points", ())
    if "points" in table and not (isinstance(points, list) and all(
            isinstance(p, list) and len(p) == 3 and all(isinstance(c, (int, float)) and not isinstance(c, bool)
                                                        for c in p) for p in points)):
        raise ctx.bad("points", points, "must be a list of [x, y, z] points (m)")
    grid = table.get("grid")
    if grid is not None and not isinstance(grid, Mapping):
        raise ctx.bad("grid", grid, "must be a table { x = { start, stop, num }, y = { ... }, z = 0.0 }")
    try:
        return Field(points=points, grid=grid, velocity=flags.get("velocity", False),
                     runup=flags.get("runup", bool(table)), hull_pressure=hull_pressure)
    except InputError as exc:
        key = "grid" if "grid" in str(exc) else "points"
        raise ctx.bad(key, table.get(key), str(exc).removeprefix("field ")) from None


def _missing(source: str):
    from wavebody.errors import CaseError

    return CaseError(f"{source}: [field] needs 'points' or 'grid' (or runup = true alone)")
