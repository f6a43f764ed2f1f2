"""analyze(): the Markdown + JSON report of a chain."""

import json
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import urdfkin
from urdfkin.model.loading import load_robot
from urdfkin.report import analyze, manipulability

PINCHER_LENGTH = 0.275  # m, joint 2 to the tool at rest (errata: 27.5 cm)


@pytest.fixture(scope="module")
def pincher_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    messages = []
    report = analyze("pincher", out_dir=out, samples=300, validation_samples=10, seed=1, progress=messages.append)
    return out, report, messages


def test_files_are_written_and_json_matches(pincher_report):
    out, report, _ = pincher_report
    assert sorted(p.name for p in out.iterdir()) == ["report.html", "report.json", "report.md"]
    data = json.loads((out / "report.json").read_text())
    assert data == report
    assert report["files"] == [str(out / "report.md"), str(out / "report.json"), str(out / "report.html")]
    md = (out / "report.md").read_text()
    for heading in ("## Joints", "## Screw axes", "## Home pose", "## Validation", "## Manipulability",
                    "## Sampled workspace", "## Picture"):
        assert heading in md
    page = (out / "report.html").read_text()
    assert report["page"]["bytes"] == len(page.encode()) and "<script" in page


def test_report_content(pincher_report):
    _, r, messages = pincher_report
    chain = urdfkin.load("pincher")
    assert (r["robot"], r["base"], r["tip"], r["n"]) == ("pincher", "base_link", "tool", 4)
    assert [j["name"] for j in r["joints"]] == chain.joint_names
    np.testing.assert_allclose([s["omega"] + s["v"] for s in r["screw_axes"]], chain.screw_axes)
    # joint 3 is about x through (0, 0, 0.105): axis point and pitch 0, by the errata
    np.testing.assert_allclose(r["screw_axes"][2]["axis_point"], [0, 0, 0.105], atol=1e-12)
    assert r["screw_axes"][2]["pitch"] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(r["home"], chain.home)
    assert r["validation"]["passed"] is True
    assert any("sampled 300/300" in m for m in messages) and any("validating" in m for m in messages)


def test_home_of_the_pincher_is_singular(pincher_report):
    """At rest the arm points straight up: joints 2-4 are parallel, J has rank 3 < 4."""
    _, r, _ = pincher_report
    home = r["manipulability"]["home"]
    assert home["yoshikawa"] == 0.0 and home["condition"] is None  # inf is written as null
    sampled = r["manipulability"]["sampled"]
    assert 0 < sampled["yoshikawa"]["median"] <= sampled["yoshikawa"]["max"]


def test_workspace_within_reach(pincher_report):
    _, r, _ = pincher_report
    w = r["workspace"]
    assert 0.2 < w["max_reach"] <= PINCHER_LENGTH + 1e-12
    assert all(lo < hi for lo, hi in zip(w["min"], w["max"]))


def test_manipulability_is_yoshikawa():
    rng = np.random.default_rng(0)
    J7 = rng.normal(size=(6, 7))
    w, c = manipulability(J7)
    assert w == pytest.approx(np.sqrt(np.linalg.det(J7 @ J7.T)))
    s = np.linalg.svd(J7, compute_uv=False)
    assert c == pytest.approx(s[0] / s[-1])
    J4 = rng.normal(size=(6, 4))
    assert manipulability(J4)[0] == pytest.approx(np.sqrt(np.linalg.det(J4.T @ J4)))
    singular = np.column_stack([J4[:, :3], J4[:, 0] + J4[:, 1]])
    w, c = manipulability(singular)
    assert w == 0.0 and np.isinf(c)


def test_report_of_a_robot_with_continuous_joints(tmp_path):
    r = analyze("kinova", tip="j2s6s200_end_effector", out_dir=tmp_path, samples=50, validation_samples=3)
    assert r["validation"]["passed"]
    assert [j["upper"] for j in r["joints"] if j["urdf_type"] == "continuous"] == [None] * 3


def test_labels_say_theta_zero_and_fk_at_q_zero_is_printed_with_offsets(tmp_path):
    """mimic.urdf's followers have offsets, so q = 0 is not θ = 0: both poses are in the report, and
    FK(q = 0) is Pinocchio's pose at q = 0 (followers at their offsets)."""
    path = Path(__file__).parent / "urdf_cases" / "mimic.urdf"
    r = analyze(path, "tool", out_dir=tmp_path, samples=20, validation_samples=2, html=False)
    md = (tmp_path / "report.md").read_text()
    assert "## Home pose M = T_base_tip at θ = 0 (every joint value zero)" in md
    assert "## Screw axes (base frame, at θ = 0 (every joint value zero))" in md
    assert "T_base_tip(0)" not in md and "home (q = 0)" not in md
    assert "## Pose at q = 0: FK(q = 0)" in md
    loaded = load_robot(path, "tool")
    qp = loaded.pinocchio_q(np.zeros(loaded.chain.n))
    data = loaded.model.createData()
    pin.framesForwardKinematics(loaded.model, data, qp)
    T = data.oMf[loaded.base_frame_id].inverse() * data.oMf[loaded.tip_frame_id]
    np.testing.assert_allclose(r["fk_q0"], T.homogeneous, atol=1e-12)
    assert not np.allclose(r["fk_q0"], r["home"], atol=1e-6)  # the offsets move the tip


