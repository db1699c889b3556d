"""Added mass and damping figures: the entries chosen, units, legends, curves, shading."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from figure_helpers import FLAGGED, LENGTH_SCALE, OMEGA, curves, legend_texts, spans, top_axis_label  # noqa: E402

from wavebody.dataset.dimensionless import dimensionless  # noqa: E402
from wavebody.plots.coefficients import entry_name, plot_added_mass_damping, significant_entries  # noqa: E402
from wavebody.plots.common import FLAG_LABEL  # noqa: E402

FLAG_SPAN = (0.5 * (OMEGA[FLAGGED - 1] + OMEGA[FLAGGED]), 0.5 * (OMEGA[FLAGGED] + OMEGA[FLAGGED + 1]))


def test_entry_names_use_the_dof_numbers_of_design():
    assert entry_name("A", "Surge", "Pitch") == "A15 (Surge-Pitch)"
    assert entry_name("B", "Heave", "Heave") == "B33 (Heave)"
    assert entry_name("M", "Sway", "Yaw") == "M26 (Sway-Yaw)"


def test_significant_entries_keep_the_diagonal_and_real_couplings(results):
    assert significant_entries(results) == [("Surge", "Surge"), ("Sway", "Sway"), ("Heave", "Heave"),
                                            ("Pitch", "Pitch"), ("Surge", "Pitch")]


def test_significant_entries_drop_a_coupling_below_the_floor(results):
    # Surge-Pitch: M15 = 60 / (rho a^4) against M33 ~ 1500 / (rho a^3): about 2 %
    assert ("Surge", "Pitch") not in significant_entries(results, rtol=0.05)
    assert ("Surge", "Pitch") in significant_entries(results, rtol=0.005)


def test_against_omega_one_row_per_kind_of_units(results):
    fig = plot_added_mass_damping(results)
    axes = np.array(fig.axes).reshape(3, 2)
    assert [ax.get_ylabel() for ax in axes[:, 0]] == [
        "added mass $A_{ij}$ (kg)", "added mass $A_{ij}$ (kg m)", "added mass $A_{ij}$ (kg m$^2$)"]
    assert [ax.get_ylabel() for ax in axes[:, 1]] == [
        "radiation damping $B_{ij}$ (kg/s)", "radiation damping $B_{ij}$ (kg m/s)",
        "radiation damping $B_{ij}$ (kg m$^2$/s)"]
    assert all("(rad/s)" in ax.get_xlabel() for ax in axes[-1])
    assert legend_texts(axes[0, 0]) == ["A11 (Surge)", "A22 (Sway)", "A33 (Heave)", FLAG_LABEL]
    assert legend_texts(axes[0, 1]) == ["B11 (Surge)", "B22 (Sway)", "B33 (Heave)", FLAG_LABEL]
    assert legend_texts(axes[1, 0]) == ["A15 (Surge-Pitch)"]
    assert legend_texts(axes[2, 1]) == ["B55 (Pitch)"]
    assert [len(curves(ax)) for ax in axes.ravel()] == [3, 3, 1, 1, 1, 1]


def test_against_omega_the_values_and_the_nu_axis_on_top(results):
    fig = plot_added_mass_damping(results)
    ax_a, ax_b = fig.axes[0], fig.axes[1]
    a11 = curves(ax_a)[0]
    # the zero-frequency limit is drawn, the infinite one cannot be
    np.testing.assert_allclose(a11.get_xdata(), OMEGA[:-1])
    np.testing.assert_allclose(a11.get_ydata(),
                               results.added_mass.sel(influenced_dof="Surge", radiating_dof="Surge").values[:-1])
    np.testing.assert_allclose(curves(ax_b)[2].get_ydata(),
                               results.radiation_damping.sel(influenced_dof="Heave", radiating_dof="Heave").values[:-1])
    label = top_axis_label(ax_a)
    assert label is not None and r"\nu" in label and f"a = {LENGTH_SCALE:g} m" in label


def test_every_axes_shades_the_flagged_frequency(results, results_unflagged):
    fig = plot_added_mass_damping(results)
    for ax in fig.axes:
        assert spans(ax) == [pytest.approx(FLAG_SPAN)]
    assert all(spans(ax) == [] for ax in plot_added_mass_damping(results_unflagged).axes)
    assert FLAG_LABEL not in legend_texts(plot_added_mass_damping(results_unflagged).axes[0])


def test_coinciding_curves_stay_distinguishable(results):
    # Surge and Sway have the same coefficients: the lines differ in style, marker and width
    surge, sway = curves(plot_added_mass_damping(results).axes[0])[:2]
    np.testing.assert_allclose(surge.get_ydata(), sway.get_ydata())
    assert surge.get_linestyle() != sway.get_linestyle()
    assert surge.get_marker() != sway.get_marker()
    assert surge.get_color() != sway.get_color()
    assert surge.get_linewidth() > sway.get_linewidth()       # the first stays visible under the second
    assert surge.get_markersize() < sway.get_markersize()


def test_dimensionless_against_nu(results):
    fig = plot_added_mass_damping(results, x="nu", dimensionless=True)
    axes = np.array(fig.axes).reshape(3, 2)
    assert axes[0, 0].get_ylabel() == r"$M_{ij} = A_{ij} / \rho a^{3}$"
    assert axes[1, 1].get_ylabel() == r"$N_{ij} = B_{ij} / \rho a^{4} \omega$"
    assert r"\nu" in axes[-1, 0].get_xlabel()
    assert legend_texts(axes[1, 0]) == ["M15 (Surge-Pitch)"]
    nd = dimensionless(results)
    m15 = curves(axes[1, 0])[0]
    np.testing.assert_allclose(m15.get_xdata(), results.nu.values[:-1])
    np.testing.assert_allclose(m15.get_ydata(), nd.M.sel(influenced_dof="Surge", radiating_dof="Pitch").values[:-1])
    n33 = curves(axes[0, 1])[2]                   # no damping coefficient N at omega = 0
    np.testing.assert_allclose(n33.get_xdata(), results.nu.values[1:-1])
    np.testing.assert_allclose(n33.get_ydata(), nd.N.sel(influenced_dof="Heave", radiating_dof="Heave").values[1:-1])
    nu_span = (0.5 * (results.nu.values[FLAGGED - 1] + results.nu.values[FLAGGED]),
               0.5 * (results.nu.values[FLAGGED] + results.nu.values[FLAGGED + 1]))
    assert all(spans(ax) == [pytest.approx(nu_span)] for ax in fig.axes)
    assert top_axis_label(axes[0, 0]) is None


def test_chosen_entries_and_bad_arguments(results):
    fig = plot_added_mass_damping(results, entries=[("Heave", "Heave")])
    assert len(fig.axes) == 2 and legend_texts(fig.axes[0]) == ["A33 (Heave)", FLAG_LABEL]
    with pytest.raises(ValueError, match="'omega' or 'nu'"):
        plot_added_mass_damping(results, x="period")
    with pytest.raises(ValueError, match="no 'nu'"):
        plot_added_mass_damping(results.drop_vars("nu"), x="nu")
    with pytest.raises(ValueError, match="no added-mass"):
        plot_added_mass_damping(results, entries=[])


def test_the_figure_saves_to_png(results, tmp_path):
    from wavebody.plots.common import save_figure

    path = save_figure(plot_added_mass_damping(results), tmp_path / "am.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
