"""§9's regularised IK with a user objective E_user(q): solve(..., objective=(value, gradient)).

The solver minimises E(q) = ½‖p_d − p(q)‖² + E_user(q). References: minimisers known by construction
(E = 0 at exactly one configuration, or on a known set), and a 1-joint arm whose stationarity
condition L² sin q + w (q − c) = 0 is solved here by bisection."""

import math

import numpy as np
import pytest

import urdfkin
from urdfkin.chain import Chain
from urdfkin.errors import InvalidInputError
from urdfkin.ik import solve


def quadratic(weights, center):
    """E_user = ½ Σ w_j (q_j − c_j)², its gradient w ∘ (q − c)."""
    w, c = np.asarray(weights, float), np.asarray(center, float)
    return (lambda q: 0.5 * float(np.sum(w * (q - c) ** 2)), lambda q: w * (q - c))


@pytest.fixture(scope="module")
def redundant():
    arm = urdfkin.load("planar_redundant")  # 10 joints, 0.5 m links: a 2-D target leaves 8 free
    q_star = np.random.default_rng(3).uniform(-0.6, 0.6, arm.n)
    return arm, q_star, arm.fk(q_star)[:2, 3]


def test_a_pull_toward_a_solution_finds_that_solution(redundant):
    """E_user = ½ w‖q − q*‖² with p(q*) = p_d: E ≥ 0 vanishes only at q*, the unique minimiser."""
    arm, q_star, p_d = redundant
    r = solve(arm, p_d, kind="planar_position", method="regularised", objective=quadratic([0.5] * arm.n, q_star),
              q0=np.zeros(arm.n))
    assert r.success
    np.testing.assert_allclose(r.q, q_star, atol=1e-9)
    plain = solve(arm, p_d, kind="planar_position", method="regularised", q0=np.zeros(arm.n))
    assert plain.success and np.max(np.abs(plain.q - q_star)) > 0.1  # without it: another of the solutions


def test_a_one_joint_objective_fixes_that_joint(redundant):
    """E_user = ½(q1 − a)² with a = q*_1: the minimisers are the solutions with q1 = a (q* is one)."""
    arm, q_star, p_d = redundant
    r = solve(arm, p_d, kind="planar_position", method="regularised",
              objective=quadratic(np.eye(arm.n)[0], q_star), q0=np.zeros(arm.n))
    assert r.success and r.position_error < 1e-9
    assert r.q[0] == pytest.approx(q_star[0], abs=1e-9)


def test_a_conflicting_objective_is_minimised_with_the_task():
    """One revolute joint at the origin, link L along +x; target p_d = (L, 0) (q = 0) and E_user =
    ½ w (q − c)²: E(q) = L²(1 − cos q) + ½ w (q − c)², stationary where L² sin q + w (q − c) = 0."""
    L, w, c = 2.0, 1.5, 1.0
    home = np.eye(4)
    home[0, 3] = L
    arm = Chain(np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]]), home, lower=[-np.pi], upper=[np.pi])
    lo, hi = 0.0, c  # dE/dq < 0 at 0 and > 0 at c
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if L * L * math.sin(mid) + w * (mid - c) < 0 else (lo, mid)
    root = 0.5 * (lo + hi)
    r = solve(arm, [L, 0.0], kind="planar_position", method="regularised", objective=quadratic([w], [c]),
              q0=[0.0], max_restarts=0)
    assert not r.success  # the minimiser of E is not on the target
    assert r.q[0] == pytest.approx(root, abs=1e-9)
    assert r.position_error == pytest.approx(2 * L * math.sin(root / 2), abs=1e-9)
    assert np.all(np.diff(r.history) <= 1e-15)  # √(2E) never rises: only steps that lower E are kept
    assert r.history[-1] == pytest.approx(math.sqrt(2 * (L * L * (1 - math.cos(root)) + 0.5 * w * (root - c) ** 2)))


def test_a_pose_target_with_an_objective(redundant):
    """Any kind: a 6-D pose on ur5 with E_user pulling every joint to its value at a solution."""
    ur5 = urdfkin.load("ur5", tip="tool0")
    q_star = np.array([0.3, -1.0, 1.2, -0.5, 0.8, 0.2])
    r = solve(ur5, ur5.fk(q_star), method="regularised", objective=quadratic([0.1] * 6, q_star), q0=q_star + 0.2)
    assert r.success
    np.testing.assert_allclose(r.q, q_star, atol=1e-7)


def test_objective_errors(redundant):
    arm, q_star, p_d = redundant
    obj = quadratic([1.0] * arm.n, q_star)
    with pytest.raises(InvalidInputError, match="only method 'regularised'"):
        solve(arm, p_d, kind="planar_position", method="lm", objective=obj)
    with pytest.raises(InvalidInputError, match="compiled kernel does not run a user objective"):
        solve(urdfkin.load("ur5", tip="tool0"), np.eye(4), method="regularised", objective=quadratic([1.0] * 6, np.zeros(6)),
              backend="compiled")
    with pytest.raises(InvalidInputError, match="pair"):
        solve(arm, p_d, kind="planar_position", method="regularised", objective=obj[0])
    with pytest.raises(InvalidInputError, match=r"shape \(10,\)"):
        solve(arm, p_d, kind="planar_position", method="regularised", objective=(obj[0], lambda q: q[:3]))
    with pytest.raises(InvalidInputError, match="NaN or inf"):
        solve(arm, p_d, kind="planar_position", method="regularised", objective=(lambda q: math.nan, obj[1]))
