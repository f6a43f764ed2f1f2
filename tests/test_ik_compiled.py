"""The compiled IK loop (urdfkin.kernels.ik_loop) takes the same iterates as the numpy reference (urdfkin.ik.iterative)."""

import numpy as np
import pytest

import urdfkin
from urdfkin import ik
from urdfkin.kernels import ik_loop as kernels
from urdfkin.ik import compiled, iterative
from urdfkin.ik.settings import Settings

from test_ik_robots import robot

pytestmark = pytest.mark.skipif(not kernels.AVAILABLE, reason="numba is not installed")


def _targets(chain, kind, count, seed):
    T = chain.fk(chain.sample(count, np.random.default_rng(seed)))
    if kind == "pose":
        return T
    if kind == "position":
        return T[:, :3, 3]
    return np.stack([T[:, 0, 3], T[:, 1, 3], np.arctan2(T[:, 1, 0], T[:, 0, 0])], axis=1)


@pytest.mark.parametrize("name,kind", [("panda", "pose"), ("ur5", "pose"), ("kinova", "pose"), ("panda", "position"),
                                       ("planar_redundant", "planar")])
def test_lm_iterates_agree_with_numpy(name, kind):
    chain = urdfkin.load("planar_redundant") if name == "planar_redundant" else robot(name).chain
    tgt = _targets(chain, kind, 30, 1)
    a = ik.solve(chain, tgt, kind=kind, backend="numpy", max_restarts=4)
    b = ik.solve(chain, tgt, kind=kind, backend="compiled", max_restarts=4)
    np.testing.assert_array_equal(a.iterations, b.iterations)
    np.testing.assert_array_equal(a.attempts, b.attempts)
    np.testing.assert_array_equal(a.success, b.success)
    np.testing.assert_allclose(a.q, b.q, atol=1e-9)
    assert a.history.shape == b.history.shape
    np.testing.assert_allclose(a.history, b.history, atol=1e-9, equal_nan=True)
    np.testing.assert_allclose(a.position_error, b.position_error, atol=1e-12)


@pytest.mark.parametrize("method", ["dls", "regularised", "transpose"])
@pytest.mark.parametrize("kind", ["pose", "position"])
def test_other_compiled_methods_take_the_same_first_steps(method, kind):
    """Undamped or fixed-step methods are not monotone, so rounding differences grow over many steps:
    compare the first few iterations. Regularised solves (JᵀJ + β²I) with β² = 1e-8 on a redundant arm
    (condition number ~1e8), so its steps agree to ~1e-8 only."""
    chain = robot("panda").chain
    tgt = _targets(chain, kind, 20, 2)
    kw = dict(kind=kind, method=method, max_restarts=0, max_iterations=4 if method == "regularised" else 6,
              stall_window=0)
    a = ik.solve(chain, tgt, backend="numpy", **kw)
    b = ik.solve(chain, tgt, backend="compiled", **kw)
    rtol = 1e-5 if method == "regularised" else 1e-7
    np.testing.assert_allclose(a.history, b.history, rtol=rtol, atol=1e-10)
    np.testing.assert_allclose(a.q, b.q, atol=1e3 * rtol)


def test_solve_batch_functions_agree_and_threads_do_not_change_answers():
    chain = robot("xarm7").chain
    T = chain.fk(chain.sample(64, np.random.default_rng(3)))
    s = Settings.for_method("lm", max_restarts=10)
    q0 = np.zeros((64, chain.n))
    idx = np.arange(100, 164)
    one = compiled.solve_batch(chain, "pose", T, q0, q0, s, index=idx, threads=1)
    two = compiled.solve_batch(chain, "pose", T, q0, q0, s, index=idx, threads=2)
    ref = iterative.solve_batch(chain, "pose", T, q0, q0, s, index=idx)
    for key in ("q", "iterations", "attempts", "position_error", "rotation_error"):
        np.testing.assert_array_equal(one[key], two[key])
    np.testing.assert_allclose(one["q"], ref["q"], atol=1e-9)
    np.testing.assert_array_equal(one["converged"], ref["converged"])


def test_compiled_backend_refuses_methods_without_kernels():
    chain = robot("ur5").chain
    with pytest.raises(ValueError, match="no kernel"):
        ik.solve(chain, np.eye(4), method="pinv", backend="compiled")
    with pytest.raises(ValueError, match="record_path"):
        ik.solve(chain, np.eye(4), backend="compiled", record_path=True)
    assert compiled.COMPILED_METHODS == tuple(kernels.METHOD_CODES) == ("lm", "dls", "regularised", "transpose")
