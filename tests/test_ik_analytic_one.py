"""ik.solve(method="analytic") on one pose target takes the one-target kernel (urdfkin.ik.analytic_one):
its IKResult must equal row 0 of the batch route's, field by field and bit for bit, for regular, wrist-
singular and unreachable targets, with and without q0, for each 6R family, a 7R arm with a joint held and
the Pincher; calls from several threads must not share outputs; a chain whose limits are replaced gets
the new limits."""

import threading

import numpy as np
import pytest

import urdfkin
from urdfkin import ik
from urdfkin.dh import from_dh
from urdfkin.ik import analytic_solve
from urdfkin.ik.result import IKResult
from urdfkin.ik.targets import check_q0

HALF_PI = np.pi / 2
PUMA_560 = np.array([[0, 0, 0, HALF_PI], [0, 0, 0.4318, 0], [0, 0.15005, 0.0203, -HALF_PI],
                     [0, 0.4318, 0, HALF_PI], [0, 0, 0, -HALF_PI], [0, 0, 0, 0]])  # as test_ik_analytic.py
FIELDS = ("q", "success", "position_error", "rotation_error", "iterations", "attempts", "within_limits", "method",
          "kind", "history", "message", "solutions", "n_solutions", "solutions_within_limits", "backend", "path")


def arm(name):
    if name == "puma560":
        return from_dh(PUMA_560, "standard", name="puma560", lower=[-np.pi] * 6, upper=[np.pi] * 6), None
    if name == "panda":
        return urdfkin.load("panda", tip="panda_hand"), {"panda_joint7": 0.3}
    if name == "pincher":
        return urdfkin.load("pincher"), None
    return urdfkin.load(name, tip="tool0"), None


def targets(chain, fixed, count=120, seed=3):
    """Reachable targets, 15 of them moved out of reach, and (6R) 10 wrist-singular ones (joint 5 at 0)."""
    Q = chain.sample(count, np.random.default_rng(seed))
    for name, v in (fixed or {}).items():
        Q[:, chain.joint_names.index(name)] = v
    if chain.n == 6:
        Q[-10:, 4] = 0.0
    T = chain.fk(Q)
    T[:15, :3, 3] *= 3.0
    return T, Q


def batch_row(r, f):
    """Field f of target 0 of a batch result r, in the one-target form."""
    v = getattr(r, f)
    if f in ("method", "kind", "backend", "path"):
        return v
    v, k = v[0], int(r.n_solutions[0])
    return {"success": bool, "within_limits": bool, "iterations": int, "attempts": int, "n_solutions": int,
            "position_error": float, "rotation_error": float, "message": str}.get(f, lambda x: x)(
        v[:k] if f in ("solutions", "solutions_within_limits") else v)


def row(r, i):
    """Target i of a batch result as a batch of one."""
    return IKResult(**{f: getattr(r, f) if f in ("method", "kind", "backend", "path") else getattr(r, f)[i:i + 1]
                       for f in FIELDS})


def assert_same(a, r):
    for f in FIELDS:
        x, y = getattr(a, f), batch_row(r, f)
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            assert isinstance(x, np.ndarray) and x.dtype == y.dtype and np.array_equal(x, y, equal_nan=True), f
        else:
            assert type(x) is type(y) and (x == y or (x != x and y != y)), (f, x, y)


@pytest.mark.parametrize("name", ["ur5", "puma560", "panda", "pincher"])
def test_one_target_equals_row_zero_of_the_batch(name, monkeypatch):
    chain, fixed = arm(name)
    T, Q = targets(chain, fixed)
    batch_sizes = []
    route = analytic_solve.solve_chain
    monkeypatch.setattr(analytic_solve, "solve_chain", lambda c, k, T_d, *a, **kw: batch_sizes.append(len(T_d))
                        or route(c, k, T_d, *a, **kw))
    Q0 = np.where((np.arange(len(T)) % 2 == 1)[:, None], np.roll(Q, -7, axis=0), check_q0(chain, None, 1))
    whole = ik.solve(chain, T, method="analytic", q0=Q0, fixed=fixed)  # in blocks of 16 targets
    outcomes = set()
    for i in range(len(T)):
        q0 = Q0[i] if i % 2 else None
        one = ik.solve(chain, T[i], method="analytic", q0=q0, fixed=fixed)
        assert_same(one, ik.solve(chain, T[i:i + 1], method="analytic", q0=q0, fixed=fixed))
        assert_same(one, row(whole, i))
        outcomes.add((one.success, one.n_solutions > 0, "singular" in one.message))
    assert batch_sizes == [len(T)] + [1] * len(T)  # the one-target calls never took the batch route
    assert (False, False, False) in outcomes and (True, True, False) in outcomes  # out of reach, regular
    if chain.n == 6:
        assert any(s for _, _, s in outcomes)  # the wrist-singular ones


def test_inputs_of_other_types_and_layouts_give_the_same_result():
    chain, _ = arm("ur5")
    T, _ = targets(chain, None, 20)
    for t in T[15:]:
        ref = ik.solve(chain, t, method="analytic")
        for other in (t.tolist(), np.asfortranarray(t), t.astype(np.longdouble), t.T.copy().T):
            r = ik.solve(chain, other, method="analytic")
            assert np.array_equal(r.q, ref.q) and np.array_equal(r.solutions, ref.solutions) and r.message == ref.message


def test_threads_do_not_share_outputs():
    chain, _ = arm("ur5")
    T, _ = targets(chain, None, 200)
    expected = [ik.solve(chain, t, method="analytic") for t in T]
    got = [[None] * len(T) for _ in range(4)]

    def work(k):
        for i in range(len(T)):
            got[k][i] = ik.solve(chain, T[i], method="analytic")

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(4):
        for a, r in zip(got[k], expected):
            assert np.array_equal(a.q, r.q) and np.array_equal(a.solutions, r.solutions) and a.message == r.message


def test_replaced_limits_reach_the_kernel():
    """The kernels' arrays are kept per decomposition: replacing the chain's (read-only) limits makes new ones."""
    chain, _ = arm("ur5")
    T = chain.fk(np.array([0.4, -1.0, 1.1, -0.6, 1.2, 2.5]))
    assert ik.solve(chain, T, method="analytic").success
    with pytest.raises(ValueError):
        chain.lower[0] = 0.0  # read-only: an in-place change would bypass the kept arrays
    chain.lower = np.full(6, 3.0)
    chain.upper = np.full(6, 3.1)
    r = ik.solve(chain, T, method="analytic")
    assert not r.success and not r.within_limits and not r.solutions_within_limits.any()
    assert r.message == ik.solve(chain, T[None], method="analytic").message[0]
