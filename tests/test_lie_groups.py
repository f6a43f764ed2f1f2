"""Group axioms, exp/log round trips (near 0 and near π) and the adjoint identity, over batch shapes.

References are independent: scipy's expm of the hat matrix for the exponentials, and matrix algebra
(associativity, inverses, T ξ^ T⁻¹) for the rest.
"""

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from urdfkin.lie import se2, se3, so2, so3

BATCH_SHAPES = st.sampled_from([(), (1,), (4,), (2, 3)])
SEEDS = st.integers(0, 2**32 - 1)
SCALES = st.sampled_from(["tiny", "small", "normal", "near_pi"])


def random_rotvec(rng, shape, scale):
    axis = rng.normal(size=shape + (3,))
    axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
    angle = {
        "tiny": rng.uniform(0, 1e-7, shape),
        "small": rng.uniform(1e-6, 2e-3, shape),
        "normal": rng.uniform(0, np.pi, shape),
        "near_pi": np.pi - rng.uniform(0, 1e-6, shape),
    }[scale]
    return axis * angle[..., None]


def random_twist(rng, shape, scale):
    return np.concatenate([random_rotvec(rng, shape, scale), rng.normal(size=shape + (3,))], axis=-1)


def random_se3(rng, shape, scale="normal"):
    return se3.exp(random_twist(rng, shape, scale))


def expm_batched(X):
    flat = X.reshape((-1,) + X.shape[-2:])
    return np.stack([scipy.linalg.expm(x) for x in flat]).reshape(X.shape)


