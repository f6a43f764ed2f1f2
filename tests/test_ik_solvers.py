"""The iterative IK solvers (§8.3–§9): every method, every target kind, limits, restarts, results
cross-checked with Pinocchio's FK."""

import numpy as np
import pytest

import urdfkin
from urdfkin import ik
from urdfkin.lie import so3
from urdfkin.ik import iterative

from test_ik_robots import robot

TOL = 1e-6


def pin_reaches(r, q, T_d, tol=TOL):
    """Pinocchio's FK of q reaches T_d within tol (position, m) and tol (rotation angle, rad)."""
    M = r.pin_fk(q)
    pe = np.linalg.norm(M[:3, 3] - T_d[:3, 3])
    re = np.linalg.norm(so3.log(M[:3, :3].T @ T_d[:3, :3]))
    return pe <= tol and re <= tol


def nearby(chain, rng, spread=0.3):
    """(q0, q_true): a start in the limits and a target configuration near it."""
    lo = np.where(np.isfinite(chain.lower), chain.lower, -np.pi)
    hi = np.where(np.isfinite(chain.upper), chain.upper, np.pi)
    q0 = rng.uniform(lo + 0.4 * (hi - lo), hi - 0.4 * (hi - lo))
    return q0, np.clip(q0 + rng.uniform(-spread, spread, chain.n), lo, hi)


@pytest.mark.parametrize("method,name", [
    ("lm", "panda"), ("dls", "panda"), ("pinv", "panda"), ("newton", "ur5"), ("regularised", "panda"),
    ("lm", "ur5"), ("dls", "kinova"), ("pinv", "xarm7"),
])
def test_each_method_solves_nearby_pose_targets_checked_by_pinocchio(method, name):
    r = robot(name)
    rng = np.random.default_rng(11)
    for _ in range(3):
        q0, qt = nearby(r.chain, rng)
        T_d = r.pin_fk(qt)
        res = ik.solve(r.chain, T_d, method=method, q0=q0, backend="numpy")
        assert res.success, res.message
        assert res.method == method and res.position_error <= TOL and res.rotation_error <= TOL
        assert pin_reaches(r, res.q, T_d)


def test_transpose_method_solves_a_nearby_position_target_slowly():
    r = robot("panda")
    q0, qt = nearby(r.chain, np.random.default_rng(2), spread=0.2)
    p = r.pin_fk(qt)[:3, 3]
    res = ik.solve(r.chain, p, kind="position", method="transpose", q0=q0)
    lm = ik.solve(r.chain, p, kind="position", method="lm", q0=q0)
    assert res.success and lm.success
    assert np.linalg.norm(r.pin_fk(res.q)[:3, 3] - p) <= TOL
    assert res.iterations > 5 * lm.iterations  # the slow convergence of Eq. 8.10 (Fig. 9.2)


@pytest.mark.parametrize("name", ["panda", "ur5", "xarm7", "kinova"])
def test_lm_solves_random_reachable_targets_within_limits(name):
    r = robot(name)
    Q = r.chain.sample(60, np.random.default_rng(21))
    T = np.array([r.pin_fk(q) for q in Q])
    res = ik.solve(r.chain, T)
    assert res.q.shape == (60, r.chain.n) and res.success.shape == (60,) and res.message.shape == (60,)
    assert res.success.all(), res.message[~res.success]
    assert r.chain.within_limits(res.q).all()
    for q, T_d in zip(res.q, T):
        assert pin_reaches(r, q, T_d)
    assert (res.message == "converged").all()


def test_position_and_planar_kinds():
    r = robot("ur5")
    Q = r.chain.sample(20, np.random.default_rng(4))
    P = np.array([r.pin_fk(q)[:3, 3] for q in Q])
    res = ik.solve(r.chain, P, kind="position")
    assert res.success.all() and np.isnan(res.rotation_error).all()
    for q, p in zip(res.q, P):
        assert np.linalg.norm(r.pin_fk(q)[:3, 3] - p) <= TOL
    arm = urdfkin.load("planar_redundant")  # 5R planar, redundant for (x, y, θ)
    Q = arm.sample(20, np.random.default_rng(5))
    T = arm.fk(Q)
    xyt = np.stack([T[:, 0, 3], T[:, 1, 3], np.arctan2(T[:, 1, 0], T[:, 0, 0])], axis=1)
    for method in ("lm", "pinv"):
        res = ik.solve(arm, xyt, kind="planar", method=method)
        assert res.success.all()
        got = arm.fk(res.q)
        np.testing.assert_allclose(got[:, :2, 3], xyt[:, :2], atol=TOL)
        np.testing.assert_allclose(iterative.wrap_angle(np.arctan2(got[:, 1, 0], got[:, 0, 0]) - xyt[:, 2]), 0, atol=TOL)


