"""Response amplitude and phase against Garrison's nu, after Garrison Part II, Figs. 2-3."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import xarray as xr


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def shade_flagged(ax, x: np.ndarray, flag: np.ndarray, *, label: bool = True) -> None:
    """Shade the x-ranges of flagged frequencies (from midway to each neighbour) on ``ax``."""
    x = np.asarray(x, dtype=float)
    flag = np.asarray(flag, dtype=bool)
    keep = np.isfinite(x)
    x, flag = x[keep], flag[keep]
    if not flag.any():
        return
    order = np.argsort(x)
    x, flag = x[order], flag[order]
    mids = np.concatenate([[x[0]], 0.5 * (x[1:] + x[:-1]), [x[-1]]])
    first = True
    for i in np.flatnonzero(flag):
        lo, hi = mids[i], mids[i + 1]
        if hi - lo <= 0:
            lo, hi = x[i] - 0.01 * (x.max() - x.min() or 1.0), x[i] + 0.01 * (x.max() - x.min() or 1.0)
        ax.axvspan(lo, hi, color="tab:red", alpha=0.15, lw=0,
                   label="flagged by the validity checks" if (first and label) else None)
        first = False


def _flags(ds: xr.Dataset) -> np.ndarray:
    if "validity_flag" in ds:
        return np.asarray(ds["validity_flag"].values, dtype=bool)
    return np.zeros(ds.sizes["omega"], dtype=bool)


def plot_rao_vs_nu(datasets: Mapping[str, xr.Dataset], dof: str, path: str | os.PathLike[str], *,
                   wave_direction: float = 0.0, title: str | None = None) -> Path:
    """Plot |xi|/A (or |xi| a/A for rotations) and the phase of one DOF against nu for several runs.

    Parameters
    ----------
    datasets : mapping label -> results dataset with a ``rao`` variable
        For instance {"h/a = 10": ds10, "h/a = 1.5": ds15}.
    dof : str
        A DOF name (``"Heave"``, ``"Surge"``...).
    path : path-like
        PNG file to write.
    wave_direction : float
        Heading (rad) to plot, the nearest available.
    """
    plt = _pyplot()
    fig, (ax_a, ax_p) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.0))
    rot = dof in ("Roll", "Pitch", "Yaw")
    for label, ds in datasets.items():
        a = float(ds.attrs.get("length_scale", 1.0))
        r = ds["rao"].sel(radiating_dof=dof).sel(wave_direction=wave_direction, method="nearest")
        nu = ds["nu"].values
        keep = np.isfinite(nu) & (ds["omega"].values > 0)
        amp = np.abs(r.values) * (a if rot else 1.0)
        ax_a.plot(nu[keep], amp[keep], marker="o", ms=3, label=label)
        ax_p.plot(nu[keep], np.degrees(np.angle(r.values))[keep], marker="o", ms=3, label=label)
    for n_run, ds in enumerate(datasets.values()):
        nu = ds["nu"].values
        keep = np.isfinite(nu) & (ds["omega"].values > 0)
        for ax in (ax_a, ax_p):
            shade_flagged(ax, nu[keep], _flags(ds)[keep], label=(n_run == 0 and ax is ax_a))
    sym = {"Surge": "X_1", "Sway": "X_2", "Heave": "X_3", "Roll": "X_4", "Pitch": "X_5", "Yaw": "X_6"}[dof]
    ax_a.set_ylabel(f"${sym}/\\eta$" + ("  ($|\\xi| a / A$)" if rot else "  ($|\\xi| / A$)"))
    ax_p.set_ylabel("phase $\\psi$ (degrees)")
    ax_p.set_xlabel(r"$\nu = \omega^2 a / g$")
    ax_a.grid(True, alpha=0.3)
    ax_p.grid(True, alpha=0.3)
    ax_p.set_ylim(-180, 180)
    ax_p.set_yticks([-180, -90, 0, 90, 180])
    ax_a.legend()
    ax_a.set_title(title or f"{dof} response (phase relative to the incident crest at the origin)")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_coefficients_vs_nu(ds: xr.Dataset, path: str | os.PathLike[str], *, pairs: Sequence[tuple[str, str]]) -> Path:
    """Garrison's dimensionless added mass M_ij and damping N_ij against nu, for the given DOF pairs."""
    from wavebody.dataset.dimensionless import dimensionless

    plt = _pyplot()
    nd = dimensionless(ds)
    fig, (ax_m, ax_n) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.0))
    nu = nd["nu"].values
    keep = np.isfinite(nu) & (ds["omega"].values > 0)
    for i, j in pairs:
        ax_m.plot(nu[keep], nd["M"].sel(influenced_dof=i, radiating_dof=j).values[keep], label=f"{i}-{j}")
        ax_n.plot(nu[keep], nd["N"].sel(influenced_dof=i, radiating_dof=j).values[keep], label=f"{i}-{j}")
    shade_flagged(ax_m, nu[keep], _flags(ds)[keep])
    shade_flagged(ax_n, nu[keep], _flags(ds)[keep], label=False)
    ax_m.set_ylabel(r"$M_{ij} = A_{ij} / \rho a^{3+p}$")
    ax_n.set_ylabel(r"$N_{ij} = B_{ij} / \rho a^{3+p} \omega$")
    ax_n.set_xlabel(r"$\nu = \omega^2 a / g$")
    for ax in (ax_m, ax_n):
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
