"""urdfkin.to_dh: chains → DH tables (both conventions), checked against published tables, the tutorial's
arms and an independent evaluation of the DH product written out in this file.

(Every example-robot-data chain is round-tripped by the sweep: tests/test_sweep_erd.py.)
"""

import math

import numpy as np
import pinocchio as pin
import pytest

import urdfkin
from urdfkin.chain import Chain, Coupling
from urdfkin.dh_extract import DHTable, round_trip_error, to_dh
from urdfkin.errors import InvalidInputError
from urdfkin.lie import screws

TOL = 1e-10
CONVENTIONS = ("standard", "modified")
PI = np.pi


# ------------------------------------------------------------------ an independent DH evaluator
def _rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _rx(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _tz(d):
    return np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, d], [0, 0, 0, 1.0]])


def _tx(a):
    return np.array([[1, 0, 0, a], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def dh_product(params, convention, joint_types, q, base=None, tool=None):
    """base · A_1(q_1) ⋯ A_n(q_n) · tool written out: standard Rz Tz Tx Rx, modified Rx Tx Rz Tz."""
    T = np.eye(4) if base is None else np.asarray(base, dtype=float)
    for (theta, d, a, alpha), kind, qj in zip(params, joint_types, q):
        theta, d = (theta + qj, d) if kind == "R" else (theta, d + qj)
        if convention == "standard":
            T = T @ _rz(theta) @ _tz(d) @ _tx(a) @ _rx(alpha)
        else:
            T = T @ _rx(alpha) @ _tx(a) @ _rz(theta) @ _tz(d)
    return T @ (np.eye(4) if tool is None else np.asarray(tool, dtype=float))


def table_fk(t: DHTable, q):
    return dh_product(t.params, t.convention, t.joint_types, q, t.base, t.tool)


def wrap(angle):
    return (angle + PI) % (2 * PI) - PI


def configurations(chain, count=20, seed=0):
    return np.vstack([np.zeros(chain.n), np.random.default_rng(seed).uniform(-PI, PI, size=(count, chain.n))])


def assert_round_trip(chain, table):
    """Same FK at random q: through from_dh (the spec's round trip) and through the written-out product."""
    Q = configurations(chain)
    np.testing.assert_allclose(table.to_chain().fk(Q), chain.fk(Q), atol=TOL, rtol=0)
    for q in Q[:6]:
        np.testing.assert_allclose(table_fk(table, q), chain.fk(q), atol=TOL, rtol=0)


# ------------------------------------------------------------------ published tables
# rows (θ, d, a, α), metres and radians, as from_dh takes them (modified: a_{j-1}, α_{j-1})
PUBLISHED = {
    # Corke, Robotics Toolbox for Python, roboticstoolbox/models/DH/Puma560.py (standard DH, after
    # Corke & Armstrong-Hélouvry, "A search for consensus among model parameters reported for the PUMA 560", 1994)
    "puma560 standard": ("standard", "RRRRRR", [[0, 0.672, 0, PI / 2], [0, 0, 0.4318, 0], [0, 0.15005, 0.0203, -PI / 2],
                                                [0, 0.4318, 0, PI / 2], [0, 0, 0, -PI / 2], [0, 0, 0, 0]], ()),
    # Corke, Robotics Toolbox for MATLAB, models/mdl_puma560akb.m (modified DH, Armstrong, Khatib & Burdick,
    # "The explicit dynamic model and inertial parameters of the Puma 560 arm", 1986)
    "puma560 modified (AKB)": ("modified", "RRRRRR", [[0, 0, 0, 0], [0, 0.2435, 0, -PI / 2], [0, -0.0934, 0.4318, 0],
                                                      [0, 0.4331, -0.0203, PI / 2], [0, 0, 0, -PI / 2], [0, 0, 0, PI / 2]], ()),
    # Stanford arm, Spong, Hutchinson & Vidyasagar, "Robot Modeling and Control" (2006), §3.3 (standard DH;
    # d2 = 0.154 m, d6 = 0.263 m after Corke's models/DH/Stanford.py, from Stanford AIM-177)
    "stanford (Spong)": ("standard", "RRPRRR", [[0, 0, 0, -PI / 2], [0, 0.154, 0, PI / 2], [0, 0, 0, 0],
                                                [0, 0, 0, -PI / 2], [0, 0, 0, PI / 2], [0, 0.263, 0, 0]], ()),
    # Corke, Robotics Toolbox for Python, models/DH/Stanford.py: the prismatic axis drawn 0.0203 m from the
    # wrist axis. A prismatic joint has a direction but no line, so that a_3 is a drawing choice, not
    # geometry: to_dh puts the line on the wrist axis (a_3 = 0), and says so in its docstring.
    "stanford (Corke)": ("standard", "RRPRRR", [[0, 0.412, 0, -PI / 2], [0, 0.154, 0, PI / 2], [-PI / 2, 0, 0.0203, 0],
                                                [0, 0, 0, -PI / 2], [0, 0, 0, PI / 2], [0, 0, 0, 0]], (2,)),
    # Adept Cobra 600 SCARA, Corke, Robotics Toolbox for Python, models/DH/Cobra600.py (standard DH)
    "cobra600 scara": ("standard", "RRPR", [[0, 0.387, 0.325, 0], [0, 0, 0.275, PI], [0, 0, 0, 0], [0, 0, 0, 0]], ()),
    # UR5, Universal Robots, "Parameters for calculations of kinematics and dynamics", as in Corke's
    # models/DH/UR5.py (standard DH; UR publishes a < 0, i.e. x reversed)
    "ur5": ("standard", "RRRRRR", [[0, 0.089459, 0, PI / 2], [0, 0, -0.425, 0], [0, 0, -0.39225, 0],
                                   [0, 0.10915, 0, PI / 2], [0, 0.09465, 0, -PI / 2], [0, 0.0823, 0, 0]], ()),
    # KUKA KR5 (6R, spherical wrist), Corke, Robotics Toolbox for Python, models/DH/KR5.py (standard DH,
    # after Gautam Sinha, IIT Kanpur)
    "kuka kr5": ("standard", "RRRRRR", [[0, 0.4, 0.18, PI / 2], [0, 0.135, 0.6, PI], [0, 0.135, 0.12, -PI / 2],
                                        [0, 0.62, 0, PI / 2], [0, 0, 0, -PI / 2], [0, 0, 0, 0]], ()),
}


def matches_up_to_x_flip(a, alpha, a_pub, alpha_pub) -> bool:
    """to_dh's x_j points from axis j to j + 1 (a ≥ 0; α ∈ (0, π) where they meet): a published table may
    have x_j reversed, which negates both a_j and α_j."""
    return any(abs(a - s * a_pub) < 1e-9 and abs(wrap(alpha - s * alpha_pub)) < 1e-9 for s in (1, -1))


@pytest.mark.parametrize("name", list(PUBLISHED))
def test_published_tables_round_trip_with_the_same_a_and_alpha(name):
    convention, types, params, not_intrinsic = PUBLISHED[name]
    params = np.array(params, dtype=float)
    chain = urdfkin.from_dh(params, convention=convention, joint_types=types)
    for q in configurations(chain)[:3]:  # from_dh itself agrees with the written-out product
        np.testing.assert_allclose(chain.fk(q), dh_product(params, convention, types, q), atol=1e-12)
    for c in CONVENTIONS:
        assert_round_trip(chain, to_dh(chain, c))
    table = to_dh(chain, convention)
    assert table.joint_types == types
    np.testing.assert_allclose(table.base, np.eye(4), atol=1e-12)  # joint 1 turns about the base z axis
    for j, (row, pub) in enumerate(zip(table.params, params)):
        if j in not_intrinsic:
            assert row[2] == 0.0  # the prismatic line placed on the next axis
            continue
        assert matches_up_to_x_flip(row[2], row[3], pub[2], pub[3]), (name, j + 1, row, pub)
    assert np.all(table.params[:, 2] >= 0)


def test_puma_tables_agree_across_conventions():
    """The standard and the modified Puma tables describe one arm: a, α of row j + 1 (modified) are the
    a, α of row j (standard), up to the x flip."""
    standard = to_dh(urdfkin.from_dh(np.array(PUBLISHED["puma560 standard"][2])), "standard")
    modified = to_dh(urdfkin.from_dh(np.array(PUBLISHED["puma560 standard"][2])), "modified")
    np.testing.assert_allclose(modified.params[1:, 2:], standard.params[:-1, 2:], atol=1e-12)
    np.testing.assert_allclose(modified.params[:-1, :2], standard.params[:-1, :2], atol=1e-12)
    np.testing.assert_allclose(modified.base, standard.base, atol=1e-12)
    assert modified.params[0, 2] == modified.params[0, 3] == 0.0


# ------------------------------------------------------------------ the tutorial's arms
def pincher_errata_poe(q):
    """§10.5 as corrected in errata.md, in metres: twists ξ1 = (0,0,1, 0,0,0), ξ2 = (1,0,0, 0,0,0),
    ξ3 = (1,0,0, 0,0.105,0), ξ4 = (1,0,0, 0,0.21,0) (ω, v) and the tool at (0, 0, 0.275); Pinocchio's exp6."""
    twists = [(0, 0, 1, 0, 0, 0), (1, 0, 0, 0, 0, 0), (1, 0, 0, 0, 0.105, 0), (1, 0, 0, 0, 0.21, 0)]
    T = pin.SE3.Identity()
    for xi, qj in zip(twists, q):
        T = T * pin.exp6(pin.Motion(np.array(xi[3:]) * qj, np.array(xi[:3]) * qj))
    return (T * pin.SE3(np.eye(3), np.array([0, 0, 0.275]))).homogeneous


@pytest.mark.parametrize("convention", CONVENTIONS)
def test_pincher_table_reproduces_section_10_5(convention):
    chain = urdfkin.load("pincher")
    table = to_dh(chain, convention)
    q = np.radians([-45, -45, -45, 0])
    T = table_fk(table, q)
    h = math.sqrt(0.5)  # errata: tool at (24.4246·√½, 24.4246·√½, 10.5·√½) cm, rotation as below
    np.testing.assert_allclose(T[:3, 3], np.array([24.4246 * h, 24.4246 * h, 10.5 * h]) / 100, atol=1e-6)
    np.testing.assert_allclose(T[:3, :3], [[h, 0, h], [-h, 0, h], [0, -1, 0]], atol=1e-12)
    for q in configurations(chain):
        np.testing.assert_allclose(table_fk(table, q), pincher_errata_poe(q), atol=1e-12)
    # axes 2, 3, 4 are 10.5 cm apart (errata), axes 1, 2 meet at the origin
    a = table.params[:, 2]
    np.testing.assert_allclose(a[:3] if convention == "standard" else a[1:], [0, 0.105, 0.105], atol=1e-12)


@pytest.mark.parametrize("robot, lengths", [("planar_2r", [1.0, 1.0]), ("planar_3r", [3.5, 3.5, 2.5]),
                                            ("planar_redundant", [0.5] * 10)])
def test_planar_arms_have_their_link_lengths_as_a_and_no_twist(robot, lengths):
    """Link lengths from the tutorial (§5: 3.5, 3.5 and the 2.5 m tool; §8.1: 1, 1; §9: ten of 0.5)."""
    chain = urdfkin.load(robot)
    standard, modified = to_dh(chain, "standard"), to_dh(chain, "modified")
    np.testing.assert_allclose(standard.params[:, 2], lengths, atol=1e-12)  # the tool length is the last a
    np.testing.assert_allclose(modified.params[:, 2], [0.0] + lengths[:-1], atol=1e-12)
    for t in (standard, modified):
        np.testing.assert_allclose(t.params[:, 3], 0.0, atol=1e-12)
        np.testing.assert_allclose(t.params[:, 1], 0.0, atol=1e-12)
        assert t.relations == ["parallel"] * (chain.n - 1)
        assert_round_trip(chain, t)
    np.testing.assert_allclose(standard.tool, np.eye(4), atol=1e-12)  # the tool frame is DH frame n
    np.testing.assert_allclose(modified.tool[:3, 3], [lengths[-1], 0, 0], atol=1e-12)


# ------------------------------------------------------------------ conventions and cases
@pytest.mark.parametrize("robot, tip", [("ur5", "tool0"), ("panda", "panda_link8"), ("scara", None),
                                        ("tiago", "arm_tool_link"), ("so101", "gripper_frame_link"),
                                        ("kinova", "j2s6s200_end_effector")])
def test_screw_axes_home_and_joints_survive_the_round_trip(robot, tip):
    """z along each joint's positive axis: the table's chain has the same unit twists (same signs of q),
    the same home pose, joint names and limits. tiago has a prismatic torso joint first; so101 and kinova
    have axes parallel to ~1e-15 and ~2e-13 rad."""
    chain = urdfkin.load(robot, tip=tip)
    for c in CONVENTIONS:
        t = to_dh(chain, c)
        back = t.to_chain()
        np.testing.assert_allclose(back.screw_axes, chain.screw_axes, atol=1e-10)
        np.testing.assert_allclose(back.home, chain.home, atol=1e-12)
        assert back.joint_names == chain.joint_names and back.joint_types == chain.joint_types
        np.testing.assert_array_equal(back.lower, chain.lower)
        assert_round_trip(chain, t)


def test_reversed_joint_axis_is_a_twist_not_a_negative_q():
    """URDF axis "0 0 -1" for joint 1 and "-1 0 0" for joint 2: z_0 points down, α flips; q keeps its sign."""
    S = np.array([screws.revolute_twist([0, 0, -1], [0, 0, 0]), screws.revolute_twist([-1, 0, 0], [0, 0, 0.3]),
                  screws.revolute_twist([1, 0, 0], [0, 0.2, 0.3])])
    M = np.eye(4)
    M[:3, 3] = [0, 0.2, 0.5]
    chain = Chain(S, M)
    t = to_dh(chain)
    np.testing.assert_allclose(t.base[:3, 2], [0, 0, -1], atol=1e-15)
    np.testing.assert_allclose(t.to_chain().screw_axes, S, atol=1e-12)
    assert t.relations == ["intersecting", "parallel"] and t.params[1, 3] == pytest.approx(PI)  # 2 and 3 anti-parallel
    assert_round_trip(chain, t)


def test_prismatic_lines_are_placed_to_meet_their_neighbours():
    """A PPP gantry: only directions are physical, so every a is 0 and α = ±90°."""
    S = np.array([screws.prismatic_twist([1, 0, 0]), screws.prismatic_twist([0, 1, 0]), screws.prismatic_twist([0, 0, 1])])
    M = np.eye(4)
    M[:3, 3] = [0.3, 0.4, 0.5]
    chain = Chain(S, M, link_homes=np.stack([M, M, M]))
    for c in CONVENTIONS:
        t = to_dh(chain, c)
        assert t.joint_types == "PPP"
        np.testing.assert_allclose(t.params[:, 2], 0.0, atol=1e-12)
        np.testing.assert_allclose(np.abs(t.params[1 if c == "modified" else 0:][:2, 3]), PI / 2, atol=1e-12)
        assert_round_trip(chain, t)


def test_single_joint_chain():
    chain = Chain(np.array([screws.revolute_twist([0, 1, 0], [0.1, 0, 0.2])]),
                  np.array([[1, 0, 0, 0.4], [0, 1, 0, 0], [0, 0, 1, 0.2], [0, 0, 0, 1.0]]))
    for c in CONVENTIONS:
        t = to_dh(chain, c)
        assert t.params.shape == (1, 4) and t.relations == []
        assert_round_trip(chain, t)


@pytest.mark.parametrize("angle", [1e-6, 1e-7, 1e-11, 1e-13])
def test_nearly_parallel_axes_round_trip(angle):
    """Axes 1e-6 … 1e-13 rad from parallel, with an offset that puts their common normal 0.1/angle m away."""
    chain = nearly_parallel_chain(angle)
    for c in CONVENTIONS:
        t = to_dh(chain, c)
        assert_round_trip(chain, t)
        if angle > 1e-12:
            assert "from parallel" in t.notes[0] and t.measured_error < TOL


def test_nearly_parallel_axes_limit_is_reported():
    """At 1e-8 rad float64 DH can do no better than ~1e-9 m here (exact: d ~ 1e7 m cancelling; parallel:
    angle × size): the table says so and measures it."""
    chain = nearly_parallel_chain(1e-8)
    t = to_dh(chain)
    Q = configurations(chain)
    error = np.max(np.abs(t.to_chain().fk(Q) - chain.fk(Q)))
    assert 1e-12 < error < 1e-8
    assert t.measured_error == pytest.approx(error, rel=1.0) and "FK error of this table" in t.notes[-1]


def nearly_parallel_chain(angle):
    S = np.array([screws.revolute_twist([0, 0, 1], [0, 0, 0]),
                  screws.revolute_twist([0, math.sin(angle), math.cos(angle)], [0.4, 0.1, 0]),
                  screws.revolute_twist([1, 0, 0], [0.4, 0.1, 0.3])])
    M = np.eye(4)
    M[:3, 3] = [0.5, 0.1, 0.3]
    return Chain(S, M)


# ------------------------------------------------------------------ what has no DH table
def test_mimic_joints_sharing_a_variable_are_refused():
    chain = urdfkin.load("romeo", tip="LThumb3Link")  # three thumb joints follow one variable
    assert chain.m > chain.n
    with pytest.raises(InvalidInputError, match="mimic"):
        to_dh(chain)


def test_scaled_mimic_and_helical_joints_are_refused():
    S = np.array([screws.revolute_twist([0, 0, 1], [0, 0, 0]), screws.revolute_twist([1, 0, 0], [0, 0, 0.3])])
    scaled = Chain(S, np.eye(4), coupling=Coupling(np.array([0, 1]), np.array([1.0, 2.0]), np.zeros(2)))
    with pytest.raises(InvalidInputError, match="multiple"):
        to_dh(scaled)
    helical = Chain(np.array([screws.helical_twist([0, 0, 1], [0, 0, 0], 0.01)]), np.eye(4))
    with pytest.raises(InvalidInputError, match="helical"):
        to_dh(helical)
    with pytest.raises(InvalidInputError, match="convention"):
        to_dh(urdfkin.load("pincher"), "craig")


def test_a_lone_mimic_joint_keeps_its_variable_and_sign():
    """baxter's finger follows its (off-chain) leader as θ = −q: the table's axis is reversed instead."""
    chain = urdfkin.load("baxter", tip="r_gripper_r_finger_tip")
    assert chain.coupling.multiplier[-1] == -1
    for c in CONVENTIONS:
        t = to_dh(chain, c)
        np.testing.assert_allclose(t.to_chain().screw_axes[-1], -chain.screw_axes[-1], atol=1e-12)
        assert_round_trip(chain, t)
    assert round_trip_error(chain) < TOL


def test_table_views():
    import csv
    import io
    import json

    t = to_dh(urdfkin.load("ur5", tip="tool0"))
    d = t.to_dict(degrees=True)
    assert json.loads(json.dumps(d, allow_nan=False))["columns"] == ["θ_j", "d_j", "a_j", "α_j"]
    assert [r["alpha"] for r in d["rows"]] == pytest.approx([90, 0, 0, 90, 90, 0], abs=1e-6)
    rows = list(csv.DictReader(io.StringIO(t.csv())))
    assert [float(r["a"]) for r in rows] == pytest.approx([0, 0.425, 0.39225, 0, 0, 0])
    text = t.markdown(degrees=True)
    assert "| 1 | shoulder_pan_joint | q1 + 180 | 0.089159 | 0 | 90 |" in text and "tool =" in text
