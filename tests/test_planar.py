"""The SE(2) view of planar chains, against the tutorial's planar RRR arm (§2-§9, App. C) and the
Pincher arm (§10.5), with every expected value taken from errata.md or the tutorial's equations."""

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from urdfkin.lie import screws, se2, se3
from urdfkin.chain import Chain
from urdfkin.errors import InvalidInputError
from urdfkin.links import LinkChain, planar_link_chain
from urdfkin.planar import PlanarView, embed_se2, embed_twist2, is_planar, planar_chain, planar_twist

URDF_DIR = Path(__file__).resolve().parents[1] / "urdf"
RNG_SEED = 753
FD_STEP = 1e-6
DEG = np.pi / 180
SQRT_HALF = np.sqrt(0.5)

# ---------------------------------------------------------------- the planar RRR arm (errata, §5, §6)
L1, L2, L_TOOL = 3.5, 3.5, 2.5
TOOL_AT_REST = np.array([[0, -1, 0], [1, 0, 9.5], [0, 0, 1.0]])  # errata: T_t^s(0)
JOINT_POINTS_AT_REST = np.array([[0, 0], [0, 3.5], [0, 7.0]])
UNIT_TWISTS_AT_REST = np.array([[0, 0, 1], [3.5, 0, 1], [7, 0, 1.0]])


def planar_T(theta, x, y):
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, x], [s, c, y], [0, 0, 1.0]])


def rrr_from_twists():
    """Eq. 6.3: the tutorial's unit twists and T_t^s(0)."""
    return planar_chain(UNIT_TWISTS_AT_REST, TOOL_AT_REST, name="planar_3r_twists")


def rrr_from_link_frames():
    """Eq. 5.1 with §5's X_1^s (90° turn), X_2^1 = X_3^2 (3.5 m along x), X_t^3 (2.5 m along x)."""
    fixed = [planar_T(np.pi / 2, 0, 0), planar_T(0, L1, 0), planar_T(0, L2, 0), planar_T(0, L_TOOL, 0)]
    return planar_link_chain(fixed, name="planar_3r_links").to_chain()


BUILDERS = {"twists": rrr_from_twists, "link_frames": rrr_from_link_frames}


@pytest.fixture(params=list(BUILDERS))
def rrr(request):
    return PlanarView(BUILDERS[request.param]())


def errata_pose(q):
    """errata.md: x = −3.5 sin θ1 − 3.5 sin α − 2.5 sin β, y = 3.5 cos θ1 + 3.5 cos α + 2.5 cos β, θ = β + π/2."""
    t1 = q[..., 0]
    a = q[..., 0] + q[..., 1]
    b = a + q[..., 2]
    x = -3.5 * np.sin(t1) - 3.5 * np.sin(a) - 2.5 * np.sin(b)
    y = 3.5 * np.cos(t1) + 3.5 * np.cos(a) + 2.5 * np.cos(b)
    return np.stack([x, y, b + np.pi / 2], axis=-1)


def eq_7_1(q):
    """Eq. 7.1: J(q) of the planar RRR arm (3×3)."""
    t1, a, b = q[0], q[0] + q[1], q[0] + q[1] + q[2]
    return np.array(
        [
            [-3.5 * np.cos(t1) - 3.5 * np.cos(a) - 2.5 * np.cos(b), -3.5 * np.cos(a) - 2.5 * np.cos(b), -2.5 * np.cos(b)],
            [-3.5 * np.sin(t1) - 3.5 * np.sin(a) - 2.5 * np.sin(b), -3.5 * np.sin(a) - 2.5 * np.sin(b), -2.5 * np.sin(b)],
            [1, 1, 1],
        ]
    )


def app_c_twists(q):
    """App. C: [ξ̄'_1 ξ̄'_2 ξ̄'_3] at q, columns (p_y, −p_x, 1)."""
    t1, a = q[0], q[0] + q[1]
    return np.array(
        [
            [0, 3.5 * np.cos(t1), 3.5 * np.cos(t1) + 3.5 * np.cos(a)],
            [0, 3.5 * np.sin(t1), 3.5 * np.sin(t1) + 3.5 * np.sin(a)],
            [1, 1, 1],
        ]
    )


