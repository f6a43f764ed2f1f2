"""validate(): agreement with Pinocchio and yourdfpy, and that a wrong chain is caught."""

import json
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import urdfkin
from urdfkin.chain import Chain, Coupling
from urdfkin.errors import InvalidInputError
from urdfkin.loading import UrdfChain, load_robot
from urdfkin.screws import pin_jacobian_to_ours
from urdfkin.validation import pinocchio_reference, validate
from urdfkin.yourdfpy_check import read_chain, yourdfpy_check

CASES = Path(__file__).parent / "urdf_cases"
TOL = 1e-10
CLI_KEYS = {"robot", "tip", "samples", "fk_max_error", "jacobian_space_max_error", "jacobian_body_max_error",
            "jacobian_world_aligned_max_error", "yourdfpy_max_error", "passed"}


@pytest.mark.parametrize(
    "robot, tip, base, locked",
    [
        ("pincher", None, None, None),
        ("pincher", "finger_right", None, None),             # a mimic joint whose leader is off the path
        (CASES / "axes.urdf", None, None, None),
        (CASES / "mimic.urdf", "tool", None, None),
        (CASES / "mimic.urdf", "finger_b", None, None),
        (CASES / "mimic.urdf", "tool", "l2", None),          # j1, j2 above the base move it in the world
        (CASES / "mimic.urdf", "finger_b", None, {"finger_a_joint": 0.2}),
        (CASES / "floating_root.urdf", None, None, None),    # the floating joint moves the base
        (CASES / "mimic_order.urdf", "tip_follower", None, None),
        ("ur5", "tool0", "shoulder_link", None),
    ],
)
def test_chains_agree_with_pinocchio_and_yourdfpy(robot, tip, base, locked):
    report = validate(robot, tip, base=base, locked=locked, samples=10, seed=3)
    assert report.passed, report.to_dict()
    assert report.max_error < TOL
    assert report.samples == 10


def test_json_has_the_cli_keys_and_is_strict_json():
    data = validate("pincher", samples=5).to_dict()
    assert CLI_KEYS <= set(data)
    assert data["robot"] == "pincher" and data["tip"] == "tool" and data["passed"] is True
    json.dumps(data, allow_nan=False)


def test_mimic_support_is_reported():
    assert validate(CASES / "mimic.urdf", "tool", samples=2).pinocchio_mimic is True
    report = validate(CASES / "mimic_order.urdf", "tip_follower", samples=2)
    assert report.pinocchio_mimic is False and "kinematic tree" in report.pinocchio_mimic_problem
    assert validate(CASES / "axes.urdf", samples=2).pinocchio_mimic is None


def _copy(chain, **changes):
    """A UrdfChain like ``chain`` with some constructor arguments changed."""
    args = dict(screw_axes=chain.screw_axes, home=chain.home, joint_names=chain.joint_names,
                joint_types=chain.joint_types, lower=chain.lower, upper=chain.upper, name=chain.name,
                base=chain.base, tip=chain.tip, link_names=chain.link_names, link_homes=chain.link_homes,
                continuous=chain.continuous, coupling=chain.coupling, factor_names=chain.factor_names)
    args.update(changes)
    out = UrdfChain(**{k: v for k, v in args.items() if k not in ("screw_axes", "home")},
                    screw_axes=args["screw_axes"], home=args["home"])
    out.source, out.locked, out.ignore_broken_mimic = chain.source, chain.locked, chain.ignore_broken_mimic
    return out


def test_validate_accepts_a_chain_from_load():
    chain = urdfkin.load(CASES / "mimic.urdf", tip="tool", locked={"j3": 0.1})
    assert validate(chain, samples=5).passed


def test_a_wrong_screw_axis_is_caught_by_pinocchio_and_yourdfpy():
    chain = urdfkin.load("pincher")
    S = chain.screw_axes.copy()
    S[2, 4] += 1e-6  # move joint 3's axis by a micrometre
    report = validate(_copy(chain, screw_axes=S), samples=5)
    assert not report.passed
    assert report.fk_position_max_error > 1e-8 and report.jacobian_space_max_error > 1e-8
    assert any("screw axes" in p for p in report.yourdfpy_problems)