def test_lm_history_never_rises_and_starts_at_the_initial_error():
    r = robot("panda")
    q0, qt = nearby(r.chain, np.random.default_rng(8), spread=0.8)
    T_d = r.chain.fk(qt)
    res = ik.solve(r.chain, T_d, q0=q0, max_restarts=0)
    h = res.history
    assert res.attempts == 1 and len(h) == res.iterations + 1
    assert np.all(np.diff(h) <= 0)  # rejected steps keep the error, accepted ones lower it
    e0 = iterative.evaluate(r.chain, "pose", T_d[None], iterative.project(r.chain, q0[None]))[0]
    assert h[0] == pytest.approx(np.linalg.norm(e0), rel=1e-12)
    assert h[-1] < 1e-6


def test_every_iterate_stays_within_the_limits():
    r = robot("panda")
    rng = np.random.default_rng(9)
    Q = r.chain.sample(8, rng)
    res = ik.solve(r.chain, r.chain.fk(Q), backend="numpy", record_path=True, max_restarts=3)
    path = res.path[np.isfinite(res.path[..., 0])]
    assert len(path) > 8
    assert np.all(path >= r.chain.lower) and np.all(path <= r.chain.upper)


def test_continuous_joints_wrap_and_start_anywhere():
    r = robot("kinova")
    q_true = np.array([2.5, 2.0, 3.0, -2.8, 1.5, 3.1])
    T_d = r.pin_fk(q_true)
    res = ik.solve(r.chain, T_d, q0=q_true + np.array([12.8, 0, 0, -6.4, 0, 19.0]))
    assert res.success
    cont = r.chain.continuous
    assert np.all(res.q[cont] >= -np.pi) and np.all(res.q[cont] < np.pi)
    assert pin_reaches(r, res.q, T_d)


def test_a_target_reachable_only_outside_the_limits_fails_with_the_answer_inside():
    chain = urdfkin.load("planar_2r")
    limited = urdfkin.Chain(chain.screw_axes, chain.home, chain.joint_names, chain.joint_types,
                            lower=[0.0, 0.0], upper=[0.5, 0.5])
    target = chain.fk(np.array([2.0, 1.0]))[:3, 3]
    res = ik.solve(limited, target, kind="position", max_restarts=5)
    assert not res.success and res.within_limits
    assert "no solution within tolerance after 6 attempts" in res.message
    assert res.attempts == 6


def test_unreachable_targets_return_quickly_without_raising():
    r = robot("panda")
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 0.5]
    res = ik.solve(r.chain, far)
    assert not res.success and res.iterations == 0 and res.attempts == 0
    assert res.message.startswith("out of reach: the target is") and "every tip position lies within" in res.message
    # inside the reach bound but not reachable: the budget bounds the work
    near = r.chain.fk(np.zeros(7))
    near[:3, 3] = [0.0, 0.0, 1.25]
    res = ik.solve(r.chain, near, max_restarts=10, max_iterations=50)
    assert not res.success and res.attempts == 11 and res.iterations <= 11 * 50
    batch = ik.solve(r.chain, np.stack([far, r.chain.fk(np.full(7, 0.1) + [0, 0, 0, -2, 0, 1, 0])]))
    assert batch.success.tolist() == [False, True]


def test_regularised_answer_has_no_null_space_component_away_from_q_ref():
    arm = urdfkin.load("planar_redundant")
    rng = np.random.default_rng(3)
    q_ref = rng.uniform(-1, 1, arm.n)
    target = arm.fk(q_ref + rng.uniform(-0.3, 0.3, arm.n))[:3, 3]
    reg = ik.solve(arm, target, kind="position", method="regularised", q0=q_ref + 0.5, q_ref=q_ref)
    lm = ik.solve(arm, target, kind="position", method="lm", q0=q_ref + 0.5)
    assert reg.success and lm.success

    def null_part(q):
        J = arm.jacobian(q, "world_aligned")[3:5]
        N = np.eye(arm.n) - np.linalg.pinv(J) @ J
        return np.linalg.norm(N @ (q - q_ref))

    assert null_part(reg.q) < 1e-3 and null_part(lm.q) > 100 * null_part(reg.q)


