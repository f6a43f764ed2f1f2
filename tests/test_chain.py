"""Chain: POE FK and the three Jacobians, against central finite differences and against Pinocchio."""

import numpy as np
import pinocchio as pin
import pytest

from urdfkin.lie import se3
from urdfkin.chain import Chain, Coupling
from urdfkin.errors import InvalidInputError
from urdfkin.lie.screws import pin_jacobian_to_ours

FD_STEP = 1e-6


def random_chain_and_pinocchio(seed, types="RRPRRP"):
    """A random serial chain built twice: as a Pinocchio model (unaligned joints, random placements)
    and as POE screw axes computed here by hand from the same placements (ω = R a, v = p × ω)."""
    rng = np.random.default_rng(seed)
    model = pin.Model()
    parent = 0
    T = np.eye(4)
    screw_axes = []
    for i, kind in enumerate(types):
        placement = se3.exp(np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-0.5, 0.5, 3)]))
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        joint = pin.JointModelRevoluteUnaligned(axis) if kind == "R" else pin.JointModelPrismaticUnaligned(axis)
        parent = model.addJoint(parent, joint, pin.SE3(placement[:3, :3], placement[:3, 3]), f"j{i}")
        T = T @ placement
        w = T[:3, :3] @ axis
        if kind == "R":
            screw_axes.append(np.concatenate([w, np.cross(T[:3, 3], w)]))
        else:
            screw_axes.append(np.concatenate([np.zeros(3), w]))
    tool = se3.exp(rng.normal(size=6) * 0.5)
    fid = model.addFrame(pin.Frame("tool", parent, pin.SE3(tool[:3, :3], tool[:3, 3]), pin.FrameType.OP_FRAME))
    chain = Chain(np.array(screw_axes), T @ tool, joint_types=types)
    return chain, model, fid


def finite_difference_jacobians(chain, q):
    """Space (dT/dq T⁻¹) and body (T⁻¹ dT/dq) Jacobians by central differences, rows (ω; v)."""
    T = chain.fk(q)
    Tinv = se3.inverse(T)
    Js, Jb = np.zeros((6, chain.n)), np.zeros((6, chain.n))
    for j in range(chain.n):
        dq = np.zeros(chain.n)
        dq[j] = FD_STEP
        dT = (chain.fk(q + dq) - chain.fk(q - dq)) / (2 * FD_STEP)
        Js[:, j] = se3.vee(dT @ Tinv)
        Jb[:, j] = se3.vee(Tinv @ dT)
    return Js, Jb


@pytest.mark.parametrize("seed", range(5))
def test_chain_matches_pinocchio(seed):
    chain, model, fid = random_chain_and_pinocchio(seed)
    data = model.createData()
    rng = np.random.default_rng(100 + seed)
    for _ in range(5):
        q = rng.uniform(-2, 2, chain.n)
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(chain.fk(q), data.oMf[fid].homogeneous, atol=1e-12)
        for frame, ref in (("space", pin.WORLD), ("body", pin.LOCAL), ("world_aligned", pin.LOCAL_WORLD_ALIGNED)):
            J_pin = pin_jacobian_to_ours(pin.computeFrameJacobian(model, data, q, fid, ref))
            np.testing.assert_allclose(chain.jacobian(q, frame), J_pin, atol=1e-12, err_msg=frame)


@pytest.mark.parametrize("seed", range(3))
def test_jacobians_match_finite_differences(seed):
    chain, _, _ = random_chain_and_pinocchio(seed, "RPRRPR")
    q = np.random.default_rng(seed).uniform(-2, 2, chain.n)
    Js, Jb = finite_difference_jacobians(chain, q)
    np.testing.assert_allclose(chain.jacobian(q, "space"), Js, atol=1e-8)
    np.testing.assert_allclose(chain.jacobian(q, "body"), Jb, atol=1e-8)
    # world_aligned: ω in base axes and the velocity of the tip origin, d p / d q
    p = lambda x: chain.fk(x)[:3, 3]
    dp = np.stack([(p(q + e * FD_STEP) - p(q - e * FD_STEP)) / (2 * FD_STEP) for e in np.eye(chain.n)], axis=1)
    Jwa = chain.jacobian(q, "world_aligned")
    np.testing.assert_allclose(Jwa[3:], dp, atol=1e-8)
    np.testing.assert_allclose(Jwa[:3], Js[:3], atol=1e-8)


