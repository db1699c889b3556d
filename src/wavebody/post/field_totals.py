"""The wave field's totals from the potentials of a sweep and the body's motions.

The sweep keeps, at the field points, along the waterline and on the panels, the potentials of
the incident wave, of the diffraction problems and of the radiation problems
(:data:`wavebody.bem.results.FIELD_COLUMNS`). With the RAOs xi_j (per metre of wave amplitude) the
body moves with velocity -i omega xi_j, and the total potential is

    phi = phi_I + phi_D + sum_j (-i omega xi_j) phi_j;

without them the body is held fixed (phi = phi_I + phi_D). Then (time factor exp(-i omega t)) the
free-surface elevation is eta = (i omega / g) phi on z = 0, the linear dynamic pressure
p = i omega rho phi and the velocity grad phi. The run-up is the elevation along the waterline
less the body's own vertical displacement there (what a gauge fixed on the hull reads).
"""

from __future__ import annotations

import numpy as np

from wavebody.bem.results import RawResults

__all__ = ["field_totals", "ON_SURFACE"]

#: A field point this close to z = 0 (m) is on the free surface: its elevation is given.
ON_SURFACE = 1e-9


def _split(values: np.ndarray, n_dir: int):
    """(incident, diffraction, radiation) of an array of FIELD_COLUMNS columns (axis 1)."""
    return values[:, :n_dir], values[:, n_dir:2 * n_dir], values[:, 2 * n_dir:]


def _total(values: np.ndarray, n_dir: int, omega: np.ndarray, rao: np.ndarray | None) -> np.ndarray:
    """phi_I + phi_D (+ the radiated waves of the motions): (n_omega, n_dir, ...) complex."""
    inc, dif, rad = _split(values, n_dir)
    total = inc + dif
    if rao is not None:
        velocity = -1j * omega[:, None, None] * np.nan_to_num(np.asarray(rao, dtype=complex))
        total = total + np.einsum("wdj,wj...->wd...", velocity, rad)
    return total


def field_totals(raw: RawResults, rao: np.ndarray | None = None,
                 waterline_displacement: np.ndarray | None = None) -> dict[str, tuple]:
    """The dataset's field variables (docs/dataset.md) as ``{name: (dims, values)}``.

    Parameters
    ----------
    raw : RawResults
        A sweep that kept field, waterline or panel potentials.
    rao : (n_omega, n_dir, n_dof) complex, optional
        The motions (m or rad per metre of wave amplitude); without them the body is fixed.
    waterline_displacement : (n_dof, w) float, optional
        The vertical displacement of each waterline point per unit amplitude of each DOF (m per
        m or rad), for the run-up relative to the moving hull.

    Returns
    -------
    dict
        ``field_x``, ``field_y``, ``field_z`` (field_point); ``free_surface_elevation``,
        ``incident_elevation``, ``field_pressure`` (omega, wave_direction, field_point), complex;
        ``field_velocity`` (omega, wave_direction, field_point, space_coordinate); the
        potentials ``field_potential`` (the total), ``field_potential_incident``,
        ``field_potential_diffraction`` and ``field_potential_radiation`` (omega, radiating_dof,
        field_point; per unit velocity);
        ``field_point_inside`` (field_point); ``waterline_x``, ``waterline_y``, ``runup``
        (omega, wave_direction, waterline_point) and ``runup_max`` (omega, waterline_point), its
        largest amplitude over the headings; ``panel_pressure``,
        ``panel_pressure_diffraction`` (omega, wave_direction, panel) and
        ``panel_pressure_radiation`` (omega, radiating_dof, panel) with ``panel_center``
        (panel, space_coordinate), ``panel_corners`` (panel, corner, space_coordinate).
    """
    n_dir = raw.wave_direction.size
    w = np.asarray(raw.omega, dtype=float)
    waves = np.where(np.isfinite(w) & (w > 0), w, np.nan)  # no waves at the limits
    to_eta = (1j * waves / raw.g)[:, None, None]
    to_p = (1j * waves * raw.rho)[:, None, None]
    out: dict[str, tuple] = {}
    if raw.field_potential is not None:
        pts = np.asarray(raw.field_points, dtype=float)
        fdim = ("omega", "wave_direction", "field_point")
        out["field_point"] = (("field_point",), np.arange(pts.shape[0]))
        for axis, name in enumerate(("field_x", "field_y", "field_z")):
            out[name] = (("field_point",), pts[:, axis])
        total = _total(raw.field_potential, n_dir, w, rao)
        surface = np.abs(pts[:, 2]) <= ON_SURFACE
        eta = np.where(surface[None, None, :], to_eta * total, np.nan)
        inc = np.where(surface[None, None, :], to_eta * raw.field_potential[:, :n_dir], np.nan)
        inc_phi, dif_phi, rad_phi = _split(raw.field_potential, n_dir)
        out["free_surface_elevation"] = (fdim, eta)
        out["incident_elevation"] = (fdim, inc)
        out["field_pressure"] = (fdim, to_p * total)
        out["field_potential"] = (fdim, total)
        out["field_potential_incident"] = (fdim, inc_phi)
        out["field_potential_diffraction"] = (fdim, dif_phi)
        out["field_potential_radiation"] = (("omega", "radiating_dof", "field_point"), rad_phi)
        out["field_point_inside"] = (("field_point",), np.asarray(raw.field_inside, dtype=bool))
        if raw.field_gradient is not None:
            out["field_velocity"] = (fdim + ("space_coordinate",), _total(raw.field_gradient, n_dir, w, rao))
    if raw.waterline_potential is not None:
        pts = np.asarray(raw.waterline_points, dtype=float)
        out["waterline_point"] = (("waterline_point",), np.arange(pts.shape[0]))
        out["waterline_x"] = (("waterline_point",), pts[:, 0])
        out["waterline_y"] = (("waterline_point",), pts[:, 1])
        runup = to_eta * _total(raw.waterline_potential, n_dir, w, rao)
        if rao is not None and waterline_displacement is not None:
            runup = runup - np.einsum("wdj,jp->wdp", np.asarray(rao, dtype=complex),
                                      np.asarray(waterline_displacement, dtype=float))
        out["runup"] = (("omega", "wave_direction", "waterline_point"), runup)
        out["runup_max"] = (("omega", "waterline_point"), np.abs(runup).max(axis=1))
    if raw.panel_potential is not None:
        corners = np.asarray(raw.panel_corners, dtype=float)
        pdim = ("omega", "wave_direction", "panel")
        inc, dif, rad = _split(raw.panel_potential, n_dir)
        triangle = np.all(corners[:, 3] == corners[:, 2], axis=1)
        center = np.where(triangle[:, None], corners[:, :3].mean(axis=1), corners.mean(axis=1))
        out["panel"] = (("panel",), np.arange(corners.shape[0]))
        out["corner"] = (("corner",), np.arange(4))
        out["panel_center"] = (("panel", "space_coordinate"), center)
        out["panel_corners"] = (("panel", "corner", "space_coordinate"), corners)
        out["panel_pressure"] = (pdim, to_p * _total(raw.panel_potential, n_dir, w, rao))
        out["panel_pressure_diffraction"] = (pdim, to_p * (inc + dif))
        out["panel_pressure_radiation"] = (("omega", "radiating_dof", "panel"), to_p * rad)
    return out
