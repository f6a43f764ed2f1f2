"""The urdfkin command for a new user: usage, help, units in text and JSON, the planar J(q), bench size."""

import argparse
import json
import math

import numpy as np
import pytest

from urdfkin.cli import COMMAND_MODULES, build_parser, main
from urdfkin.ik.settings import METHODS


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _commands():
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices


def test_bare_urdfkin_prints_the_usage_and_every_command(capsys):
    code, out, err = run(capsys)
    assert code == 2 and out == ""
    assert err.startswith("usage: urdfkin")
    assert "required" not in err
    for name in _commands():
        assert f"\n    {name}" in err, name
    assert len(_commands()) >= len(COMMAND_MODULES)


def test_every_option_has_help_text():
    missing = []
    for name, parser in [("urdfkin", build_parser())] + list(_commands().items()):
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                continue
            if not action.help or action.help == argparse.SUPPRESS:
                missing.append(f"{name} {'/'.join(action.option_strings) or action.dest}")
    assert missing == []


def test_method_lists_its_choices(capsys):
    code, out, _ = run(capsys, "ik", "--help")
    assert code == 0
    text = " ".join(out.split())
    assert "solver: " + ", ".join(METHODS) in text
    code, _, err = run(capsys, "ik", "planar_2r", "--position", "1", "1", "0", "--method", "gauss")
    assert code == 2 and "invalid choice: 'gauss'" in err and "'closed_form'" in err


def test_prismatic_joints_are_in_metres_everywhere(capsys):
    """The scara's joint4 is prismatic (urdf/scara.urdf): its values are m, never rad."""
    code, out, _ = run(capsys, "info", "scara")
    table = out.split("\n\n")[1].splitlines()  # the joints table (after the robot/chain/family lines)
    rows = {line.split()[0]: line.split() for line in table[1:]}
    assert rows["joint4"][1] == "P" and rows["joint4"][-1] == "m" and rows["joint1"][-1] == "rad"
    code, out, err = run(capsys, "ik", "scara", "--position", "0.3", "0.2", "0.1")
    assert code == 0, err
    assert "joint4=0.15 m" in out and "joint1=" in out and "[rad]" not in out
    code, out, _ = run(capsys, "ik", "scara", "--position", "0.3", "0.2", "0.1", "--deg")
    assert "joint4=0.15 m" in out and " deg" in out
    code, out, _ = run(capsys, "jacobian", "scara", "0", "0", "0", "0.1")
    assert "joint4 [m]" in out and "joint1 [rad]" in out
    code, _, err = run(capsys, "fk", "scara", "0", "0", "0", "0.5")
    assert "joint4 = 0.5 not in [0, 0.2] m" in err
    doc = json.loads(run(capsys, "info", "scara", "--json")[1])
    assert doc["units"]["q"] == ["rad", "rad", "rad", "m"]


def test_text_labels_the_unit_of_theta_and_never_prints_minus_zero(capsys):
    code, out, _ = run(capsys, "fk", "planar_3r", "-30", "-45", "-90", "--deg")
    assert "(5.777788 m, 1.522141 m, θ = -75.000000 deg)" in out
    code, out, _ = run(capsys, "fk", "planar_3r", "-30", "-45", "-90")
    assert "θ = " in out and out.rstrip().endswith(" rad)")
    code, out, _ = run(capsys, "fk", "planar_3r", "180", "0", "0", "--deg")  # x = −3.5 sin 180° ... = −0.0
    assert "-0.000000" not in out and "(0.000000 m, -9.500000 m" in out
    code, out, _ = run(capsys, "ik", "scara", "--position", "0.3", "0.2", "0.1")
    assert "e-1" not in out.splitlines()[1] and "-0 " not in out  # joint3 = 1.3e-16 is 0 rad


def test_json_is_in_si_units_and_says_so(capsys):
    for argv in (["info", "pincher"], ["fk", "planar_3r", "-30", "-45", "-90", "--deg"],
                 ["jacobian", "pincher", "0", "0", "0", "0", "--deg"], ["validate", "planar_2r", "--samples", "2"],
                 ["ik", "planar_3r", "--planar", "5", "5", "0", "--deg"]):
        code, out, err = run(capsys, *argv, "--json")
        assert code == 0, (argv, err)
        doc = json.loads(out)
        assert doc["units"]["length"] == "m" and doc["units"]["angle"] == "rad", argv
    fk = json.loads(run(capsys, "fk", "planar_3r", "-30", "-45", "-90", "--deg", "--json")[1])
    assert fk["planar"][2] == pytest.approx(math.radians(-75))  # typed in degrees, written in rad
    ik = json.loads(run(capsys, "ik", "planar_3r", "--planar", "5", "5", "0", "--deg", "--all", "--json")[1])
    np.testing.assert_allclose(np.degrees(ik["solutions"][0]), [-63.56884, 74.00758, -100.43874], atol=1e-5)


