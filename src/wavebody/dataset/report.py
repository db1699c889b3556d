"""Plain-text summary of the validity diagnostics of a results dataset (for the command line).

Example
-------
>>> import numpy as np, xarray as xr
>>> ds = xr.Dataset({"validity_flag": ("omega", np.array([False, True]))},
...                 coords={"omega": [1.0, 2.0]})
>>> validity_report(ds)[0]
'1 of 2 frequencies flagged by the validity checks:'
"""

from __future__ import annotations

import numpy as np
import xarray as xr

__all__ = ["validity_report"]

_LABELS = {
    "haskind_residual": "Haskind vs direct excitation",
    "energy_balance_residual": "energy balance",
    "newman_residual": "Newman's relation",
    "reciprocity_residual": "reciprocity",
}


def _reasons(ds: xr.Dataset, i: int) -> list[str]:
    from wavebody.checks.consistency import MIN_PANELS_PER_WAVELENGTH, THRESHOLDS

    out = []
    for name, label in _LABELS.items():
        if name not in ds:
            continue
        values = np.nan_to_num(np.asarray(ds[name].isel(omega=i).values, dtype=float), nan=0.0)
        worst = float(values.max()) if values.size else 0.0
        limit = float(ds[name].attrs.get("threshold", THRESHOLDS[name]))
        if worst > limit:
            out.append(f"{label} {100 * worst:.1f} % > {100 * limit:g} %")
    if "near_irregular_frequency" in ds and bool(ds["near_irregular_frequency"].values[i]):
        used = "lid_used" in ds and bool(ds["lid_used"].values[i])
        if not used:
            out.append("near an irregular frequency (removal off)")
    if "panels_per_wavelength" in ds:
        ppw = float(ds["panels_per_wavelength"].values[i])
        if ppw < MIN_PANELS_PER_WAVELENGTH:
            out.append(f"only {ppw:.1f} panels per wavelength")
    return out


def validity_report(ds: xr.Dataset, *, max_lines: int = 12) -> list[str]:
    """Lines describing the flagged frequencies of ``ds`` (empty when nothing is flagged).

    Each flagged frequency gets one line with omega, nu (when present) and the checks that failed;
    after ``max_lines`` of them the rest are counted.
    """
    if "validity_flag" not in ds:
        return []
    flag = np.asarray(ds["validity_flag"].values, dtype=bool)
    if not flag.any():
        return []
    n = flag.size
    lines = [f"{int(flag.sum())} of {n} frequenc{'y' if n == 1 else 'ies'} flagged by the validity checks:"]
    shown = 0
    for i in np.flatnonzero(flag):
        if shown == max_lines:
            lines.append(f"  ... and {int(flag.sum()) - shown} more (see validity_flag in the results)")
            break
        w = float(ds["omega"].values[i])
        nu = f", nu = {float(ds['nu'].values[i]):.4g}" if "nu" in ds.coords else ""
        reasons = _reasons(ds, int(i)) or ["see the *_residual variables"]
        lines.append(f"  omega = {w:.4g} rad/s{nu}: {'; '.join(reasons)}")
        shown += 1
    if "irregular_frequency" in ds.coords and ds["irregular_frequency"].size:
        irr = ", ".join(f"{v:.4g}" for v in ds["irregular_frequency"].values[:8])
        lines.append(f"  estimated irregular frequencies of the hull (rad/s): {irr}")
    return lines
