"""Conversion Pinocchio model → Chain on hand-written URDFs (tests/urdf_cases/), with expected values
derived by hand (axes.urdf) or computed by Pinocchio inside the test."""

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import urdfkin
from urdfkin.model import convert, intake
from urdfkin.errors import (
    AmbiguousTipError,
    ChainError,
    InvalidInputError,
    MissingLimitError,
    UnknownFrameError,
    UnsupportedJointError,
)
from urdfkin.model.loading import UrdfChain, load_robot, open_robot
from urdfkin.lie.screws import pin_jacobian_to_ours

CASES = Path(__file__).parent / "urdf_cases"
AXES, MIMIC = CASES / "axes.urdf", CASES / "mimic.urdf"
R2 = np.sqrt(0.5)


def pin_world_pose_and_jacobian(path, tip, q, mimic=False):
    """Pinocchio's own T_world_tip and WORLD Jacobian (ours: rows (ω; v)) at Pinocchio q."""
    model = pin.buildModelFromUrdf(str(path), mimic=mimic)
    data = model.createData()
    fid = model.getFrameId(tip)
    pin.framesForwardKinematics(model, data, q)
    J = pin.computeFrameJacobian(model, data, q, fid, pin.ReferenceFrame.WORLD)
    return model, data.oMf[fid].homogeneous, pin_jacobian_to_ours(J)


# ----------------------------------------------------------------------------------------- axes


def test_axes_screw_axes_derived_by_hand():
    chain = urdfkin.load(AXES)
    expected = np.array([
        [0, 0, -1, 0, 0, 0],                               # negative axis through (0, 0, 0.1): v = p × ω = 0
        [-R2, R2, 0, -0.1 * R2, -0.1 * R2, 0.2 * R2],      # Rz(90°)(1,1,0)/√2 through (0.2, 0, 0.1)
        [0, 0, 1, 0, 0.1, 0],                              # (0 0 2) normalised, through (-0.1, 0, 0.1)
        [1, 0, 0, 0, 0.3, 0],                              # Rz(90°)(0,-1,0) = x, through (-0.1, 0, 0.3)
        [0, 0, 0, -1, 0, 0],                               # prismatic Rz(90°) y = -x
        [0, 0, 0, 0.8, 0, 0.6],                            # Rz(90°) Rx(90°) (0, .6, .8) = (.8, 0, .6)
    ])
    np.testing.assert_allclose(chain.screw_axes, expected, atol=1e-12)
    R_home = np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0]])    # Rz(90°) Rx(90°)
    np.testing.assert_allclose(chain.home[:3, :3], R_home, atol=1e-12)
    np.testing.assert_allclose(chain.home[:3, 3], [-0.05, 0.1, 0.3], atol=1e-12)
    assert chain.joint_names == ["j_neg", "j_unaligned", "j_scaled", "j_cont", "j_pris", "j_pris_un"]
    assert chain.joint_types == "RRRRPP"
    assert chain.continuous.tolist() == [False, False, False, True, False, False]
    np.testing.assert_array_equal(chain.lower, [-1, -2, -1.5, -np.inf, 0, -0.1])
    np.testing.assert_array_equal(chain.upper, [1, 2, 1.5, np.inf, 0.3, 0.1])
    assert (chain.base, chain.tip) == ("base_link", "tool")
    assert chain.link_names == ["l1", "l2", "l3", "l4", "l5", "l6"]


def test_continuous_angle_beyond_pi_matches_pinocchio_cos_sin():
    loaded = load_robot(AXES)
    q = np.array([0.3, -0.7, 1.1, 4.0, 0.2, -0.05])  # j_cont at 4 rad, past π
    qp = loaded.pinocchio_q(q)
    model = loaded.model
    j = model.joints[model.getJointId("j_cont")]
    assert (j.nq, j.nv) == (2, 1)
    np.testing.assert_allclose(qp[j.idx_q:j.idx_q + 2], [np.cos(4.0), np.sin(4.0)])
    # Pinocchio's configuration written by hand, independently of pinocchio_q
    q_hand = pin.neutral(model)
    for name, value in zip(loaded.chain.joint_names, q):
        jm = model.joints[model.getJointId(name)]
        if jm.nq == 2:
            q_hand[jm.idx_q:jm.idx_q + 2] = np.cos(value), np.sin(value)
        else:
            q_hand[jm.idx_q] = value
    _, T, J = pin_world_pose_and_jacobian(AXES, "tool", q_hand)
    np.testing.assert_allclose(loaded.chain.fk(q), T, atol=1e-12)
    np.testing.assert_allclose(loaded.chain.jacobian(q, "space"), J, atol=1e-12)


def test_tip_may_be_a_joint_name():
    by_joint = urdfkin.load(AXES, tip="tool_joint")
    by_link = urdfkin.load(AXES, tip="tool")
    np.testing.assert_array_equal(by_joint.home, by_link.home)
    assert by_joint.tip == "tool_joint"


