"""Identical bodies share their self-influence: the shared path equals the unshared one."""

from __future__ import annotations

import numpy as np
import pytest

import wavebody as wb
import wavebody.bem.prepare as prepare_module
from wavebody.bem.assembly import Block
from wavebody.bem.panels import PanelArrays
from wavebody.bem.twins import Twins, body_ranges, find_twins, twin_pattern
from wavebody.bem.wave_matrices import placeholder_finite_depth_table
from wavebody.green.finite_depth import prepare_finite_depth
from wavebody.green.infinite_depth import load_deep_water_table
from wavebody.mesh.shapes import box, vertical_cylinder
from wavebody.options import SolverOptions
from wavebody.post.kochin import kochin_functions
from wavebody.waves.dispersion import wavenumber
from wavebody.waves.incident import panel_incident_fields


def _tables(omega: float, depth: float):
    t = load_deep_water_table()
    ftab = tuple(prepare_finite_depth(omega, depth)) if np.isfinite(depth) else placeholder_finite_depth_table()
    k = max(float(wavenumber(omega, depth, 9.81)), omega * omega / 9.81)
    return k, (t.meta, t.lut, t.rings, t.coef), ftab


def _three_bodies():
    """Panels of a hull, a different hull and the first moved by (4, 1.5): (panels, owner, n)."""
    hull = box(size=(1.6, 1.0, 0.8), center=(0.0, 0.0, -0.4), panels=150)
    other = vertical_cylinder(0.5, draft=0.6, panels=90).translated((-3.0, 0.0, 0.0))
    joined = hull.joined(other).joined(hull.translated((4.0, 1.5, 0.0)))
    owner = np.repeat([0, 1, 2], [hull.nb_faces, other.nb_faces, hull.nb_faces])
    return PanelArrays.from_mesh(joined), owner, hull.nb_faces


def _with_copies_from_sources(a: np.ndarray, twins: Twins) -> np.ndarray:
    """The unshared matrix with each copied block replaced by its source block: what the
    shared path must give (entries by a rule that rounding may flip between twins included)."""
    return twins.fill(np.array(a, copy=True))


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(a).max())


