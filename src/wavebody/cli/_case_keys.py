"""The key readers the sections of a case file share (private to :mod:`wavebody.cli.case`).

The table of sections and their keys, how a value is written back in a message (:func:`_fmt`),
the "did you mean" hint (:func:`_suggest`), the place of a value (:class:`_Ctx`: file and
section, and the :class:`~wavebody.errors.CaseError` naming them), and the readers of numbers,
flags, lists and 3-vectors, each refusing a bad value with a message naming the key.
"""

from __future__ import annotations

import difflib
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from wavebody import validation
from wavebody.cli.case_records import Vector3
from wavebody.errors import CaseError, InputError

# ---------------------------------------------------------------------------------------- tables
_SECTIONS: dict[str, tuple[str, ...]] = {
    "environment": ("depth", "rho", "g"),
    "body": ("mesh", "mass", "center_of_mass", "rotation_center", "inertia", "radii_of_gyration", "dofs",
             "free_floating", "external_mass", "external_damping", "external_stiffness", "translation", "lid",
             "mesh_check", "name", "modes", "generalized_mass", "generalized_stiffness", "mass_distribution"),
    "waves": ("omega", "period", "nu", "directions", "length_scale"),
    "solver": ("formulation", "irregular_frequency_removal", "symmetry", "scheduler", "processes",
               "linear_solver"),
    "output": ("directory", "formats", "plots", "hull_pressure"),
    "field": ("points", "grid", "velocity", "runup"),
    "connection": ("bodies", "dof", "stiffness", "damping"),
    "system": ("external_mass", "external_damping", "external_stiffness"),
}
#: Sections that may be TOML arrays of tables ([[body]], [[connection]]).
_ARRAY_SECTIONS = ("body", "connection")
_REQUIRED_SECTIONS = ("body", "waves")


# ---------------------------------------------------------------------------------------- helpers
def _fmt(value: Any) -> str:
    """A value written back as in TOML, for messages."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, Mapping):
        return "{ " + ", ".join(f"{k} = {_fmt(v)}" for k, v in value.items()) + " }"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return str(value)


def _suggest(word: str, choices: Sequence[str], *, template: str = "'{}'") -> str:
    """"; did you mean 'x'?" for the closest of ``choices`` (case-insensitive), or ""."""
    lower = {c.lower(): c for c in choices}
    close = difflib.get_close_matches(word.lower(), list(lower), n=1, cutoff=0.6)
    return f"; did you mean {template.format(lower[close[0]])}?" if close else ""


@dataclass(frozen=True)
class _Ctx:
    """Where a value comes from: the file label and the section."""

    source: str
    section: str

    def bad(self, key: str, value: Any, message: str) -> CaseError:
        return CaseError(f"{self.source}: [{self.section}] {key} = {_fmt(value)}: {message}")

    def checked(self, check, key: str, value: Any, **options: Any) -> Any:
        """``check(key, value, **options)`` of :mod:`wavebody.validation` (the checks the API
        shares), its InputError turned into a CaseError naming the file and the section."""
        try:
            return check(key, value, **options)
        except InputError as exc:
            raise CaseError(f"{self.source}: [{self.section}] {exc}") from None

    def missing(self, key: str, hint: str = "") -> CaseError:
        return CaseError(f"{self.source}: [{self.section}] missing key '{key}'{hint}")

    def check_keys(self, table: Mapping[str, Any], allowed: Sequence[str], *, prefix: str = "") -> None:
        for key in table:
            if key not in allowed:
                raise CaseError(
                    f"{self.source}: [{self.section}] unknown key '{prefix}{key}' "
                    f"(allowed: {', '.join(allowed)}){_suggest(key, allowed)}"
                )


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _number(ctx: _Ctx, key: str, value: Any) -> float:
    if not _is_number(value):
        raise ctx.bad(key, value, "must be a number")
    out = float(value)
    if math.isnan(out):
        raise ctx.bad(key, value, "must be a number, not nan")
    return out


def _positive(ctx: _Ctx, key: str, value: Any, *, allow_inf: bool = False) -> float:
    _number(ctx, key, value)
    return ctx.checked(validation.positive, key, value, allow_inf=allow_inf)


def _finite(ctx: _Ctx, key: str, value: Any) -> float:
    out = _number(ctx, key, value)
    if not math.isfinite(out):
        raise ctx.bad(key, value, "must be finite")
    return out


def _bool(ctx: _Ctx, key: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise ctx.bad(key, value, "must be true or false")
    return value


def _int_positive(ctx: _Ctx, key: str, value: Any) -> int:
    if not isinstance(value, int) or isinstance(value, bool) or value <= 0:
        raise ctx.bad(key, value, "must be a positive integer")
    return int(value)


def _list(ctx: _Ctx, key: str, value: Any, *, what: str) -> list[Any]:
    if not isinstance(value, list):
        raise ctx.bad(key, value, f"must be a list of {what}")
    if not value:
        raise ctx.bad(key, value, f"must be a non-empty list of {what}")
    return value


def _vector3(ctx: _Ctx, key: str, value: Any, *, nonnegative: bool = False, positive: bool = False) -> Vector3:
    what = "3 positive numbers" if positive else "3 non-negative numbers" if nonnegative else "3 numbers"
    if not isinstance(value, list) or len(value) != 3 or not all(_is_number(v) for v in value):
        raise ctx.bad(key, value, f"must be a list of {what} (m)")
    out = tuple(float(v) for v in value)
    if not all(math.isfinite(v) for v in out):
        raise ctx.bad(key, value, f"must be a list of {what}, all finite (m)")
    if positive and not all(v > 0.0 for v in out):
        raise ctx.bad(key, value, f"must be a list of {what} (m)")
    if nonnegative and not all(v >= 0.0 for v in out):
        raise ctx.bad(key, value, f"must be a list of {what} (m)")
    return out  # type: ignore[return-value]


def _distinct(ctx: _Ctx, key: str, given: Any, values: Sequence[float], unit: str) -> None:
    seen: set[float] = set()
    for v in values:
        if v in seen:
            raise ctx.bad(key, given, f"values must be distinct ({v:g} {unit} appears twice)")
        seen.add(v)
