"""Closed-form IK of planar 2R / 3R arms (§8.2, Eq. 8.2–8.3 as corrected in errata.md)."""

import math

import numpy as np
import pytest

import urdfkin
from urdfkin.lie import screws, se3, so3
from urdfkin.chain import Chain
from urdfkin.errors import InvalidInputError
from urdfkin.ik import closed_form, solve

from test_ik_robots import robot


def planar_chain(points, tool, tool_angle=0.0, signs=None, lower=None, upper=None):
    """Revolute joints about ±z through the given xy points; tool origin ``tool`` at angle ``tool_angle``."""
    signs = signs or [1] * len(points)
    S = np.array([screws.revolute_twist([0, 0, s], [x, y, 0]) for s, (x, y) in zip(signs, points)])
    M = se3.from_rotation_translation(so3.rotation_about("z", tool_angle), [tool[0], tool[1], 0.0])
    n = len(points)
    return Chain(S, M, lower=lower if lower is not None else [-np.pi] * n, upper=upper if upper is not None else [np.pi] * n)


def errata_3r_fk(q):
    """The errata's FK of the tutorial's planar RRR arm: (x, y, θ)."""
    t1, a, b = q[0], q[0] + q[1], q[0] + q[1] + q[2]
    return np.array([-3.5 * math.sin(t1) - 3.5 * math.sin(a) - 2.5 * math.sin(b),
                     3.5 * math.cos(t1) + 3.5 * math.cos(a) + 2.5 * math.cos(b), b + math.pi / 2])


def eq_8_2_8_3(x, y, L, sign, rest=0.0):
    """Eq. 8.2 (corrected) and Eq. 8.3 with the rest direction of link 1 subtracted (π/2 in the tutorial)."""
    t2 = sign * 2 * math.atan(math.sqrt((2 * L) ** 2 / (x * x + y * y) - 1))
    t1 = math.atan2(y, x) - math.atan2(L * math.sin(t2), L * (1 + math.cos(t2))) - rest
    return np.array([t1, t2])


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


TUTORIAL_3R = dict(points=[(0, 0), (0, 3.5), (0, 7)], tool=(0, 9.5), tool_angle=math.pi / 2)


@pytest.mark.parametrize("source", ["built", "urdf"])
def test_figure_8_1_two_exact_solutions(source):
    chain = planar_chain(**TUTORIAL_3R) if source == "built" else urdfkin.load("planar_3r")
    r = solve(chain, [5.0, 5.0, 0.0], kind="planar", method="closed_form")
    assert r.success and r.solutions.shape == (2, 3)
    expected = np.radians([[-63.56884, 74.00758, -100.43874], [10.43874, -74.00758, -26.43116]])
    np.testing.assert_allclose(r.solutions, expected, atol=np.radians(1e-5))
    for q in r.solutions:
        np.testing.assert_allclose(errata_3r_fk(q)[:2], [5.0, 5.0], atol=1e-12)
        assert wrap(errata_3r_fk(q)[2]) == pytest.approx(0.0, abs=1e-12)
    assert r.position_error < 1e-12 and r.rotation_error < 1e-12
    assert any(np.allclose(r.q, s) for s in r.solutions) and r.iterations == 0


def test_figure_8_1_printed_rounded_angles_miss_by_what_the_errata_says():
    q = np.radians([-63.6, 74.0, -100.4])
    np.testing.assert_allclose(errata_3r_fk(q)[:2], [5.00317, 4.99872], atol=1e-5)


def test_two_link_arm_along_x_both_elbows_match_eq_8_2_and_8_3():
    chain = urdfkin.load("planar_2r")  # l1 = l2 = 1 m along +x at rest (Eq. 8.1)
    rng = np.random.default_rng(0)
    for _ in range(20):
        r_, phi = rng.uniform(0.05, 1.99), rng.uniform(-np.pi, np.pi)
        x, y = r_ * math.cos(phi), r_ * math.sin(phi)
        res = solve(chain, [x, y, 0.0], kind="position", method="closed_form")
        assert res.success and res.solutions.shape == (2, 2)
        for sign, q in zip((+1, -1), res.solutions):
            np.testing.assert_allclose(wrap(q - eq_8_2_8_3(x, y, 1.0, sign)), 0.0, atol=1e-12)
            fk = [math.cos(q[0]) + math.cos(q[0] + q[1]), math.sin(q[0]) + math.sin(q[0] + q[1])]  # Eq. 8.1
            np.testing.assert_allclose(fk, [x, y], atol=1e-12)
        assert res.solutions[0, 1] > 0 > res.solutions[1, 1]  # elbow +, elbow −