def wrap(angle):
    """Angle into (−π, π]."""
    return np.pi - np.mod(np.pi - angle, 2 * np.pi)


def test_tool_at_rest(rrr):
    np.testing.assert_allclose(rrr.transform(np.zeros(3)), TOOL_AT_REST, atol=1e-14)
    np.testing.assert_allclose(rrr.pose(np.zeros(3)), [0, 9.5, np.pi / 2], atol=1e-14)


def test_joint_axes_and_unit_twists_at_rest(rrr):
    np.testing.assert_allclose(rrr.joint_points(np.zeros(3)), JOINT_POINTS_AT_REST, atol=1e-14)
    np.testing.assert_allclose(rrr.unit_twists(), UNIT_TWISTS_AT_REST, atol=1e-14)
    # §6.1: a revolute unit twist about p is (p_y, −p_x, 1)
    np.testing.assert_allclose(se2.revolute_twist(JOINT_POINTS_AT_REST), UNIT_TWISTS_AT_REST, atol=0)


def test_fk_closed_form_at_random_q(rrr):
    rng = np.random.default_rng(RNG_SEED)
    Q = rng.uniform(-np.pi, np.pi, size=(50, 3))
    pose = rrr.pose(Q)
    expected = errata_pose(Q)
    np.testing.assert_allclose(pose[:, :2], expected[:, :2], atol=1e-12)
    np.testing.assert_allclose(wrap(pose[:, 2] - expected[:, 2]), 0.0, atol=1e-12)
    assert np.all((pose[:, 2] > -np.pi) & (pose[:, 2] <= np.pi))
    # Eq. 5.3 (errata-corrected) as a matrix, with β the tool orientation relative to rest
    b = Q.sum(axis=1)
    T = rrr.transform(Q)
    np.testing.assert_allclose(T[:, 0, 0], -np.sin(b), atol=1e-12)
    np.testing.assert_allclose(T[:, 0, 1], -np.cos(b), atol=1e-12)
    np.testing.assert_allclose(T[:, 1, 0], np.cos(b), atol=1e-12)
    np.testing.assert_allclose(T[:, 1, 1], -np.sin(b), atol=1e-12)


def test_figure_5_1(rrr):
    """q = (−30°, −45°, −90°): tool at (5.777788, 1.522141), θ = −75°."""
    pose = rrr.pose(np.array([-30, -45, -90]) * DEG)
    np.testing.assert_allclose(pose[:2], [5.777788, 1.522141], atol=5e-7)
    np.testing.assert_allclose(pose[2], -75 * DEG, atol=1e-12)


FIG_8_1_EXACT = [(-63.56884, 74.00758, -100.43874), (10.43874, -74.00758, -26.43116)]
FIG_8_1_PRINTED = [(-63.6, 74.0, -100.4), (10.4, -74.0, -26.4)]


@pytest.mark.parametrize("q_deg", FIG_8_1_EXACT)
def test_figure_8_1_exact_solutions_reach_target(rrr, q_deg):
    pose = rrr.pose(np.array(q_deg) * DEG)
    np.testing.assert_allclose(pose, [5, 5, 0], atol=1e-5)


@pytest.mark.parametrize("q_deg", FIG_8_1_PRINTED)
def test_figure_8_1_printed_rounded_angles(rrr, q_deg):
    """errata: the printed, rounded angles reach (5.00317, 4.99872); both solutions do (the rounded angles
    still sum to −90°, so θ stays 0). Tolerance: the 5th printed decimal."""
    pose = rrr.pose(np.array(q_deg) * DEG)
    np.testing.assert_allclose(pose[:2], [5.00317, 4.99872], atol=5e-6)
    np.testing.assert_allclose(pose[2], 0.0, atol=1e-12)
    assert abs(pose[0] - 5) > 3e-3  # the rounding really moves the tool off the target


def test_jacobian_eq_7_1(rrr):
    rng = np.random.default_rng(RNG_SEED + 1)
    Q = rng.uniform(-np.pi, np.pi, size=(20, 3))
    J = rrr.jacobian(Q)
    assert J.shape == (20, 3, 3)
    for q, Jq in zip(Q, J):
        np.testing.assert_allclose(Jq, eq_7_1(q), atol=1e-12)