def test_chain_from_an_inner_base_has_only_the_joints_below_it():
    chain = urdfkin.load(AXES, base="l3", tip="l5")
    assert chain.joint_names == ["j_cont", "j_pris"]
    # in l3 coordinates: l3's frame is base_link's turned 90° about z at (-0.1, 0, 0.1)
    np.testing.assert_allclose(chain.screw_axes, [[0, -1, 0, 0.2, 0, 0], [0, 0, 0, 0, 1, 0]], atol=1e-12)


# ----------------------------------------------------------------------------------------- mimic


def test_mimic_coupling_and_pinocchio_with_mimic_support():
    chain = urdfkin.load(MIMIC, tip="tool")
    assert chain.joint_names == ["j1", "j3"]
    assert chain.factor_names == ["j1", "j2", "j3", "j4"]
    np.testing.assert_array_equal(chain.coupling.variable_index, [0, 0, 1, 1])
    np.testing.assert_array_equal(chain.coupling.multiplier, [1, -0.5, 1, 2])
    np.testing.assert_array_equal(chain.coupling.offset, [0, 0.2, 0, 0.01])
    assert chain.joint_types == "RP"
    q = np.array([0.7, 0.15])
    model = pin.buildModelFromUrdf(str(MIMIC), mimic=True)
    qp = pin.neutral(model)
    qp[model.joints[model.getJointId("j1")].idx_q] = 0.7
    qp[model.joints[model.getJointId("j3")].idx_q] = 0.15
    _, T, J = pin_world_pose_and_jacobian(MIMIC, "tool", qp, mimic=True)
    cols = [model.joints[model.getJointId(n)].idx_v for n in ("j1", "j3")]
    np.testing.assert_allclose(chain.fk(q), T, atol=1e-12)
    np.testing.assert_allclose(chain.jacobian(q, "space"), J[:, cols], atol=1e-12)


def test_mimic_follower_on_the_path_with_its_leader_off_it():
    chain = urdfkin.load(MIMIC, tip="finger_b")
    assert chain.joint_names == ["j1", "finger_a_joint"]
    assert chain.factor_names == ["j1", "finger_b_joint"]
    np.testing.assert_array_equal(chain.coupling.multiplier, [1, 1.5])
    np.testing.assert_array_equal(chain.lower, [-1, 0])  # the leader's limits
    # by hand: j1 about z through the origin, finger_b_joint about x through (-0.05, 0, 0.15)
    np.testing.assert_allclose(chain.screw_axes, [[0, 0, 1, 0, 0, 0], [1, 0, 0, 0, 0.15, 0]], atol=1e-12)


def test_locked_leader_holds_its_followers():
    chain = urdfkin.load(MIMIC, tip="finger_b", locked={"finger_a_joint": 0.3})
    assert chain.joint_names == ["j1"] and chain.n == 1
    model = pin.buildModelFromUrdf(str(MIMIC), mimic=True)
    qp = pin.neutral(model)
    qp[model.joints[model.getJointId("j1")].idx_q] = -0.4
    qp[model.joints[model.getJointId("finger_a_joint")].idx_q] = 0.3
    _, T, _ = pin_world_pose_and_jacobian(MIMIC, "finger_b", qp, mimic=True)
    np.testing.assert_allclose(chain.fk([-0.4]), T, atol=1e-12)
    assert chain.locked == {"finger_a_joint": 0.3}


def test_locked_joint_on_the_path():
    chain = urdfkin.load(MIMIC, tip="tool", locked={"j3": 0.1})
    assert chain.joint_names == ["j1"] and chain.factor_names == ["j1", "j2"]
    model = pin.buildModelFromUrdf(str(MIMIC), mimic=True)
    qp = pin.neutral(model)
    qp[model.joints[model.getJointId("j1")].idx_q] = 0.5
    qp[model.joints[model.getJointId("j3")].idx_q] = 0.1
    _, T, _ = pin_world_pose_and_jacobian(MIMIC, "tool", qp, mimic=True)
    np.testing.assert_allclose(chain.fk([0.5]), T, atol=1e-12)


@pytest.mark.parametrize(
    "locked, error, words",
    [
        ({"j33": 0.1}, UnknownFrameError, "no joint named 'j33'"),
        ({"j2": 0.1}, InvalidInputError, "lock its leader"),
        ({"j3": 0.9}, InvalidInputError, "outside its limits"),
        ({"tool_joint": 0.0}, InvalidInputError, "fixed"),
        ({"j1": float("nan")}, InvalidInputError, "outside its limits"),
    ],
)
def test_bad_locked(locked, error, words):
    with pytest.raises(error, match=words):
        urdfkin.load(MIMIC, tip="tool", locked=locked)


