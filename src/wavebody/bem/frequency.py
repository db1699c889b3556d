"""The per-frequency stage: assemble the system of one frequency, solve it, return the potentials.

:func:`assemble` forms the Neumann data (the radiation DOFs, then the diffraction problems of the
user's headings and, for Newman's relation, of a uniform set over the circle) and the wave part of
the hull's influence matrices; :meth:`FrequencySystem.solve` solves the plain integral equation,
:meth:`FrequencySystem.solve_with_lid` the lid's extended one (the hull's matrices are handed over,
so a system is solved with the lid at most once and then not again). Both give a
:class:`FrequencyResult`: the panel potentials and what the post-processing needs to turn them into
loads, Kochin functions and diagnostics (:mod:`wavebody.post`). The zero- and infinite-frequency
limits are :func:`solve_limit`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wavebody.bem.angles import newman_headings
from wavebody.bem.lid_system import potentials_with_lid
from wavebody.bem.linear import DEFAULT_RTOL, blas_threads, solve_system, solver_threads
from wavebody.bem.panels import PanelArrays
from wavebody.bem.prepare import Prepared
from wavebody.bem.systems import per_character, potentials, potentials_stacked, split_solve
from wavebody.waves.dispersion import wavenumber
from wavebody.waves.incident import panel_incident_fields

__all__ = ["FrequencyResult", "FrequencySystem", "assemble", "solve_limit", "DIAGNOSTIC_RTOL"]

# GMRES tolerance of the extra headings of Newman's relation (a diagnostic checked to 2 %: an
# error of about this size in their excitation, and in the damping from it, is far below it)
DIAGNOSTIC_RTOL = 1e-4


@dataclass
class FrequencyResult:
    """The panel potentials of one frequency and what the post-processing needs with them.

    Attributes
    ----------
    omega : float
        Angular frequency (rad/s); 0 or inf for the added-mass limits.
    k : float
        Wavenumber (rad/m; NaN at the limits).
    headings : (n_heads,) float
        Wave directions (rad) of the diffraction problems: the user's ``n_user`` first, then
        those of Newman's relation (of the first sector only with a rotational symmetry).
    n_user : int
        How many of ``headings`` are the user's.
    potentials : (n, n_dof + n_heads) complex
        Hull potentials: the radiation problems (unit velocity), then the diffraction problems
        (unit wave amplitude). Real (n, n_dof) at the limits.
    lid_sources : (n_lid, n_dof + n_heads) complex or None
        The lid's equivalent source strengths where the lid was used.
    incident_potential : (n_heads, n) complex
        The incident wave's potential averaged over each panel.
    incident_normal_velocity : (n_heads, n) complex
        Its normal derivative dphi_I/dn averaged over each panel (m/s per metre).
    lid_used : bool
    prepared : Prepared
        The solve this frequency belongs to (panels, normals, problem).
    """

    omega: float
    k: float
    headings: np.ndarray
    n_user: int
    potentials: np.ndarray
    lid_sources: np.ndarray | None
    incident_potential: np.ndarray
    incident_normal_velocity: np.ndarray
    lid_used: bool
    prepared: Prepared

    @property
    def limit(self) -> bool:
        """True at the zero- and infinite-frequency limits (added mass only)."""
        return self.omega == 0.0 or bool(np.isinf(self.omega))

    @property
    def panels(self) -> PanelArrays:
        """The hull's panels."""
        return self.prepared.panels