def test_translated_copies_are_found_and_other_bodies_are_not():
    p, owner, n = _three_bodies()
    twins = find_twins(p, p, owner)
    other = p.n - 2 * n
    assert twins.copies == ((0, n + other, n),)
    assert np.allclose(twins.shifts, [(4.0, 1.5)])
    assert body_ranges(owner) == [(0, n), (n, other), (n + other, n)]
    # a rotated copy and a copy moved down are not twins (the Green function is not invariant)
    hull = box(size=(1.6, 1.0, 0.8), center=(0.0, 0.0, -0.4), panels=150)
    for moved in (hull.rotated_z(np.pi / 2).translated((4.0, 0.0, 0.0)), hull.translated((4.0, 0.0, -0.1))):
        q = PanelArrays.from_mesh(hull.joined(moved))
        assert find_twins(q, q, np.repeat([0, 1], n)) is None
    # bodies whose panels are not contiguous: no sharing
    assert find_twins(p, p, np.tile([0, 1], p.n // 2 + 1)[:p.n]) is None


@pytest.mark.parametrize("depth", [np.inf, 3.0])
@pytest.mark.parametrize("want_d", [True, False])
def test_shared_block_equals_the_unshared_one(depth, want_d):
    p, owner, _ = _three_bodies()
    twins = find_twins(p, p, owner)
    plain = Block(p, p, want_d, depth, pair_symmetric=True, keep_parts=True)
    shared = Block(p, p, want_d, depth, pair_symmetric=True, keep_parts=True, twins=twins)
    for a, b in zip((plain.s_rankine, plain.x_rankine) + plain.parts,
                    (shared.s_rankine, shared.x_rankine) + shared.parts):
        assert _relative(_with_copies_from_sources(a, twins), b) <= 1e-13
    rng = np.random.default_rng(5)
    vn = rng.standard_normal((p.n, 4)) + 1j * rng.standard_normal((p.n, 4))
    for omega in (0.8, 4.0):  # long waves (the centroid rule for most pairs) and short ones
        k, tab, ftab = _tables(omega, depth)
        s0, x0 = plain.matrices(k, tab, ftab)
        s1, x1 = shared.matrices(k, tab, ftab)
        s0, x0 = (_with_copies_from_sources(a.real, twins) + 1j * _with_copies_from_sources(a.imag, twins)
                  for a in (s0, x0))
        assert _relative(s0, s1) <= 1e-13 and _relative(x0, x1) <= 1e-13
        # S not stored: the copies' part of S @ vn from the kept source blocks
        sv, xs = shared.matrices(k, tab, ftab, vn, split=True)
        assert _relative(s0 @ vn, sv) <= 1e-13
        assert _relative(x0, xs.dense()) <= 1e-13


def test_twin_pattern_copies_the_sources_entries():
    offsets = np.array([0, 2, 3, 5, 6])  # rows 0, 1 a source, rows 2, 3 its copy
    cols = np.array([0, 1, 1, 2, 3, 3])
    twins = Twins(4, ((0, 2, 2),), ((1.0, 0.0),))
    (new_offsets, new_cols), (rows, own_cols, gather) = twin_pattern((offsets, cols), twins)
    assert new_offsets.tolist() == [0, 2, 3, 5, 6] and new_cols.tolist() == [0, 1, 1, 2, 3, 3]
    assert list(zip(rows.tolist(), own_cols.tolist())) == [(0, 0), (0, 1), (1, 1)]
    assert gather.tolist() == [0, 1, 2, 0, 1, 2]


def test_incident_fields_and_kochin_of_copies_by_their_phase():
    p, owner, _ = _three_bodies()
    twins = find_twins(p, p, owner)
    k, omega, headings = 1.2, np.sqrt(9.81 * 1.2), np.array([0.0, 0.7, 2.0])
    phi, dphi = panel_incident_fields(p.qpoints, p.qweights, p.normals, p.areas, omega, k, headings, g=9.81,
                                      water_depth=np.inf)
    own = twins.own

    def phase(shift):
        return np.exp(1j * k * (shift[0] * np.cos(headings) + shift[1] * np.sin(headings)))

    for full, mine in zip((phi, dphi), panel_incident_fields(p.qpoints[own], p.qweights[own], p.normals[own],
                                                             p.areas[own], omega, k, headings, g=9.81,
                                                             water_depth=np.inf)):
        assert _relative(full, twins.translated_values(mine, phase)) <= 1e-12
    rng = np.random.default_rng(2)
    pot = rng.standard_normal((p.n, 3)) + 1j * rng.standard_normal((p.n, 3))
    dn = rng.standard_normal((p.n, 3)) + 0j
    theta = np.linspace(0.0, 2.0 * np.pi, 40, endpoint=False)
    for depth in (np.inf, 5.0):
        plain = kochin_functions(theta, k, depth, p.qpoints, p.qweights, p.normals, pot, dn)
        shared = kochin_functions(theta, k, depth, p.qpoints, p.qweights, p.normals, pot, dn,
                                  copies=twins.copy_arrays())
        assert _relative(plain, shared) <= 1e-12


@pytest.mark.parametrize("symmetry, depth, solver", [("none", np.inf, "auto"), ("none", 8.0, "gmres"),
                                                     ("auto", np.inf, "auto")])
def test_solve_with_shared_bodies_equals_the_unshared_solve(monkeypatch, symmetry, depth, solver):
    hull = vertical_cylinder(1.0, draft=1.0, panels=150)
    bodies = [wb.FloatingBody(hull, name="a"),
              wb.FloatingBody(hull.translated((5.0, 0.0, 0.0)), name="b", rotation_center=(5.0, 0.0, 0.0)),
              wb.FloatingBody(vertical_cylinder(0.6, draft=0.8, panels=80).translated((2.5, 4.0, 0.0)), name="c",
                              rotation_center=(2.5, 4.0, 0.0))]
    if symmetry == "auto":  # the two twins alone: mirror-symmetric about y = 0, solved by halves
        bodies = bodies[:2]
    options = SolverOptions(symmetry=symmetry, linear_solver=solver)
    omega = [0.9, 2.2, 3.5]
    found = []
    finder = prepare_module._twins
    monkeypatch.setattr(prepare_module, "_twins", lambda *args: found.append(finder(*args)) or found[-1])
    shared = wb.solve(bodies, omega=omega, water_depth=depth, options=options)
    assert found and all(t is not None for t in found[-2 if symmetry == "auto" else -1:])  # the blocks shared
    monkeypatch.setattr(prepare_module, "_twins", lambda *args: None)
    plain = wb.solve(bodies, omega=omega, water_depth=depth, options=options)
    for name in ("added_mass", "radiation_damping", "diffraction_force", "haskind_excitation_force", "kochin",
                 "far_field_damping"):
        a, b = plain[name].values, shared[name].values
        assert np.abs(a - b).max() <= 1e-8 * np.abs(a).max(), name
