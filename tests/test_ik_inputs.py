"""Bad input to urdfkin.ik.solve: a ValueError (InvalidInputError) that names the problem."""

import numpy as np
import pytest

import urdfkin
from urdfkin import ik
from urdfkin.lie import so3
from urdfkin.errors import InvalidInputError

from test_ik_robots import robot


@pytest.fixture(scope="module")
def ur5():
    return robot("ur5").chain


def _pose(ur5):
    return ur5.fk(np.full(6, 0.3))


@pytest.mark.parametrize("bad,match", [
    (np.full((4, 4), np.nan), "NaN or inf"),
    (np.diag([1.0, 1.0, 1.0, np.inf]), "NaN or inf"),
    (np.diag([1.0, 2.0, 1.0, 1.0]), "not a rotation"),
    (np.diag([1.0, 1.0, -1.0, 1.0]), "det = -1"),
    (np.zeros((3, 3)), "expected a 4×4 pose"),
    (np.zeros((2, 3, 4, 4)), "expected a 4×4 pose"),
    (np.zeros(16), "expected a 4×4 pose"),
    ("pose", "expected a 4×4 pose"),
    (np.zeros((0, 4, 4)), "empty batch"),
])
def test_bad_pose_targets(ur5, bad, match):
    with pytest.raises(ValueError, match=match):
        ik.solve(ur5, bad)


def test_bad_rows_in_a_batch_are_named(ur5):
    T = np.stack([_pose(ur5)] * 3)
    T[2, :3, :3] = so3.exp([0.1, 0.2, 0.3]) * 1.01
    with pytest.raises(InvalidInputError, match="target 2"):
        ik.solve(ur5, T)
    T[2] = _pose(ur5)
    T[1, 3] = [0, 0, 1, 1]
    with pytest.raises(InvalidInputError, match="last row of target 1"):
        ik.solve(ur5, T)
    T[1] = _pose(ur5)
    T[0, 0, 3] = np.nan
    with pytest.raises(InvalidInputError, match=r"NaN or inf \(target 0\)"):
        ik.solve(ur5, T)


def _noisy_poses(ur5, count, seed=0):
    """FK poses with rotations perturbed by up to ~3e-5 (some within, some beyond RIGID_TOLERANCE) and
    last rows nudged, so that every check has both outcomes."""
    rng = np.random.default_rng(seed)
    T = ur5.fk(ur5.sample(count, rng))
    T[:, :3, :3] += rng.normal(scale=1e-5, size=(count, 3, 3)) * (rng.random((count, 1, 1)) < 0.5)
    T[:, 3, :] += rng.normal(scale=4e-6, size=(count, 4)) * (rng.random((count, 1)) < 0.3)
    return T


def test_compiled_pose_checks_give_the_numpy_deviations_bit_for_bit(ur5):
    from urdfkin.ik import targets

    T = _noisy_poses(ur5, 5000)
    T[7, 1, 2] = np.nan
    finite = np.isfinite(T.reshape(len(T), -1)).all(axis=1)
    ours = targets._deviations(T, compiled=True)
    ref = targets._deviations(T[finite], compiled=False)
    for a, b in zip(ours, ref):
        assert np.isnan(a[~finite]).all()
        np.testing.assert_array_equal(a[finite], b)
    assert (ref[0] > targets.RIGID_TOLERANCE).any() and (ref[0] <= targets.RIGID_TOLERANCE).any()
    assert (ref[2] > targets.RIGID_TOLERANCE).any() and (ref[2] <= targets.RIGID_TOLERANCE).any()


@pytest.mark.parametrize("backend", ["numpy", "compiled"])
def test_a_large_batch_is_checked_alike_by_either_backend(ur5, backend):
    from urdfkin.ik import targets

    T = _noisy_poses(ur5, 200, seed=1)
    gap, det_error, last = targets._deviations(T, compiled=False)
    ok = (gap <= targets.RIGID_TOLERANCE) & (det_error <= targets.RIGID_TOLERANCE) & (last <= targets.RIGID_TOLERANCE)
    good = T[ok]
    checked, _ = targets.check_targets(ur5, good, "pose", backend)
    reference, _ = targets.check_targets(ur5, good, "pose", "numpy")
    np.testing.assert_array_equal(checked, reference)
    assert not np.shares_memory(checked, good) and (checked[:, 3] == [0, 0, 0, 1]).all()
    first_bad = int(np.flatnonzero(~ok)[0])
    rotation_bad = max(gap[first_bad], det_error[first_bad]) > targets.RIGID_TOLERANCE
    what = "not a rotation" if rotation_bad else "last row"
    with pytest.raises(InvalidInputError, match=f"target {first_bad}"):
        targets.check_targets(ur5, T[:first_bad + 1] if what == "last row" else T, "pose", backend)


