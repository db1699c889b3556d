"""Potentials at points of the fluid from one frequency's solution (the field values).

:func:`field_potentials` gives, at given points, the incident wave's potential and those of the
diffraction problems (per unit wave amplitude, the user's headings) and of the radiation problems
(per unit velocity of each DOF), from the hull's panel potentials and normal velocities by
Green's identity and, where the lid was used, the lid's source layer
(:mod:`wavebody.bem.field_sums`); with ``gradient`` their gradients by central differences. The
totals (the incident wave, the diffracted wave and the waves the body radiates as it moves) are
formed from these with the RAOs by :mod:`wavebody.post.field_totals`.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import numpy as np

from wavebody.bem.field_sums import layer_potentials
from wavebody.bem.frequency import FrequencyResult
from wavebody.waves.incident import incident_gradient, incident_potential

__all__ = ["FieldRequest", "FieldPotentials", "field_potentials", "frequency_fields", "waterline_edges",
           "INSIDE_ANGLE", "gradient_step"]

#: A point where the hull and its free-surface image subtend a solid angle beyond this (sr) is
#: inside a body (0 in the fluid, 4 pi inside, 2 pi on the surface).
INSIDE_ANGLE = 2.0 * np.pi
#: The central differences' step as a fraction of the distance to the nearest panel centroid
#: (capped by :data:`_STEP_OF_SIZE` of the hull's size): the kernels' relative accuracy is about
#: 1e-7, so a step of 1e-3 of the local scale keeps both the rounding and the truncation error of
#: the gradient near 1e-5 of it.
_STEP_OF_DISTANCE = 1e-3
_STEP_OF_SIZE = 1e-3


@dataclass(frozen=True)
class FieldRequest:
    """What a sweep computes besides the loads (the sweep's ``field`` argument).

    Attributes
    ----------
    points : (m, 3) float
        Points of the fluid (m) for the field potentials (possibly none).
    gradient : bool
        Their gradients too (the velocities).
    waterline : bool
        The potentials along the hull's waterline (the run-up).
    hull : bool
        The panel potentials of the hull (the hull pressures).
    """

    points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    gradient: bool = False
    waterline: bool = False
    hull: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "points", np.ascontiguousarray(np.asarray(self.points, dtype=float).reshape(-1, 3)))

    @property
    def wanted(self) -> bool:
        """True when anything is asked for."""
        return bool(self.points.shape[0] or self.waterline or self.hull)


@dataclass(frozen=True)
class FieldPotentials:
    """Potentials at ``m`` points of the fluid for one frequency.

    Attributes
    ----------
    incident, diffraction : (n_dir, m) complex
        The incident wave's potential and the diffraction potential, m^2/s per metre of wave
        amplitude (the user's headings).
    radiation : (n_dof, m) complex
        The radiation potentials, m^2/s per m/s (or rad/s) of the DOF's velocity.
    inside : (m,) bool
        The points inside a body (their values are NaN).
    incident_gradient, diffraction_gradient : (n_dir, m, 3) complex or None
        Their gradients (velocities, m/s per metre of wave amplitude) when asked for.
    radiation_gradient : (n_dof, m, 3) complex or None
        Per unit velocity of the DOF.
    """

    incident: np.ndarray
    diffraction: np.ndarray
    radiation: np.ndarray
    inside: np.ndarray
    incident_gradient: np.ndarray | None = None
    diffraction_gradient: np.ndarray | None = None
    radiation_gradient: np.ndarray | None = None


def gradient_step(points: np.ndarray, centers: np.ndarray, size: float) -> np.ndarray:
    """The central differences' step (m) at each point: a fraction of its distance to the nearest
    panel centroid, at most a fraction of the body's size ``size`` (m)."""
    from scipy.spatial import cKDTree

    distance, _ = cKDTree(centers).query(points)
    return np.minimum(_STEP_OF_DISTANCE * distance, _STEP_OF_SIZE * size)


def field_potentials(result: FrequencyResult, points: np.ndarray, *, gradient: bool = False) -> FieldPotentials:
    """The potentials of one solved frequency at ``points`` (m, (m, 3), z <= 0).

    At the zero- and infinite-frequency limits (no waves) every value is NaN. The points inside a
    body are found by the solid angle the hull and its image subtend there and get NaN.
    """
    prep, args = result.prepared, result.prepared.problem.arguments
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    n_dir, n_dof, m = result.n_user, len(args.dofs), pts.shape[0]
    if result.limit:
        nan = np.full((n_dir, m), np.nan + 0j)
        grads = (np.full((n_dir, m, 3), np.nan + 0j), np.full((n_dir, m, 3), np.nan + 0j),
                 np.full((n_dof, m, 3), np.nan + 0j)) if gradient else (None, None, None)
        return FieldPotentials(nan, nan.copy(), np.full((n_dof, m), np.nan + 0j), np.zeros(m, bool), *grads)
    omega, k = result.omega, result.k
    columns = np.r_[np.arange(n_dof), n_dof + np.arange(n_dir)]
    evaluate = _evaluator(result, columns, pts)
    phi, angle = evaluate(pts)
    inside = np.abs(angle) > INSIDE_ANGLE
    beta = args.wave_direction
    inc = np.stack([incident_potential(pts, omega, k, b, g=args.g, water_depth=args.water_depth) for b in beta])
    grads = (None, None, None)
    if gradient:
        step = gradient_step(pts, prep.panels.centers, prep.size)
        grad = np.empty((columns.size, m, 3), dtype=complex)
        for axis in range(3):
            shift = np.zeros((m, 3))
            shift[:, axis] = step
            plus, _ = evaluate(pts + shift)
            minus, _ = evaluate(pts - shift)
            grad[:, :, axis] = ((plus - minus) / (2.0 * step[:, None])).T
        inc_grad = np.stack([incident_gradient(pts, omega, k, b, g=args.g, water_depth=args.water_depth)
                             for b in beta])
        grad[:, inside] = np.nan
        inc_grad[:, inside] = np.nan
        grads = (inc_grad, grad[n_dof:], grad[:n_dof])
    phi = phi.T
    phi[:, inside] = np.nan
    inc[:, inside] = np.nan
    return FieldPotentials(inc, phi[n_dof:], phi[:n_dof], inside, *grads)


def _evaluator(result: FrequencyResult, columns: np.ndarray, points: np.ndarray):
    """A function of points giving ((m, c) potentials of the ``columns`` of the result, the solid
    angles of the hull): the frequency's kernel tables made once."""
    prep, args = result.prepared, result.prepared.problem.arguments
    p = prep.panels
    big_k = result.omega ** 2 / args.g
    kq = max(result.k, big_k)
    tab, ftab = prep.deep_table, prep.placeholder_table
    if args.finite_depth:
        from wavebody.green.finite_depth import prepare_finite_depth

        xy = np.concatenate([p.centers[:, :2], points[:, :2]])
        reach = float(np.hypot(*np.ptp(xy, axis=0))) * 1.01
        ftab = tuple(prepare_finite_depth(result.omega, args.water_depth, args.g, max_distance=reach))
    # the Neumann data of the columns: the generalized normals, then -dphi_I/dn of the headings
    vn = np.concatenate([prep.normals.astype(complex), -result.incident_normal_velocity.T], axis=1)[:, columns]
    phi = result.potentials[:, columns]
    lid = prep.lid_panels if result.lid_used else None
    sigma = result.lid_sources[:, columns] if lid is not None else None

    def evaluate(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # what does not depend on the frequency kept for the sweep's next ones, per set of points
        key = hashlib.sha1(np.ascontiguousarray(pts).tobytes()).hexdigest()
        caches = prep.field_cache.setdefault(key, ({}, {}))
        values, angle = layer_potentials(pts, p, vn, phi, kq, args.water_depth, tab, ftab, caches[0])
        if lid is not None:  # the lid's field is that of the source layer -int_L G sigma
            extra, _ = layer_potentials(pts, lid, -sigma, None, kq, args.water_depth, tab, ftab, caches[1])
            values += extra
        return values, angle

    return evaluate


def waterline_edges(corners: np.ndarray, tol: float = 1e-9) -> tuple[np.ndarray, np.ndarray]:
    """The hull's panels with an edge on z = 0 and that edge's midpoint.

    Parameters
    ----------
    corners : (n, 4, 3) float
        The panels' corners (a triangle repeats its last one).
    tol : float
        A corner within ``tol`` times the hull's size of z = 0 is on it.

    Returns
    -------
    panels : (w,) int
        Indices of the waterline panels.
    midpoints : (w, 3) float
        The midpoint of each one's edge on z = 0 (m), z = 0.
    """
    size = float(np.ptp(corners.reshape(-1, 3), axis=0).max()) or 1.0
    on = np.abs(corners[:, :, 2]) <= tol * size
    nxt = np.roll(np.arange(4), -1)
    distinct = np.any(corners != corners[:, nxt], axis=2)  # the repeated corner of a triangle is no edge
    edge = on & on[:, nxt] & distinct
    panels = np.flatnonzero(edge.any(axis=1))
    first = np.argmax(edge[panels], axis=1)
    mid = 0.5 * (corners[panels, first] + corners[panels, nxt[first]])
    mid[:, 2] = 0.0
    return panels, mid


def frequency_fields(result: FrequencyResult, request: FieldRequest) -> dict[str, np.ndarray]:
    """The one-frequency arrays of :class:`~wavebody.bem.results.RawResults` that ``request``
    asks for: ``field_potential``, ``field_gradient``, ``waterline_potential`` and
    ``panel_potential`` (leading axis of length 1; columns of
    :data:`~wavebody.bem.results.FIELD_COLUMNS`), with the frequency-independent
    ``field_points``, ``field_inside``, ``waterline_points`` and ``panel_corners``."""
    args = result.prepared.problem.arguments
    n_dir = result.n_user
    out: dict[str, np.ndarray] = {}
    if request.points.shape[0]:
        fp = field_potentials(result, request.points, gradient=request.gradient)
        out["field_potential"] = np.concatenate([fp.incident, fp.diffraction, fp.radiation])[None]
        out["field_points"] = request.points
        out["field_inside"] = fp.inside
        if request.gradient:
            out["field_gradient"] = np.concatenate([fp.incident_gradient, fp.diffraction_gradient,
                                                    fp.radiation_gradient])[None]
    panel = _panel_columns(result, n_dir) if (request.hull or request.waterline) else None
    if request.hull:
        out["panel_potential"] = panel[None]
        out["panel_corners"] = result.prepared.panels.corners
    if request.waterline:
        corners = result.prepared.panels.corners
        panels, out["waterline_points"] = waterline_edges(corners)
        values = panel[:, panels]
        if not result.limit:
            # the centroid's potential carried to z = 0 by the free-surface condition dphi/dz = K phi
            # (first order in the centroid's depth; the waterline panels are small)
            big_k = result.omega ** 2 / args.g
            values = values / (1.0 + big_k * result.prepared.panels.centers[panels, 2])[None, :]
        out["waterline_potential"] = values[None]
    return out


def _panel_columns(result: FrequencyResult, n_dir: int) -> np.ndarray:
    """The hull's panel potentials in the columns of FIELD_COLUMNS (NaN for the waves at the
    limits): (2 n_dir + n_dof, n) complex."""
    n_dof = len(result.prepared.problem.arguments.dofs)
    n = result.prepared.panels.n
    if result.limit:
        waves = np.full((2 * n_dir, n), np.nan + 0j)
        return np.concatenate([waves, result.potentials[:, :n_dof].T.astype(complex)])
    return np.concatenate([result.incident_potential[:n_dir], result.potentials[:, n_dof:n_dof + n_dir].T,
                           result.potentials[:, :n_dof].T])
