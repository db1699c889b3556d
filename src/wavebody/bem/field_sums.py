"""The potential of the hull's (and the lid's) layers at points of the fluid: the field kernel.

Green's identity gives the potential at a point x of the fluid from the hull's panel potentials
phi and normal velocities vn (the direct formulation's unknowns and data),

    phi(x) = sum_j S_j(x) vn_j - sum_j D_j(x) phi_j,

with S_j(x) = int_j G(x, xi) dS and D_j(x) = int_j dG/dn_xi dS over panel j (normal out of the
body) and G = -(1/4 pi) [1/r + 1/r1 (+ 1/r2) + wave part] the free-surface Green function of
:mod:`wavebody.bem.wave_quadrature`. The Rankine terms (the source, its free-surface image and in
finite depth its sea-bed image) are integrated exactly over each panel
(:func:`wavebody.green.rankine.panel_integrals`: exact near the panel, Gauss far from it) and the
wave part by the rule the pair needs (the centroid far away, Gauss or a subdivided Gauss rule near
the panel's image), as the influence matrices take them, so that points close to the hull get the
exact near-field integrals rather than the centroid's value. The imaginary part (the propagating
wave, smooth) comes from its plane-wave expansion, as products of factors.

The same sweep over the panels adds up the solid angle the hull and its free-surface image
subtend at x: 0 in the fluid, 4 pi inside a body (:func:`solid_angles`), which tells the points
inside a hull from those in the water.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from wavebody._numba import install as _install_kernel_cache
from wavebody.bem.panels import PanelArrays
from wavebody.bem.wave_quadrature import M_INV_4PI, _entry, _real
from wavebody.green.rankine import panel_integrals

_install_kernel_cache()  # before the kernels below are decorated: their cache directory

__all__ = ["layer_potentials", "solid_angles"]


def layer_potentials(points: np.ndarray, panels: PanelArrays, sources: np.ndarray, dipoles: np.ndarray | None,
                     k: float, water_depth: float, tab, ftab) -> tuple[np.ndarray, np.ndarray]:
    """The potentials sum_j S_j(x) sources_j - sum_j D_j(x) dipoles_j at ``points``.

    Parameters
    ----------
    points : (m, 3) float
        Points of the fluid (m), z <= 0.
    panels : PanelArrays
        The panels carrying the layers (the hull, or the lid).
    sources : (n, c) complex
        Source strengths per panel and column (m/s per unit of the column's problem: the normal
        velocity of the direct formulation).
    dipoles : (n, c) complex or None
        Dipole strengths (m^2/s: the panel potentials); None for a source layer alone.
    k : float
        The quadrature wavenumber (1/m): the largest of K = omega^2 / g and the propagating
        wavenumber, as the influence matrices use it (deep water: K, the kernel's wavenumber).
    water_depth : float
        Depth (m) or inf.
    tab, ftab : tuple
        The deep-water and finite-depth kernel tables of the frequency (those of the solve).

    Returns
    -------
    potentials : (m, c) complex
        m^2/s per unit of the column's problem.
    solid_angle : (m,) float
        The solid angle (sr) that ``panels`` and their free-surface image subtend at each point
        (:func:`solid_angles`).
    """
    pts = np.ascontiguousarray(points, dtype=float)
    src = np.ascontiguousarray(sources, dtype=np.complex128)
    use_dipoles = dipoles is not None
    dip = np.ascontiguousarray(dipoles, dtype=np.complex128) if use_dipoles else src
    out = np.zeros((pts.shape[0], src.shape[1]), dtype=np.complex128)
    angle = np.zeros(pts.shape[0])
    finite = bool(np.isfinite(water_depth))
    depth = float(water_depth) if finite else 0.0
    p = panels
    _layer_sums(float(k), pts, np.zeros_like(pts), p.centers, p.normals, p.areas, p.radii, p.corners, p.qpoints,
                p.qweights, finite, depth, tab, ftab, src, dip, use_dipoles, out, angle)
    out += 1j * _imaginary_sums(float(k), pts, p, src, dip if use_dipoles else None, water_depth, ftab)
    return out, angle


def _imaginary_sums(k: float, points: np.ndarray, p: PanelArrays, src: np.ndarray, dip: np.ndarray | None,
                    water_depth: float, ftab) -> np.ndarray:
    """The imaginary parts' sums (m, c): the propagating wave C Z(z) Z(zeta) J0(k R) is smooth, so
    its plane-wave expansion (:mod:`wavebody.green.propagating`) gives them as products of
    factors, by the rule the influence matrices take for their distant pairs (the centroid, or
    the panel's Gauss rule where k r > 0.5) for every pair."""
    from wavebody.bem.assembly import expansion_disk
    from wavebody.green.propagating import Vertical, column_factors, directions_needed, row_factors

    vertical = Vertical.finite(float(ftab[1]), float(water_depth)) if np.isfinite(water_depth) else Vertical.deep(k)
    center, reach = expansion_disk([points, p.qpoints.reshape(-1, 3)])
    m = directions_needed(vertical.k * 2.0 * reach)
    gauss = (k * p.radii > 0.5)[:, None]
    qpoints = np.where(gauss[:, :, None], p.qpoints, p.centers[:, None, :])
    weights = np.where(gauss, p.qweights, np.where(np.arange(p.qweights.shape[1]) == 0, p.areas[:, None], 0.0))
    rows = row_factors(vertical, points, None, center, m)
    q_s, q_x = column_factors(vertical, qpoints, weights, p.normals if dip is not None else None, center, m)
    out = rows @ (q_s.T @ src)
    if dip is not None:
        out -= rows @ (q_x.T @ dip)
    return out


def solid_angles(points: np.ndarray, panels: PanelArrays) -> np.ndarray:
    """The solid angle (sr) that the panels and their mirror image in z = 0 subtend at ``points``.

    With the normals out of the body, a hull cut at z = 0 and its image close into one surface:
    the sum is 0 at points of the fluid, of magnitude 4 pi at points inside the body and 2 pi on
    its surface (a submerged hull is closed on its own, its image then adds nothing below z = 0).
    """
    pts = np.ascontiguousarray(points, dtype=float)
    angle = np.zeros(pts.shape[0])
    p = panels
    _angles(pts, p.centers, p.normals, p.radii, p.corners, p.qpoints, p.qweights, angle)
    return angle


@njit(cache=True, parallel=True)
def _angles(points, centers, normals, radii, corners, qpoints, qweights, angle):
    for i in prange(points.shape[0]):
        o = np.empty(5)
        total = 0.0
        for j in range(centers.shape[0]):
            panel_integrals(points[i, 0], points[i, 1], points[i, 2], j, corners, normals, centers, radii, qpoints,
                            qweights, o)
            total += o[4]
            panel_integrals(points[i, 0], points[i, 1], -points[i, 2], j, corners, normals, centers, radii, qpoints,
                            qweights, o)
            total += o[4]
        angle[i] = total


@njit(cache=True, parallel=True)
def _layer_sums(k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights, finite, depth, tab,
                ftab, src, dip, use_dipoles, out, angle):
    """Fill ``out`` and ``angle``: see :func:`layer_potentials`."""
    m = points.shape[0]
    n = centers.shape[0]
    c = src.shape[1]
    for i in prange(m):
        o = np.empty(5)
        acc = np.zeros(c, dtype=np.complex128)
        px = points[i, 0]
        py = points[i, 1]
        pz = points[i, 2]
        total = 0.0
        for j in range(n):
            panel_integrals(px, py, pz, j, corners, normals, centers, radii, qpoints, qweights, o)
            s_r = o[0]
            d_r = o[4]
            panel_integrals(px, py, -pz, j, corners, normals, centers, radii, qpoints, qweights, o)
            s_r += o[0]
            d_r += o[4]
            total += d_r
            if finite:
                panel_integrals(px, py, -2.0 * depth - pz, j, corners, normals, centers, radii, qpoints, qweights, o)
                s_r += o[0]
                d_r += o[4]
            ws, wx = _entry(i, j, k, points, fnormals, centers, normals, areas, radii, corners, qpoints, qweights,
                            True, finite, tab, ftab, _real())
            g = M_INV_4PI * (s_r + ws)
            for col in range(c):
                acc[col] += g * src[j, col]
            if use_dipoles:
                d = M_INV_4PI * (d_r + wx)
                for col in range(c):
                    acc[col] -= d * dip[j, col]
        for col in range(c):
            out[i, col] = acc[col]
        angle[i] = total
