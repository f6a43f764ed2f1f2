"""``urdfkin dh`` (Markdown, JSON, CSV, --deg, --convention) and the family line of ``urdfkin info``.

The printed tables are checked by rebuilding the chain from them (urdfkin.from_dh) and comparing its FK
with the robot's, and against the UR5's published link lengths (Universal Robots' DH parameters:
d1 = 0.089159, a2 = 0.425, a3 = 0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m).
"""

import csv
import io
import json

import numpy as np
import pytest

import urdfkin
from urdfkin.cli import main

UR5_D = [0.089159, 0, 0, 0.10915, 0.09465, 0.0823]
UR5_A = [0, 0.425, 0.39225, 0, 0, 0]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def ur5():
    return urdfkin.load("ur5", tip="tool0")


def same_fk(chain, params, convention, joint_types, base, tool):
    rebuilt = urdfkin.from_dh(np.asarray(params), convention=convention, joint_types=joint_types,
                              base=np.asarray(base), tool=np.asarray(tool))
    Q = chain.sample(20, 0)
    np.testing.assert_allclose(rebuilt.fk(Q), chain.fk(Q), atol=1e-10, rtol=0)


def test_markdown_table(capsys):
    code, out, err = run(capsys, "dh", "ur5", "--tip", "tool0")
    assert code == 0 and err == ""
    assert "| j | joint | θ_j | d_j (m) | a_j (m) | α_j (rad) |" in out
    rows = [line for line in out.splitlines() if line.startswith("| ") and line[2].isdigit()]
    assert len(rows) == 6
    cells = [[c.strip() for c in row.strip("|").split("|")] for row in rows]
    assert [c[1] for c in cells] == ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                     "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
    assert [c[2].split()[0] for c in cells] == [f"q{j}" for j in range(1, 7)]  # revolute: q in θ
    assert [float(c[3]) for c in cells] == pytest.approx(UR5_D, abs=1e-9)
    assert [float(c[4]) for c in cells] == pytest.approx(UR5_A, abs=1e-9)
    assert "base =" in out and "tool =" in out


def test_json_rebuilds_the_chain(capsys, ur5):
    code, out, _ = run(capsys, "dh", "ur5", "--tip", "tool0", "--json")
    assert code == 0
    doc = json.loads(out)
    assert doc["convention"] == "standard" and doc["angles"] == "rad" and doc["joint_types"] == "RRRRRR"
    params = [[r["theta"], r["d"], r["a"], r["alpha"]] for r in doc["rows"]]
    same_fk(ur5, params, "standard", doc["joint_types"], doc["base"], doc["tool"])


def test_csv_in_degrees_modified_rebuilds_the_chain(capsys, ur5):
    code, out, _ = run(capsys, "dh", "ur5", "--tip", "tool0", "--csv", "--deg", "--convention", "modified")
    assert code == 0
    comments = [line for line in out.splitlines() if line.startswith("#")]
    base = json.loads(next(c for c in comments if c.startswith("# base = ")).split("=", 1)[1])
    tool = json.loads(next(c for c in comments if c.startswith("# tool = ")).split("=", 1)[1])
    rows = list(csv.DictReader(io.StringIO("\n".join(line for line in out.splitlines() if not line.startswith("#")))))
    assert [r["joint"] for r in rows] == ur5.joint_names and {r["variable"] for r in rows} == {"theta"}
    alpha = [float(r["alpha"]) for r in rows]
    assert alpha == pytest.approx([0, 90, 0, 0, 90, 90], abs=1e-6)  # degrees; modified: α_{j-1}
    assert [float(r["a"]) for r in rows] == pytest.approx([0] + UR5_A[:-1], abs=1e-9)
    params = [[np.radians(float(r["theta"])), float(r["d"]), float(r["a"]), np.radians(float(r["alpha"]))] for r in rows]
    same_fk(ur5, params, "modified", "RRRRRR", base, tool)


def test_prismatic_rows_carry_the_variable_in_d(capsys):
    code, out, _ = run(capsys, "dh", "scara")
    assert code == 0
    last = [line for line in out.splitlines() if line.startswith("| 4 |")][0]
    cells = [c.strip() for c in last.strip("|").split("|")]
    assert cells[3].startswith("q4") and not cells[2].startswith("q")


@pytest.mark.parametrize("argv, needle", [
    (["dh", "romeo", "--tip", "LThumb3Link"], "mimic"),
    (["dh", "no_such_robot"], "unknown robot"),
    (["dh", "ur5", "--tip", "tool0", "--json", "--csv"], "not allowed"),
    (["dh", "ur5", "--tip", "tool0", "--convention", "craig"], "invalid choice"),
])
def test_bad_input_is_one_error_line_and_exit_2(capsys, argv, needle):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("urdfkin: error: ") and needle in err
    assert "Traceback" not in err


def test_info_shows_the_family(capsys):
    code, out, _ = run(capsys, "info", "ur5", "--tip", "tool0")
    assert code == 0
    assert "family: 6R, three parallel inner axes (2, 3, 4)" in out.splitlines()
    code, out, _ = run(capsys, "info", "panda", "--tip", "panda_link8", "--json")
    assert code == 0 and json.loads(out)["family"].startswith("7R redundant")