def test_two_link_arm_along_y_needs_the_minus_half_pi_of_eq_8_3():
    chain = planar_chain([(0, 0), (0, 1)], (0, 2), tool_angle=math.pi / 2)
    x, y = 0.7, 1.1
    res = solve(chain, [x, y, 0.0], kind="position", method="closed_form")
    for sign, q in zip((+1, -1), res.solutions):
        np.testing.assert_allclose(wrap(q - eq_8_2_8_3(x, y, 1.0, sign, rest=math.pi / 2)), 0.0, atol=1e-12)
        np.testing.assert_allclose(chain.fk(q)[:2, 3], [x, y], atol=1e-12)


def test_unequal_links_negative_axis_and_offsets():
    chain = planar_chain([(0.3, -0.2), (1.1, 0.4)], (1.2, 1.0), tool_angle=0.4, signs=[1, -1])
    T = chain.fk(np.array([0.5, -1.2]))
    res = solve(chain, T[:3, 3], kind="position", method="closed_form")
    assert res.success and len(res.solutions) == 2
    for q in res.solutions:
        np.testing.assert_allclose(chain.fk(q)[:3, 3], T[:3, 3], atol=1e-12)
    assert any(np.allclose(q, [0.5, -1.2], atol=1e-12) for q in res.solutions)


def test_three_link_random_poses_recovered_by_pinocchio():
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdfkin.resolve_robot("planar_3r").urdf_path))
    data = model.createData()
    fid = model.getFrameId("tool")

    def pin_pose(q):
        pin.framesForwardKinematics(model, data, np.asarray(q, dtype=float))
        M = data.oMf[fid]
        return np.array([M.translation[0], M.translation[1], math.atan2(M.rotation[1, 0], M.rotation[0, 0])])

    rng = np.random.default_rng(1)
    Q = rng.uniform(-np.pi, np.pi, size=(10, 3))
    poses = np.array([pin_pose(q) for q in Q])
    res = solve(urdfkin.load("planar_3r"), poses, kind="planar", method="closed_form")
    assert res.success.all() and res.solutions.shape == (10, 2, 3)
    for i in range(10):
        assert any(np.allclose(wrap(s - Q[i]), 0, atol=1e-9) for s in res.solutions[i])
        for s in res.solutions[i]:
            got = pin_pose(s)
            np.testing.assert_allclose(got[:2], poses[i, :2], atol=1e-9)
            assert wrap(got[2] - poses[i, 2]) == pytest.approx(0, abs=1e-9)


def test_out_of_reach_answers_say_why():
    chain = urdfkin.load("planar_2r")
    far = solve(chain, [5.0, 5.0, 0.0], kind="position", method="closed_form")
    assert not far.success and far.solutions.shape == (0, 2)
    assert "out of reach" in far.message and "beyond the reach l1 + l2 = 2" in far.message
    near = solve(planar_chain([(0, 0), (1, 0)], (1.5, 0)), [0.2, 0.1, 0.0], kind="position", method="closed_form")
    assert not near.success and "inside the inner radius |l1 − l2| = 0.5" in near.message
    off = solve(chain, [1.0, 0.5, 0.3], kind="position", method="closed_form")
    assert not off.success and "off the arm's plane" in off.message
    three = solve(planar_chain(**TUTORIAL_3R), [20.0, 0.0, 0.0], kind="planar", method="closed_form")
    assert not three.success and "out of reach" in three.message
    angle = solve(chain, [1.0, 1.0, 2.0], kind="planar", method="closed_form")
    assert not angle.success and "orientation unreachable" in angle.message


def test_workspace_edge_gives_one_solution():
    res = solve(urdfkin.load("planar_2r"), [0.0, 2.0, 0.0], kind="position", method="closed_form")
    assert res.success and res.solutions.shape == (1, 2)
    np.testing.assert_allclose(res.solutions[0], [math.pi / 2, 0.0], atol=1e-12)


def test_solutions_outside_the_limits_are_reported_not_successes():
    chain = planar_chain([(0, 0), (1, 0)], (2, 0), lower=[-np.pi, 0.0], upper=[np.pi, np.pi])  # elbow + only
    res = solve(chain, [1.0, 1.0, 0.0], kind="position", method="closed_form")
    assert res.success and res.q[1] > 0 and len(res.solutions) == 2
    chain = planar_chain([(0, 0), (1, 0)], (2, 0), lower=[-0.1, -0.1], upper=[0.1, 0.1])
    res = solve(chain, [0.0, 1.5, 0.0], kind="position", method="closed_form")
    assert not res.success and not res.within_limits and "none within the joint limits" in res.message