def test_jacobian_is_derivative_of_pose(rrr):
    rng = np.random.default_rng(RNG_SEED + 2)
    q = rng.uniform(-np.pi, np.pi, 3)
    J = rrr.jacobian(q)
    for j in range(3):
        dq = np.zeros(3)
        dq[j] = FD_STEP
        d = (rrr.pose(q + dq) - rrr.pose(q - dq)) / (2 * FD_STEP)
        d[2] = wrap(d[2] * 2 * FD_STEP) / (2 * FD_STEP)
        np.testing.assert_allclose(J[:, j], d, atol=1e-8)


FIG_7_2 = {
    # q (degrees): Eq. 7.1 evaluated by hand (columns per joint), and the pose (x, y, θ°)
    (-90, 90, 0): ([[-6, 3.5, 1], [-6, 0, 1], [-2.5, 0, 1]], (3.5, 6, 90)),
    (-90, 90, -90): ([[-3.5, 6, 1], [-3.5, 2.5, 1], [0, 2.5, 1]], (6, 3.5, 0)),
}


@pytest.mark.parametrize("q_deg", list(FIG_7_2))
def test_figure_7_2_jacobian_columns(rrr, q_deg):
    columns, pose = FIG_7_2[q_deg]
    q = np.array(q_deg) * DEG
    np.testing.assert_allclose(rrr.jacobian(q).T, columns, atol=1e-12)
    np.testing.assert_allclose(rrr.pose(q), [pose[0], pose[1], pose[2] * DEG], atol=1e-12)


def test_app_c_twists_at_q(rrr):
    rng = np.random.default_rng(RNG_SEED + 3)
    Q = rng.uniform(-np.pi, np.pi, size=(10, 3))
    xi = rrr.unit_twists_at(Q)
    assert xi.shape == (10, 3, 3)
    for q, x in zip(Q, xi):
        np.testing.assert_allclose(x.T, app_c_twists(q), atol=1e-12)
    # the joint points p(q) behind them: joint 2 at 3.5 (−sin θ1, cos θ1), joint 3 adds 3.5 (−sin α, cos α)
    t1, a = Q[:, 0], Q[:, 0] + Q[:, 1]
    p2 = 3.5 * np.stack([-np.sin(t1), np.cos(t1)], -1)
    p3 = p2 + 3.5 * np.stack([-np.sin(a), np.cos(a)], -1)
    np.testing.assert_allclose(rrr.joint_points(Q), np.stack([np.zeros_like(p2), p2, p3], 1), atol=1e-12)


def test_app_c_linear_velocity_from_twists(rrr):
    """App. C: column j of J(q) (translation) is ω'_j × p(q) + v'_j; errata-corrected J_{1:2,2}."""
    rng = np.random.default_rng(RNG_SEED + 4)
    q = rng.uniform(-np.pi, np.pi, 3)
    x, y, _ = rrr.pose(q)
    xi = rrr.unit_twists_at(q)
    w_cross_p = np.array([-y, x])  # (0, 0, 1) × (x, y, ·)
    J = rrr.jacobian(q)
    for j in range(3):
        np.testing.assert_allclose(J[:2, j], w_cross_p + xi[j, :2], atol=1e-12)
    a, b = q[0] + q[1], q.sum()
    np.testing.assert_allclose(J[:2, 1], [-3.5 * np.cos(a) - 2.5 * np.cos(b), -3.5 * np.sin(a) - 2.5 * np.sin(b)], atol=1e-12)


