"""Helpers of the figure tests: a small synthetic results dataset with known structure, and what the
tests read off a matplotlib axes (curves, legend entries, shaded spans).

The dataset: four DOFs (Surge, Sway, Heave, Pitch), frequencies 0, 0.5 ... 2 rad/s and inf,
headings 0 and 90 degrees, length scale 2 m. Surge and Sway have the same added mass and damping
(curves that lie on top of each other); Surge-Pitch is a real coupling, Surge-Sway a negligible one
(1e-9 kg). Surge is excited only by waves along x, Sway only by waves along y, Heave and Pitch by
both. The frequency 1.5 rad/s is flagged.
"""

from __future__ import annotations

import numpy as np

from wavebody.bem.results import RawResults
from wavebody.dataset.builder import build_dataset

OMEGA = np.array([0.0, 0.5, 1.0, 1.5, 2.0, np.inf])
DIRECTIONS = np.array([0.0, np.pi / 2])
DOFS = ("Surge", "Sway", "Heave", "Pitch")
FLAGGED = 3  # index of omega = 1.5 rad/s
LENGTH_SCALE = 2.0


def make_dataset(*, flagged: bool = True):
    n_o, n_b, n_d = OMEGA.size, DIRECTIONS.size, len(DOFS)
    w = np.where(np.isfinite(OMEGA), OMEGA, 10.0)
    added = np.zeros((n_o, n_d, n_d))
    added[:, 0, 0] = added[:, 1, 1] = 800.0 + 200.0 * np.exp(-w)
    added[:, 2, 2] = 1500.0 - 300.0 * w / (1.0 + w)
    added[:, 3, 3] = 300.0 + 50.0 * np.cos(w)
    added[:, 0, 3] = added[:, 3, 0] = 60.0 * np.exp(-w)
    added[:, 0, 1] = added[:, 1, 0] = 1e-9
    damping = np.zeros_like(added)
    bump = w * np.exp(-w)
    damping[:, 0, 0] = damping[:, 1, 1] = 900.0 * bump
    damping[:, 2, 2] = 1200.0 * bump
    damping[:, 3, 3] = 150.0 * bump
    damping[:, 0, 3] = damping[:, 3, 0] = 40.0 * bump
    damping[~np.isfinite(OMEGA) | (OMEGA == 0.0)] = 0.0

    amp = np.exp(-0.5 * w)[:, None]
    phase = np.exp(1j * (0.8 * w))[:, None]
    fk = np.zeros((n_o, n_b, n_d), dtype=complex)
    fk[:, 0, 0] = (3000.0 * amp * -1j * phase)[:, 0]          # surge: waves along x only
    fk[:, 1, 1] = (3000.0 * amp * -1j * phase)[:, 0]          # sway: waves along y only
    fk[:, :, 2] = 9000.0 * amp * phase                        # heave: both headings
    fk[:, :, 3] = 400.0 * amp * 1j * phase                    # pitch moment: both headings
    diff = 0.25 * fk * np.exp(0.3j)
    load_nan = ~np.isfinite(OMEGA) | (OMEGA == 0.0)
    fk[load_nan] = np.nan
    diff[load_nan] = np.nan
    raw = RawResults(omega=OMEGA.copy(), wave_direction=DIRECTIONS.copy(), dofs=DOFS, added_mass=added,
                     radiation_damping=damping, froude_krylov_force=fk, diffraction_force=diff,
                     haskind_excitation_force=fk + diff, rho=1025.0, g=9.81, water_depth=np.inf,
                     rotation_center=np.zeros(3), nb_panels=100)
    rao = (fk + diff) / 5000.0
    rao[:, :, 3] *= 0.5                                       # rad/m
    ds = build_dataset(raw, length_scale=LENGTH_SCALE, rao=rao)
    flag = np.zeros(n_o, dtype=bool)
    flag[FLAGGED] = flagged
    return ds.assign(validity_flag=("omega", flag, dict(ds["validity_flag"].attrs)))




def curves(ax):
    """The plotted curves, without reference lines such as the zero line (an axhline, whose x is in
    axes coordinates)."""
    return [line for line in ax.lines if line.get_transform() == ax.transData]


def legend_texts(ax) -> list[str]:
    legend = ax.get_legend()
    return [] if legend is None else [t.get_text() for t in legend.get_texts()]


def spans(ax) -> list[tuple[float, float]]:
    """x-ranges of the shaded (axvspan) patches."""
    out = []
    for patch in ax.patches:
        if hasattr(patch, "get_width"):
            out.append((float(patch.get_x()), float(patch.get_x() + patch.get_width())))
        else:
            xs = np.asarray(patch.get_xy())[:, 0]
            out.append((float(xs.min()), float(xs.max())))
    return sorted(out)


def top_axis_label(ax) -> str | None:
    """Label of the secondary x-axis on top of ``ax`` (the nu axis), if any."""
    for child in ax.child_axes:
        label = child.get_xlabel()
        if label:
            return label
    return None
