"""The plots a run writes (``wavebody.cli.run._write_plots``): which figures, under which names."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from figure_helpers import make_dataset  # noqa: E402

from wavebody.cli.run import _write_plots  # noqa: E402
from wavebody.mesh.shapes import sphere  # noqa: E402

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def mesh():
    return sphere(radius=1.0, panels=60)


def test_one_figure_per_kind_and_dof(tmp_path, mesh):
    files, note = _write_plots(make_dataset(), mesh, tmp_path / "plots", "")
    assert note is None
    names = [p.name for p in files]
    assert names == ["mesh.png", "added_mass_damping_omega.png", "added_mass_damping_nu.png",
                     "excitation_surge.png", "excitation_sway.png", "excitation_heave.png", "excitation_pitch.png",
                     "rao_surge.png", "rao_sway.png", "rao_heave.png", "rao_pitch.png"]
    assert sorted(p.name for p in (tmp_path / "plots").iterdir()) == sorted(names)   # no temporary file left
    assert all(p.read_bytes()[:8] == PNG for p in files)


def test_prefix_and_a_dataset_without_rao(tmp_path, mesh):
    files, note = _write_plots(make_dataset().drop_vars("rao"), mesh, tmp_path, "results_h1.5_")
    assert note is None
    assert [p.name for p in files][:3] == ["results_h1.5_mesh.png", "results_h1.5_added_mass_damping_omega.png",
                                           "results_h1.5_added_mass_damping_nu.png"]
    assert not [p for p in files if "rao" in p.name]
    assert len([p for p in files if "excitation" in p.name]) == 4


def test_negligible_dofs_get_no_figure(tmp_path, mesh):
    ds = make_dataset()
    for name in ("excitation_force", "Froude_Krylov_force", "diffraction_force", "rao"):
        ds[name].values[:, :, 1] *= 1e-12          # Sway: numerical noise only
    files, _ = _write_plots(ds, mesh, tmp_path, "")
    names = {p.name for p in files}
    assert "excitation_sway.png" not in names and "rao_sway.png" not in names
    assert "excitation_surge.png" in names and "rao_heave.png" in names


def test_without_regular_frequency_only_the_mesh(tmp_path, mesh):
    ds = make_dataset().isel(omega=[0, -1])
    files, note = _write_plots(ds, mesh, tmp_path, "")
    assert [p.name for p in files] == ["mesh.png"]
    assert note == "No coefficient, excitation or RAO plots: no frequency between 0 and inf."
    assert np.isinf(ds.omega.values[-1])