def test_pinocchio_without_mimic_support_is_noted():
    robot = open_robot(CASES / "mimic_order.urdf")
    assert robot.check_mimic is False
    assert "not in the kinematic tree" in robot.check_mimic_problem
    chain = robot.chain("tip_follower").chain
    assert chain.joint_names == ["shoulder", "z_leader"]
    np.testing.assert_array_equal(chain.coupling.multiplier, [1, -1.5])
    np.testing.assert_array_equal(chain.coupling.offset, [0, 0.25])


# ----------------------------------------------------------------------------------------- trees, bases, tips


def test_several_leaves_without_tip_lists_the_candidates():
    with pytest.raises(AmbiguousTipError) as err:
        urdfkin.load(MIMIC)
    assert err.value.candidates == ["tool", "finger_a", "finger_b"]
    assert "tool, finger_a, finger_b" in str(err.value) and "mimic" in str(err.value)
    assert urdfkin.list_tips(MIMIC) == ["tool", "finger_a", "finger_b"]
    assert urdfkin.list_tips(MIMIC, base="l2") == ["tool"]


def test_tutorial_arm_defaults_to_its_tool():
    chain = urdfkin.load("pincher")
    assert chain.tip == "tool" and chain.joint_names == ["joint1", "joint2", "joint3", "joint4"]
    # errata: q = (-45°, -45°, -45°, 0) puts the tool at (24.4246·√½, 24.4246·√½, 10.5·√½) cm
    T = chain.fk(np.radians([-45, -45, -45, 0]))
    np.testing.assert_allclose(T[:3, 3], [0.244246 * R2, 0.244246 * R2, 0.105 * R2], atol=1e-6)
    np.testing.assert_allclose(T[:3, :3], [[R2, 0, R2], [-R2, 0, R2], [0, -1, 0]], atol=1e-12)


def test_floating_root_joint_is_not_part_of_the_chain():
    chain = urdfkin.load(CASES / "floating_root.urdf")
    assert chain.base == "base" and chain.joint_names == ["j1", "j2"]
    np.testing.assert_allclose(chain.home[:3, 3], [0.3, 0, 0.1], atol=1e-12)
    np.testing.assert_allclose(chain.screw_axes, [[0, 0, 1, 0, 0, 0], [0, 1, 0, -0.1, 0, 0.3]], atol=1e-12)
    with pytest.raises(UnsupportedJointError) as err:
        urdfkin.load(CASES / "floating_root.urdf", base="world")
    assert err.value.joint == "float"


@pytest.mark.parametrize("kind", ["floating", "planar"])
def test_multi_dof_joint_inside_the_chain_is_refused(kind):
    path = CASES / f"{kind}_inside.urdf"
    with pytest.raises(UnsupportedJointError) as err:
        urdfkin.load(path)
    assert err.value.joint == "middle" and err.value.robot == f"{kind}_inside"
    assert kind in str(err.value) and "base='l2'" in str(err.value)
    assert urdfkin.load(path, base="l2").joint_names == ["j2"]


def test_base_that_is_not_an_ancestor_of_the_tip():
    with pytest.raises(ChainError, match="not an ancestor"):
        urdfkin.load(MIMIC, base="finger_a", tip="tool")


def test_mimic_leader_above_the_base_is_refused():
    with pytest.raises(ChainError, match="j1"):
        urdfkin.load(MIMIC, base="l1", tip="l2")


def test_unknown_tip_names_the_nearest_frames():
    with pytest.raises(UnknownFrameError) as err:
        urdfkin.load(MIMIC, tip="toool")
    assert err.value.frame == "toool" and "tool" in err.value.valid
    assert "nearest: tool" in str(err.value)


def test_intake_refuses_before_pinocchio_sees_the_file(tmp_path, monkeypatch):
    bad = tmp_path / "no_limit.urdf"
    bad.write_text(
        '<robot name="r"><link name="a"/><link name="b"/>'
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>'
    )

    def pinocchio_must_not_run(*args, **kwargs):
        raise AssertionError("Pinocchio was handed a file intake refuses")

    for name in ("buildModelFromUrdf", "buildModelFromXML"):
        monkeypatch.setattr(pin, name, pinocchio_must_not_run)
    with pytest.raises(MissingLimitError):
        urdfkin.load(bad)


def test_load_returns_a_urdf_chain_that_knows_its_source():
    chain = urdfkin.load(MIMIC, tip="tool", locked={"j3": 0.05})
    assert isinstance(chain, UrdfChain) and isinstance(chain, urdfkin.Chain)
    assert chain.source.urdf_path == MIMIC.resolve() and chain.locked == {"j3": 0.05}