def test_batches_gain_the_leading_axis():
    chain, _, _ = random_chain_and_pinocchio(7)
    Q = np.random.default_rng(0).uniform(-1, 1, (5, chain.n))
    T = chain.fk(Q)
    assert T.shape == (5, 4, 4)
    for frame in ("space", "body", "world_aligned"):
        J = chain.jacobian(Q, frame)
        assert J.shape == (5, 6, chain.n)
        np.testing.assert_allclose(J[3], chain.jacobian(Q[3], frame), atol=1e-14)
    np.testing.assert_allclose(T[2], chain.fk(Q[2]), atol=1e-14)
    assert chain.fk(Q.reshape(5, 1, chain.n)).shape == (5, 1, 4, 4)


def test_home_and_body_screw_axes():
    chain, _, _ = random_chain_and_pinocchio(3)
    np.testing.assert_allclose(chain.fk(np.zeros(chain.n)), chain.home, atol=1e-14)
    # body form of the POE: T = M exp(B_1 q_1) … exp(B_n q_n)
    q = np.random.default_rng(4).uniform(-1, 1, chain.n)
    T = chain.home.copy()
    for b, qi in zip(chain.body_screw_axes, q):
        T = T @ se3.exp(b * qi)
    np.testing.assert_allclose(chain.fk(q), T, atol=1e-12)
    # at q = 0 the body Jacobian's columns are the body screw axes
    np.testing.assert_allclose(chain.jacobian(np.zeros(chain.n), "body"), chain.body_screw_axes.T, atol=1e-12)


def test_coupled_factors_follow_their_leader():
    """A mimic joint θ_3 = 2 q_2 + 0.1: FK equals the uncoupled chain at the expanded angles,
    and the Jacobian is the chain rule (finite differences over the independent variables)."""
    base, _, _ = random_chain_and_pinocchio(11, "RRR")
    coupled = Chain(base.screw_axes, base.home, coupling=Coupling(np.array([0, 1, 1]), np.array([1, 1, 2.0]), np.array([0, 0, 0.1])))
    assert coupled.n == 2 and coupled.m == 3
    q = np.array([0.4, -0.7])
    np.testing.assert_allclose(coupled.fk(q), base.fk(np.array([0.4, -0.7, -1.3])), atol=1e-14)
    Js, Jb = finite_difference_jacobians(coupled, q)
    np.testing.assert_allclose(coupled.jacobian(q, "space"), Js, atol=1e-8)
    np.testing.assert_allclose(coupled.jacobian(q, "body"), Jb, atol=1e-8)


def test_link_poses_are_prefix_products():
    chain, _, _ = random_chain_and_pinocchio(5)
    q = np.random.default_rng(5).uniform(-1, 1, chain.n)
    poses = chain.link_poses(q)
    assert poses.shape == (chain.n, 4, 4)
    np.testing.assert_allclose(poses[-1], chain.fk(q), atol=1e-12)  # default link_homes = home


@pytest.mark.parametrize(
    "q, message",
    [([0.0] * 5, "6 joint variables"), ([np.nan] * 6, "NaN"), ("x", "not an array"), (3.0, "6 joint variables")],
)
def test_bad_q_is_refused(q, message):
    chain, _, _ = random_chain_and_pinocchio(1)
    with pytest.raises(InvalidInputError, match=message):
        chain.fk(q)


def test_bad_frame_and_bad_construction():
    chain, _, _ = random_chain_and_pinocchio(1)
    with pytest.raises(ValueError, match="space, body, world_aligned"):
        chain.jacobian(np.zeros(6), "WORLD")
    with pytest.raises(ValueError, match="unit twist"):
        Chain([[0, 0, 2, 0, 0, 0]], np.eye(4))
    with pytest.raises(ValueError, match="rigid transform"):
        Chain([[0, 0, 1, 0, 0, 0]], np.ones((4, 4)))