def test_results_are_deterministic_and_independent_of_chunks_threads_and_backend():
    r = robot("panda")
    Q = r.chain.sample(40, np.random.default_rng(13))
    T = r.chain.fk(Q)
    a = ik.solve(r.chain, T, seed=3)
    b = ik.solve(r.chain, T, seed=3, chunk_size=7)
    c = ik.solve(r.chain, T, seed=3, backend="numpy")
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.iterations, b.iterations)
    np.testing.assert_array_equal(a.history, b.history)
    assert ik.solve(r.chain, T, seed=3, keep_history=False).history.shape == (40, 0)
    np.testing.assert_allclose(a.q, c.q, atol=1e-9)
    np.testing.assert_array_equal(a.attempts, c.attempts)
    assert a.attempts.max() > 1  # restarts happened, and were drawn the same way each time
    d = ik.solve(r.chain, T, seed=4)
    assert not np.array_equal(a.q[a.attempts > 1], d.q[a.attempts > 1])


def test_single_and_batch_shapes():
    r = robot("ur5")
    T = r.chain.fk(r.chain.sample(3, np.random.default_rng(0)))
    one = ik.solve(r.chain, T[0])
    assert one.q.shape == (6,) and isinstance(one.success, bool) and isinstance(one.iterations, int)
    assert one.history.ndim == 1 and isinstance(one.message, str)
    many = ik.solve(r.chain, T, q0=np.zeros((3, 6)))
    assert many.q.shape == (3, 6) and many.history.ndim == 2 and many.history.shape[0] == 3
    assert many.iterations.shape == many.attempts.shape == many.within_limits.shape == (3,)
    d = one.to_dict()
    assert set(d) >= {"success", "q", "solutions", "position_error", "rotation_error", "iterations", "method"}
    assert isinstance(d["q"], list) and d["solutions"] is None


def test_methods_listed_and_settings_named():
    assert set(ik.METHODS) == {"lm", "dls", "pinv", "newton", "transpose", "regularised", "closed_form", "analytic"}
    from urdfkin.ik.settings import Settings

    s = Settings.for_method("dls", damping=0.2)
    assert s.damping == 0.2 and s.max_iterations == 200
    assert Settings.for_method("lm").stall_window == 4
    assert Settings.for_method("lm", stall_window=0).stall_window is None


def test_without_numba_auto_uses_the_numpy_path(monkeypatch):
    from urdfkin import backends
    from urdfkin.ik import compiled

    r = robot("ur5")
    T = r.chain.fk(r.chain.sample(5, np.random.default_rng(1)))
    with_numba = ik.solve(r.chain, T)
    assert with_numba.backend == "compiled"
    monkeypatch.setattr(backends, "_NUMBA_INSTALLED", False)
    assert not compiled.available("lm")
    without = ik.solve(r.chain, T)
    assert without.backend == "numpy" and without.success.all()
    np.testing.assert_allclose(without.q, with_numba.q, atol=1e-9)


@pytest.mark.parametrize("target,tol", [([0.0, 9.5005, np.pi / 2], 1e-3), ([0.0, 9.5000001, np.pi / 2], None)])
def test_a_target_within_tolerance_of_the_reach_is_not_out_of_reach(target, tol):
    """planar_3r reaches 3.5 + 3.5 + 2.5 = 9.5 m along +y (tutorial §8.2; at q = 0 the tool is at (0, 9.5)
    pointing along +y). A target that far plus less than the position tolerance is met by q = 0."""
    arm = urdfkin.load("planar_3r")
    kw = {} if tol is None else {"position_tolerance": tol}
    res = ik.solve(arm, target, kind="planar", **kw)
    tol = TOL if tol is None else tol
    assert res.success and "out of reach" not in res.message
    assert res.position_error <= tol
    T = arm.fk_reference(res.q)
    assert np.hypot(T[0, 3] - target[0], T[1, 3] - target[1]) <= tol
    far = ik.solve(arm, [0.0, 9.5 + 2 * tol, np.pi / 2], kind="planar", **kw)
    assert not far.success and far.message.startswith("out of reach")


