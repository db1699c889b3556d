"""CSV tables of the results in Garrison's dimensionless form (one row per frequency and heading).

Columns: ``nu``, ``omega`` (rad/s), ``beta_deg`` (heading, degrees), then per DOF pair the non-zero
``M_ij``, ``N_ij`` (1-based DOF numbers in the order Surge..Yaw), per DOF ``C_i`` (|C_i|),
``delta_i`` (degrees), ``X_j`` (X_j/eta) and ``psi_j`` (degrees), and the constant ``K_ij``.
The file is written atomically.
"""

from __future__ import annotations

import csv
import io
import os
from pathlib import Path

import numpy as np
import xarray as xr

from wavebody.bem.panels import DOF_INDEX
from wavebody.dataset.dimensionless import dimensionless
from wavebody.errors import WavebodyError
from wavebody.io.meshfile import _atomic_write_text


def _num(d) -> int:
    return DOF_INDEX[str(d)] + 1


def write_dimensionless_csv(path: str | os.PathLike[str], ds: xr.Dataset, *, atol: float = 1e-12) -> Path:
    """Write the dimensionless table of ``ds`` to ``path`` (CSV); returns the path."""
    nd = dimensionless(ds)
    dofs = [str(d) for d in ds["radiating_dof"].values]
    betas = ds["wave_direction"].values
    pairs = []
    for i in dofs:
        for j in dofs:
            m = nd["M"].sel(influenced_dof=i, radiating_dof=j).values
            n = nd["N"].sel(influenced_dof=i, radiating_dof=j).values
            if np.nanmax(np.abs(m)) > atol or np.nanmax(np.abs(n)) > atol:
                pairs.append((i, j))
    header = ["nu", "omega", "beta_deg"]
    header += [f"M_{_num(i)}{_num(j)}" for i, j in pairs] + [f"N_{_num(i)}{_num(j)}" for i, j in pairs]
    have_f = "C_amplitude" in nd
    have_x = "X_over_eta" in nd
    if have_f:
        header += [f"C_{_num(d)}" for d in dofs] + [f"delta_{_num(d)}" for d in dofs]
    if have_x:
        header += [f"X_{_num(d)}" for d in dofs] + [f"psi_{_num(d)}" for d in dofs]
    kpairs = []
    if "K" in nd:
        kpairs = [(i, j) for i in dofs for j in dofs if abs(float(nd["K"].sel(influenced_dof=i, radiating_dof=j))) > atol]
        header += [f"K_{_num(i)}{_num(j)}" for i, j in kpairs]
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(header)
    for iw in range(ds.sizes["omega"]):
        for ib, beta in enumerate(betas):
            row = [nd["nu"].values[iw], ds["omega"].values[iw], np.degrees(beta)]
            row += [nd["M"].sel(influenced_dof=i, radiating_dof=j).values[iw] for i, j in pairs]
            row += [nd["N"].sel(influenced_dof=i, radiating_dof=j).values[iw] for i, j in pairs]
            if have_f:
                row += [nd["C_amplitude"].sel(influenced_dof=d).values[iw, ib] for d in dofs]
                row += [np.degrees(nd["delta"].sel(influenced_dof=d).values[iw, ib]) for d in dofs]
            if have_x:
                row += [nd["X_over_eta"].sel(radiating_dof=d).values[iw, ib] for d in dofs]
                row += [np.degrees(nd["psi"].sel(radiating_dof=d).values[iw, ib]) for d in dofs]
            row += [float(nd["K"].sel(influenced_dof=i, radiating_dof=j)) for i, j in kpairs]
            w.writerow([f"{float(v):.10g}" for v in row])
    path = Path(path)
    try:
        _atomic_write_text(path, buf.getvalue())
    except OSError as exc:
        raise WavebodyError(f"cannot write {path}: {exc.strerror or exc}") from None
    return path