def test_sample_within_limits():
    chain = Chain([[0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 0, 1]], np.eye(4), lower=[-np.inf, 0.0], upper=[np.inf, 0.2])
    Q = chain.sample(1000, rng=0)
    assert Q.shape == (1000, 2)
    assert np.all(chain.within_limits(Q))
    assert Q[:, 0].min() < -3 and Q[:, 0].max() > 3
    np.testing.assert_array_equal(Q, chain.sample(1000, rng=0))


def test_huge_finite_joint_values_give_rigid_transforms():
    """sin/cos of 1e300 are finite, so the pose must be too (θ² would overflow without wrapping)."""
    chain, _, _ = random_chain_and_pinocchio(2, "RRR")
    for q in ([1e300, 0.0, 0.0], [0.0, -1e200, 3.0]):
        T = chain.fk_reference(np.array(q))
        assert np.all(se3.is_rigid_transform(T))
        assert np.all(np.isfinite(chain.jacobian_reference(np.array(q), "body")))
    # θ and θ + 2πk give the same pose
    q = np.array([0.3, -1.1, 2.0])
    np.testing.assert_allclose(chain.fk_reference(q + 2 * np.pi * np.array([3, -5, 7])), chain.fk_reference(q), atol=1e-12)
    # large angles: the reference agrees with an independent product of Pinocchio-style exponentials
    # built from math.sin/cos of the raw angle (no angle reduction of ours on either side)
    q = np.array([1e6 + 0.25, -3e5, 12345.678])
    T = np.eye(4)
    for xi, th in zip(chain.screw_axes, q):
        w, v = xi[:3], xi[3:]
        W = se3.hat(np.concatenate([w, np.zeros(3)]))[:3, :3]
        R = np.eye(3) + np.sin(th) * W + (1 - np.cos(th)) * W @ W
        E = np.eye(4)
        E[:3, :3], E[:3, 3] = R, (np.eye(3) - R) @ np.cross(w, v) + w * (w @ v) * th
        T = T @ E
    np.testing.assert_allclose(chain.fk_reference(q), T @ chain.home, rtol=0, atol=1e-9)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(home=np.stack([np.eye(4)] * 2)), "one \\(4, 4\\) pose"),
        (dict(joint_types="PR"), "disagrees with the screw axes"),
        (dict(joint_types="XY"), "disagrees with the screw axes"),
        (dict(lower=[0.0]), "lower: expected shape"),
        (dict(lower=[np.nan, 0.0]), "NaN"),
        (dict(continuous=[True]), "continuous: expected shape"),
        (dict(link_homes=np.eye(4)), "link_homes: expected shape"),
        (dict(factor_names=["a"]), "factor_names"),
        (dict(coupling=Coupling(np.array([0, -1]), np.ones(2), np.zeros(2))), "non-negative integers"),
        (dict(coupling=Coupling(np.array([0.0, 0.7]), np.ones(2), np.zeros(2))), "non-negative integers"),
        (dict(coupling=Coupling(np.array([0, 0]), np.array([1.0, np.inf]), np.zeros(2))), "finite"),
    ],
)
def test_construction_checks_every_argument(kwargs, message):
    S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 1, 0, 0.0]])
    args = dict(home=np.eye(4))
    args.update(kwargs)
    with pytest.raises(InvalidInputError, match=message):
        Chain(S, **args)
    with pytest.raises(InvalidInputError, match="shape \\(m, 6\\)"):
        Chain(np.zeros((2, 2, 6)), np.eye(4))


def test_complex_q_and_bad_sample_counts_are_refused():
    chain, _, _ = random_chain_and_pinocchio(1, "RR")
    with pytest.raises(InvalidInputError, match="complex"):
        chain.fk(np.array([1 + 1j, 0]))
    for bad in (2.5, -1, True):
        with pytest.raises(InvalidInputError, match="count"):
            chain.sample(bad)


def test_degrees_convert_revolute_joints_only():
    chain = Chain([[0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 0, 1]], np.eye(4))
    np.testing.assert_allclose(chain.from_degrees([180.0, 0.5]), [np.pi, 0.5])
    np.testing.assert_allclose(chain.to_degrees(chain.from_degrees([[30.0, 0.2]] * 3)), [[30.0, 0.2]] * 3)