@pytest.mark.parametrize("theta", [0.0, 0.4, -1.3, np.pi / 2])
def test_eq_6_2_single_joint_exponentials(rrr, theta):
    """§6.2: exp(ξ̄_3 θ3) = [[c, −s, 7s], [s, c, 7(1 − c)], [0, 0, 1]], and likewise ξ̄_2 with 3.5;
    it is the conjugation [[I, p], [0, 1]] R(θ) [[I, −p], [0, 1]] (Eq. 6.2), and moves the tool: T(θ3) = exp(ξ̄_3 θ3) T(0)."""
    c, s = np.cos(theta), np.sin(theta)
    for joint, d in ((2, 7.0), (1, 3.5)):
        expected = np.array([[c, -s, d * s], [s, c, d * (1 - c)], [0, 0, 1]])
        xi = rrr.unit_twists()[joint]
        np.testing.assert_allclose(se2.exp(xi * theta), expected, atol=1e-14)
        conj = planar_T(0, 0, d) @ planar_T(theta, 0, 0) @ planar_T(0, 0, -d)
        np.testing.assert_allclose(conj, expected, atol=1e-14)
        q = np.zeros(3)
        q[joint] = theta
        np.testing.assert_allclose(rrr.transform(q), expected @ TOOL_AT_REST, atol=1e-13)


def test_pose_angle_range_at_pi(rrr):
    """θ = β + π/2 = π at β = π/2: reported as π (never −π)."""
    pose = rrr.pose(np.array([np.pi / 2, 0.0, 0.0]))
    assert pose[2] > 0
    np.testing.assert_allclose(pose[2], np.pi, atol=1e-12)


def test_pose_angle_minus_pi_maps_to_pi():
    """A turn by −π: arctan2 of the rotation gives exactly −π (checked), the pose reports +π."""
    view = PlanarView(planar_chain([[0, 0, 1]], np.eye(3)))
    R = view.chain.fk([-np.pi])[:2, :2]
    assert np.arctan2(R[1, 0] - R[0, 1], R[0, 0] + R[1, 1]) == -np.pi
    assert view.pose([-np.pi])[2] == np.pi


def test_batch_shapes(rrr):
    q = np.zeros((2, 4, 3))
    assert rrr.pose(q).shape == (2, 4, 3)
    assert rrr.transform(q).shape == (2, 4, 3, 3)
    assert rrr.jacobian(q).shape == (2, 4, 3, 3)
    assert rrr.unit_twists_at(q).shape == (2, 4, 3, 3)
    assert rrr.joint_points(q).shape == (2, 4, 3, 2)
    assert rrr.pose(np.zeros(3)).shape == (3,)


def test_urdf_planar_3r_agrees_via_pinocchio():
    """urdf/planar_3r.urdf read by Pinocchio: tool pose and LOCAL_WORLD_ALIGNED Jacobian equal the view's."""
    model = pin.buildModelFromUrdf(str(URDF_DIR / "planar_3r.urdf"))
    data = model.createData()
    fid = model.getFrameId("tool")
    view = PlanarView(rrr_from_twists())
    rng = np.random.default_rng(RNG_SEED + 5)
    for q in rng.uniform(-np.pi, np.pi, size=(5, 3)):
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(data.oMf[fid].homogeneous, view.chain.fk(q), atol=1e-12)
        J = screws.pin_jacobian_to_ours(pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED))
        np.testing.assert_allclose(J[[3, 4, 2], :], view.jacobian(q), atol=1e-12)


# ---------------------------------------------------------------- planarity
def test_is_planar():
    assert is_planar(rrr_from_twists())
    assert is_planar(rrr_from_link_frames())
    assert not is_planar(pincher_from_twists())
    tilted = Chain([screws.revolute_twist([0, 0.1, 1], [0, 0, 0])], np.eye(4))
    assert not is_planar(tilted)
    assert is_planar(tilted, tol=0.2)
    lifting = Chain([screws.prismatic_twist([0, 0, 1])], np.eye(4))
    assert not is_planar(lifting)
    tool_tilted = Chain([screws.revolute_twist([0, 0, 1], [1, 0, 0])], se3.exp([0.3, 0, 0, 0, 0, 0]))
    assert not is_planar(tool_tilted)
    # a planar arm may move in a plane z = h, and turn about −z
    raised = Chain([screws.revolute_twist([0, 0, -1], [1, 2, 5])], se3.translation([0, 0, 5.0]))
    assert is_planar(raised)
    assert PlanarView(raised).height == 5.0


def test_planar_view_rejects_spatial_chain():
    with pytest.raises(InvalidInputError, match="not a planar chain"):
        PlanarView(pincher_from_twists())


