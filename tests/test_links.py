"""The link-frame form (Eq. 5.1 / 10.2): LinkChain FK, its POE Chain, and Pinocchio agree."""

import numpy as np
import pinocchio as pin
import pytest

from urdfkin.lie import screws, se3
from urdfkin.errors import InvalidInputError
from urdfkin.links import LinkChain, planar_link_chain

RNG_SEED = 20240611
FD_STEP = 1e-6
ROUND_OFF = 1e-12


def rodrigues(axis, angle):
    """Rotation by ``angle`` about the unit ``axis``: cos θ I + sin θ [a]× + (1 − cos θ) a aᵀ."""
    a = np.asarray(axis, dtype=float)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.cos(angle) * np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * np.outer(a, a)


def random_transform(rng):
    """A random rigid transform (rotation from a random unit quaternion, translation in [-1, 1]³)."""
    quat = rng.normal(size=4)
    w, x, y, z = quat / np.linalg.norm(quat)
    R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = rng.uniform(-1, 1, 3)
    return T


def naive_fk(fixed, joint_types, axes, q):
    """Eq. 10.2 multiplied out one matrix at a time, with Z_j written directly (independent of urdfkin)."""
    T = np.eye(4)
    for j, t in enumerate(joint_types):
        Z = np.eye(4)
        if t == "R":
            Z[:3, :3] = rodrigues(axes[j], q[j])
        else:
            Z[:3, 3] = np.asarray(axes[j]) * q[j]
        T = T @ fixed[j] @ Z
    return T @ fixed[-1]


def random_link_chain(rng, joint_types, z_axes=False):
    n = len(joint_types)
    fixed = np.stack([random_transform(rng) for _ in range(n + 1)])
    if z_axes:
        axes = None
    else:
        axes = rng.normal(size=(n, 3))
        axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    return LinkChain(fixed, joint_types, axes)


CASES = ["R", "P", "RRR", "RPR", "PRRP", "RRPRRR", "PPP"]


@pytest.mark.parametrize("joint_types", CASES)
@pytest.mark.parametrize("z_axes", [True, False])
def test_fk_equals_naive_product_and_poe(joint_types, z_axes):
    rng = np.random.default_rng(RNG_SEED + len(joint_types))
    lc = random_link_chain(rng, joint_types, z_axes)
    axes = lc.axes
    chain = lc.to_chain()
    Q = rng.uniform(-np.pi, np.pi, size=(25, lc.n))
    expected = np.stack([naive_fk(lc.fixed, joint_types, axes, q) for q in Q])
    np.testing.assert_allclose(lc.fk(Q), expected, atol=ROUND_OFF)
    np.testing.assert_allclose(chain.fk(Q), expected, atol=1e-11)
    # link frames: the same in both forms
    np.testing.assert_allclose(chain.link_poses(Q), lc.link_poses(Q), atol=1e-11)


def test_batch_shapes():
    rng = np.random.default_rng(RNG_SEED)
    lc = random_link_chain(rng, "RPR")
    q = rng.uniform(-1, 1, size=(2, 5, 3))
    assert lc.fk(q).shape == (2, 5, 4, 4)
    assert lc.link_poses(q).shape == (2, 5, 3, 4, 4)
    assert lc.fk(q[0, 0]).shape == (4, 4)
    assert lc.link_poses(q[0, 0]).shape == (3, 4, 4)
    np.testing.assert_allclose(lc.fk(q)[1, 3], lc.fk(q[1, 3]), atol=ROUND_OFF)
    np.testing.assert_allclose(lc.to_chain().fk(q), lc.fk(q), atol=1e-11)


def test_home_and_link_homes_are_products_of_fixed_transforms():
    rng = np.random.default_rng(RNG_SEED + 1)
    lc = random_link_chain(rng, "RRP")
    X = lc.fixed
    np.testing.assert_allclose(lc.home, X[0] @ X[1] @ X[2] @ X[3], atol=ROUND_OFF)
    np.testing.assert_allclose(lc.link_homes, [X[0], X[0] @ X[1], X[0] @ X[1] @ X[2]], atol=ROUND_OFF)
    chain = lc.to_chain()
    np.testing.assert_allclose(chain.home, lc.home, atol=ROUND_OFF)
    np.testing.assert_allclose(chain.link_homes, lc.link_homes, atol=ROUND_OFF)


def test_screw_axes_are_the_joint_axes_carried_to_the_base():
    """Revolute: (ω̄, p × ω̄) with ω̄ = R_j a_j and p the origin of link frame j at rest; prismatic: (0, R_j a_j)."""
    rng = np.random.default_rng(RNG_SEED + 2)
    lc = random_link_chain(rng, "RPRP")
    S = lc.to_chain().screw_axes
    for j, t in enumerate(lc.joint_types):
        Tj = lc.link_homes[j]
        w = Tj[:3, :3] @ lc.axes[j]
        p = Tj[:3, 3]
        expected = np.concatenate([w, np.cross(p, w)]) if t == "R" else np.concatenate([np.zeros(3), w])
        np.testing.assert_allclose(S[j], expected, atol=ROUND_OFF)


def test_axes_are_normalised():
    fixed = np.stack([np.eye(4)] * 2)
    lc = LinkChain(fixed, "R", [[0.0, 0.0, 3.0]])
    np.testing.assert_allclose(lc.axes, [[0, 0, 1]])