def test_bad_position_and_planar_targets(ur5):
    with pytest.raises(InvalidInputError, match=r"expected \(3,\) or \(N, 3\) for kind='position'"):
        ik.solve(ur5, [1.0, 2.0], kind="position")
    with pytest.raises(InvalidInputError, match="NaN or inf"):
        ik.solve(ur5, [1.0, np.nan, 2.0], kind="position")
    with pytest.raises(InvalidInputError, match="not planar"):
        ik.solve(ur5, [0.1, 0.2, 0.3], kind="planar")
    with pytest.raises(InvalidInputError, match="kind: must be one of pose, position, planar"):
        ik.solve(ur5, [0.1, 0.2, 0.3], kind="xyz")


def test_bad_options(ur5):
    T = _pose(ur5)
    with pytest.raises(InvalidInputError, match="method: must be one of"):
        ik.solve(ur5, T, method="fabrik")
    with pytest.raises(InvalidInputError, match="backend"):
        ik.solve(ur5, T, backend="gpu")
    with pytest.raises(InvalidInputError, match="q0: .*6 joint variables"):
        ik.solve(ur5, T, q0=[0.0, 0.0])
    with pytest.raises(InvalidInputError, match="q0: contains NaN"):
        ik.solve(ur5, T, q0=[np.nan] * 6)
    with pytest.raises(InvalidInputError, match=r"q0: expected \(6,\) or \(2, 6\)"):
        ik.solve(ur5, np.stack([T, T]), q0=np.zeros((3, 6)))
    with pytest.raises(InvalidInputError, match="damping"):
        ik.solve(ur5, T, method="dls", damping=-1.0)
    with pytest.raises(InvalidInputError, match="max_iterations"):
        ik.solve(ur5, T, max_iterations=0)
    with pytest.raises(InvalidInputError, match="seed"):
        ik.solve(ur5, T, seed=-3)
    with pytest.raises(InvalidInputError, match="position_tolerance"):
        ik.solve(ur5, T, position_tolerance=float("nan"))


def test_newton_needs_a_square_jacobian():
    with pytest.raises(InvalidInputError, match="square Jacobian"):
        ik.solve(robot("panda").chain, np.eye(4), method="newton")
    with pytest.raises(InvalidInputError, match="square Jacobian"):
        ik.solve(urdfkin.load("planar_2r"), [1.0, 0.5, 0.0], kind="planar", method="newton")
    far = np.eye(4)
    far[0, 3] = 50.0  # out of reach: still refused, before any iteration
    with pytest.raises(InvalidInputError, match="square Jacobian"):
        ik.solve(robot("panda").chain, far, method="newton")


def test_a_pose_rounded_to_six_decimals_is_accepted_and_solved(ur5):
    q = np.array([0.3, -1.0, 1.2, -0.5, 0.8, 0.2])
    T = np.round(ur5.fk(q), 6)
    assert np.max(np.abs(T[:3, :3] @ T[:3, :3].T - np.eye(3))) > 1e-7
    res = ik.solve(ur5, T, q0=q + 0.05)
    assert res.success
    np.testing.assert_allclose(ur5.fk(res.q), T, atol=2e-6)


@pytest.mark.parametrize("kw,match", [
    (dict(seed=True), "seed: must be"),
    (dict(seed=2**64), "seed: must be a non-negative integer below 2\\*\\*64"),
    (dict(seed=1.5), "seed: must be"),
    (dict(seed="3"), "seed: must be"),
    (dict(max_iterations=2.5), "max_iterations"),
    (dict(max_iterations=True), "max_iterations"),
    (dict(max_iterations=float("inf")), "max_iterations"),
    (dict(max_restarts=float("nan")), "max_restarts"),
    (dict(stall_window=1.5), "stall_window"),
    (dict(method="transpose", step_size=float("inf")), "step_size: must be a positive finite"),
    (dict(method="transpose", step_size=float("nan")), "step_size"),
    (dict(method="dls", damping=float("inf")), "damping"),
    (dict(method="regularised", beta=float("inf")), "beta"),
    (dict(damping_up=float("inf")), "damping_up"),
    (dict(stall_ratio=float("nan")), "stall_ratio"),
])
def test_bad_integer_and_non_finite_settings_raise_invalid_input(ur5, kw, match):
    with pytest.raises(InvalidInputError, match=match):
        ik.solve(ur5, _pose(ur5), max_restarts=kw.pop("max_restarts", 0), **kw)


