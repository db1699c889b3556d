"""A synthetic results dataset with a wave field: the exact diffraction of a plane wave by a vertical
circular column (MacCamy & Fuchs, deep water), on a grid of field points and along the waterline.

eta = A sum_m eps_m i^m [J_m(kr) - J_m'(ka) / H_m'(ka) H_m(kr)] cos m(theta - beta), with
H_m = H_m^(1) (outgoing waves for the time factor exp(-i omega t)); on r = a the bracket is
2 i / (pi ka H_m'(ka)) (the Wronskian). Points inside the column are NaN.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from scipy import special

G = 9.81
RADIUS = 1.0
OMEGA = np.array([1.5, 2.5])
DIRECTIONS = np.radians([0.0, 30.0])
NX, NY = 41, 31
X = np.linspace(-6.0, 6.0, NX)
Y = np.linspace(-4.5, 4.5, NY)
N_WATERLINE = 36
_TERMS = 30


def _series(k: float, r: np.ndarray, theta: np.ndarray, beta: float, *, on_body: bool = False) -> np.ndarray:
    ka = k * RADIUS
    out = np.zeros(r.shape, dtype=complex)
    for m in range(_TERMS):
        eps = 1.0 if m == 0 else 2.0
        dh = special.h1vp(m, ka)
        if on_body:
            bracket = 2j / (np.pi * ka * dh)
        else:
            bracket = special.jv(m, k * r) - special.jvp(m, ka) / dh * special.hankel1(m, k * r)
        out += eps * 1j**m * bracket * np.cos(m * (theta - beta))
    return out


def make_field_dataset(*, center=(0.0, 0.0), user_points=((8.0, 0.0),), grid: bool = True) -> xr.Dataset:
    """A dataset with the field variables of DESIGN.md section 7 around a column of radius 1 m at
    ``center``, a 41 x 31 grid (x fastest) and the ``user_points`` after it."""
    cx, cy = center
    gx, gy = np.meshgrid(X + cx, Y + cy)  # (ny, nx): x fastest once raveled
    px = np.concatenate([gx.ravel(), [p[0] for p in user_points]])
    py = np.concatenate([gy.ravel(), [p[1] for p in user_points]])
    r = np.hypot(px - cx, py - cy)
    theta = np.arctan2(py - cy, px - cx)
    phi = np.linspace(0.0, 2.0 * np.pi, N_WATERLINE, endpoint=False) + 0.05
    wx, wy = cx + RADIUS * np.cos(phi), cy + RADIUS * np.sin(phi)
    k = OMEGA**2 / G
    n_o, n_b = OMEGA.size, DIRECTIONS.size
    total = np.zeros((n_o, n_b, px.size), dtype=complex)
    incident = np.zeros_like(total)
    runup = np.zeros((n_o, n_b, N_WATERLINE), dtype=complex)
    for i in range(n_o):
        for j, beta in enumerate(DIRECTIONS):
            incident[i, j] = np.exp(1j * k[i] * (px * np.cos(beta) + py * np.sin(beta)))
            # the series is about the column's axis: the phase of the incident wave there
            shift = np.exp(1j * k[i] * (cx * np.cos(beta) + cy * np.sin(beta)))
            total[i, j] = shift * _series(k[i], r, theta, beta)
            runup[i, j] = shift * _series(k[i], np.full(N_WATERLINE, RADIUS), phi, beta, on_body=True)
    inside = r < RADIUS
    total[:, :, inside] = np.nan
    incident[:, :, inside] = np.nan
    attrs = {"units": "m/m"}
    ds = xr.Dataset(
        {
            "free_surface_elevation": (("omega", "wave_direction", "field_point"), total, attrs),
            "incident_elevation": (("omega", "wave_direction", "field_point"), incident, attrs),
            "runup": (("omega", "wave_direction", "waterline_point"), runup, attrs),
        },
        coords={
            "omega": OMEGA, "period": ("omega", 2.0 * np.pi / OMEGA), "wave_direction": DIRECTIONS,
            "field_x": ("field_point", px), "field_y": ("field_point", py),
            "field_z": ("field_point", np.zeros(px.size)),
            "waterline_x": ("waterline_point", wx), "waterline_y": ("waterline_point", wy),
            "waterline_body": ("waterline_point", np.array(["column"] * N_WATERLINE)),
        },
    )
    if grid:
        ds.attrs["field_grid"] = [NX, NY]
    return ds