def _errata_3r_pose(q):
    """The errata's FK of the tutorial's planar 3R arm: (x, y, θ)."""
    a, b, c = q[0], q[0] + q[1], q[0] + q[1] + q[2]
    return np.array([-3.5 * math.sin(a) - 3.5 * math.sin(b) - 2.5 * math.sin(c),
                     3.5 * math.cos(a) + 3.5 * math.cos(b) + 2.5 * math.cos(c), c + math.pi / 2])


def test_jacobian_planar_is_the_tutorials_3_by_n(capsys):
    """Figure 7.2's configuration; reference: central differences of the errata's (x, y, θ)(q)."""
    q = np.radians([-90.0, 90.0, 0.0])
    h = 1e-6
    ref = np.column_stack([(_errata_3r_pose(q + h * e) - _errata_3r_pose(q - h * e)) / (2 * h) for e in np.eye(3)])
    doc = json.loads(run(capsys, "jacobian", "planar_3r", "-90", "90", "0", "--deg", "--planar", "--json")[1])
    assert doc["frame"] == "planar" and doc["rows"] == ["vx", "vy", "omega_z"]
    np.testing.assert_allclose(doc["jacobian"], ref, atol=1e-8)
    code, out, _ = run(capsys, "jacobian", "planar_3r", "-90", "90", "0", "--deg", "--planar")
    assert code == 0 and "rows (vx vy ωz)" in out and len(out.strip().splitlines()) == 4
    code, _, err = run(capsys, "jacobian", "pincher", "0", "0", "0", "0", "--planar")
    assert code == 2 and "--planar" in err and "not a planar chain" in err
    code, _, err = run(capsys, "jacobian", "planar_3r", "0", "0", "0", "--planar", "--frame", "body")
    assert code == 2 and "exclude each other" in err


def test_bench_workspace_shows_each_pair_and_the_median_of_their_shares(capsys):
    """`bench workspace` measures single process and cluster in pairs: the text names every pair's two
    times and the cluster's share (single-process time / cluster time), and the median share."""
    from urdfkin.cli.format import bench_text
    from urdfkin.workspace.bench import _row, paired_share

    assert _commands()["bench"].parse_args(["workspace", "--repeat", "5"]).repeat == 5
    code, _, err = run(capsys, "bench", "workspace", "--repeat", "0")
    assert code == 2 and "--repeat" in err
    single_s, cluster_s = [6.0, 5.0, 9.0], [5.0, 6.0, 12.0]
    share, shares = paired_share(single_s, cluster_s)
    assert shares == pytest.approx([1.2, 5 / 6, 0.75]) and share == pytest.approx(5 / 6)  # medians' ratio: 1
    rows = [_row("fk-only", "single process", 100, single_s, 50.0, ""),
            _row("fk-only", "LocalCluster, 2 workers", 100, cluster_s, None, "", share_median=share, shares=shares)]
    assert rows[0]["median_s"] == 6.0 and rows[1]["median_s"] == 6.0
    line, = [x for x in bench_text({"rows": rows}).splitlines() if "pairs in order" in x]
    assert "6 s / 5 s (120 %), 5 s / 6 s (83 %), 9 s / 12 s (75 %); median share 83 %" in line


def test_bench_takes_a_size_and_prints_no_goals(capsys):
    from urdfkin.bench import _row
    from urdfkin.cli.format import bench_text

    bench = _commands()["bench"]
    assert bench.parse_args(["fk", "--size", "500"]).size == 500
    code, _, err = run(capsys, "bench", "fk", "--size", "0")
    assert code == 2 and "--size" in err
    rows = [_row("fk", "batched", 1000, 0.002, 0.05, 1.5)]
    assert "goal" not in rows[0]
    text = bench_text({"machine": {"cpu": "x"}, "rows": rows})
    assert "goal" not in text and "ratio" not in text.splitlines()[1]  # the header has no goal column