@settings(max_examples=60, deadline=None)
@given(shape=BATCH_SHAPES, seed=SEEDS, scale=SCALES)
def test_so3_exp_matches_expm_and_log_inverts(shape, seed, scale):
    rng = np.random.default_rng(seed)
    w = random_rotvec(rng, shape, scale)
    R = so3.exp(w)
    assert R.shape == shape + (3, 3)
    np.testing.assert_allclose(R, expm_batched(so3.hat(w)), rtol=0, atol=1e-12)
    np.testing.assert_allclose(so3.log(R), w, rtol=0, atol=1e-8 if scale == "near_pi" else 1e-12)
    np.testing.assert_allclose(so3.exp(so3.log(R)), R, atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(shape=BATCH_SHAPES, seed=SEEDS, scale=SCALES)
def test_se3_exp_matches_expm_and_log_inverts(shape, seed, scale):
    rng = np.random.default_rng(seed)
    xi = random_twist(rng, shape, scale)
    T = se3.exp(xi)
    assert T.shape == shape + (4, 4)
    np.testing.assert_allclose(T, expm_batched(se3.hat(xi)), rtol=0, atol=1e-11)
    # near π the log may return the other end of the axis only at exactly π; here θ < π
    np.testing.assert_allclose(se3.exp(se3.log(T)), T, rtol=0, atol=1e-12)
    if scale != "near_pi":
        np.testing.assert_allclose(se3.log(T), xi, rtol=0, atol=1e-10)


@settings(max_examples=40, deadline=None)
@given(shape=BATCH_SHAPES, seed=SEEDS)
def test_se3_group_axioms(shape, seed):
    rng = np.random.default_rng(seed)
    A, B, C = (random_se3(rng, shape) for _ in range(3))
    I = np.broadcast_to(np.eye(4), shape + (4, 4))
    np.testing.assert_allclose(se3.compose(se3.compose(A, B), C), se3.compose(A, se3.compose(B, C)), atol=1e-12)
    np.testing.assert_allclose(se3.compose(A, se3.inverse(A)), I, atol=1e-12)
    np.testing.assert_allclose(se3.compose(se3.inverse(A), A), I, atol=1e-12)
    np.testing.assert_allclose(se3.compose(A, I), A, atol=0)
    assert np.all(se3.is_rigid_transform(se3.compose(A, B)))
    p = rng.normal(size=shape + (3,))
    np.testing.assert_allclose(se3.act(se3.compose(A, B), p), se3.act(A, se3.act(B, p)), atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(shape=BATCH_SHAPES, seed=SEEDS, scale=SCALES)
def test_se3_adjoint_identity(shape, seed, scale):
    """T ξ^ T⁻¹ = (Ad_T ξ)^ and Ad_{AB} = Ad_A Ad_B (App. C)."""
    rng = np.random.default_rng(seed)
    T = random_se3(rng, shape, scale)
    B = random_se3(rng, shape)
    xi = random_twist(rng, shape, "normal")
    lhs = T @ se3.hat(xi) @ se3.inverse(T)
    rhs = se3.hat(np.einsum("...ij,...j->...i", se3.adjoint(T), xi))
    np.testing.assert_allclose(lhs, rhs, atol=1e-11)
    np.testing.assert_allclose(se3.adjoint(T @ B), se3.adjoint(T) @ se3.adjoint(B), atol=1e-11)
    np.testing.assert_allclose(se3.adjoint(se3.inverse(T)), np.linalg.inv(se3.adjoint(T)), atol=1e-10)


@settings(max_examples=40, deadline=None)
@given(shape=BATCH_SHAPES, seed=SEEDS)
def test_so3_group_axioms_and_adjoint(shape, seed):
    rng = np.random.default_rng(seed)
    R1, R2 = so3.exp(random_rotvec(rng, shape, "normal")), so3.exp(random_rotvec(rng, shape, "normal"))
    w = rng.normal(size=shape + (3,))
    np.testing.assert_allclose(so3.compose(R1, so3.inverse(R1)), np.broadcast_to(np.eye(3), R1.shape), atol=1e-12)
    assert np.all(so3.is_rotation(so3.compose(R1, R2)))
    np.testing.assert_allclose(R1 @ so3.hat(w) @ so3.inverse(R1), so3.hat(so3.act(so3.adjoint(R1), w)), atol=1e-12)
    np.testing.assert_allclose(so3.vee(so3.hat(w)), w, atol=0)


def test_so3_log_exactly_pi_and_identity():
    for axis in np.eye(3):
        R = so3.exp(np.pi * axis)
        w = so3.log(R)
        assert np.isclose(np.linalg.norm(w), np.pi)
        np.testing.assert_allclose(so3.exp(w), R, atol=1e-12)
    np.testing.assert_allclose(so3.log(np.eye(3)), np.zeros(3), atol=0)
    # an axis with all components non-zero, at exactly π
    a = np.array([1.0, -2.0, 3.0]) / np.sqrt(14.0)
    R = so3.exp(np.pi * a)
    np.testing.assert_allclose(so3.exp(so3.log(R)), R, atol=1e-12)
    assert np.allclose(np.abs(so3.log(R)), np.pi * np.abs(a), atol=1e-9)


@pytest.mark.parametrize("theta", [1e-9, 0.999e-3, 1.001e-3, 2e-3, 0.0099, 0.0101, 0.0999, 0.1001, 0.5, 3.0])
def test_exp_and_log_are_accurate_across_the_series_thresholds(theta):
    """No digits lost on either side of a series threshold (closed forms of 1 − cos θ, θ − sin θ and
    1 − (θ/2)cot(θ/2) cancel for small θ): against scipy's expm, to round-off, with rtol = 0."""
    rng = np.random.default_rng(int(theta * 1e6) % 2**32)
    for _ in range(20):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        xi = np.concatenate([axis * theta, rng.normal(size=3) * 5])
        T = se3.exp(xi)
        np.testing.assert_allclose(T, scipy.linalg.expm(se3.hat(xi)), rtol=0, atol=5e-14)
        np.testing.assert_allclose(se3.log(T), xi, rtol=0, atol=5e-13)
        np.testing.assert_allclose(se3.exp(se3.log(T)), T, rtol=0, atol=5e-14)
        w2 = np.array([rng.normal() * 5, rng.normal() * 5, theta])
        np.testing.assert_allclose(se2.exp(w2), scipy.linalg.expm(se2.hat(w2)), rtol=0, atol=5e-14)
        np.testing.assert_allclose(se2.log(se2.exp(w2)), w2, rtol=0, atol=5e-13)


@settings(max_examples=40, deadline=None)
@given(shape=BATCH_SHAPES, seed=SEEDS, scale=SCALES)
def test_se2_exp_log_axioms_adjoint(shape, seed, scale):
    rng = np.random.default_rng(seed)
    w = {"tiny": 1e-8, "small": 1e-3, "normal": 2.0, "near_pi": np.pi - 1e-7}[scale]
    xi = np.concatenate([rng.normal(size=shape + (2,)), rng.uniform(-w, w, shape)[..., None]], axis=-1)
    T = se2.exp(xi)
    np.testing.assert_allclose(T, expm_batched(se2.hat(xi)), atol=1e-12)
    np.testing.assert_allclose(se2.log(T), xi, atol=1e-9)
    A = se2.exp(np.concatenate([rng.normal(size=shape + (2,)), rng.uniform(-3, 3, shape)[..., None]], axis=-1))
    np.testing.assert_allclose(se2.compose(A, se2.inverse(A)), np.broadcast_to(np.eye(3), A.shape), atol=1e-12)
    lhs = A @ se2.hat(xi) @ se2.inverse(A)
    rhs = se2.hat(np.einsum("...ij,...j->...i", se2.adjoint(A), xi))
    np.testing.assert_allclose(lhs, rhs, atol=1e-12)
    p = rng.normal(size=shape + (2,))
    np.testing.assert_allclose(se2.act(A, p), (A @ np.concatenate([p, np.ones(shape + (1,))], -1)[..., None])[..., :2, 0])
    np.testing.assert_allclose(se2.to_pose(se2.from_pose(se2.to_pose(A))), se2.to_pose(A), atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(shape=BATCH_SHAPES, seed=SEEDS)
def test_so2(shape, seed):
    rng = np.random.default_rng(seed)
    t = rng.uniform(-np.pi + 1e-9, np.pi, shape)
    R = so2.exp(t)
    np.testing.assert_allclose(R, expm_batched(so2.hat(t)), atol=1e-12)
    np.testing.assert_allclose(so2.log(R), t, atol=1e-12)
    np.testing.assert_allclose(so2.compose(R, so2.inverse(R)), np.broadcast_to(np.eye(2), R.shape), atol=1e-12)


def test_tutorial_2d_twist_example_6_2():
    """§6.2: exp(ξ̄_3 θ_3) for ξ̄_3 = (7, 0, 1) is [[c, −s, 7 s], [s, c, 7(1 − c)], [0, 0, 1]]."""
    for th in (0.3, -1.2, 2.9):
        c, s = np.cos(th), np.sin(th)
        expected = np.array([[c, -s, 7 * s], [s, c, 7 * (1 - c)], [0, 0, 1]])
        np.testing.assert_allclose(se2.exp(np.array([7.0, 0.0, 1.0]) * th), expected, atol=1e-12)
        np.testing.assert_allclose(se2.exp(se2.revolute_twist([0.0, 7.0]) * th), expected, atol=1e-12)
    # B.2: the rotation point of (7, 0, 1) is v⊥/ω = (0, 7)
    np.testing.assert_allclose(se2.rotation_point(np.array([7.0, 0.0, 1.0])), [0.0, 7.0])


@pytest.mark.parametrize("bad", [np.zeros((3,)), np.zeros((4, 3)), "abc"])
def test_shape_errors_are_value_errors(bad):
    with pytest.raises(ValueError):
        se3.exp(bad)


def test_so2_log_range_is_half_open_at_minus_pi():
    """(−π, π]: a rotation by π comes back as +π, whatever the sign of the zero atan2 sees."""
    R = np.array([[-1.0, 0.0], [-0.0, -1.0]])
    assert so2.log(R) == np.pi
    assert se2.to_pose(se2.from_pose([0.0, 0.0, -np.pi]))[2] == np.pi
