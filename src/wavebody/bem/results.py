"""Raw results of a frequency sweep: plain numpy arrays, no xarray (the dataset layer converts)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wavebody.dofs import DOF_NAMES

__all__ = ["DOF_NAMES", "RawResults", "FIELD_COLUMNS"]

#: The column order of the field, waterline and panel potentials of :class:`RawResults`.
FIELD_COLUMNS = ("incident per heading", "diffraction per heading", "radiation per DOF")


@dataclass(frozen=True)
class RawResults:
    """Hydrodynamic coefficients of one body for a sweep of frequencies and headings.

    All quantities are dimensional SI, time convention Re[Z exp(-i omega t)], per metre of wave
    amplitude for the loads. Index order of matrices: (influenced_dof i, radiating_dof j).

    Attributes
    ----------
    omega : (n_omega,) float
        Angular frequencies (rad/s); may contain 0 and inf (added-mass limits only).
    wave_direction : (n_dir,) float
        Directions the waves travel to (rad, from +x towards +y).
    dofs : tuple of str
        Names of the rigid-body DOFs, a subset of :data:`DOF_NAMES` in that order.
    added_mass, radiation_damping : (n_omega, n_dof, n_dof) float
        A_ij (kg, kg m, kg m^2) and B_ij (kg/s, ...); B is 0 at omega = 0 and inf.
    froude_krylov_force, diffraction_force : (n_omega, n_dir, n_dof) complex
        N/m or N m/m; NaN at omega = 0 and inf (no excitation there).
    haskind_excitation_force : (n_omega, n_dir, n_dof) complex
        Excitation from Haskind's relation (radiation potentials and the incident wave).
    rho, g, water_depth : float
        Water density (kg/m^3), gravity (m/s^2), depth (m, inf for deep water).
    rotation_center : (3,) float
        Point about which rotations and moments are taken (m).
    nb_panels : int
        Number of hull panels.
    settings : dict
        Solver settings (formulation, quadrature...) recorded as dataset attributes.
    panel_size : float
        Largest panel diameter (m), for the resolution check against the wavelength.
    body_size : float
        Largest extent of the mesh (m): the length that makes moments comparable with forces in
        the validity residuals.
    kochin_theta : (n_theta,) float
        Uniform directions (rad) of the Kochin functions; empty when they were not computed.
    kochin_radiation : (n_omega, n_dof, n_theta) complex
        Kochin functions of the radiation potentials (unit velocity), m^3/s (divided by cosh kh
        in finite depth); NaN at omega = 0 and inf.
    kochin_diffraction : (n_omega, n_dir, n_theta) complex
        Kochin functions of the diffraction potentials (unit wave amplitude), m^3/s.
    far_field_damping : (n_omega, n_dof, n_dof) float
        Damping from the far-field energy flux of the Kochin functions.
    newman_damping : (n_omega, n_dof) float
        B_jj from Newman's relation with the directly computed excitation over all headings.
    irregular_wavenumbers : (m,) float
        Estimated irregular wavenumbers K = omega^2/g (1/m) in the range of the sweep.
    lid_used : (n_omega,) bool
        Whether the frequency was solved with the lid (extended integral equation).
    field_points : (m, 3) float or None
        Points of the fluid where the potentials were asked for (m); with ``field_inside``
        (m,) bool, those inside a body (NaN values).
    field_potential : (n_omega, 2 n_dir + n_dof, m) complex or None
        Potentials at the field points (m^2/s), in the column order of :data:`FIELD_COLUMNS`: the
        incident wave per heading, the diffraction potential per heading (per metre of wave
        amplitude), the radiation potential per DOF (per unit velocity); NaN at omega = 0, inf.
    field_gradient : (n_omega, 2 n_dir + n_dof, m, 3) complex or None
        Their gradients (m/s per unit), when asked for.
    waterline_points : (w, 3) float or None
        The midpoints of the hull's panel edges on z = 0 (m).
    waterline_potential : (n_omega, 2 n_dir + n_dof, w) complex or None
        The potentials there (columns as ``field_potential``): the waterline panel's value carried
        to z = 0 by the free-surface condition.
    panel_corners : (n, 4, 3) float or None
        The solved hull's panels (a triangle repeats its last corner), when the hull's
        potentials were asked for; ``panel_potential`` (n_omega, 2 n_dir + n_dof, n) complex
        their potentials (columns as ``field_potential``).
    """

    omega: np.ndarray
    wave_direction: np.ndarray
    dofs: tuple[str, ...]
    added_mass: np.ndarray
    radiation_damping: np.ndarray
    froude_krylov_force: np.ndarray
    diffraction_force: np.ndarray
    haskind_excitation_force: np.ndarray
    rho: float
    g: float
    water_depth: float
    rotation_center: np.ndarray
    nb_panels: int
    settings: dict = field(default_factory=dict)
    body_size: float = float("nan")
    panel_size: float = float("nan")
    kochin_theta: np.ndarray = field(default_factory=lambda: np.zeros(0))
    kochin_radiation: np.ndarray | None = None
    kochin_diffraction: np.ndarray | None = None
    far_field_damping: np.ndarray | None = None
    newman_damping: np.ndarray | None = None
    irregular_wavenumbers: np.ndarray = field(default_factory=lambda: np.zeros(0))
    lid_used: np.ndarray | None = None
    field_points: np.ndarray | None = None
    field_inside: np.ndarray | None = None
    field_potential: np.ndarray | None = None
    field_gradient: np.ndarray | None = None
    waterline_points: np.ndarray | None = None
    waterline_potential: np.ndarray | None = None
    panel_corners: np.ndarray | None = None
    panel_potential: np.ndarray | None = None

    @property
    def excitation_force(self) -> np.ndarray:
        """Froude-Krylov plus diffraction force, (n_omega, n_dir, n_dof) complex."""
        return self.froude_krylov_force + self.diffraction_force