@pytest.mark.parametrize("joint_types", ["RRR", "RPRP"])
def test_chain_jacobians_match_finite_differences_of_link_chain(joint_types):
    rng = np.random.default_rng(RNG_SEED + 3)
    lc = random_link_chain(rng, joint_types)
    chain = lc.to_chain()
    q = rng.uniform(-np.pi, np.pi, lc.n)
    T = lc.fk(q)
    Tinv = np.linalg.inv(T)
    Js = chain.jacobian(q, "space")
    Jb = chain.jacobian(q, "body")
    for j in range(lc.n):
        dq = np.zeros(lc.n)
        dq[j] = FD_STEP
        dT = (lc.fk(q + dq) - lc.fk(q - dq)) / (2 * FD_STEP)
        space = dT @ Tinv
        body = Tinv @ dT
        np.testing.assert_allclose(Js[:, j], se3.vee(space), atol=1e-8)
        np.testing.assert_allclose(Jb[:, j], se3.vee(body), atol=1e-8)


def pinocchio_model(lc):
    """The link chain as a Pinocchio model: joint j placed at X_j in its parent, unaligned axes."""
    model = pin.Model()
    parent = 0
    for j, t in enumerate(lc.joint_types):
        joint = pin.JointModelRevoluteUnaligned(lc.axes[j]) if t == "R" else pin.JointModelPrismaticUnaligned(lc.axes[j])
        parent = model.addJoint(parent, joint, pin.SE3(lc.fixed[j]), f"j{j}")
    fid = model.addFrame(pin.Frame("tool", parent, pin.SE3(lc.fixed[-1]), pin.FrameType.OP_FRAME))
    return model, fid


@pytest.mark.parametrize("joint_types", ["RRRRRR", "RPRRPR"])
def test_against_pinocchio(joint_types):
    rng = np.random.default_rng(RNG_SEED + 4)
    lc = random_link_chain(rng, joint_types)
    chain = lc.to_chain()
    model, fid = pinocchio_model(lc)
    data = model.createData()
    for q in rng.uniform(-np.pi, np.pi, size=(5, lc.n)):
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(lc.fk(q), data.oMf[fid].homogeneous, atol=1e-12)
        for frame, ref in (("space", pin.WORLD), ("body", pin.LOCAL), ("world_aligned", pin.LOCAL_WORLD_ALIGNED)):
            J_pin = pin.computeFrameJacobian(model, data, q, fid, ref)
            np.testing.assert_allclose(chain.jacobian(q, frame), screws.pin_jacobian_to_ours(J_pin), atol=1e-11)


# ---------------------------------------------------------------- planar helper (§5)
def planar_T(theta_deg, x, y):
    c, s = np.cos(np.radians(theta_deg)), np.sin(np.radians(theta_deg))
    return np.array([[c, -s, x], [s, c, y], [0, 0, 1.0]])


def test_planar_link_chain_tutorial_rrr_at_rest():
    """§5: X_1^s = rotation by 90°, X_2^1 = X_3^2 = 3.5 m along x, X_t^3 = 2.5 m along x ⇒ T_t^s(0) of §6.2."""
    lc = planar_link_chain([planar_T(90, 0, 0), planar_T(0, 3.5, 0), planar_T(0, 3.5, 0), planar_T(0, 2.5, 0)])
    expected = np.array([[0, -1, 0, 0], [1, 0, 0, 9.5], [0, 0, 1, 0], [0, 0, 0, 1.0]])
    np.testing.assert_allclose(lc.home, expected, atol=ROUND_OFF)
    np.testing.assert_allclose(lc.link_homes[:, :2, 3], [[0, 0], [0, 3.5], [0, 7]], atol=ROUND_OFF)


def test_planar_link_chain_prismatic_direction():
    """A planar RP arm: revolute at the origin, then a slider along the link's local y."""
    lc = planar_link_chain([planar_T(0, 0, 0), planar_T(0, 1, 0), planar_T(0, 0, 0)], "RP", [[0, 0], [0, 1]])
    th, d = 0.3, 0.7
    # hand-multiplied: the slider sits at (1, 0) in link 1, moving along link-1 y
    expected_xy = np.array([np.cos(th) - d * np.sin(th), np.sin(th) + d * np.cos(th)])
    T = lc.fk([th, d])
    np.testing.assert_allclose(T[:2, 3], expected_xy, atol=ROUND_OFF)
    assert T[2, 3] == 0.0
    np.testing.assert_allclose(lc.to_chain().fk([th, d]), T, atol=ROUND_OFF)


# ---------------------------------------------------------------- bad input
def test_bad_inputs():
    I2 = np.stack([np.eye(4)] * 2)
    with pytest.raises(InvalidInputError, match="fixed"):
        LinkChain(np.eye(4), "R")
    with pytest.raises(InvalidInputError, match="fixed"):
        LinkChain(np.stack([np.eye(4)]), "")
    bad = I2.copy()
    bad[0, 0, 0] = 2.0
    with pytest.raises(InvalidInputError, match="rigid"):
        LinkChain(bad, "R")
    with pytest.raises(InvalidInputError, match="'X'"):
        LinkChain(I2, "X")
    with pytest.raises(InvalidInputError, match="letters"):
        LinkChain(I2, "RR")
    with pytest.raises(InvalidInputError, match="axes"):
        LinkChain(I2, "R", [[0, 0, 0]])
    with pytest.raises(InvalidInputError, match="axes"):
        LinkChain(I2, "R", [[0, 0, 1], [0, 0, 1]])
    with pytest.raises(InvalidInputError, match="lower"):
        LinkChain(I2, "R", lower=[1.0], upper=[0.0])
    lc = LinkChain(I2, "R")
    with pytest.raises(InvalidInputError, match="shape"):
        lc.fk([0.0, 1.0])
    with pytest.raises(InvalidInputError, match="NaN"):
        lc.fk([np.nan])
    with pytest.raises(InvalidInputError, match="0 0 1"):
        planar_link_chain(np.stack([np.eye(3), 2 * np.eye(3)]))