def test_planar_rp_arm_with_prismatic_joint():
    """A revolute joint at the origin, then a slider along the link: x = d cos θ, y = d sin θ, and J by hand."""
    chain = planar_chain([[0, 0, 1], [1, 0, 0]], np.eye(3), joint_types="RP")
    view = PlanarView(chain)
    th, d = 0.7, 1.3
    np.testing.assert_allclose(view.pose([th, d]), [d * np.cos(th), d * np.sin(th), th], atol=1e-14)
    np.testing.assert_allclose(view.jacobian([th, d]), [[-d * np.sin(th), np.cos(th)], [d * np.cos(th), np.sin(th)], [1, 0]], atol=1e-14)
    np.testing.assert_allclose(view.unit_twists_at([th, d])[1], [np.cos(th), np.sin(th), 0], atol=1e-14)
    # the prismatic joint's point is its link frame origin (here the chain's default: the tool pose)
    np.testing.assert_allclose(view.joint_points([th, d]), [[0, 0], [d * np.cos(th), d * np.sin(th)]], atol=1e-14)


def test_embedding_helpers_round_trip():
    rng = np.random.default_rng(RNG_SEED + 6)
    xi2 = rng.normal(size=(5, 3))
    np.testing.assert_allclose(planar_twist(embed_twist2(xi2)), xi2, atol=0)
    T3 = embed_se2(se2.exp(xi2))
    np.testing.assert_allclose(T3, se3.exp(embed_twist2(xi2)), atol=1e-12)
    with pytest.raises(InvalidInputError):
        embed_se2(np.ones((3, 3)))
    with pytest.raises(InvalidInputError):
        planar_chain(np.zeros(3), np.eye(3))


# ---------------------------------------------------------------- the Pincher arm (§10.5, errata, meters)
PINCHER_J3, PINCHER_J4, PINCHER_TOOL = 0.105, 0.21, 0.275


def pincher_from_twists():
    S = [
        screws.revolute_twist([0, 0, 1], [0, 0, 0]),
        screws.revolute_twist([1, 0, 0], [0, 0, 0]),
        screws.revolute_twist([1, 0, 0], [0, 0, PINCHER_J3]),
        screws.revolute_twist([1, 0, 0], [0, 0, PINCHER_J4]),
    ]
    return Chain(S, se3.translation([0, 0, PINCHER_TOOL]), name="pincher_twists")


def pincher_from_link_frames():
    """Eq. 10.2 with joints 2-4 turning about their local x axes, 10.5 cm apart, tool 6.5 cm past joint 4."""
    Tz = lambda h: se3.translation([0, 0, h])  # noqa: E731
    fixed = [np.eye(4), np.eye(4), Tz(0.105), Tz(0.105), Tz(0.065)]
    axes = [[0, 0, 1], [1, 0, 0], [1, 0, 0], [1, 0, 0]]
    return LinkChain(fixed, "RRRR", axes, name="pincher_links").to_chain()


PINCHER_BUILDERS = {"twists": pincher_from_twists, "link_frames": pincher_from_link_frames}


@pytest.fixture(params=list(PINCHER_BUILDERS))
def pincher(request):
    return PINCHER_BUILDERS[request.param]()


def test_pincher_twists_as_printed(pincher):
    """§10.5 (errata: ξ̄2 has six numbers), in meters."""
    expected = [[0, 0, 1, 0, 0, 0], [1, 0, 0, 0, 0, 0], [1, 0, 0, 0, 0.105, 0], [1, 0, 0, 0, 0.21, 0]]
    np.testing.assert_allclose(pincher.screw_axes, expected, atol=1e-15)
    np.testing.assert_allclose(pincher.home, se3.translation([0, 0, 0.275]), atol=1e-15)


@pytest.mark.parametrize("theta", [0.3, -1.1])
def test_pincher_joint_exponentials(theta):
    """§10.5: e^{ξ̄3 θ3} = [[1,0,0,0],[0,c,−s,10.5 s],[0,s,c,10.5 (1 − c)]] (cm), here in meters."""
    c, s = np.cos(theta), np.sin(theta)
    for xi, h in ((pincher_from_twists().screw_axes[2], 0.105), (pincher_from_twists().screw_axes[3], 0.21)):
        expected = np.array([[1, 0, 0, 0], [0, c, -s, h * s], [0, s, c, h * (1 - c)], [0, 0, 0, 1]])
        np.testing.assert_allclose(se3.exp(xi * theta), expected, atol=1e-15)


