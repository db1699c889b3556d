"""Split the solver's results into frequencies and put parts of a sweep back together.

:func:`wavebody.sweep.driver.solve` returns per-frequency arrays and a few frequency-independent
ones. Two of the latter depend on the frequencies of the call: the Kochin directions (a grid that
resolves the largest wavenumber of the call) and the estimated irregular wavenumbers (computed up
to 1.2 times the largest K = omega^2 / g of the call). Parts of one sweep therefore concatenate
into exactly what one call over the whole sweep returns when

- every part is solved with the Kochin directions of the whole sweep
  (:func:`sweep_kochin_angles`, passed as ``solve(..., kochin_theta=...)``), and
- the irregular wavenumbers and the lid settings are taken from the part that holds the sweep's
  largest frequency (its call saw the same largest K as a call over the whole sweep; the lid
  decision of each frequency only looks at irregular wavenumbers below 1.09 K, which every part
  computes alike).

Example
-------
>>> import numpy as np
>>> from wavebody.bem.results import RawResults
>>> from wavebody.sweep.combine import concatenate, frequency_parts
>>> n = np.full((2, 1, 1), np.nan + 0j)
>>> raw = RawResults(omega=np.array([1.0, 2.0]), wave_direction=np.array([0.0]), dofs=("Heave",),
...                  added_mass=np.array([[[1.0]], [[2.0]]]), radiation_damping=np.zeros((2, 1, 1)),
...                  froude_krylov_force=n, diffraction_force=n, haskind_excitation_force=n,
...                  rho=1025.0, g=9.81, water_depth=np.inf, rotation_center=np.zeros(3), nb_panels=10)
>>> parts = frequency_parts(raw)
>>> [float(p.omega[0]) for p in parts], concatenate(parts[::-1]).added_mass.ravel().tolist()
([1.0, 2.0], [2.0, 1.0])
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from wavebody.bem.results import RawResults
from wavebody.errors import SolverError
from wavebody.mesh.mesh import Mesh

__all__ = ["PER_FREQUENCY", "SHARED", "frequency_part", "frequency_parts", "concatenate", "sweep_kochin_angles"]

#: Fields of :class:`RawResults` with a leading frequency axis (None allowed for the optional ones).
PER_FREQUENCY: tuple[str, ...] = (
    "omega", "added_mass", "radiation_damping", "froude_krylov_force", "diffraction_force",
    "haskind_excitation_force", "kochin_radiation", "kochin_diffraction", "far_field_damping",
    "newman_damping", "lid_used", "field_potential", "field_gradient", "waterline_potential", "panel_potential",
)
#: Frequency-independent fields that all parts of a sweep must share.
SHARED: tuple[str, ...] = (
    "wave_direction", "dofs", "rho", "g", "water_depth", "rotation_center", "nb_panels", "body_size",
    "panel_size", "kochin_theta", "field_points", "field_inside", "waterline_points", "panel_corners",
)
# settings entries that are lists over the frequencies of the call
_PER_FREQUENCY_SETTINGS = ("lid_used",)


def sweep_kochin_angles(mesh: Mesh, omega: Sequence[float], *, water_depth: float, g: float,
                        symmetry="auto") -> np.ndarray:
    """The Kochin directions (rad) that :func:`~wavebody.sweep.driver.solve` picks for a whole sweep.

    Parameters
    ----------
    mesh : Mesh
        The hull given to the solver.
    omega : sequence of float
        All frequencies of the sweep (rad/s); 0 and inf are ignored.
    water_depth : float
        Depth (m) or ``inf``.
    g : float
        Gravity (m/s^2).
    symmetry : str, Planes, Rotation or None
        The solver's ``symmetry`` argument (or the symmetry resolved): with a rotational symmetry
        of order n the number of directions is a multiple of n, as the solver makes it.

    Returns
    -------
    (n_theta,) float
        Uniform directions over [0, 2 pi): :func:`wavebody.post.kochin.kochin_angles` at the
        wavenumber of the largest frequency and the body's horizontal radius, computed as the
        solver does.
    """
    from wavebody.bem.problem import default_kochin_theta
    from wavebody.bem.symmetry import resolve_symmetry

    return default_kochin_theta(mesh, omega, float(water_depth), float(g), resolve_symmetry(mesh, symmetry))


def frequency_part(raw: RawResults, i: int) -> RawResults:
    """The results of frequency ``i`` of ``raw`` alone (frequency-independent fields kept)."""
    changes = {}
    for name in PER_FREQUENCY:
        value = getattr(raw, name)
        changes[name] = None if value is None else np.asarray(value)[i:i + 1].copy()
    settings = dict(raw.settings)
    for key in _PER_FREQUENCY_SETTINGS:
        if key in settings:
            settings[key] = list(settings[key])[i:i + 1]
    changes["settings"] = settings
    return dataclasses.replace(raw, **changes)


def frequency_parts(raw: RawResults) -> list[RawResults]:
    """One :class:`RawResults` per frequency of ``raw``, in its order.

    Each part keeps the frequency-independent fields and settings of ``raw``; the per-frequency
    settings (``lid_used``) are cut to the one frequency.
    """
    return [frequency_part(raw, i) for i in range(len(raw.omega))]


def _same(a, b) -> bool:
    if isinstance(a, tuple) or isinstance(b, tuple):
        return tuple(a) == tuple(b)
    return bool(np.array_equal(np.asarray(a), np.asarray(b), equal_nan=np.asarray(a).dtype.kind in "fc"))


def _top_part(parts: Sequence[RawResults]) -> RawResults:
    """The part holding the largest finite positive frequency (the first part if there is none)."""
    best, best_w = parts[0], -np.inf
    for part in parts:
        w = np.asarray(part.omega, dtype=float)
        w = w[np.isfinite(w) & (w > 0)]
        if w.size and w.max() > best_w:
            best, best_w = part, float(w.max())
    return best


def concatenate(parts: Sequence[RawResults]) -> RawResults:
    """Join the results of parts of one sweep along the frequency axis, in the order given.

    Parameters
    ----------
    parts : sequence of RawResults
        Solved with the same mesh and options and, for the Kochin functions, the same directions
        (see the module docstring).

    Returns
    -------
    RawResults
        The per-frequency arrays joined; the shared fields of the parts; the irregular
        wavenumbers and the solver settings of the part with the largest frequency, with the
        per-frequency ``lid_used`` setting joined.

    Raises
    ------
    SolverError
        If ``parts`` is empty or the parts disagree on a shared field (for instance the Kochin
        directions, the DOFs or the water depth), or only some of them hold an optional array.
    """
    if not parts:
        raise SolverError("no results to concatenate: the sweep has no frequencies")
    first = parts[0]
    for name in SHARED:
        for part in parts[1:]:
            if not _same(getattr(first, name), getattr(part, name)):
                raise SolverError(f"cannot join the parts of the sweep: they differ in '{name}' "
                                  f"(at omega = {float(part.omega[0]):.6g} rad/s)")
    changes = {}
    for name in PER_FREQUENCY:
        values = [getattr(p, name) for p in parts]
        present = [v is not None for v in values]
        if not any(present):
            changes[name] = None
        elif not all(present):
            raise SolverError(f"cannot join the parts of the sweep: only some of them hold '{name}'")
        else:
            changes[name] = np.concatenate([np.asarray(v) for v in values], axis=0)
    top = _top_part(parts)
    settings = dict(top.settings)
    for key in _PER_FREQUENCY_SETTINGS:
        if all(key in p.settings for p in parts):
            settings[key] = [v for p in parts for v in list(p.settings[key])]
        else:
            settings.pop(key, None)
    changes["settings"] = settings
    changes["irregular_wavenumbers"] = np.asarray(top.irregular_wavenumbers, dtype=float).copy()
    return dataclasses.replace(first, **changes)
