"""The per-frequency store: exact round trip, fingerprints, refusal of a changed case."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from wavebody.errors import WavebodyWarning
from wavebody.sweep.combine import frequency_parts
from wavebody.sweep.store import FINGERPRINT_FILE, FrequencyStore, ResumeError, mesh_digest, sweep_fingerprint

KWARGS = {"omega": np.array([0.5, 1.0, 1.5]), "wave_direction": np.array([0.0]), "rho": 1025.0, "g": 9.81,
          "water_depth": np.inf, "rotation_center": (0.0, 0.0, -0.1), "dofs": ("Surge", "Heave"),
          "formulation": "direct", "irregular_frequency_removal": True}


def test_round_trip_is_bit_exact(tmp_path, synthetic_results, result_differences):
    raw = synthetic_results(omega=(0.5, 1.0, 1.5))
    parts = frequency_parts(raw)
    parts[1] = dataclasses.replace(parts[1], added_mass=parts[1].added_mass * (1 / 3) + 1e-300)
    store = FrequencyStore(tmp_path / "results.partial", {"settings": {"omega": [0.5, 1.0, 1.5]}})
    assert not store.exists() and not (tmp_path / "results.partial").exists()
    for i, part in enumerate(parts):
        store.save(i, part)
    assert store.completed() == [0, 1, 2]
    for i, part in enumerate(parts):
        assert result_differences(store.load(i), part) == []
    # atomic writes leave no temporary files behind
    assert sorted(p.name for p in store.directory.iterdir()) == [FINGERPRINT_FILE, "omega_0000.json",
                                                                   "omega_0001.json", "omega_0002.json"]
    store.remove()
    assert not store.exists()


def test_infinite_and_missing_values_survive(tmp_path, synthetic_results, result_differences):
    raw = synthetic_results(omega=(0.0, np.inf))
    raw = dataclasses.replace(raw, froude_krylov_force=np.full((2, 2, 2), np.nan + 0j), kochin_radiation=None,
                              lid_used=None)
    store = FrequencyStore(tmp_path / "s", {})
    for i, part in enumerate(frequency_parts(raw)):
        store.save(i, part)
    back = [store.load(i) for i in range(2)]
    assert back[1].omega[0] == np.inf and back[0].kochin_radiation is None
    assert all(result_differences(b, p) == [] for b, p in zip(back, frequency_parts(raw)))


def test_fingerprint_depends_on_mesh_and_settings_only(small_hull):
    from wavebody.mesh.shapes import vertical_cylinder

    a = sweep_fingerprint(small_hull, KWARGS)
    assert a == sweep_fingerprint(small_hull, {**KWARGS, "progress": True, "check": False})
    assert a["settings"]["omega"] == [0.5, 1.0, 1.5] and a["settings"]["water_depth"] == np.inf
    assert a["mesh_sha256"] == mesh_digest(small_hull)
    other = vertical_cylinder(1.0, draft=0.5, panels=200)
    assert sweep_fingerprint(other, KWARGS)["mesh_sha256"] != a["mesh_sha256"]
    assert json.loads(json.dumps(a)) == a


def test_a_changed_case_is_refused(tmp_path, small_hull, synthetic_results):
    part = frequency_parts(synthetic_results(omega=(0.5,)))[0]
    FrequencyStore(tmp_path / "s", sweep_fingerprint(small_hull, KWARGS)).save(0, part)
    same = FrequencyStore(tmp_path / "s", sweep_fingerprint(small_hull, dict(KWARGS)))
    same.check()
    assert same.differences() == []
    changed = FrequencyStore(tmp_path / "s", sweep_fingerprint(small_hull, {**KWARGS, "water_depth": 10.0,
                                                                              "omega": np.array([0.5, 2.0])}))
    with pytest.raises(ResumeError) as info:
        changed.check()
    message = str(info.value)
    assert "written for a different case" in message and "changed: omega, water_depth" in message
    assert "delete that folder" in message and str(tmp_path / "s") in message
    from wavebody.mesh.shapes import vertical_cylinder

    remeshed = FrequencyStore(tmp_path / "s", sweep_fingerprint(vertical_cylinder(1.0, draft=0.5, panels=200), KWARGS))
    assert remeshed.differences() == ["the mesh"]


def test_a_record_of_another_frequency_is_refused(tmp_path, synthetic_results):
    part = frequency_parts(synthetic_results(omega=(0.7,)))[0]
    store = FrequencyStore(tmp_path / "s", {"settings": {"omega": [0.5, 0.7]}})
    store.save(0, part)
    with pytest.raises(ResumeError, match="holds omega = 0.7 rad/s, the sweep's frequency 0 is 0.5 rad/s"):
        store.load(0)


def test_an_unreadable_record_is_solved_again(tmp_path, synthetic_results):
    store = FrequencyStore(tmp_path / "s", {})
    for i, part in enumerate(frequency_parts(synthetic_results(omega=(0.5, 1.0)))):
        store.save(i, part)
    (tmp_path / "s" / "omega_0001.json").write_text("{not json")
    with pytest.warns(WavebodyWarning, match="1 stored frequency could not be read and will be solved again"):
        valid = store.load_valid()
    assert list(valid) == [0] and store.completed() == [0]


def test_a_file_in_place_of_the_folder_is_refused(tmp_path):
    (tmp_path / "s").write_text("")
    with pytest.raises(ResumeError, match="is not a folder"):
        FrequencyStore(tmp_path / "s", {}).check()


def test_an_empty_folder_is_no_store(tmp_path):
    (tmp_path / "s").mkdir()
    (tmp_path / "s" / ".omega_0000.json.abc.tmp").write_text("half")
    store = FrequencyStore(tmp_path / "s", {})
    assert not store.exists() and store.completed() == []


def test_the_wave_field_survives_the_store_and_changes_the_fingerprint(tmp_path, small_hull):
    """A frequency's field, waterline and panel potentials come back from the store as solved, and
    a changed set of field points is a changed case (``--resume`` refuses it)."""
    from wavebody.post.field import FieldRequest
    from wavebody.sweep.driver import solve

    request = FieldRequest(points=[[3.0, 0.0, 0.0], [0.0, 0.0, -0.3]], gradient=True, waterline=True, hull=True)
    raw = solve(small_hull, omega=[1.2], dofs=["Heave"], field=request, diagnostics=False)
    store = FrequencyStore(tmp_path / "s", sweep_fingerprint(small_hull, {"omega": [1.2], "field": request}))
    store.save(0, raw)
    back = store.load(0)
    for name in ("field_points", "field_inside", "field_potential", "field_gradient", "waterline_points",
                 "waterline_potential", "panel_corners", "panel_potential"):
        np.testing.assert_array_equal(getattr(back, name), getattr(raw, name), err_msg=name)
    moved = FieldRequest(points=[[3.0, 0.0, 0.0], [0.0, 0.0, -0.4]], gradient=True, waterline=True, hull=True)
    other = FrequencyStore(tmp_path / "s", sweep_fingerprint(small_hull, {"omega": [1.2], "field": moved}))
    assert "field" in other.differences()
