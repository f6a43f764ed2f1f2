"""validate(): agreement with Pinocchio and yourdfpy, and that a wrong chain is caught."""

import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

import urdfkin
from urdfkin.chain import Chain, Coupling
from urdfkin.errors import InvalidInputError
from urdfkin.model.loading import UrdfChain, load_robot
from urdfkin.lie.screws import pin_jacobian_to_ours
from urdfkin.model.validation import pinocchio_reference, validate, worst_error
from urdfkin.model import yourdfpy_check as yourdfpy_check_module
from urdfkin.model.yourdfpy_check import _max_abs, read_chain, yourdfpy_check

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
    out.loaded = chain.loaded  # what it was loaded from (model, data, source, locked joints), in one object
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


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"samples": "3"}, "samples"),
        ({"samples": 2.7}, "samples"),
        ({"samples": True}, "samples"),
        ({"samples": -1}, "samples"),
        ({"tol": float("nan")}, "tol"),
        ({"tol": float("inf")}, "tol"),
        ({"tol": 0.0}, "tol"),
        ({"tol": "1e-10"}, "tol"),
    ],
)
def test_samples_and_tol_are_checked(kwargs, words):
    with pytest.raises(InvalidInputError, match=words):
        validate("pincher", **kwargs)


def test_numpy_integer_samples_are_accepted():
    assert validate("pincher", samples=np.int64(2), tol=np.float64(1e-9)).samples == 2


@pytest.mark.parametrize("method", ["fk", "jacobian"])
def test_nan_errors_fail_validation(monkeypatch, method):
    """A chain whose FK (or Jacobians) are NaN must not pass: max(0.0, nan) is 0.0 in Python."""
    chain = urdfkin.load("pincher")
    real = getattr(UrdfChain, method)

    def nan_result(self, q, *args, **kwargs):
        return np.full_like(real(self, q, *args, **kwargs), np.nan)

    monkeypatch.setattr(UrdfChain, method, nan_result)
    report = validate(chain, samples=3)
    assert not report.passed
    if method == "fk":
        assert report.fk_position_max_error == np.inf and report.fk_rotation_max_error == np.inf
    else:
        assert report.jacobian_space_max_error == report.jacobian_body_max_error == np.inf
        assert report.jacobian_world_aligned_max_error == np.inf
    assert report.max_error == np.inf
    data = report.to_dict()
    assert data["passed"] is False and data["fk_max_error" if method == "fk" else "jacobian_body_max_error"] is None
    json.dumps(data, allow_nan=False)


def test_worst_error_keeps_nan_as_inf():
    assert worst_error(0.0, np.nan) == np.inf and worst_error(np.array([1e-3, 2e-3])) == 2e-3
    assert worst_error() == 0.0 and worst_error(np.zeros(0), 0.5) == 0.5


def test_yourdfpy_nan_never_agrees():
    assert _max_abs([np.nan], [np.nan]) == np.inf
    assert _max_abs([np.inf, -np.inf], [np.inf, -np.inf]) == 0.0  # unbounded limits do agree



def test_yourdfpy_check_fails_when_both_readings_are_nan(monkeypatch):
    """Both home poses NaN (a Chain refuses NaN, so a stand-in object): no agreement."""
    chain = urdfkin.load(CASES / "axes.urdf")
    reading = read_chain(CASES / "axes.urdf", chain.base, chain.tip)
    reading.home = np.full((4, 4), np.nan)
    monkeypatch.setattr(yourdfpy_check_module, "read_chain", lambda *args, **kwargs: reading)
    fields = ("base", "tip", "factor_names", "joint_names", "screw_axes", "link_homes", "coupling", "lower", "upper")
    stand_in = SimpleNamespace(**{k: getattr(chain, k) for k in fields}, home=np.full((4, 4), np.nan))
    check = yourdfpy_check(stand_in, CASES / "axes.urdf")
    assert not check.passed and check.max_error == np.inf
    assert any("home pose" in p for p in check.problems)


def test_a_name_that_is_both_a_joint_and_a_link_is_the_link_for_yourdfpy_too():
    """name_clash.urdf: link "l2" and joint "l2" (child l3); urdfkin's tip "l2" is the link."""
    report = validate(CASES / "name_clash.urdf", "l2", samples=3)
    assert report.joint_names == ["j1"]
    assert report.passed and not report.yourdfpy_problems, report.to_dict()
    assert read_chain(CASES / "name_clash.urdf", "base_link", "l2").factor_names == ["j1"]


def test_pinocchio_mimic_problem_keeps_the_first_line(monkeypatch):
    real = pin.buildModelFromXML  # open_robot builds from the checked bytes

    def build(xml, *args, mimic=False):
        if mimic:
            raise ValueError("no mimic here\nIn file: some.cpp\nline 12")
        return real(xml, *args)

    monkeypatch.setattr(pin, "buildModelFromXML", build)
    report = validate(CASES / "mimic.urdf", "tool", samples=2)
    assert report.passed and report.pinocchio_mimic is False
    assert report.pinocchio_mimic_problem == "no mimic here"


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
