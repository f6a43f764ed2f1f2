"""urdfkin.kernels.ik_loop: the compiled FK / Jacobian / residual / step of the IK loop, against the numpy
reference (Chain, se3, so3, urdfkin.ik.iterative) and against Pinocchio. (The whole loop is compared
with the numpy loop in test_ik_compiled.py.)"""

import numpy as np
import pinocchio as pin
import pytest

from test_ik_robots import robot
from urdfkin.kernels import ik_loop as kernels
from urdfkin.lie import screws, se3, so3
from urdfkin.chain import Chain, Coupling
from urdfkin.ik import iterative

pytestmark = pytest.mark.skipif(not kernels.AVAILABLE, reason="numba is not installed")


def _mixed_chain():
    """Revolute, prismatic and a mimic factor: factor 3 follows variable 1 (θ3 = −2 q1 + 0.1)."""
    S = np.array([
        screws.revolute_twist([0, 0, 1], [0, 0, 0]),
        screws.prismatic_twist([1, 0, 0]),
        screws.revolute_twist([0, 1, 0], [0.4, 0, 0.3]),
        screws.revolute_twist([1, 1, 0], [0.2, -0.1, 0.5]),
    ])
    M = se3.from_rotation_translation(so3.rotation_about("x", 0.3), [0.6, 0.1, 0.7])
    coupling = Coupling(np.array([0, 1, 0, 2]), np.array([1.0, 1.0, -2.0, 1.0]), np.array([0.0, 0.0, 0.1, 0.0]))
    return Chain(S, M, coupling=coupling, lower=[-3, -0.5, -3], upper=[3, 0.5, 3])


def fk_jac(chain, q):
    """The IK loop's T_base_tip (4, 4) and world-aligned Jacobian (6, n) at q (through urdfkin.kernels.fk)."""
    T, Jw = np.empty((4, 4)), np.empty((6, chain.n))
    assert kernels._fk_jacobian(chain.packed, np.ascontiguousarray(q, dtype=float), T, Jw)
    return T, Jw


@pytest.mark.parametrize("name", ["panda", "ur5", "kinova", "xarm7"])
def test_fk_and_jacobian_match_chain_and_pinocchio(name):
    r = robot(name)
    Q = r.chain.sample(40, np.random.default_rng(3))
    for i, q in enumerate(Q):
        T, Jw = fk_jac(r.chain, q)
        np.testing.assert_allclose(T, r.chain.fk(q), atol=1e-13)
        np.testing.assert_allclose(Jw, r.chain.jacobian(q, "world_aligned"), atol=1e-13)
        if i < 5:
            np.testing.assert_allclose(T, r.pin_fk(q), atol=1e-12)
            np.testing.assert_allclose(Jw, r.pin_jacobian(q, pin.LOCAL_WORLD_ALIGNED), atol=1e-12)


def test_mimic_and_prismatic_chain():
    c = _mixed_chain()
    for q in c.sample(30, np.random.default_rng(0)):
        T, Jw = fk_jac(c, q)
        np.testing.assert_allclose(T, c.fk(q), atol=1e-13)
        np.testing.assert_allclose(Jw, c.jacobian(q, "world_aligned"), atol=1e-13)


def test_run_rows_splits_a_batch_without_changing_it():
    seen = []

    def kernel(scale, a, out):
        seen.append(len(a))
        out[:] = scale * a

    a = np.arange(1000.0)
    for threads in (1, 2, 3):
        out = np.empty_like(a)
        seen.clear()
        kernels.run_rows(kernel, len(a), (a, out), (2.0,), threads=threads)
        np.testing.assert_array_equal(out, 2 * a)
        assert sum(seen) == 1000 and (len(seen) == 1) == (threads == 1)


UNIT_TWIST_ANGLES = [0.0, 1e-300, 1e-9, 1e-4, 2e-3, 0.1 - 1e-12, 0.1 + 1e-12, 0.5 - 1e-12, 0.5 + 1e-12, 0.7, -2.5,
                     np.pi, 7.0, -40.0]


