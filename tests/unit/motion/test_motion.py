"""Mass matrix and equations of motion: residual, fixed DOFs, degenerate and limit cases."""

import numpy as np
import pytest

from wavebody.motion import response_amplitude_operators, rigid_body_mass_matrix, skew

DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
rng = np.random.default_rng(3)


def _spd(n, scale=1.0):
    a = rng.standard_normal((n, n))
    return scale * (a @ a.T + n * np.eye(n))


def test_mass_matrix_parallel_axis_and_symmetry():
    i_g = _spd(3)
    m = 7.0
    g = np.array([0.3, -0.2, 0.5])
    c = np.array([-0.1, 0.4, 0.0])
    mm = rigid_body_mass_matrix(m, g, i_g, c)
    np.testing.assert_allclose(mm, mm.T, atol=1e-14)
    r = g - c
    np.testing.assert_allclose(mm[3:, 3:], i_g - m * skew(r) @ skew(r), atol=1e-12)
    # kinetic energy of a rigid motion of a point mass at G: (1/2) m |v + w x (G - c)|^2
    v = rng.standard_normal(6)
    vel = v[:3] + np.cross(v[3:], g - c)
    assert 0.5 * v @ rigid_body_mass_matrix(m, g, np.zeros((3, 3)), c) @ v == pytest.approx(0.5 * m * vel @ vel)


def _random_problem(nw=4, nb=2):
    omega = np.array([0.0, 0.5, 1.3, np.inf])[:nw]
    a = np.stack([_spd(6, 10.0) for _ in range(nw)])
    b = np.stack([_spd(6, 3.0) for _ in range(nw)])
    f = rng.standard_normal((nw, nb, 6)) + 1j * rng.standard_normal((nw, nb, 6))
    m = _spd(6, 50.0)
    c = _spd(6, 20.0)
    return omega, a, b, f, m, c


def test_equation_of_motion_residual():
    omega, a, b, f, m, c = _random_problem()
    be, ce = _spd(6), _spd(6)
    xi = response_amplitude_operators(omega, a, b, f, m, c, dofs=DOFS, external_damping=be, external_stiffness=ce)
    for iw in (1, 2):
        w = omega[iw]
        mat = -w**2 * (m + a[iw]) - 1j * w * (b[iw] + be) + c + ce
        res = mat @ xi[iw].T - f[iw].T
        assert np.abs(res).max() < 1e-10 * np.abs(f[iw]).max()
    assert np.all(xi[3] == 0)  # infinite frequency: no motion


def test_fixed_dofs_are_zero_and_free_ones_solve_their_rows():
    omega, a, b, f, m, c = _random_problem()
    xi = response_amplitude_operators(omega, a, b, f, m, c, dofs=DOFS, free_dofs=("Surge", "Heave", "Pitch"))
    free = [0, 2, 4]
    assert np.all(xi[:, :, [1, 3, 5]] == 0)
    w = omega[2]
    mat = (-w**2 * (m + a[2]) - 1j * w * b[2] + c)[np.ix_(free, free)]
    np.testing.assert_allclose(mat @ xi[2][:, free].T, f[2][:, free].T, rtol=1e-10, atol=1e-10)


def test_degenerate_dof_gets_zero_not_nan():
    """A DOF with no stiffness, no excitation, at zero frequency (a sphere's free yaw) -> 0."""
    omega = np.array([0.0, 1.0])
    a = np.zeros((2, 6, 6))
    b = np.zeros((2, 6, 6))
    f = np.zeros((2, 1, 6), dtype=complex)
    f[:, 0, 2] = 5.0
    m = np.diag([1.0, 1, 1, 1, 1, 1])
    c = np.diag([0.0, 0, 4.0, 1.0, 1.0, 0.0])
    xi = response_amplitude_operators(omega, a, b, f, m, c, dofs=DOFS)
    assert np.all(np.isfinite(xi))
    assert xi[0, 0, 2] == pytest.approx(1.0)  # static: heave follows the surface
    assert xi[0, 0, 5] == 0 and xi[0, 0, 0] == 0
    assert xi[1, 0, 2] == pytest.approx(5.0 / (4.0 - 1.0))