def test_pincher_figure_10_2(pincher):
    """errata: q = (−45°, −45°, −45°, 0) → tool (0.244246 √½, 0.244246 √½, 0.105 √½) m, exactly
    ((0.17 + 0.105 √½) √½, same, 0.105 √½), rotation [[√½, 0, √½], [−√½, 0, √½], [0, −1, 0]]."""
    T = pincher.fk(np.array([-45, -45, -45, 0]) * DEG)
    np.testing.assert_allclose(T[:3, 3], [0.244246 * SQRT_HALF, 0.244246 * SQRT_HALF, 0.105 * SQRT_HALF], atol=1e-6)
    exact = (0.17 + 0.105 * SQRT_HALF) * SQRT_HALF
    np.testing.assert_allclose(T[:3, 3], [exact, exact, 0.105 * SQRT_HALF], atol=1e-15)
    np.testing.assert_allclose(T[:3, :3], [[SQRT_HALF, 0, SQRT_HALF], [-SQRT_HALF, 0, SQRT_HALF], [0, -1, 0]], atol=1e-15)
    np.testing.assert_allclose(T[:3, 3], [0.1727, 0.1727, 0.0742], atol=5e-5)  # the rounded (17.27, 17.27, 7.42) cm


def pincher_printed_fk(q):
    """§10.5's FK matrix (errata: last row 0 0 0 1), lengths 21 → 0.21 and 13 → 0.13 (meters)."""
    t1, t2 = q[0], q[1]
    a, b = q[1] + q[2], q[1] + q[2] + q[3]
    c1, s1, cb, sb = np.cos(t1), np.sin(t1), np.cos(b), np.sin(b)
    reach = 0.21 * np.sin(t2) + 0.21 * np.sin(a) + 0.13 * np.sin(b)
    return np.array(
        [
            [c1, -s1 * cb, s1 * sb, 0.5 * s1 * reach],
            [s1, c1 * cb, -c1 * sb, -0.5 * c1 * reach],
            [0, sb, cb, 0.5 * (0.21 * np.cos(t2) + 0.21 * np.cos(a) + 0.13 * np.cos(b))],
            [0, 0, 0, 1],
        ]
    )


def test_pincher_printed_fk_matrix(pincher):
    rng = np.random.default_rng(RNG_SEED + 7)
    Q = rng.uniform(-np.pi, np.pi, size=(30, 4))
    T = pincher.fk(Q)
    for q, Tq in zip(Q, T):
        np.testing.assert_allclose(Tq, pincher_printed_fk(q), atol=1e-14)


def test_pincher_urdf_agrees_via_pinocchio():
    model = pin.buildModelFromUrdf(str(URDF_DIR / "pincher.urdf"))
    data = model.createData()
    fid = model.getFrameId("tool")
    chain = pincher_from_link_frames()
    idx = [model.joints[model.getJointId(f"joint{k}")].idx_q for k in range(1, 5)]
    rng = np.random.default_rng(RNG_SEED + 8)
    for q4 in rng.uniform(-2.5, 2.5, size=(5, 4)):
        q = np.zeros(model.nq)
        q[idx] = q4
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(data.oMf[fid].homogeneous, chain.fk(q4), atol=1e-12)


def test_joint_points_of_a_mimic_chain_are_per_joint():
    """Two revolute joints driven by one variable (θ2 = −q): each factor's own axis point, not v⊥/ω of
    the summed Jacobian column (which has ω = 0 here)."""
    from urdfkin.chain import Coupling

    S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1.0, 0]])  # axes through (0, 0) and (1, 0)
    chain = Chain(S, np.eye(4), coupling=Coupling(np.array([0, 0]), np.array([1.0, -1.0]), np.zeros(2)))
    view = PlanarView(chain)
    q = np.array([0.4])
    # joint 2's axis point (1, 0) turned by joint 1 through 0.4 rad about the origin
    np.testing.assert_allclose(view.joint_points(q), [[0, 0], [np.cos(0.4), np.sin(0.4)]], atol=1e-14)
