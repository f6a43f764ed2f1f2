"""The urdfkin command: JSON documents (checked against the tutorial and Pinocchio) and error exits."""

import json

import numpy as np
import pinocchio as pin
import pytest

from urdfkin.cli import main
from urdfkin.model.robots import tutorial_urdf_path
from urdfkin.lie.screws import pin_jacobian_to_ours


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *argv):
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    return json.loads(out)


def pinocchio_tool(name, q):
    model = pin.buildModelFromUrdf(str(tutorial_urdf_path(name)))
    data = model.createData()
    fid = model.getFrameId("tool")
    qp = np.zeros(model.nq)
    qp[: len(q)] = q
    pin.framesForwardKinematics(model, data, qp)
    return model, data, fid, qp


def test_info_json_keys_and_pincher_twists(capsys):
    info = run_json(capsys, "info", "pincher")
    for key in ("robot", "base", "tip", "joint_names", "joint_types", "screw_axes", "home", "lower", "upper"):
        assert key in info
    assert info["joint_types"] == "RRRR" and info["tip"] == "tool"
    # §10.5 in meters: ξ̄1 = (0,0,1,0,0,0), ξ̄2 = (1,0,0,0,0,0), ξ̄3 = (1,0,0,0,.105,0), ξ̄4 = (1,0,0,0,.21,0)
    expected = [[0, 0, 1, 0, 0, 0], [1, 0, 0, 0, 0, 0], [1, 0, 0, 0, 0.105, 0], [1, 0, 0, 0, 0.21, 0]]
    np.testing.assert_allclose(info["screw_axes"], expected, atol=1e-12)
    np.testing.assert_allclose(np.array(info["home"])[:3, 3], [0, 0, 0.275], atol=1e-12)
    np.testing.assert_allclose(info["axis_points"][2], [0, 0, 0.105], atol=1e-12)


def test_info_text_runs(capsys):
    code, out, _ = run(capsys, "info", "pincher")
    assert code == 0 and "joint4" in out and "screw axes" in out


def test_fk_planar_3r_figure_5_1(capsys):
    doc = run_json(capsys, "fk", "planar_3r", "-30", "-45", "-90", "--deg")
    np.testing.assert_allclose(doc["planar"][:2], [5.777788, 1.522141], atol=1e-6)
    assert np.isclose(np.degrees(doc["planar"][2]), -75.0)
    _, data, fid, _ = pinocchio_tool("planar_3r", np.radians([-30, -45, -90]))
    np.testing.assert_allclose(doc["pose"], data.oMf[fid].homogeneous, atol=1e-12)


def test_fk_pincher_has_no_planar_pose(capsys):
    doc = run_json(capsys, "fk", "pincher", "-45", "-45", "-45", "0", "--deg")
    assert "planar" not in doc
    s = np.sqrt(0.5)
    reach = (0.21 * np.sin(np.pi / 4) + 0.21 + 0.13) / 2  # §10.5 formula at θ2 = θ3 = −45°, θ4 = 0
    np.testing.assert_allclose(np.array(doc["pose"])[:3, 3], [reach * s, reach * s, 0.105 * s], atol=1e-12)


@pytest.mark.parametrize("frame, ref", [("space", pin.WORLD), ("body", pin.LOCAL), ("world_aligned", pin.LOCAL_WORLD_ALIGNED)])
def test_jacobian_json_matches_pinocchio(capsys, frame, ref):
    q = [0.3, -0.4, 0.5, 0.2]
    doc = run_json(capsys, "jacobian", "pincher", *map(str, q), "--frame", frame)
    assert doc["frame"] == frame
    model, data, fid, qp = pinocchio_tool("pincher", q)
    J = pin_jacobian_to_ours(pin.computeFrameJacobian(model, data, qp, fid, ref))[:, :4]
    np.testing.assert_allclose(doc["jacobian"], J, atol=1e-12)


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["info", "no_such_robot"], "unknown robot"),
        (["fk", "pincher", "1", "2"], "4 joint variables"),
        (["fk", "pincher", "1", "2", "x", "4"], "not a number"),
        (["fk", "pincher", "nan", "0", "0", "0"], "finite"),
        (["jacobian", "pincher", "0", "0", "0", "0", "--frame", "WORLD"], "--frame"),
        (["fk", "pincher", "0", "0", "0", "0", "--tip", "toool"], "toool"),
        (["info", "/nonexistent/robot.urdf"], "robot.urdf"),
        (["frobnicate"], "invalid choice"),
        (["fk"], "required"),
    ],
)
def test_bad_input_exits_2_with_one_line(capsys, argv, fragment):
    code, out, err = run(capsys, *argv)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("urdfkin: error: ")
    assert fragment in lines[0]
    assert "Traceback" not in err


def test_unreadable_file_is_a_clean_error(capsys, tmp_path):
    bad = tmp_path / "broken.urdf"
    bad.write_text("<robot name='x'><link name='a'></robot>")
    code, _, err = run(capsys, "info", str(bad))
    assert code == 2 and err.startswith("urdfkin: error: ") and "broken.urdf" in err