def solve_limit(prep: Prepared, omega: float) -> FrequencyResult:
    """The radiation potentials at omega = 0 (phi_z = 0 on z = 0) or inf (phi = 0 on z = 0)."""
    problem, args = prep.problem, prep.problem.arguments
    label = f"omega = {omega:.6g} rad/s"
    sign = 1.0 if omega == 0.0 else -1.0
    form, method, nrm = args.formulation, args.linear_solver, prep.normals
    if problem.symmetry is not None:
        phi = split_solve(lambda s, x, v: potentials(form, s, x, v, label, method), prep.hull.limit_matrices(sign),
                          nrm, problem.symmetry, stacked=lambda s, x, v: potentials_stacked(form, s, x, v, label))
    else:
        s0, s1, x0, x1 = prep.hull.parts
        phi = potentials(form, -(s0 + sign * s1) / (4 * np.pi), -(x0 + sign * x1) / (4 * np.pi), nrm, label, method)
    n = prep.panels.n
    empty = np.zeros((0, n), dtype=complex)
    return FrequencyResult(omega=float(omega), k=float("nan"), headings=np.zeros(0), n_user=0, potentials=phi,
                           lid_sources=None, incident_potential=empty, incident_normal_velocity=empty, lid_used=False,
                           prepared=prep)


