"""Motion control (§7): joint-space and Cartesian proportional control, straight-line Cartesian paths."""

import math

import numpy as np
import pytest

import urdfkin
from urdfkin import control, so3
from urdfkin.errors import InvalidInputError

from test_ik_robots import robot


@pytest.fixture(scope="module")
def arm3():
    return urdfkin.load("planar_3r")


def eq_7_1(q):
    """The tutorial's 3 × 3 Jacobian of the planar RRR arm (Eq. 7.1)."""
    t1, a, b = q[0], q[0] + q[1], q[0] + q[1] + q[2]
    return np.array([
        [-3.5 * math.cos(t1) - 3.5 * math.cos(a) - 2.5 * math.cos(b), -3.5 * math.cos(a) - 2.5 * math.cos(b), -2.5 * math.cos(b)],
        [-3.5 * math.sin(t1) - 3.5 * math.sin(a) - 2.5 * math.sin(b), -3.5 * math.sin(a) - 2.5 * math.sin(b), -2.5 * math.sin(b)],
        [1.0, 1.0, 1.0],
    ])


def distance_to_segment(p, a, b):
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return np.linalg.norm(p - (a + t * (b - a)))


def test_joint_control_is_geometric_in_q(arm3):
    q0, qd = np.radians([-30, -45, -90]), np.radians([60, 30, 10])
    tr = control.joint_control(arm3, q0, qd, gain=0.1)
    assert tr.converged and tr.q.shape[1] == 3 and tr.poses.shape == (len(tr.q), 4, 4)
    t = np.arange(len(tr.q))[:, None]
    np.testing.assert_allclose(tr.q, qd + 0.9**t * (q0 - qd), atol=1e-12)
    np.testing.assert_allclose(tr.poses, arm3.fk(tr.q))


def test_cartesian_control_uses_eq_7_1_and_moves_the_tool_straight_unlike_joint_control(arm3):
    q0 = np.radians([-30, -45, -90])
    e, J = control.cartesian_error(arm3, "planar", np.eye(4), q0)
    np.testing.assert_allclose(J, eq_7_1(q0), atol=1e-12)
    target = np.array([5.0, 5.0, 0.0])
    cart = control.cartesian_control(arm3, q0, target, kind="planar", gain=0.1)
    assert cart.converged
    np.testing.assert_allclose(cart.poses[-1][:2, 3], target[:2], atol=1e-5)
    q_goal = urdfkin.ik.solve(arm3, target, kind="planar", method="closed_form").solutions[0]
    joint = control.joint_control(arm3, q0, q_goal)
    start, end = cart.poses[0][:2, 3], target[:2]
    dev_cart = max(distance_to_segment(T[:2, 3], start, end) for T in cart.poses)
    dev_joint = max(distance_to_segment(T[:2, 3], start, end) for T in joint.poses)
    assert dev_cart < 0.05 < 0.5 < dev_joint  # Fig. 7.3 straight, Fig. 7.1 curved


def test_cartesian_path_through_waypoints_tracks_straight_lines(arm3):
    q0 = np.radians([-30, -45, -90])
    wps = np.array([[5.0, 5.0, 0.0], [2.0, 6.0, math.pi / 2], [-3.0, 6.0, math.pi]])
    tr = control.cartesian_path(arm3, q0, wps, kind="planar", steps_per_segment=60, settle_steps=5)
    assert tr.converged and len(tr.q) == 1 + 3 * 60 + 5 and tr.setpoints.shape == (len(tr.q), 4, 4)
    np.testing.assert_allclose(tr.poses[-1][:2, 3], wps[-1, :2], atol=1e-6)
    corners = [tr.poses[0][:2, 3]] + [w[:2] for w in wps]
    for k in range(3):
        seg = tr.poses[1 + 60 * k: 1 + 60 * (k + 1)]
        dev = max(distance_to_segment(T[:2, 3], corners[k], corners[k + 1]) for T in seg)
        assert dev < 5e-3
    assert tr.within_limits.shape == (len(tr.q),)


def test_pose_and_position_control_on_3d_arms():
    r = robot("ur5")
    q0 = np.array([0.3, -1.2, 1.4, -0.6, 1.1, 0.2])
    T_d = r.pin_fk(q0 + 0.25)
    tr = control.cartesian_control(r.chain, q0, T_d, kind="pose", gain=0.2)
    assert tr.converged
    np.testing.assert_allclose(r.pin_fk(tr.q[-1]), T_d, atol=1e-5)
    a, b = tr.poses[0][:3, 3], T_d[:3, 3]
    assert max(distance_to_segment(T[:3, 3], a, b) for T in tr.poses) < 0.03 * np.linalg.norm(b - a)
    p = robot("panda")
    q0 = np.array([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.7])
    wps = np.array([p.pin_fk(q0)[:3, 3] + [0.1, 0.05, 0.0], p.pin_fk(q0)[:3, 3] + [0.1, -0.1, 0.1]])
    tr = control.cartesian_path(p.chain, q0, wps, kind="position", steps_per_segment=40, settle_steps=10,
                                solver="dls", damping=1e-3)
    np.testing.assert_allclose(p.pin_fk(tr.q[-1])[:3, 3], wps[-1], atol=1e-5)
    R0 = tr.poses[0][:3, :3]
    tr = control.cartesian_path(p.chain, q0, np.stack([p.pin_fk(q0 + 0.2)]), kind="pose", steps_per_segment=30,
                                settle_steps=10)
    assert tr.converged and np.linalg.norm(so3.log(R0.T @ tr.setpoints[0][:3, :3])) < 1e-12


def test_joint_path_and_bad_arguments(arm3):
    wps = np.radians([[10, 20, 30], [-40, 0, 60]])
    tr = control.joint_path(arm3, np.zeros(3), wps, gain=0.5)
    assert tr.converged
    np.testing.assert_allclose(tr.q[-1], wps[-1], atol=1e-6)
    with pytest.raises(InvalidInputError, match="gain"):
        control.joint_control(arm3, np.zeros(3), np.ones(3), gain=1.5)
    with pytest.raises(InvalidInputError, match="solver"):
        control.cartesian_control(arm3, np.zeros(3), [5, 5, 0], kind="planar", solver="inv")
    with pytest.raises(InvalidInputError, match="one target"):
        control.cartesian_control(arm3, np.zeros(3), [[5, 5, 0], [4, 4, 0]], kind="planar")
    with pytest.raises(ValueError, match="q: "):
        control.joint_control(arm3, np.zeros(2), np.ones(3))
