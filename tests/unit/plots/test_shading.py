"""Flagged frequencies are shaded on the plots, from midway to each neighbour."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from wavebody.plots.rao import shade_flagged  # noqa: E402


def _spans(ax):
    out = []
    for patch in ax.patches:
        if hasattr(patch, "get_width"):  # a Rectangle (matplotlib >= 3.9)
            out.append((float(patch.get_x()), float(patch.get_x() + patch.get_width())))
        else:  # a Polygon
            xs = np.asarray(patch.get_xy())[:, 0]
            out.append((float(xs.min()), float(xs.max())))
    return sorted(out)


def test_each_flagged_frequency_gets_one_span_with_one_legend_entry():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    x = np.array([1.0, 2.0, 3.0, 4.0, 6.0])
    shade_flagged(ax, x, np.array([False, True, False, False, True]))
    assert _spans(ax) == [(1.5, 2.5), (5.0, 6.0)]
    labels = [h.get_label() for h in ax.patches if h.get_label() and not h.get_label().startswith("_")]
    assert labels == ["flagged by the validity checks"]
    plt.close(fig)


def test_nothing_flagged_nothing_drawn():
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    shade_flagged(ax, np.array([1.0, 2.0, np.nan]), np.array([False, False, True]))
    assert len(ax.patches) == 0
    plt.close(fig)
