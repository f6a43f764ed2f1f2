"""urdfkin.cli.ik.cli_solve: what `urdfkin ik` runs (exit codes, JSON keys, degrees, --all)."""

import json
import math

import numpy as np
import pytest

import urdfkin
from urdfkin.errors import InvalidInputError
from urdfkin.cli.ik import cli_solve, format_text

from test_ik_robots import robot

KEYS = {"success", "q", "solutions", "position_error", "rotation_error", "iterations", "method"}


def test_pose_target_from_16_numbers():
    r = robot("ur5")
    T = r.pin_fk(np.array([0.3, -1.0, 1.2, -0.5, 0.8, 0.2]))
    code, payload = cli_solve(r.chain, pose=T.reshape(-1).tolist())
    assert code == 0 and KEYS <= set(payload) and payload["success"]
    np.testing.assert_allclose(r.pin_fk(np.array(payload["q"])), T, atol=1e-6)
    assert payload["solutions"] is None and payload["method"] == "lm"
    json.dumps(payload, allow_nan=False)  # valid JSON: no NaN
    assert "success (lm)" in format_text(payload)


def test_planar_arms_default_to_the_closed_form_with_all_solutions_typed_in_degrees():
    """--deg is how angles are typed and shown; the payload (the JSON) stays in rad, and says so."""
    code, payload = cli_solve(urdfkin.load("planar_3r"), planar=[5, 5, 0], all_solutions=True, degrees=True)
    assert code == 0 and payload["method"] == "closed_form"
    assert payload["units"]["angle"] == "rad" and payload["units"]["q"] == ["rad"] * 3
    np.testing.assert_allclose(np.degrees(payload["solutions"]), [[-63.56884, 74.00758, -100.43874],
                                                                  [10.43874, -74.00758, -26.43116]], atol=1e-5)
    assert payload["q"] in payload["solutions"]
    text = format_text(payload, degrees=True)
    assert "solution 1: -63.5688405 deg, 74.0075787 deg, -100.438738 deg" in text
    code, payload = cli_solve(urdfkin.load("planar_3r"), planar=[5, 5, 90], degrees=True, q0=[0, 0, 0])
    assert code == 0 and payload["method"] == "closed_form" and payload["solutions"] is None
    code, payload = cli_solve(urdfkin.load("planar_3r"), planar=[5, 5, 90], degrees=True, q0=[10, 20, 30],
                              method="lm")
    assert code == 0 and payload["method"] == "lm"
    assert payload["rotation_error"] < 1e-6


def test_no_solution_exits_1_with_the_reason():
    code, payload = cli_solve(urdfkin.load("planar_2r"), position=[5, 5, 0], all_solutions=True)
    assert code == 1 and not payload["success"] and payload["solutions"] == []
    assert "out of reach" in payload["message"]
    json.dumps(payload, allow_nan=False)
    assert "no solution" in format_text(payload)
    code, payload = cli_solve(robot("panda").chain, position=[3, 0, 0])
    assert code == 1 and payload["rotation_error"] is None and payload["iterations"] == 0


def test_bad_input_raises_value_errors():
    chain = robot("ur5").chain
    with pytest.raises(InvalidInputError, match="exactly one target"):
        cli_solve(chain)
    with pytest.raises(InvalidInputError, match="exactly one target"):
        cli_solve(chain, position=[1, 2, 3], planar=[1, 2, 3])
    with pytest.raises(InvalidInputError, match="--pose: expected 16 numbers, got 15"):
        cli_solve(chain, pose=[0.0] * 15)
    with pytest.raises(InvalidInputError, match="--q0: expected 6 numbers"):
        cli_solve(chain, position=[0.3, 0.1, 0.4], q0=[0, 0])
    with pytest.raises(ValueError, match="not a rotation"):
        cli_solve(chain, pose=np.diag([2.0, 1, 1, 1]).reshape(-1).tolist())
    with pytest.raises(ValueError, match="NaN or inf"):
        cli_solve(chain, position=[math.nan, 0, 0])


