"""kind="planar_position": the tutorial's 2-D position target p_d ∈ R² of §8.3 (Eq. 8.4–8.7)."""

import math

import numpy as np
import pytest

import urdfkin
from urdfkin import control
from urdfkin.errors import InvalidInputError
from urdfkin.ik import solve

L1 = L2 = 1.0  # urdf/planar_2r.urdf: two 1 m links along +x at rest, joints about +z


def tutorial_p(q):
    """§8.3: p(q) of the 2-link arm."""
    return np.array([L1 * math.cos(q[0]) + L2 * math.cos(q[0] + q[1]), L1 * math.sin(q[0]) + L2 * math.sin(q[0] + q[1])])


def tutorial_J(q):
    """§8.3's 2×2 Jacobian: [[−y(q), −l2 sin(θ1 + θ2)], [x(q), l2 cos(θ1 + θ2)]]."""
    x, y = tutorial_p(q)
    return np.array([[-y, -L2 * math.sin(q[0] + q[1])], [x, L2 * math.cos(q[0] + q[1])]])


def test_newton_takes_the_steps_of_eq_8_7():
    """q ← q + J⁻¹(p_d − p(q)) with the tutorial's own p and J, iterate by iterate."""
    arm = urdfkin.load("planar_2r")
    p_d, q0 = np.array([1.0, 1.2]), np.array([0.3, 0.5])
    r = solve(arm, p_d, kind="planar_position", method="newton", q0=q0, record_path=True, backend="numpy")
    assert r.success and r.kind == "planar_position" and math.isnan(r.rotation_error)
    q, ref = q0.copy(), [q0.copy()]
    for _ in range(len(r.path) - 1):
        q = q + np.linalg.solve(tutorial_J(q), p_d - tutorial_p(q))
        ref.append(q.copy())
    np.testing.assert_allclose(r.path, ref, atol=1e-12)
    np.testing.assert_allclose(tutorial_p(r.q), p_d, atol=1e-9)
    np.testing.assert_allclose(r.history, [np.linalg.norm(p_d - tutorial_p(x)) for x in ref], atol=1e-12)


def test_only_the_2d_target_makes_newtons_jacobian_square():
    arm = urdfkin.load("planar_2r")
    with pytest.raises(InvalidInputError, match="square Jacobian"):
        solve(arm, [1.0, 1.2, 0.0], kind="position", method="newton")
    assert solve(arm, [1.0, 1.2], kind="planar_position", method="newton").success


def test_auto_runs_numpy_and_compiled_is_refused():
    arm = urdfkin.load("planar_2r")
    auto = solve(arm, [1.0, 1.2], kind="planar_position", method="lm")
    numpy = solve(arm, [1.0, 1.2], kind="planar_position", method="lm", backend="numpy")
    np.testing.assert_array_equal(auto.q, numpy.q)
    with pytest.raises(InvalidInputError, match="compiled kernel does not run kind 'planar_position'"):
        solve(arm, [1.0, 1.2], kind="planar_position", method="lm", backend="compiled")


def test_closed_form_and_batches():
    """Both elbows of Eq. 8.2 (errata) and 8.3 (rest direction 0) for equal links L = 1."""
    arm = urdfkin.load("planar_2r")
    x, y = 1.0, 1.2
    expected = []
    for sign in (1, -1):
        t2 = sign * 2 * math.atan(math.sqrt((2 * L1) ** 2 / (x * x + y * y) - 1))
        expected.append([math.atan2(y, x) - math.atan2(L2 * math.sin(t2), L1 + L2 * math.cos(t2)), t2])
    r = solve(arm, [x, y], kind="planar_position", method="closed_form")
    np.testing.assert_allclose(r.solutions, expected, atol=1e-12)
    batch = solve(arm, [[x, y], [0.5, -0.3], [3.0, 0.0]], kind="planar_position", method="dls")
    assert batch.success.tolist() == [True, True, False]
    assert "out of reach" in batch.message[2]


def test_bad_planar_position_targets():
    with pytest.raises(InvalidInputError, match=r"\(2,\) or \(N, 2\)"):
        solve(urdfkin.load("planar_2r"), [1.0, 1.2, 0.0], kind="planar_position")
    with pytest.raises(InvalidInputError, match="kind='planar_position' needs a chain moving in the base xy-plane"):
        solve(urdfkin.load("pincher"), [0.1, 0.1], kind="planar_position")


def test_cartesian_control_to_a_planar_position():
    arm = urdfkin.load("planar_3r")
    traj = control.cartesian_control(arm, np.radians([10.0, 20.0, 30.0]), [4.0, 5.0], kind="planar_position")
    assert traj.converged
    np.testing.assert_allclose(traj.poses[-1][:2, 3], [4.0, 5.0], atol=1e-6)