def test_plan_reads_the_urdf_tree_only():
    doc = intake.read_urdf(MIMIC)
    plan = convert.plan_chain(doc, "mimic", "base_link", "tool", {"j3": 0.1})
    assert [j.name for j in plan.path] == ["j1", "j2", "j3", "j4", "tool_joint"]
    assert plan.factors == ("j1", "j2") and plan.variables == ("j1",)
    assert plan.held == pytest.approx({"j3": 0.1, "j4": 2 * 0.1 + 0.01})


# ----------------------------------------------------------------------------------------- review fixes


def test_fallback_mimic_with_a_continuous_leader_beyond_pi():
    """Without Pinocchio mimic support the follower is 0.5 · q_leader + 0.3 with q_leader the chain's own
    4 rad, not the angle read back from (cos, sin) (4 − 2π)."""
    path = CASES / "mimic_continuous.urdf"
    loaded = load_robot(path, "tip_follower")
    assert loaded.robot.check_mimic is False
    assert loaded.chain.joint_names == ["shoulder", "z_leader"]
    q = np.array([0.1, 4.0])
    model = pin.buildModelFromUrdf(str(path))  # every joint its own variable
    qp = pin.neutral(model)
    qp[model.joints[model.getJointId("shoulder")].idx_q] = 0.1
    i = model.joints[model.getJointId("z_leader")].idx_q
    qp[i:i + 2] = np.cos(4.0), np.sin(4.0)
    qp[model.joints[model.getJointId("a_follower")].idx_q] = 0.5 * 4.0 + 0.3  # set by hand
    np.testing.assert_allclose(loaded.pinocchio_q(q), qp, atol=1e-15)
    data = model.createData()
    pin.framesForwardKinematics(model, data, qp)
    T_world_tip = data.oMf[model.getFrameId("tip_follower")].homogeneous
    np.testing.assert_allclose(loaded.chain.fk(q), T_world_tip, atol=1e-12)  # base_link is the world here


def test_runtime_error_from_the_mimic_build_falls_back(monkeypatch):
    real = pin.buildModelFromXML  # open_robot builds from intake's checked bytes

    def build(xml, *args, mimic=False):
        if mimic:
            raise RuntimeError("mimic build failed\n  at some C++ frame")
        return real(xml, *args)

    monkeypatch.setattr(pin, "buildModelFromXML", build)
    robot = open_robot(MIMIC)
    assert robot.check_mimic is False and "mimic build failed" in robot.check_mimic_problem
    assert urdfkin.validate(robot.chain("tool"), samples=3).passed  # the fallback writes the followers


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"tip": 5}, "tip"),
        ({"tip": "tool", "base": ["base_link"]}, "base"),
        ({"tip": "tool", "locked": "j1"}, "locked"),
        ({"tip": "tool", "locked": 5}, "locked"),
        ({"tip": "tool", "locked": {"j1": "0.1"}}, "not a number"),
        ({"tip": "tool", "locked": {"j1": True}}, "not a number"),
        ({"tip": "tool", "locked": {"j1": None}}, "not a number"),
        ({"tip": "tool", "locked": {1: 0.1}}, "joint names"),
    ],
)
def test_argument_types_are_checked(kwargs, words):
    with pytest.raises(InvalidInputError, match=words):
        urdfkin.load(MIMIC, **kwargs)


@pytest.mark.parametrize("value", [0, np.float64(0.1), 0.1, np.int64(0)])
def test_numpy_and_integer_lock_values_are_accepted(value):
    chain = urdfkin.load(MIMIC, tip="tool", locked={"j3": value})
    assert chain.joint_names == ["j1"] and chain.locked == {"j3": float(value)}


def test_unknown_locked_joint_says_so():
    with pytest.raises(UnknownFrameError, match=r"no joint named 'j33' to lock \(nearest: .*j3"):
        urdfkin.load(MIMIC, tip="tool", locked={"j33": 0.1})


@pytest.mark.parametrize(
    "robot, tip, base, locked",
    [
        (MIMIC, "tool", "tool", None),            # base = tip
        (MIMIC, "tool", "l4", None),              # only the fixed tool joint between them
        (MIMIC, "l3", "l2", {"j3": 0.1}),         # the only joint is locked
        ("ur5", "world", None, None),             # ur5's root
    ],
)
def test_chain_without_moving_joint_is_refused(robot, tip, base, locked):
    with pytest.raises(ChainError, match="has no moving joint"):
        urdfkin.load(robot, tip, base=base, locked=locked)


def test_floating_joint_refusal_does_not_suggest_the_tip_as_base():
    with pytest.raises(UnsupportedJointError) as err:
        urdfkin.load(CASES / "floating_root.urdf", "base", base="world")
    assert "base='base'" not in str(err.value) and "no joint below it moves" in str(err.value)
    with pytest.raises(UnsupportedJointError, match="base='base'"):  # j1, j2 below it: a real suggestion
        urdfkin.load(CASES / "floating_root.urdf", "tool", base="world")
