"""The far-field quantities of one frequency: Kochin functions, far-field and Newman's damping.

They are what the validity checks compare with the pressure loads (:mod:`wavebody.checks`): the
damping from the energy flux of the Kochin functions (:func:`wavebody.post.kochin.far_field_damping`)
and from Newman's relation over the excitation of a uniform set of headings
(:func:`wavebody.post.kochin.newman_damping`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wavebody.bem.frequency import FrequencyResult
from wavebody.post.kochin import far_field_damping, kochin_functions, newman_damping
from wavebody.post.loads import FrequencyLoads

__all__ = ["FarField", "far_field", "rotated_excitation"]


@dataclass(frozen=True)
class FarField:
    """The far field of one frequency.

    Attributes
    ----------
    kochin_radiation : (n_dof, n_theta) complex
        Kochin functions of the radiation potentials (unit velocity), m^3/s.
    kochin_diffraction : (n_user, n_theta) complex
        Kochin functions of the diffraction potentials of the user's headings, m^3/s.
    far_field_damping : (n_dof, n_dof) float
        Damping from the energy flux (kg/s, ...).
    newman_damping : (n_dof,) float
        B_jj from Newman's relation.
    """

    kochin_radiation: np.ndarray
    kochin_diffraction: np.ndarray
    far_field_damping: np.ndarray
    newman_damping: np.ndarray


def rotated_excitation(q: np.ndarray, weighted: np.ndarray, order: int, w: float, rho: float) -> np.ndarray:
    """Excitation (order * b, nd) at the headings beta_c + 2 pi p / order (index p b + c) of a hull
    whose panels are in sector order (sector p = the first rotated by 2 pi p / order), from the
    total potential ``q`` (n, b) = incident (panel mean) + diffraction at the b headings beta_c.

    Rotating the whole problem by alpha_p = 2 pi p / order maps the hull onto itself and the wave
    of heading beta onto that of beta + alpha_p, so the pressure at the panel rotated by alpha_p
    is that of the wave beta at the panel itself:
    X_j(beta + alpha_p) = -i omega rho sum_i q_i(beta) (n_j dS) at panel R(alpha_p) i, the panel of
    the same place in the sector p further on (any DOF definition: only the hull is symmetric)."""
    n, nd = weighted.shape
    ns = n // order
    # pair[c, s, t, j] = sum_l q[(s, l), c] weighted[(t, l), j]: sector s's potentials against the
    # normals of sector t; the rotation by p pairs each sector s with t = s + p
    c = q.shape[1]
    a = q.reshape(order, ns, c).transpose(2, 0, 1).reshape(c * order, ns)
    b = weighted.reshape(order, ns, nd).transpose(1, 0, 2).reshape(ns, order * nd)
    pair = (a @ b).reshape(c, order, order, nd)
    s_idx = np.arange(order)
    out = pair[:, s_idx[None, :], (s_idx[None, :] + s_idx[:, None]) % order].sum(axis=2)  # (c, p, nd)
    return -1j * w * rho * out.transpose(1, 0, 2).reshape(order * q.shape[1], nd)


def far_field(result: FrequencyResult, loads: FrequencyLoads) -> FarField:
    """The far field of a solved frequency, from its potentials and loads."""
    prep = result.prepared
    problem, args = prep.problem, prep.problem.arguments
    nd, nb, theta, order = len(args.dofs), result.n_user, problem.kochin_theta, problem.rotation_order
    w, k, depth, rho, g = result.omega, result.k, args.water_depth, args.rho, args.g
    p, phi = prep.panels, result.potentials
    dn = np.concatenate([prep.normals, -result.incident_normal_velocity[:nb].T], axis=1)
    h = kochin_functions(theta, k, depth, p.qpoints, p.qweights, p.normals, phi[:, :nd + nb], dn,
                         rotation_order=order, copies=prep.twins.copy_arrays() if prep.twins is not None else None)
    mu = result.lid_sources
    if mu is not None:  # the far field of the lid: phi = ... - int_L G mu, mu = K psi
        lid = prep.lid_panels
        h -= kochin_functions(theta, k, depth, lid.qpoints, lid.qweights, lid.normals, np.zeros_like(mu[:, :nd + nb]),
                              mu[:, :nd + nb])
    excitation = loads.excitation[nb:]
    if order > 1:
        excitation = rotated_excitation(phi[:, nd + nb:] + result.incident_potential[nb:].T, prep.weighted, order, w,
                                        rho)
    return FarField(kochin_radiation=h[:nd], kochin_diffraction=h[nd:],
                    far_field_damping=far_field_damping(h[:nd], theta, omega=w, k=k, water_depth=depth, rho=rho, g=g),
                    newman_damping=newman_damping(excitation, omega=w, k=k, water_depth=depth, rho=rho, g=g))
