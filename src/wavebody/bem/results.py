"""Raw results of a frequency sweep: plain numpy arrays, no xarray (the dataset layer converts)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

DOF_NAMES: tuple[str, ...] = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")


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

    @property
    def excitation_force(self) -> np.ndarray:
        """Froude-Krylov plus diffraction force, (n_omega, n_dir, n_dof) complex."""
        return self.froude_krylov_force + self.diffraction_force