def _incident_fields(prep: Prepared, omega: float, k: float, headings: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(phi, dphi/dn) (b, n) of :func:`~wavebody.waves.incident.panel_incident_fields` on the
    hull's panels; a translated copy of a body (``prep.twins``) takes its source's times the
    incident wave's phase over the translation, exp(i k (dx cos beta + dy sin beta))."""
    args, p, twins = prep.problem.arguments, prep.panels, prep.twins
    if twins is None:
        return panel_incident_fields(p.qpoints, p.qweights, p.normals, p.areas, omega, k, headings, g=args.g,
                                     water_depth=args.water_depth)
    own = twins.own
    phi, dphi = panel_incident_fields(p.qpoints[own], p.qweights[own], p.normals[own], p.areas[own], omega, k,
                                      headings, g=args.g, water_depth=args.water_depth)

    def phase(shift):
        return np.exp(1j * k * (shift[0] * np.cos(headings) + shift[1] * np.sin(headings)))

    return twins.translated_values(phi, phase), twins.translated_values(dphi, phase)


class FrequencySystem:
    """The assembled system of one frequency (see the module docstring).

    Parameters
    ----------
    prep : Prepared
    omega : float
        Angular frequency (rad/s), finite and positive.
    memory : dict
        The linear solver's memory of the sweep (the sizes on which GMRES gave up).
    """

    def __init__(self, prep: Prepared, omega: float, memory: dict):
        problem, args = prep.problem, prep.problem.arguments
        self.prep, self.omega, self.memory = prep, float(omega), memory
        self.label = f"omega = {omega:.6g} rad/s"
        self.big_k = self.omega ** 2 / args.g
        self.k = float(wavenumber(self.omega, args.water_depth, args.g))
        self.ftab = prep.placeholder_table
        if args.finite_depth:
            from wavebody.green.finite_depth import prepare_finite_depth

            self.ftab = tuple(prepare_finite_depth(self.omega, args.water_depth, args.g, max_distance=prep.extent))
        self.kq = max(self.k, self.big_k)  # the quadrature wavenumber
        order = problem.rotation_order
        # the user's headings, then (for Newman's relation) a uniform set over the full circle
        # (with a rotational symmetry only those of the first sector: the rest by rotation)
        extra = newman_headings(self.k, prep.radius, multiple_of=order) if problem.diagnostics else np.zeros(0)
        extra = extra[: extra.size // order]
        self.n_user = args.wave_direction.size
        self.headings = np.concatenate([args.wave_direction, extra])
        # Neumann data: radiation (n_j) and diffraction (-dphi_I/dn, panel-averaged over the Gauss rule)
        self.phi_inc, dphi_dn = _incident_fields(prep, self.omega, self.k, self.headings)
        self.dphi_dn = dphi_dn
        self.rhs = np.concatenate([prep.normals.astype(complex), -dphi_dn.T], axis=1)
        # tolerance per column: the loads' columns, then Newman's extra headings
        nd = len(args.dofs)
        self.rtol = np.concatenate([np.full(nd + self.n_user, DEFAULT_RTOL), np.full(extra.size, DIAGNOSTIC_RTOL)])
        # the direct formulation without symmetry never stores S: the assembly forms S @ rhs
        # (memory: the real part of X, the factors of its imaginary part and the Rankine sums)
        self.streamed = problem.symmetry is None and prep.direct
        self._mats = None

    def _hull_matrices(self):
        if self._mats is None:
            hull, tabs = self.prep.hull, (self.kq, self.prep.deep_table, self.ftab)
            self._mats = [hull.matrices(*tabs, self.rhs, split=True)] if self.streamed else per_character(
                hull.matrices(*tabs))
        return self._mats

    def _result(self, phi: np.ndarray, mu: np.ndarray | None) -> FrequencyResult:
        return FrequencyResult(omega=self.omega, k=self.k, headings=self.headings, n_user=self.n_user,
                               potentials=phi, lid_sources=mu, incident_potential=self.phi_inc,
                               incident_normal_velocity=self.dphi_dn, lid_used=mu is not None, prepared=self.prep)

    def solve(self) -> FrequencyResult:
        """The potentials from the hull's integral equation alone."""
        args = self.prep.problem.arguments
        mats = self._hull_matrices()
        if self.streamed:
            sv, x = mats[0]
            with blas_threads(solver_threads()):
                phi = solve_system(x, sv, label=self.label, method=args.linear_solver, rtol=self.rtol, shift=0.5,
                                   memory=self.memory, precondition=self.prep.hull.cluster_inverse(0.5))
            return self._result(phi, None)
        form, label = args.formulation, self.label

        def hull_only(s, x, v):
            return potentials(form, s, x, v, label, args.linear_solver, self.rtol, self.memory)

        phi = split_solve(hull_only, mats, self.rhs, self.prep.problem.symmetry,
                          stacked=lambda s, x, v: potentials_stacked(form, s, x, v, label))
        return self._result(phi, None)

    def solve_with_lid(self) -> FrequencyResult:
        """The potentials from the lid's extended integral equation
        (:func:`wavebody.bem.lid_system.potentials_with_lid`); the hull's matrices are released."""
        prep, args = self.prep, self.prep.problem.arguments
        mats = self._hull_matrices()
        self._mats = None
        tabs = (self.kq, prep.deep_table, self.ftab)
        lid_mats = {key: per_character(b.matrices(*tabs, split=True) if self.streamed else b.matrices(*tabs))
                    for key, b in prep.lid_blocks().items()}
        big_k, label, method, rtol, memory = self.big_k, self.label, args.linear_solver, self.rtol, self.memory
        if self.streamed:
            sv, x = mats[0]
            hull_x = [x]  # handed over: freed once copied into the extended matrix
            mats = x = None
            with blas_threads(solver_threads()):
                phi, mu = potentials_with_lid(sv, hull_x, {key: m[0] for key, m in lid_mats.items()}, self.rhs,
                                              big_k, label, method, rtol, memory, prep.hull.cluster_inverse(0.5))
            return self._result(phi, mu)
        per_part = [(s, x, {key: m[c] for key, m in lid_mats.items()}) for c, (s, x) in enumerate(mats)]
        mats = lid_mats = None

        def with_lid(s, x, lb, v):
            return potentials_with_lid(s @ v, x, lb, v, big_k, label, method, rtol, memory)

        phi, mu = split_solve(with_lid, per_part, self.rhs, prep.problem.symmetry)
        return self._result(phi, mu)

    def release(self) -> None:
        """Drop the assembled matrices (before the next frequency's are formed: peak memory)."""
        self._mats = None


def assemble(prep: Prepared, omega: float, memory: dict) -> FrequencySystem:
    """The system of frequency ``omega`` (rad/s) of the prepared solve ``prep``; the hull's
    matrices are formed by the first solve."""
    return FrequencySystem(prep, omega, memory)