def test_batch_fields_gain_the_leading_axis():
    res = solve(urdfkin.load("planar_2r"), [[1.0, 1.0, 0.0], [9.0, 0.0, 0.0], [0.0, 2.0, 0.0]], kind="position",
                method="closed_form")
    assert res.q.shape == (3, 2) and res.solutions.shape == (3, 2, 2) and res.success.tolist() == [True, False, True]
    assert np.isnan(res.solutions[1]).all() and np.isnan(res.solutions[2, 1]).all()
    assert res.message.shape == (3,)


def test_closed_form_refuses_other_chains_and_kinds():
    with pytest.raises(InvalidInputError, match="planar 2R or 3R"):
        solve(robot("ur5").chain, np.eye(4), method="closed_form")
    with pytest.raises(InvalidInputError, match="infinitely many"):
        solve(planar_chain(**TUTORIAL_3R), [1.0, 2.0, 0.0], kind="position", method="closed_form")


def test_two_link_function_directly():
    theta, ok, why = closed_form.two_link(np.array([1.0, 3.0]), np.array([1.0, 0.0]), 1.0, 1.0)
    assert ok.tolist() == [True, False] and why[1].startswith("the point is beyond")
    np.testing.assert_allclose(theta[0], [[0.0, np.pi / 2], [np.pi / 2, -np.pi / 2]], atol=1e-12)


def two_r_fk(q, L=1.0):
    """Independent FK of the equal-link 2R arm along +x at rest: (x, y, tool angle)."""
    return np.array([L * math.cos(q[0]) + L * math.cos(q[0] + q[1]),
                     L * math.sin(q[0]) + L * math.sin(q[0] + q[1]), q[0] + q[1]])


@pytest.mark.parametrize("theta", [0.7, -2.5, math.pi - 1e-3, 0.0])
def test_equal_link_2r_at_the_origin_takes_theta1_from_the_tool_angle(theta):
    """With l1 = l2 the origin is reached with θ2 = π and any θ1: a planar target (0, 0, θ) is solved by
    θ1 = θ − π, and the message says the solutions are infinitely many (it used to be refused)."""
    chain = planar_chain([(0, 0), (1, 0)], (2, 0))
    res = solve(chain, [0.0, 0.0, theta], kind="planar", method="closed_form")
    assert res.success and "infinitely many solutions" in res.message
    x, y, th = two_r_fk(res.q)
    assert math.hypot(x, y) <= 1e-9 and abs(wrap(th - theta)) <= 1e-9
    near = solve(chain, [3e-7, -2e-7, theta], kind="planar", method="closed_form")  # within the 1e-6 m tolerance
    assert near.success and "infinitely many" in near.message
    assert np.hypot(*(two_r_fk(near.q)[:2] - [3e-7, -2e-7])) <= 1e-6


def test_equal_link_2r_position_at_the_origin_keeps_theta1_of_q0():
    chain = planar_chain([(0, 0), (1, 0)], (2, 0))
    res = solve(chain, [0.0, 0.0, 0.0], kind="position", method="closed_form", q0=[0.4, 0.0])
    assert res.success and "infinitely many solutions" in res.message
    assert res.q[0] == pytest.approx(0.4, abs=1e-12) and abs(wrap(res.q[1] - math.pi)) <= 1e-12
    assert np.hypot(*two_r_fk(res.q)[:2]) <= 1e-12


@pytest.mark.parametrize("b", [0.0, 1.0, -2.0])
def test_tutorial_3r_with_the_wrist_on_joint_1_is_solved_and_called_infinite(b):
    """The tutorial arm has l1 = l2 = 3.5: a pose whose wrist (joint-3 axis) lies on joint 1 is
    (x, y, θ) = (−2.5 sin b, 2.5 cos b, b + π/2) (errata FK with θ2 = π); θ1 is free (kept at q0)."""
    chain = planar_chain(**TUTORIAL_3R)
    target = [-2.5 * math.sin(b), 2.5 * math.cos(b), b + math.pi / 2]
    res = solve(chain, target, kind="planar", method="closed_form", q0=[0.3, 0.0, 0.0])
    assert res.success and "infinitely many solutions" in res.message
    assert res.q[0] == pytest.approx(0.3, abs=1e-12)
    got = errata_3r_fk(res.q)
    np.testing.assert_allclose(got[:2], target[:2], atol=1e-9)
    assert abs(wrap(got[2] - target[2])) <= 1e-9
