"""DH tables (App. A), both conventions, against hand-derived forward kinematics of classic arms.

References written here, independently of urdfkin.dh:
- the textbook one-link matrices (Spong/Corke for standard DH, Craig Eq. 3.6 for modified DH);
- closed-form FK of the Puma 560 (standard: derived below; modified: Craig Eq. 3.13-3.14), the
  Stanford arm (Spong Eq. 3.18-3.19, with the base offset d1), a planar 3R and a SCARA (RRPR);
- Pinocchio, with a model built joint by joint from the textbook link matrices.
"""

import numpy as np
import pinocchio as pin
import pytest

from urdfkin.lie import screws, se3
from urdfkin.dh import dh_link_chain, dh_link_transform, from_dh
from urdfkin.errors import InvalidInputError

RNG_SEED = 5601
FD_STEP = 1e-6
PI, HALF_PI = np.pi, np.pi / 2


# ---------------------------------------------------------------- independent references
def A_standard(theta, d, a, alpha):
    """Textbook distal DH matrix Rz(θ) Tz(d) Tx(a) Rx(α), multiplied out by hand."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1.0]]
    )


def A_modified(theta, d, a, alpha):
    """Craig's Eq. 3.6: Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i), multiplied out by hand."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1.0]]
    )


def dh_product(params, joint_types, q, convention, base=np.eye(4), tool=np.eye(4), upto=None):
    """base · A_1(q_1) … A_k(q_k) (· tool when k = n), q added to θ or d."""
    A = A_standard if convention == "standard" else A_modified
    T = np.array(base, dtype=float)
    n = len(params) if upto is None else upto
    for j in range(n):
        theta, d, a, alpha = params[j]
        if joint_types[j] == "R":
            theta = theta + q[j]
        else:
            d = d + q[j]
        T = T @ A(theta, d, a, alpha)
    return T @ tool if upto is None else T