def test_regularised_step_leaves_joints_frozen_at_a_limit_where_they_are():
    """(JᵀJ + β²I) δq = Jᵀe − β² free·(q − q_ref): a joint taken out of J (at a limit) gets δq = 0; the
    free joints get the regularised step of the reduced problem, derived here directly."""
    rng = np.random.default_rng(5)
    J, e = rng.normal(size=(1, 3, 4)), rng.normal(size=(1, 3))
    q, q_ref = rng.normal(size=(1, 4)), rng.normal(size=(1, 4))
    free = np.array([[True, False, True, True]])
    beta = 0.3
    from urdfkin.ik.settings import Settings

    s = Settings.for_method("regularised", beta=beta)
    dq = iterative.step(s, J, e, q, q_ref, np.ones(1), free)
    f = free[0]
    Jf = J[0][:, f]
    want = np.linalg.solve(Jf.T @ Jf + beta**2 * np.eye(3), Jf.T @ e[0] - beta**2 * (q[0, f] - q_ref[0, f]))
    assert dq[0, 1] == 0.0
    np.testing.assert_allclose(dq[0, f], want, rtol=1e-12)
    from urdfkin.kernels import ik_loop as kernels
    if kernels.AVAILABLE:
        n = 4
        A, b, g, dqk = np.empty((n, n)), np.empty(n), np.empty(n), np.empty(n)
        kernels._step(2, np.ascontiguousarray(J[0]), np.ascontiguousarray(e[0]), 3, 0.0, beta, 0.0,
                      np.ascontiguousarray(q[0]), np.ascontiguousarray(q_ref[0]), f.copy(), A, b, g, dqk)
        assert dqk[1] == 0.0
        np.testing.assert_allclose(dqk[f], want, rtol=1e-10)


def test_regularised_solve_keeps_a_joint_at_its_limit_instead_of_jumping_to_q_ref():
    """End to end: a planar 2R arm whose joint 2 starts at its upper limit, pushed outward by the target,
    with q_ref far inside: joint 2 must stay at the limit on the first iteration (it used to jump to q_ref)."""
    arm = urdfkin.load("planar_2r")
    limited = type(arm)(arm.screw_axes, arm.home, lower=[-np.pi, -0.5], upper=[np.pi, 0.5])
    target = arm.fk_reference(np.array([0.0, 1.0]))[:3, 3]  # needs q2 = 1 > 0.5
    q0 = np.array([0.0, 0.5])
    res = ik.solve(limited, target, kind="position", method="regularised", q0=q0, q_ref=[0.0, -0.5],
                   backend="numpy", record_path=True, max_restarts=0, max_iterations=5)
    assert np.all(res.path[:, 1] == 0.5)
    comp = ik.solve(limited, target, kind="position", method="regularised", q0=q0, q_ref=[0.0, -0.5],
                    backend="compiled", max_restarts=0, max_iterations=5) if ik.compiled.available("regularised") else res
    assert comp.q[1] == 0.5


def test_the_numpy_path_never_uses_the_backend_switching_fk(monkeypatch):
    """chain.fk / chain.jacobian switch to compiled kernels after AUTO_COMPILE_CALLS calls, so identical
    numpy-path solves could differ; the numpy IK path must use fk_reference / jacobian_reference."""
    r = robot("ur5")
    chain = r.chain
    q = np.full(6, 0.3)
    T = chain.fk(q)

    def forbidden(*args, **kwargs):
        raise AssertionError("the numpy IK path called chain.fk / chain.jacobian")

    before = ik.solve(chain, T, q0=q + 0.1, backend="numpy")
    monkeypatch.setattr(chain, "fk", forbidden)
    monkeypatch.setattr(chain, "jacobian", forbidden)
    for kind, tgt in (("pose", T), ("position", T[:3, 3])):
        res = ik.solve(chain, tgt, kind=kind, q0=q + 0.1, backend="numpy")
        assert res.success
    again = ik.solve(chain, T, q0=q + 0.1, backend="numpy")
    np.testing.assert_array_equal(before.q, again.q)
    assert pin_reaches(r, again.q, T)


def test_check_method_fits_runs_once_per_solve_not_per_chunk(monkeypatch):
    calls = []
    real = iterative.check_method_fits
    monkeypatch.setattr(iterative, "check_method_fits", lambda *a: (calls.append(a), real(*a))[1])
    arm = urdfkin.load("planar_3r")
    T = arm.fk(arm.sample(6, np.random.default_rng(0)))
    res = ik.solve(arm, T[:, :3, 3], kind="position", method="pinv", chunk_size=2)
    assert res.success.all() and len(calls) == 1


def test_transpose_gives_up_on_a_stalled_attempt():
    """Inside the reach bound but unreachable (panda, 1.25 m straight up from the base): transpose used
    to spend all 5000 iterations of each of its 6 attempts; now an attempt stops once E has not fallen
    by 10% in 200 iterations."""
    r = robot("panda")
    target = np.array([0.0, 0.0, 1.25])
    res = ik.solve(r.chain, target, kind="position", method="transpose")
    assert not res.success and res.attempts == 6
    assert res.iterations <= 6 * 1000
    never = ik.solve(r.chain, target, kind="position", method="transpose", stall_window=0, max_restarts=0)
    assert never.iterations == 5000  # stall_window=0 still means never stop early