@pytest.mark.parametrize("pitch", [0.0, 0.3])
def test_the_one_unit_twist_exponential_matches_se3_exp_to_round_off(pitch):
    """exp(ξ̄θ) of the compiled FK (a one-joint chain) against urdfkin.lie.se3.exp, on both sides of every
    series threshold (the Lie groups' 0.1, the kernel's θ − sin θ at 0.5), revolute, helical and prismatic."""
    rng = np.random.default_rng(2)
    for _ in range(4):
        w = rng.normal(size=3)
        w /= np.linalg.norm(w)
        p = rng.normal(size=3)
        for xi in (np.concatenate([w, np.cross(p, w) + pitch * w]), np.concatenate([np.zeros(3), w])):
            chain = Chain(xi[None], np.eye(4), backend="compiled")
            Q = np.array(UNIT_TWIST_ANGLES)[:, None]
            E = chain.fk(Q)
            for k, theta in enumerate(UNIT_TWIST_ANGLES):
                scale = 1.0 + abs(theta) * (1.0 + np.linalg.norm(xi[3:]))
                np.testing.assert_allclose(E[k], se3.exp(xi * theta), atol=4e-16 * scale, rtol=0)


def test_so3_log_matches_reference_near_identity_and_pi():
    rng = np.random.default_rng(4)
    w = np.empty(3)
    axes = rng.normal(size=(6, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    for a in axes:
        for angle in [0.0, 1e-8, 1e-4, 0.5, 2.0, np.pi - 5e-3, np.pi - 1e-7, np.pi]:
            R = so3.exp(a * angle)
            th = kernels._so3_log(R, w)
            np.testing.assert_allclose(w, so3.log(R), atol=1e-9)
            assert th == pytest.approx(np.linalg.norm(so3.log(R)), abs=1e-12)


@pytest.mark.parametrize("kind", ["pose", "position"])
def test_residual_matches_numpy_evaluate(kind):
    c = robot("panda").chain
    rng = np.random.default_rng(6)
    Q = c.sample(20, rng)
    Td = c.fk(c.sample(20, rng))
    if kind == "position":
        Td[:, :3, :3] = np.eye(3)
    e_ref, J_ref, pe_ref, re_ref = iterative.evaluate(c, kind, Td, Q)
    k = {"pose": 6, "position": 3}[kind]
    W = np.empty((3, 3))
    J, e = np.empty((6, c.n)), np.empty(6)
    for i in range(len(Q)):
        T, Jw = fk_jac(c, Q[i])
        pe, re = kernels._residual(kernels.KIND_CODES[kind], T, Td[i], Jw, J, e, W)
        np.testing.assert_allclose(e[:k], e_ref[i], atol=1e-12)
        np.testing.assert_allclose(J[:k], J_ref[i], atol=1e-13)
        assert pe == pytest.approx(pe_ref[i], abs=1e-14) and re == pytest.approx(re_ref[i], abs=1e-12)


def test_cholesky_solve():
    rng = np.random.default_rng(7)
    B = rng.normal(size=(7, 7))
    A = B @ B.T + 0.1 * np.eye(7)
    b = rng.normal(size=7)
    x = np.empty(7)
    assert kernels._cholesky_solve(A.copy(), b, x)
    np.testing.assert_allclose(x, np.linalg.solve(A, b), atol=1e-10)
    assert not kernels._cholesky_solve(-np.eye(3), np.ones(3), np.empty(3))


def test_restart_numbers_agree_between_numba_and_numpy():
    u = iterative.restart_uniform(12345, np.array([0, 1, 7, 10**6]), 3, 5)
    for a, t in enumerate([0, 1, 7, 10**6]):
        for j in range(5):
            assert kernels.restart_uniform(np.uint64(12345), t, 3, j) == u[a, j]  # the IK loop's seed type
    big = iterative.restart_uniform(1, np.arange(20000), 1, 2)
    assert 0.0 <= big.min() and big.max() < 1.0
    assert abs(big.mean() - 0.5) < 0.01 and abs(big.var() - 1 / 12) < 0.005
    assert not np.array_equal(iterative.restart_uniform(1, [0], 1, 3), iterative.restart_uniform(2, [0], 1, 3))


def _log_coefficient_exact(theta: float, terms: int = 60) -> float:
    """(1 − (θ/2) cot(θ/2)) / θ² from its power series Σ_{k≥1} (−1)^{k+1} B_2k θ^{2k−2} / (2k)!, summed in
    exact rationals (Bernoulli numbers by the recurrence Σ_{j<m+1} C(m+1, j) B_j = 0); converges for θ < 2π."""
    from fractions import Fraction
    from math import comb, factorial

    B = [Fraction(1)]
    for m in range(1, 2 * terms + 1):
        B.append(-sum(comb(m + 1, j) * B[j] for j in range(m)) / (m + 1))
    t2 = Fraction(theta) ** 2
    total = sum((-1) ** (k + 1) * B[2 * k] * t2 ** (k - 1) / factorial(2 * k) for k in range(1, terms + 1))
    return float(total)


@pytest.mark.parametrize("theta", [0.0, 1e-8, 9.9e-4, 1.001e-3, 1.1e-3, 3e-3, 0.01, 0.05, 0.0999, 0.1, 0.1001, 0.5, 1.5, 2.5])
def test_se3_log_coefficient_is_accurate_on_both_sides_of_the_series_switch(theta):
    """The residual's SE(3) log uses (1 − h cot h)/θ², h = θ/2. Its old form lost ~5 digits just above
    1e-3; now: the 5-term series below LOG_SERIES_ANGLE = 0.1, the cot form above."""
    assert kernels.LOG_SERIES_ANGLE == 0.1
    want = _log_coefficient_exact(theta)
    got = kernels._log_coefficient(theta)
    assert got == pytest.approx(want, rel=1e-15 if theta < 0.1 else 1e-12, abs=0)


def test_pose_residual_matches_the_se3_log_just_above_the_small_angle():
    """e = log(T⁻¹ T_d) of the kernel's residual against an independent closed-form V⁻¹ (Rodrigues' V
    inverted numerically) for rotation angles near the old SMALL_ANGLE switch."""
    rng = np.random.default_rng(2)
    for theta in (1.01e-3, 2e-3, 0.05, 0.2, 1.0):
        w = rng.normal(size=3)
        w *= theta / np.linalg.norm(w)
        v = rng.normal(size=3)
        W = so3.hat(w)
        V = np.eye(3) + (1 - np.cos(theta)) / theta**2 * W + (theta - np.sin(theta)) / theta**3 * W @ W
        Td = np.eye(4)
        Td[:3, :3] = so3.exp(w)
        Td[:3, 3] = V @ v  # exp of the twist (w, v)
        T = np.eye(4)
        Jw, J, e, Wk = np.zeros((6, 1)), np.zeros((6, 1)), np.empty(6), np.empty((3, 3))
        kernels._residual(0, T, Td, Jw, J, e, Wk)
        np.testing.assert_allclose(e[:3], w, rtol=1e-12, atol=1e-16)
        np.testing.assert_allclose(e[3:], np.linalg.solve(V, Td[:3, 3]), rtol=1e-12, atol=1e-15)


def test_ik_kernel_writes_every_output_row_even_without_a_finite_error(monkeypatch):
    """With step_size = inf (solve() now refuses it; Settings is built here without validation) the
    continuous joints turn NaN and no attempt has a finite error: the kernel must still write each row
    (the first attempt's result) rather than leave whatever memory the outputs held."""
    from urdfkin.ik import compiled
    from urdfkin.ik.settings import Settings

    S = np.array([screws.revolute_twist([0, 0, 1], [0, 0, 0]), screws.revolute_twist([0, 0, 1], [1, 0, 0])])
    M = se3.translation([2.0, 0.0, 0.0])
    chain = Chain(S, M, lower=[-np.inf] * 2, upper=[np.inf] * 2, continuous=[True, True])
    SENTINEL = 12345.0
    real_run_rows = kernels.run_rows

    def run_rows_on_dirty_outputs(kernel, count, rows, shared, threads=None):
        for a in rows[4:7]:  # q_out, pe_out, re_out: as np.empty might have left them
            a[...] = SENTINEL
        real_run_rows(kernel, count, rows, shared, threads)

    monkeypatch.setattr(kernels, "run_rows", run_rows_on_dirty_outputs)
    s = Settings(method="transpose", step_size=np.inf, max_iterations=3, max_restarts=2, stall_window=None)
    T_d = np.stack([se3.translation([1.0, 1.0, 0.0])] * 3)
    q0 = np.array([[0.1, 0.2], [0.3, -0.4], [1.0, 1.0]])
    out = compiled.solve_batch(chain, "position", T_d, q0, q0, s)
    for key in ("q", "position_error", "rotation_error"):
        assert not np.any(out[key] == SENTINEL), key
    assert np.all(out["attempts"] == 3) and not np.any(out["converged"])
    with pytest.raises(ValueError, match="step_size"):
        Settings.for_method("transpose", step_size=np.inf)


def test_kernel_atan2_is_within_two_ulp_of_the_c_library():
    """urdfkin.kernels.arctan.atan2 against math.atan2 (the C library, correctly rounded) over all four
    quadrants, many magnitudes and the signed zeros / infinities."""
    import math

    import numba

    from urdfkin.kernels.arctan import atan2

    @numba.njit
    def run(y, x, out):
        for i in range(y.shape[0]):
            out[i] = atan2(y[i], x[i])

    rng = np.random.default_rng(3)
    y = rng.normal(size=20000) * np.exp(rng.normal(size=20000) * 8)
    x = rng.normal(size=20000) * np.exp(rng.normal(size=20000) * 8)
    special = [0.0, -0.0, 1.0, -1.0, 1e-300, -1e300, np.inf, -np.inf, np.tan(np.pi / 8), 1.0 + 1e-16]
    sy, sx = np.meshgrid(special, special)
    y, x = np.concatenate([y, sy.ravel()]), np.concatenate([x, sx.ravel()])
    got = np.empty_like(y)
    run(y, x, got)
    ref = np.array([math.atan2(a, b) for a, b in zip(y, x)])
    assert np.all(np.abs(got - ref) <= 2 * np.spacing(np.abs(ref)))
    assert np.array_equal(np.signbit(got), np.signbit(ref))  # the signs of zero and of ±π
    nan = np.empty(1)
    run(np.array([np.nan]), np.array([1.0]), nan)
    assert np.isnan(nan[0])


def test_deferred_arc_tangents_have_the_bits_of_atan2():
    """urdfkin.kernels.arctan.resolve_deferred (the vectorised pass over the analytic IK's angles) gives
    each DEFERRED slot exactly atan2(y, x) and leaves given angles alone, with irregular pairs ((0, 0),
    infinities, NaN) among them or not."""
    import numba

    from urdfkin.kernels.arctan import DEFERRED, atan2, resolve_deferred

    @numba.njit
    def scalar(y, x, out):
        for i in range(y.shape[0]):
            out[i] = atan2(y[i], x[i])

    rng = np.random.default_rng(4)
    M = 203  # not a multiple of the vector width
    for irregular in (False, True):
        t = np.empty((3, M))
        t[1], t[2] = rng.normal(size=M), rng.normal(size=M)
        if irregular:
            t[1, :4], t[2, :4] = [0.0, -0.0, np.inf, np.nan], [0.0, -1.0, 1.0, 2.0]
        given = rng.random(M) < 0.3
        t[0] = np.where(given, rng.normal(size=M), DEFERRED)
        ref = np.empty(M)
        scalar(t[1].copy(), t[2].copy(), ref)
        ref = np.where(given, t[0], ref)
        resolve_deferred(t)
        assert np.array_equal(t[0].view(np.int64), ref.view(np.int64))