def Rz(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def Ry(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def Rx(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


# Puma 560, Corke's p560 (standard DH): a2, a3, d3, d4 in meters.
P560_A2, P560_A3, P560_D3, P560_D4 = 0.4318, 0.0203, 0.15005, 0.4318
PUMA_STANDARD = np.array(
    [
        [0, 0, 0, HALF_PI],
        [0, 0, P560_A2, 0],
        [0, P560_D3, P560_A3, -HALF_PI],
        [0, P560_D4, 0, HALF_PI],
        [0, 0, 0, -HALF_PI],
        [0, 0, 0, 0],
    ]
)


def puma_standard_fk(q):
    """Derivation: R01 = Rz(q1) Rx(π/2) has axes x1 = (c1, s1, 0), y1 = (0, 0, 1), z1 = (s1, −c1, 0);
    Rx(π/2) Rz(φ) Rx(−π/2) = Ry(−φ), so R03 = Rz(q1) Ry(−q23), R36 = Rz(q4) Ry(−q5) Rz(q6).
    Origin: a2 x2 + d3 z2 + a3 x3 + d4 z3 with x2 = c2 x1 + s2 y1, z2 = z1, x3 = c23 x1 + s23 y1,
    z3 = −s23 x1 + c23 y1 (frames 4-6 share the wrist centre)."""
    c1, s1 = np.cos(q[0]), np.sin(q[0])
    c2, s2 = np.cos(q[1]), np.sin(q[1])
    c23, s23 = np.cos(q[1] + q[2]), np.sin(q[1] + q[2])
    r = P560_A2 * c2 + P560_A3 * c23 - P560_D4 * s23
    p = [c1 * r + P560_D3 * s1, s1 * r - P560_D3 * c1, P560_A2 * s2 + P560_A3 * s23 + P560_D4 * c23]
    R = Rz(q[0]) @ Ry(-(q[1] + q[2])) @ Rz(q[3]) @ Ry(-q[4]) @ Rz(q[5])
    return R, np.array(p)


# Puma 560, Craig's modified DH (rows: θ_i, d_i, a_{i-1}, α_{i-1}), same lengths as above.
PUMA_MODIFIED = np.array(
    [
        [0, 0, 0, 0],
        [0, 0, 0, -HALF_PI],
        [0, P560_D3, P560_A2, 0],
        [0, P560_D4, P560_A3, -HALF_PI],
        [0, 0, 0, HALF_PI],
        [0, 0, 0, -HALF_PI],
    ]
)


def puma_craig_fk(q):
    """Craig, Introduction to Robotics, Eq. 3.13-3.14 (T06 of the Puma 560)."""
    c1, s1, c2, s2 = np.cos(q[0]), np.sin(q[0]), np.cos(q[1]), np.sin(q[1])
    c4, s4, c5, s5, c6, s6 = np.cos(q[3]), np.sin(q[3]), np.cos(q[4]), np.sin(q[4]), np.cos(q[5]), np.sin(q[5])
    c23, s23 = np.cos(q[1] + q[2]), np.sin(q[1] + q[2])
    a2, a3, d3, d4 = P560_A2, P560_A3, P560_D3, P560_D4
    r11 = c1 * (c23 * (c4 * c5 * c6 - s4 * s6) - s23 * s5 * c6) + s1 * (s4 * c5 * c6 + c4 * s6)
    r21 = s1 * (c23 * (c4 * c5 * c6 - s4 * s6) - s23 * s5 * c6) - c1 * (s4 * c5 * c6 + c4 * s6)
    r31 = -s23 * (c4 * c5 * c6 - s4 * s6) - c23 * s5 * c6
    r12 = c1 * (c23 * (-c4 * c5 * s6 - s4 * c6) + s23 * s5 * s6) + s1 * (c4 * c6 - s4 * c5 * s6)
    r22 = s1 * (c23 * (-c4 * c5 * s6 - s4 * c6) + s23 * s5 * s6) - c1 * (c4 * c6 - s4 * c5 * s6)
    r32 = -s23 * (-c4 * c5 * s6 - s4 * c6) + c23 * s5 * s6
    r13 = -c1 * (c23 * c4 * s5 + s23 * c5) - s1 * s4 * s5
    r23 = -s1 * (c23 * c4 * s5 + s23 * c5) + c1 * s4 * s5
    r33 = s23 * c4 * s5 - c23 * c5
    px = c1 * (a2 * c2 + a3 * c23 - d4 * s23) - d3 * s1
    py = s1 * (a2 * c2 + a3 * c23 - d4 * s23) + d3 * c1
    pz = -a3 * s23 - a2 * s2 - d4 * c23
    return np.array([[r11, r12, r13], [r21, r22, r23], [r31, r32, r33]]), np.array([px, py, pz])


# Stanford arm (standard DH, Spong's frames; lengths from Corke's mdl_stanford); joint 3 prismatic.
STAN_D1, STAN_D2, STAN_D3_REST, STAN_D6 = 0.412, 0.154, 0.3, 0.263
STANFORD_STANDARD = np.array(
    [
        [0, STAN_D1, 0, -HALF_PI],
        [0, STAN_D2, 0, HALF_PI],
        [0, STAN_D3_REST, 0, 0],
        [0, 0, 0, -HALF_PI],
        [0, 0, 0, HALF_PI],
        [0, STAN_D6, 0, 0],
    ]
)
STANFORD_TYPES = "RRPRRR"


def stanford_fk(q):
    """Spong, Hutchinson & Vidyasagar, Eq. 3.18-3.19, plus the shoulder height d1 in z.
    Rotation: Rx(−π/2) Rz(φ) Rx(π/2) = Ry(φ) gives R06 = Rz(q1) Ry(q2) Rz(q4) Ry(q5) Rz(q6)."""
    c1, s1, c2, s2 = np.cos(q[0]), np.sin(q[0]), np.cos(q[1]), np.sin(q[1])
    c4, s4, c5, s5 = np.cos(q[3]), np.sin(q[3]), np.cos(q[4]), np.sin(q[4])
    d2, d3, d6 = STAN_D2, STAN_D3_REST + q[2], STAN_D6
    px = c1 * s2 * d3 - s1 * d2 + d6 * (c1 * c2 * c4 * s5 + c1 * c5 * s2 - s1 * s4 * s5)
    py = s1 * s2 * d3 + c1 * d2 + d6 * (c1 * s4 * s5 + c2 * c4 * s1 * s5 + c5 * s1 * s2)
    pz = STAN_D1 + c2 * d3 + d6 * (c2 * c5 - c4 * s2 * s5)
    R = Rz(q[0]) @ Ry(q[1]) @ Rz(q[3]) @ Ry(q[4]) @ Rz(q[5])
    return R, np.array([px, py, pz])


# Planar 3R (standard DH) with joint offsets θ0: x = Σ a_k cos(φ_1 + … + φ_k), φ_j = θ0_j + q_j.
PLANAR_A = (1.0, 0.8, 0.5)
PLANAR_THETA0 = (0.1, -0.2, 0.3)
PLANAR_STANDARD = np.array([[PLANAR_THETA0[j], 0, PLANAR_A[j], 0] for j in range(3)])


def planar_fk(q):
    phi = np.cumsum(np.asarray(PLANAR_THETA0) + q)
    p = [np.sum(np.multiply(PLANAR_A, np.cos(phi))), np.sum(np.multiply(PLANAR_A, np.sin(phi))), 0.0]
    return Rz(phi[-1]), np.array(p)


# SCARA, modified DH (RRPR): shoulder height d1, arms l1, l2; α2 = π turns z down for the quill.
SCARA_D1, SCARA_L1, SCARA_L2, SCARA_D3_REST, SCARA_D4 = 0.4, 0.35, 0.3, 0.05, 0.1
SCARA_MODIFIED = np.array(
    [[0, SCARA_D1, 0, 0], [0, 0, SCARA_L1, 0], [0, SCARA_D3_REST, SCARA_L2, PI], [0, SCARA_D4, 0, 0]]
)
SCARA_TYPES = "RRPR"


def scara_fk(q):
    """x = l1 c1 + l2 c12, y = l1 s1 + l2 s12, z = d1 − d3 − d4 (quill points down);
    R = Rz(q1 + q2) Rx(π) Rz(q4) = Rz(q1 + q2 − q4) Rx(π)."""
    p = [
        SCARA_L1 * np.cos(q[0]) + SCARA_L2 * np.cos(q[0] + q[1]),
        SCARA_L1 * np.sin(q[0]) + SCARA_L2 * np.sin(q[0] + q[1]),
        SCARA_D1 - (SCARA_D3_REST + q[2]) - SCARA_D4,
    ]
    return Rz(q[0] + q[1] - q[3]) @ Rx(PI), np.array(p)


def standard_to_modified(params):
    """Regroup A_1 … A_n = M_1 … M_n · Tx(a_n) Rx(α_n): row j of the modified table takes a_{j-1}, α_{j-1}
    (Rx and Tx commute), and the last link's a_n, α_n move into the tool."""
    P = np.asarray(params, dtype=float)
    M = P.copy()
    M[:, 2:] = np.vstack([[0.0, 0.0], P[:-1, 2:]])
    tool = A_standard(0.0, 0.0, P[-1, 2], P[-1, 3])
    return M, tool


# (id, params, convention, joint_types, closed-form FK)
ARMS = [
    ("puma560_standard", PUMA_STANDARD, "standard", "RRRRRR", puma_standard_fk),
    ("stanford_standard", STANFORD_STANDARD, "standard", STANFORD_TYPES, stanford_fk),
    ("planar3r_standard", PLANAR_STANDARD, "standard", "RRR", planar_fk),
    ("puma560_craig_modified", PUMA_MODIFIED, "modified", "RRRRRR", puma_craig_fk),
    ("scara_modified", SCARA_MODIFIED, "modified", SCARA_TYPES, scara_fk),
]
ARM_IDS = [a[0] for a in ARMS]


def random_q(rng, joint_types, count):
    """Angles in [−π, π], prismatic extensions in [−0.2, 0.5] m."""
    q = rng.uniform(-PI, PI, size=(count, len(joint_types)))
    for j, t in enumerate(joint_types):
        if t == "P":
            q[:, j] = rng.uniform(-0.2, 0.5, count)
    return q


# ---------------------------------------------------------------- tests
@pytest.mark.parametrize("convention, reference", [("standard", A_standard), ("modified", A_modified)])
def test_single_link_matches_textbook_matrix(convention, reference):
    rng = np.random.default_rng(RNG_SEED)
    for theta, d, a, alpha in rng.uniform(-3, 3, size=(20, 4)):
        np.testing.assert_allclose(dh_link_transform(theta, d, a, alpha, convention), reference(theta, d, a, alpha), atol=1e-14)
    # batched
    rows = rng.uniform(-3, 3, size=(7, 4))
    batch = dh_link_transform(rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3], convention)
    np.testing.assert_allclose(batch, [reference(*r) for r in rows], atol=1e-14)


def test_single_link_at_hand_chosen_values():
    """θ = 90°, d = 2, a = 3, α = 90°: standard → [[0,0,1,0],[1,0,0,3],[0,1,0,2]]; modified → Rx Tx Rz Tz."""
    T = dh_link_transform(HALF_PI, 2.0, 3.0, HALF_PI, "standard")
    np.testing.assert_allclose(T, [[0, 0, 1, 0], [1, 0, 0, 3], [0, 1, 0, 2], [0, 0, 0, 1]], atol=1e-15)
    # modified: Rx(90°)Tx(3) moves to (3, 0, 0) with y → z, z → −y; Rz(90°)Tz(2) then puts the origin 2 along −y.
    T = dh_link_transform(HALF_PI, 2.0, 3.0, HALF_PI, "modified")
    np.testing.assert_allclose(T, [[0, -1, 0, 3], [0, 0, -1, -2], [1, 0, 0, 0], [0, 0, 0, 1]], atol=1e-15)


@pytest.mark.parametrize("arm_id, params, convention, joint_types, closed_form", ARMS, ids=ARM_IDS)
def test_fk_matches_closed_form(arm_id, params, convention, joint_types, closed_form):
    chain = from_dh(params, convention, joint_types, name=arm_id)
    rng = np.random.default_rng(RNG_SEED + 1)
    Q = random_q(rng, joint_types, 30)
    T = chain.fk(Q)
    for q, Tq in zip(Q, T):
        R, p = closed_form(q)
        np.testing.assert_allclose(Tq[:3, :3], R, atol=1e-12)
        np.testing.assert_allclose(Tq[:3, 3], p, atol=1e-12)
    assert chain.joint_types == joint_types


@pytest.mark.parametrize("arm_id, params, convention, joint_types, closed_form", ARMS, ids=ARM_IDS)
def test_chain_equals_link_chain_equals_dh_product(arm_id, params, convention, joint_types, closed_form):
    rng = np.random.default_rng(RNG_SEED + 2)
    base = se3.exp(rng.normal(size=6))
    tool = se3.exp(rng.normal(size=6))
    chain = from_dh(params, convention, joint_types, base=base, tool=tool)
    lc = dh_link_chain(params, convention, joint_types, base=base, tool=tool)
    Q = random_q(rng, joint_types, 20)
    direct = np.stack([dh_product(params, joint_types, q, convention, base, tool) for q in Q])
    np.testing.assert_allclose(lc.fk(Q), direct, atol=1e-12)
    np.testing.assert_allclose(chain.fk(Q), direct, atol=1e-12)
    # link frames are the DH frames base · A_1 … A_j
    frames = np.stack([[dh_product(params, joint_types, q, convention, base, upto=j + 1) for j in range(len(q))] for q in Q])
    np.testing.assert_allclose(chain.link_poses(Q), frames, atol=1e-12)


@pytest.mark.parametrize("arm_id, params, convention, joint_types, closed_form", ARMS, ids=ARM_IDS)
def test_jacobians_match_finite_differences(arm_id, params, convention, joint_types, closed_form):
    chain = from_dh(params, convention, joint_types)
    rng = np.random.default_rng(RNG_SEED + 3)
    for q in random_q(rng, joint_types, 4):
        T = chain.fk(q)
        Tinv = np.linalg.inv(T)
        Js, Jb = chain.jacobian(q, "space"), chain.jacobian(q, "body")
        for j in range(chain.n):
            dq = np.zeros(chain.n)
            dq[j] = FD_STEP
            dT = (chain.fk(q + dq) - chain.fk(q - dq)) / (2 * FD_STEP)
            np.testing.assert_allclose(Js[:, j], se3.vee(dT @ Tinv), atol=1e-8)
            np.testing.assert_allclose(Jb[:, j], se3.vee(Tinv @ dT), atol=1e-8)


@pytest.mark.parametrize(
    "params, joint_types, closed_form",
    [(PUMA_STANDARD, "RRRRRR", puma_standard_fk), (STANFORD_STANDARD, STANFORD_TYPES, stanford_fk), (PLANAR_STANDARD, "RRR", planar_fk)],
    ids=["puma560", "stanford", "planar3r"],
)
def test_same_arm_in_both_conventions(params, joint_types, closed_form):
    """A standard table regrouped as a modified one (plus Tx(a_n) Rx(α_n) in the tool) gives the same tool pose."""
    modified, tool = standard_to_modified(params)
    std = from_dh(params, "standard", joint_types)
    mod = from_dh(modified, "modified", joint_types, tool=tool)
    rng = np.random.default_rng(RNG_SEED + 4)
    Q = random_q(rng, joint_types, 20)
    np.testing.assert_allclose(mod.fk(Q), std.fk(Q), atol=1e-12)
    R, p = closed_form(Q[0])
    np.testing.assert_allclose(mod.fk(Q[0])[:3, :3], R, atol=1e-12)
    np.testing.assert_allclose(mod.fk(Q[0])[:3, 3], p, atol=1e-12)
    # the tutorial's names for the conventions
    np.testing.assert_allclose(from_dh(modified, "proximal", joint_types, tool=tool).fk(Q), std.fk(Q), atol=1e-12)
    np.testing.assert_allclose(from_dh(params, "distal", joint_types).fk(Q), std.fk(Q), atol=1e-12)


def test_offsets_shift_the_rest_configuration():
    """q is measured from the table's θ (R) or d (P): from_dh(θ0) at q equals from_dh(0) at q + θ0."""
    rng = np.random.default_rng(RNG_SEED + 5)
    params = STANFORD_STANDARD.copy()
    offsets = rng.uniform(-1, 1, 6)
    shifted = params.copy()
    for j, t in enumerate(STANFORD_TYPES):
        shifted[j, 0 if t == "R" else 1] += offsets[j]
    q = random_q(rng, STANFORD_TYPES, 5)
    np.testing.assert_allclose(
        from_dh(shifted, "standard", STANFORD_TYPES).fk(q), from_dh(params, "standard", STANFORD_TYPES).fk(q + offsets), atol=1e-12
    )


def pinocchio_from_textbook(params, joint_types, convention, tool=np.eye(4)):
    """A Pinocchio model whose joints are placed by the textbook link matrices at q = 0.

    standard: joint 1 at the base, joint j + 1 at A_j(0) in joint j's frame, the tool at A_n(0)·tool;
    modified: joint j at A_j(0) (which ends on axis j) in joint j−1's frame, the tool at ``tool``.
    """
    A = A_standard if convention == "standard" else A_modified
    links = [A(*row) for row in params]
    if convention == "standard":
        placements, tool_placement = [np.eye(4)] + links[:-1], links[-1] @ tool
    else:
        placements, tool_placement = links, tool
    model = pin.Model()
    parent = 0
    for j, t in enumerate(joint_types):
        joint = pin.JointModelRZ() if t == "R" else pin.JointModelPZ()
        parent = model.addJoint(parent, joint, pin.SE3(placements[j]), f"joint{j + 1}")
    fid = model.addFrame(pin.Frame("tool", parent, pin.SE3(tool_placement), pin.FrameType.OP_FRAME))
    return model, fid


@pytest.mark.parametrize(
    "params, convention, joint_types",
    [(STANFORD_STANDARD, "standard", STANFORD_TYPES), (PUMA_MODIFIED, "modified", "RRRRRR"), (SCARA_MODIFIED, "modified", SCARA_TYPES)],
    ids=["stanford_standard", "puma560_modified", "scara_modified"],
)
def test_against_pinocchio(params, convention, joint_types):
    rng = np.random.default_rng(RNG_SEED + 6)
    tool = se3.exp(rng.normal(size=6))
    chain = from_dh(params, convention, joint_types, tool=tool)
    model, fid = pinocchio_from_textbook(params, joint_types, convention, tool)
    data = model.createData()
    for q in random_q(rng, joint_types, 6):
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(chain.fk(q), data.oMf[fid].homogeneous, atol=1e-12)
        J_world = screws.pin_jacobian_to_ours(pin.computeFrameJacobian(model, data, q, fid, pin.WORLD))
        np.testing.assert_allclose(chain.jacobian(q, "space"), J_world, atol=1e-12)
        J_local = screws.pin_jacobian_to_ours(pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL))
        np.testing.assert_allclose(chain.jacobian(q, "body"), J_local, atol=1e-12)


def test_metadata_passes_through():
    chain = from_dh(SCARA_MODIFIED, "modified", SCARA_TYPES, joint_names=list("abcd"), lower=[-1, -2, 0, -3], upper=[1, 2, 0.2, 3], name="scara")
    assert chain.joint_names == list("abcd")
    assert chain.name == "scara"
    np.testing.assert_array_equal(chain.lower, [-1, -2, 0, -3])
    np.testing.assert_array_equal(chain.upper, [1, 2, 0.2, 3])
    assert chain.link_names == ["dh_frame1", "dh_frame2", "dh_frame3", "dh_frame4"]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(params=np.zeros(4)), r"\(n, 4\)"),
        (dict(params=np.zeros((0, 4))), r"\(n, 4\)"),
        (dict(params=np.zeros((3, 3))), "params"),
        (dict(params=[[0, 0, np.nan, 0]]), "row 1, column a"),
        (dict(params=[[0, 0, 1, 0], [0, np.inf, 0, 0]]), "row 2, column d"),
        (dict(params=[["x", 0, 0, 0]]), "params"),
        (dict(params=np.zeros((2, 4)), convention="craig"), "convention"),
        (dict(params=np.zeros((2, 4)), joint_types="RX"), "'X'"),
        (dict(params=np.zeros((2, 4)), joint_types="RRR"), "3 letters for 2 joints"),
        (dict(params=np.zeros((2, 4)), joint_types=["R", "R"]), "string"),
        (dict(params=np.zeros((2, 4)), base=2 * np.eye(4)), "base"),
        (dict(params=np.zeros((2, 4)), tool=np.eye(3)), "tool"),
    ],
)
def test_bad_input(kwargs, message):
    with pytest.raises(InvalidInputError, match=message):
        from_dh(**kwargs)


def test_bad_link_transform_input():
    with pytest.raises(InvalidInputError, match="convention"):
        dh_link_transform(0, 0, 0, 0, "other")
    with pytest.raises(InvalidInputError, match="finite"):
        dh_link_transform(np.nan, 0, 0, 0)