def test_a_wrong_mimic_multiplier_is_caught():
    chain = urdfkin.load(CASES / "mimic.urdf", tip="tool")
    c = chain.coupling
    wrong = Coupling(c.variable_index, c.multiplier * np.array([1, 1.01, 1, 1]), c.offset)
    report = validate(_copy(chain, coupling=wrong), samples=5)
    assert not report.passed and report.jacobian_body_max_error > 1e-6
    assert any("mimic multipliers" in p for p in report.yourdfpy_problems)


def test_a_wrong_home_is_caught():
    chain = urdfkin.load(CASES / "axes.urdf")
    M = chain.home.copy()
    M[0, 3] += 1e-7
    report = validate(_copy(chain, home=M), samples=3)
    # the tip moves by P(q)·(1e-7, 0, 0): a rotated 1e-7 shift, largest component at most 1e-7
    assert not report.passed and 1e-8 < report.fk_position_max_error <= 1e-7 + 1e-15
    assert any("home pose" in p for p in report.yourdfpy_problems)


def test_base_transform_of_the_jacobians_by_hand():
    """The reference for a non-root base, rebuilt here from Pinocchio's WORLD/LOCAL Jacobians by hand."""
    loaded = load_robot(CASES / "mimic.urdf", "tool", base="l2")
    rng = np.random.default_rng(7)
    q = loaded.chain.sample(1, rng)[0]
    qp = loaded.pinocchio_q(q, loaded.random_background(rng))
    model, data = loaded.model, loaded.model.createData()
    pin.framesForwardKinematics(model, data, qp)
    oMb = data.oMf[model.getFrameId("l2")]
    tip = model.getFrameId("tool")
    cols = [model.joints[model.getJointId(n)].idx_v for n in loaded.chain.joint_names]
    J_world = pin.computeFrameJacobian(model, data, qp, tip, pin.ReferenceFrame.WORLD)[:, cols]
    J_space = pin_jacobian_to_ours(oMb.actInv(pin.Motion(J_world[:, 0])).vector[:, None])
    ref = pinocchio_reference(loaded, qp)
    np.testing.assert_allclose(ref["space"][:, :1], J_space, atol=1e-12)
    np.testing.assert_allclose(ref["space"], loaded.chain.jacobian(q, "space"), atol=1e-12)
    T = oMb.inverse() * data.oMf[tip]
    np.testing.assert_allclose(loaded.chain.fk(q), T.homogeneous, atol=1e-12)


def test_bad_arguments():
    plain = Chain(np.array([[0, 0, 1, 0, 0, 0.0]]), np.eye(4))
    with pytest.raises(InvalidInputError, match="does not come from a URDF"):
        validate(plain)
    with pytest.raises(InvalidInputError, match="samples"):
        validate("pincher", samples=0)
    with pytest.raises(InvalidInputError, match="tip"):
        validate(urdfkin.load("pincher"), tip="tool")


def test_yourdfpy_reading_is_its_own():
    """yourdfpy's un-normalised axes give the same unit twists as the chain, and a mismatch is reported."""
    r = read_chain(CASES / "axes.urdf", "base_link", "tool")
    assert r.factor_names == ["j_neg", "j_unaligned", "j_scaled", "j_cont", "j_pris", "j_pris_un"]
    np.testing.assert_allclose(np.linalg.norm(r.screw_axes[:4, :3], axis=1), 1.0)
    other = urdfkin.load(CASES / "axes.urdf", base="l1")
    check = yourdfpy_check(other, CASES / "axes.urdf")
    assert check.passed  # same base and tip as the chain: l1 → tool
    wrong = _copy(other, joint_names=["a", "b", "c", "d", "e"])
    assert any("joint variables" in p for p in yourdfpy_check(wrong, CASES / "axes.urdf").problems)