def test_joint_values_may_follow_options(capsys):
    a = run_json(capsys, "fk", "ur5", "--tip", "tool0", "0.1", "-0.2", "0.3", "0", "0", "0")
    b = run_json(capsys, "fk", "ur5", "0.1", "-0.2", "0.3", "0", "0", "0", "--tip", "tool0")
    c = run_json(capsys, "fk", "ur5", "--tip", "tool0", "1e-1", "-2e-1", "0.3", "0", "0", "0")
    np.testing.assert_allclose(a["pose"], b["pose"], atol=0)
    np.testing.assert_allclose(a["pose"], c["pose"], atol=0)


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["analyze", "--samples", "0"], "--samples"),
        (["validate", "pincher", "--seed", "-1"], "--seed"),
        (["validate", "pincher", "--tol", "nan"], "--tol"),
        (["info", "pincher", "--list-tips", "--tip", "tool"], "--list-tips"),
        (["info", "pincher", "stray"], "unrecognized arguments"),
    ],
)
def test_bad_options_exit_2(capsys, argv, fragment):
    code, _, err = run(capsys, *argv)
    assert code == 2 and err.startswith("urdfkin: error: ") and fragment in err


def test_analyze_out_must_be_a_directory(capsys, tmp_path):
    target = tmp_path / "afile"
    target.write_text("")
    code, _, err = run(capsys, "analyze", "--out", str(target))
    assert code == 2 and "--out" in err and "not a directory" in err


def test_values_outside_limits_are_computed_with_a_note(capsys):
    code, out, err = run(capsys, "fk", "pincher", "0", "0", "0", "3", "--json")
    assert code == 0 and json.loads(out)["pose"]
    assert "joint4 = 3 not in" in err


def test_robots_and_version(capsys):
    code, out, _ = run(capsys, "robots")
    assert code == 0 and "pincher" in out and "ur5" in out and "panda" in out
    assert main(["--version"]) == 0
    assert "urdfkin" in capsys.readouterr().out


def test_export_html_and_bad_trajectory(capsys, tmp_path):
    page = tmp_path / "p.html"
    code, out, err = run(capsys, "export-html", "pincher", str(page), "--q", "-45", "-45", "-45", "0", "--deg")
    assert code == 0, err
    assert page.stat().st_size > 0 and str(page) in out
    np.save(tmp_path / "traj.npy", np.zeros((5, 3)))  # wrong width for the 4-joint pincher
    code, _, err = run(capsys, "export-html", "pincher", str(tmp_path / "t.html"), "--trajectory", str(tmp_path / "traj.npy"))
    assert code == 2 and err.startswith("urdfkin: error: ") and "4 joint variables" in err
    assert not (tmp_path / "t.html").exists()


def test_figures_command_writes_pngs(capsys, tmp_path):
    code, out, err = run(capsys, "figures", str(tmp_path), "--only", "5.1")
    assert code == 0, err
    png = tmp_path / "figure_5_1.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code, _, err = run(capsys, "figures", str(tmp_path), "--only", "99.9")
    assert code == 2 and "99.9" in err


def test_trajectory_csv_header_and_exclusive_q(capsys, tmp_path):
    csv = tmp_path / "path.csv"
    csv.write_text("joint1,joint2,joint3,joint4\n0,0,0,0\n0.1,0.2,0.3,0.4\n")
    code, _, err = run(capsys, "export-html", "pincher", str(tmp_path / "a.html"), "--trajectory", str(csv))
    assert code == 0, err
    code, _, err = run(capsys, "export-html", "pincher", str(tmp_path / "b.html"), "--trajectory", str(csv), "--q", "0", "0", "0", "0")
    assert code == 2 and "exclude each other" in err


@pytest.mark.parametrize(
    "extra, fragment",
    [(["--position", "0.3", "nan", "0.2"], "--position: values must be finite"),
     (["--position", "0.3", "0.1", "0.2", "--q0", "0", "0"], "--q0: ur5 has 6 joint variables")],
)
def test_ik_errors_name_the_option(capsys, extra, fragment):
    code, _, err = run(capsys, "ik", "ur5", "--tip", "tool0", *extra)
    assert code == 2 and fragment in err


def test_empty_trajectory_and_huge_samples_are_one_line_errors(capsys, tmp_path):
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    code, _, err = run(capsys, "export-html", "pincher", str(tmp_path / "x.html"), "--trajectory", str(empty))
    assert code == 2 and len(err.strip().splitlines()) == 1 and err.startswith("urdfkin: error: ")
    code, _, err = run(capsys, "validate", "pincher", "--samples", "100000000000")
    assert code == 2 and "at most" in err


def test_debug_is_accepted_after_the_command(capsys):
    code, out, _ = run(capsys, "fk", "pincher", "0", "0", "0", "0", "--debug")
    assert code == 0 and "tip pose" in out


def test_info_says_whether_an_analytic_solver_exists(capsys):
    assert run_json(capsys, "info", "ur5", "--tip", "tool0")["analytic_ik"].startswith("yes: three parallel axes")
    assert run_json(capsys, "info", "scara")["analytic_ik"].startswith("no")
    code, out, _ = run(capsys, "info", "panda", "--tip", "panda_hand")
    assert code == 0 and "analytic IK: with one joint fixed" in out and "panda_joint7" in out