def test_whole_floats_and_the_largest_seed_are_accepted(ur5):
    """max_iterations=2.0 works like 2 (it used to raise TypeError); seeds span the whole uint64 range
    on both backends (2**64 − 1 used to overflow the compiled kernel's int64)."""
    q = np.full(6, 0.3)
    T = ur5.fk(q)
    a = ik.solve(ur5, T, q0=q + 0.05, max_iterations=2.0, max_restarts=0)
    b = ik.solve(ur5, T, q0=q + 0.05, max_iterations=2, max_restarts=0)
    np.testing.assert_array_equal(a.q, b.q)
    assert a.iterations == 2
    far = ur5.fk(np.array([2.5, -2.0, 2.5, 1.0, -2.0, 1.0]))  # from q0 = 0 with 3 iterations: restarts are used
    res = [ik.solve(ur5, far, seed=2**64 - 1, max_iterations=3, max_restarts=2, backend=be)
           for be in ("numpy", "compiled")]
    assert res[0].attempts == res[1].attempts == 3
    np.testing.assert_allclose(res[0].q, res[1].q, atol=1e-9)


def test_a_near_rotation_is_solved_against_its_projection_as_documented(ur5):
    """Fix of the silent projection: solve's docstring states the acceptance tolerance and that the
    rotation error is measured against the SVD projection; the reported error is exactly that."""
    doc = ik.solve.__doc__
    assert "RIGID_TOLERANCE = 1e-5" in doc and "projection" in doc
    q = np.array([0.3, -1.0, 1.2, -0.5, 0.8, 0.2])
    T = ur5.fk(q)
    T[:3, :3] += 2e-6 * np.array([[0.0, 1.0, -1.0], [1.0, 0.0, 1.0], [1.0, -1.0, 0.0]])  # not orthonormal
    res = ik.solve(ur5, T, q0=q + 0.05, backend="numpy")
    assert res.success
    U, _, Vt = np.linalg.svd(T[:3, :3])
    R_hat = U @ Vt  # the nearest rotation, derived here independently
    Rq = ur5.fk(res.q)[:3, :3]
    angle_to_projection = np.arccos(np.clip((np.trace(Rq.T @ R_hat) - 1) / 2, -1, 1))
    assert res.rotation_error <= 1e-6 and abs(res.rotation_error - angle_to_projection) < 1e-7
    assert np.max(np.abs(T[:3, :3] - R_hat)) > 1e-6  # the matrix as given is farther than the tolerance


def test_a_single_pose_with_a_bad_last_row_is_named(ur5):
    T = _pose(ur5)
    T[3, 2] = 0.5
    with pytest.raises(InvalidInputError, match="last row of target 0"):
        ik.solve(ur5, T)


def _same_result(one, batch):
    """Every field of a one-target result equals row 0 of the batch-of-one result."""
    assert one.success == bool(batch.success[0]) and one.within_limits == bool(batch.within_limits[0])
    assert one.message == str(batch.message[0])
    np.testing.assert_array_equal(one.q, batch.q[0])
    for name in ("position_error", "rotation_error", "iterations", "attempts"):
        np.testing.assert_array_equal(getattr(one, name), getattr(batch, name)[0], err_msg=name)
    h = batch.history[0]
    np.testing.assert_array_equal(one.history, h[np.isfinite(h)])
    if batch.solutions is None:
        assert one.solutions is None and one.n_solutions is None
        return
    valid = np.isfinite(batch.solutions[0]).all(axis=1)
    assert one.n_solutions == int(batch.n_solutions[0]) == valid.sum()
    np.testing.assert_array_equal(one.solutions, batch.solutions[0][valid])
    np.testing.assert_array_equal(one.solutions_within_limits, batch.solutions_within_limits[0][valid])


@pytest.mark.parametrize("method", ["lm", "dls", "analytic"])
def test_one_target_gives_row_0_of_a_batch_of_one(ur5, method):
    """The one-target path (scalar checks and assembly) gives what the batch path gives: a reachable
    pose, a pose 1e-7 from orthonormal (projected), an unreachable one; and kind "position"."""
    T = _pose(ur5)
    tilted = T.copy()
    tilted[:3, :3] += 1e-7 * np.arange(9).reshape(3, 3)
    far = T.copy()
    far[:3, 3] = (3.0, 0.0, 0.0)
    for target in (T, tilted, far):
        _same_result(ik.solve(ur5, target, method=method), ik.solve(ur5, target[None], method=method))
    if method != "analytic":
        p = T[:3, 3]
        _same_result(ik.solve(ur5, p, kind="position", method=method),
                     ik.solve(ur5, p[None], kind="position", method=method))


def test_one_planar_target_gives_row_0_of_a_batch_of_one():
    chain = urdfkin.load("planar_3r")
    target = np.array([1.0, 0.5, 0.3])
    for method in ("closed_form", "analytic"):
        _same_result(ik.solve(chain, target, kind="planar", method=method),
                     ik.solve(chain, target[None], kind="planar", method=method))