def test_through_the_urdfkin_command(capsys):
    from urdfkin.cli import main

    assert main(["ik", "planar_3r", "--planar", "5", "5", "0", "--all", "--deg", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["method"] == "closed_form" and len(payload["solutions"]) == 2
    assert main(["ik", "planar_2r", "--position", "5", "5", "0", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["success"] is False
    assert main(["ik", "planar_2r", "--pose", *(["2"] * 16)]) == 2  # not a rotation
    assert "not a rotation" in capsys.readouterr().err
    assert main(["ik", "planar_2r", "--position", "1", "x", "0"]) == 2
    ur5_pose = robot("ur5").pin_fk(np.full(6, 0.4)).reshape(-1)
    assert main(["ik", "ur5", "--tip", "tool0", "--pose", *map(str, ur5_pose), "--q0", *(["20"] * 6), "--deg"]) == 0
    assert "success (lm)" in capsys.readouterr().out


def test_analytic_method_lists_every_solution():
    r = robot("ur5")
    T = r.pin_fk(np.array([0.3, -1.1, 1.2, -0.7, 1.3, 0.4]))
    code, payload = cli_solve(r.chain, pose=T.reshape(-1).tolist(), method="analytic", all_solutions=True)
    assert code == 0 and payload["method"] == "analytic" and payload["n_solutions"] == 8
    assert len(payload["solutions"]) == 8 and payload["solutions_within_limits"] == [True] * 8
    for q in payload["solutions"]:  # Pinocchio's FK of every solution is the target
        np.testing.assert_allclose(r.pin_fk(np.array(q)), T, atol=1e-9)
    text = format_text(payload)
    assert "8 solutions" in text and text.count("solution ") >= 8
    json.dumps(payload, allow_nan=False)
    code, payload = cli_solve(r.chain, pose=T.reshape(-1).tolist(), method="analytic")
    assert code == 0 and payload["solutions"] is None


def test_analytic_fixed_joint_and_its_errors():
    from urdfkin.cli.ik import parse_fixed
    from urdfkin.cli.args import UsageError

    panda = robot("panda").chain
    T = panda.fk(np.array([0.2, -0.3, 0.1, -2.0, 0.3, 1.6, 0.5]))
    fixed = parse_fixed(["panda_joint7=0.5"])
    code, payload = cli_solve(panda, pose=T.reshape(-1).tolist(), method="analytic", fixed=fixed, all_solutions=True)
    assert code == 0 and all(abs(q[6] - 0.5) < 1e-15 for q in payload["solutions"])
    assert parse_fixed(["panda_joint7=90"], degrees=True) == {"panda_joint7": np.pi / 2}
    with pytest.raises(UsageError, match="expected NAME=VALUE"):
        parse_fixed(["panda_joint7"])
    with pytest.raises(InvalidInputError, match="fixed=\\{name: value\\}"):
        cli_solve(panda, pose=T.reshape(-1).tolist(), method="analytic")


def test_fixed_option_repeats_and_stands_anywhere(capsys):
    """`--fixed NAME=VALUE` takes one joint per option: repeated, every one is held (a second one was once
    dropped silently); before the robot name it does not swallow it; a joint given twice is refused."""
    from urdfkin.cli import main

    T = robot("panda").chain.fk(np.array([0.2, -0.3, 0.1, -2.0, 0.3, 1.6, 0.5]))
    pose = ["--pose", *map(repr, T.reshape(-1).tolist())]
    base = ["--tip", "panda_hand", *pose, "--method", "analytic", "--json"]
    assert main(["ik", "--fixed", "panda_joint7=0.5", "panda", *base]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["success"] and abs(out["q"][6] - 0.5) < 1e-15
    assert main(["ik", "panda", *base, "--fixed", "panda_joint7=0.5", "--fixed", "panda_joint6=1.6"]) != 0
    err = capsys.readouterr().err
    assert "no known decomposition for panda (5R" in err and "Traceback" not in err  # both held: a 5R arm
    assert main(["ik", "panda", *base, "--fixed", "panda_joint7=0.5", "--fixed", "panda_joint7=0.4"]) != 0
    assert "joint 'panda_joint7' given twice" in capsys.readouterr().err
    no_method = [a for a in base if a not in ("--method", "analytic")]
    assert main(["ik", "panda", *no_method, "--fixed", "panda_joint7=0.5"]) == 0  # --fixed implies analytic
    assert json.loads(capsys.readouterr().out)["method"] == "analytic"


def test_analytic_errors_name_the_joint_and_what_works():
    from urdfkin import ik

    panda, ur5 = robot("panda").chain, robot("ur5").chain
    T = panda.fk(np.array([0.2, -0.3, 0.1, -2.0, 0.3, 1.6, 0.5]))
    with pytest.raises(InvalidInputError, match="the value of 'panda_joint7' must be a number, got 'a'"):
        ik.solve(panda, T, method="analytic", fixed={"panda_joint7": "a"})
    with pytest.raises(InvalidInputError, match="fixing one of panda_joint4, panda_joint6, panda_joint7 instead"):
        ik.solve(panda, T, method="analytic", fixed={"panda_joint1": 0.3})
    with pytest.raises(InvalidInputError, match="^q0: "):
        ik.AnalyticIK(ur5).solutions(ur5.fk(np.zeros(6)), q0=[0.0, 0.0])
    with pytest.raises(InvalidInputError, match="6 decimals or more"):
        ik.solve(ur5, np.round(ur5.fk(np.full(6, 0.3)), 4), method="analytic")


def test_a_printed_pose_pastes_back_as_a_target(capsys):
    """`urdfkin fk` prints the pose to 6 decimals: its 16 numbers, given to `urdfkin ik --pose`, pass the
    target check and are solved (at 4 decimals the rotation failed it by 5e-5)."""
    from urdfkin.cli import main

    q = ["0.1", "0.2", "0.3", "0.4", "0.5", "0.6"]
    assert main(["fk", "ur5", "--tip", "tool0", *q]) == 0
    numbers = capsys.readouterr().out.split("\n", 1)[1].split()
    assert len(numbers) == 16
    assert main(["ik", "ur5", "--tip", "tool0", "--pose", *numbers, "--method", "analytic", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["success"] and np.max(np.abs(np.array(out["q"]) - np.array(q, dtype=float))) < 1e-4


def test_exponent_negatives_after_options_and_the_q0_limits_note_in_degrees(capsys):
    """`--planar 5 -1e-3 0` and `--q0 -1e-3 ...` (numbers as numpy prints them) are values, not options
    (argparse's own pattern stopped at them: "expected 3 arguments"); with --deg the limits note on --q0
    compares degrees converted to radians (-63° was "outside [-3.14159, 3.14159] rad")."""
    from urdfkin.cli import main

    assert main(["ik", "planar_3r", "--planar", "5", "-1e-3", "0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["success"]
    assert main(["ik", "ur5", "--tip", "tool0", "--position", "0.3", "-2e-1", "0.4", "--q0", "-1e-3", "0", "0", "0",
                 "0", "0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["success"]
    assert main(["ik", "planar_3r", "--planar", "5", "5", "0", "--deg", "--q0", "-63", "74", "-100"]) == 0
    assert "outside the joint limits" not in capsys.readouterr().err
    assert main(["ik", "planar_3r", "--planar", "5", "5", "0", "--deg", "--q0", "-263", "74", "-100"]) == 0
    assert "joint1 = -4.59022 not in" in capsys.readouterr().err  # -263° in rad: outside ±π
