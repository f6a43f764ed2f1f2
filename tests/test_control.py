"""Motion control (§7): joint-space and Cartesian proportional control, straight-line Cartesian paths."""

import math

import numpy as np
import pytest

import urdfkin
from urdfkin import control
from urdfkin.lie import so3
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


def test_joint_control_turns_continuous_joints_the_short_way():
    """A continuous joint from 3.0 to −3.0 rad is 2π − 6 ≈ 0.28 rad away through ±π: every step moves it
    a fraction K_p of the wrapped error, so it never passes through 0 (the 6 rad long way)."""
    from urdfkin.lie import screws, se3
    from urdfkin.chain import Chain

    S = np.array([screws.revolute_twist([0, 0, 1], [0, 0, 0]), screws.revolute_twist([0, 0, 1], [1, 0, 0])])
    chain = Chain(S, se3.translation([2.0, 0.0, 0.0]), lower=[-np.inf, -1.0], upper=[np.inf, 1.0],
                  continuous=[True, False])
    traj = control.joint_control(chain, [3.0, 0.5], [-3.0, -0.5])
    assert traj.converged
    assert np.all(traj.q[:, 0] >= 3.0 - 1e-12)  # heads up through π, never down through 0
    short = 2 * math.pi - 6.0
    assert traj.q[-1, 0] == pytest.approx(3.0 + short, abs=1e-5)
    assert traj.q[-1, 1] == pytest.approx(-0.5, abs=1e-5)
    # the wrapped geometric error after step 1 is (1 − K_p) of the short distance
    assert traj.q[1, 0] - 3.0 == pytest.approx(control.JOINT_GAIN * short, rel=1e-12)
    np.testing.assert_allclose(traj.poses[-1], chain.fk(np.array([-3.0, -0.5])), atol=1e-5)


def test_trajectory_setpoints_are_4x4_for_every_kind_as_documented(arm3):
    doc = control.Trajectory.__doc__
    assert "(T + 1, 4, 4)" in doc and "pure translation" in doc and "Rz(θ)" in doc
    q0 = np.array([0.3, 0.4, 0.2])
    T_goal = arm3.fk(q0 + 0.2)
    from urdfkin.ik.targets import planar_pose

    for kind, wp in (("position", T_goal[:3, 3]), ("planar", planar_pose(T_goal))):
        traj = control.cartesian_path(arm3, q0, wp[None], kind=kind, steps_per_segment=5, settle_steps=2)
        assert traj.setpoints.shape == (len(traj.q), 4, 4)
        last = traj.setpoints[-1]
        if kind == "position":
            np.testing.assert_allclose(last[:3, 3], wp)
            np.testing.assert_allclose(last[:3, :3], np.eye(3))
        else:
            np.testing.assert_allclose(planar_pose(last), wp, atol=1e-12)