def test_no_fk_at_q_zero_without_offsets(pincher_report):
    out, r, _ = pincher_report
    assert r["fk_q0"] is None and "FK(q = 0)" not in (out / "report.md").read_text()


HOSTILE_NAMES = """<robot name="x&lt;/script&gt;|y"><link name="base"/><link name="tip|&lt;b&gt;"/>
<joint name="j`|&lt;i&gt;" type="revolute"><parent link="base"/><child link="tip|&lt;b&gt;"/>
<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""


def test_urdf_names_are_inert_in_the_markdown(tmp_path):
    urdf = tmp_path / "x<script>|y.urdf"  # a file's robot name is its stem
    urdf.write_text(HOSTILE_NAMES)
    r = analyze(urdf, out_dir=tmp_path / "out", samples=5, validation_samples=3, html=False)
    md = (tmp_path / "out" / "report.md").read_text()
    assert r["robot"] == "x<script>|y"
    assert "<script>" not in md and "<b>" not in md and "<i>" not in md
    assert "x&lt;script&gt;\\|y" in md and "j\\`\\|&lt;i&gt;" in md


def test_a_page_over_its_limits_leaves_the_report_written(tmp_path, monkeypatch):
    from urdfkin.viz import html_export
    from urdfkin.viz.limits import ExportTooLargeError

    def too_large(*args, **kwargs):
        raise ExportTooLargeError("max_total_bytes", 10**9, 10**8, "bytes to embed")

    monkeypatch.setattr(html_export, "export_html", too_large)
    monkeypatch.setattr("urdfkin.viz.export_html", too_large, raising=False)
    r = analyze("pincher", out_dir=tmp_path, samples=5, validation_samples=3)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.json", "report.md"]
    assert r["page"]["error"] and "No page was written" in (tmp_path / "report.md").read_text()


def test_report_holds_the_axis_geometry_and_both_dh_tables(pincher_report):
    """The pincher (errata): axes 1, 2 meet at the origin, 2 ∥ 3 ∥ 4 at 10.5 cm; both DH tables rebuild
    the chain (urdfkin.from_dh) with its FK."""
    out, r, _ = pincher_report
    md = (out / "report.md").read_text()
    assert "## Axis geometry" in md and "## Denavit–Hartenberg tables" in md
    assert "Kinematic family: **4R" in md and "| j | joint | θ_j | d_j (m) | a_{j-1} (m) | α_{j-1} (rad) |" in md
    g = r["geometry"]
    assert [p["relation"] for p in g["pairs"]] == ["intersecting", "parallel", "parallel"]
    assert [p["distance"] for p in g["pairs"][1:]] == pytest.approx([0.105, 0.105])
    assert g["tolerances"]["parallel_rad"] == urdfkin.geometry.PARALLEL_TOL
    chain = urdfkin.load("pincher")
    Q = chain.sample(10, 0)
    for convention in ("standard", "modified"):
        t = r["dh"][convention]
        params = [[row["theta"], row["d"], row["a"], row["alpha"]] for row in t["rows"]]
        rebuilt = urdfkin.from_dh(params, convention=convention, joint_types=t["joint_types"],
                                  base=np.array(t["base"]), tool=np.array(t["tool"]))
        np.testing.assert_allclose(rebuilt.fk(Q), chain.fk(Q), atol=1e-12)


def test_report_of_a_mimic_chain_says_why_there_is_no_dh_table(tmp_path):
    path = Path(__file__).parent / "urdf_cases" / "mimic.urdf"
    r = analyze(path, "tool", out_dir=tmp_path, samples=5, validation_samples=2, html=False)
    md = (tmp_path / "report.md").read_text()
    assert (r["n"], len(r["screw_axes"])) == (2, 4)  # j2 follows j1, j4 follows j3
    assert set(r["dh"]) == {"error"} and "mimic" in r["dh"]["error"] and "No DH table: " in md
    assert "mimic" in r["geometry"]["family"] and len(r["geometry"]["pairs"]) == 3
