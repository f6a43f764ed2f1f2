"""Interactive pages without a browser (urdfkin.viz.interactive, link_motion, shown): the embedded data,
how every link moves (checked against Pinocchio's forward kinematics of the whole tree), the default
configuration within the joint limits (issue 15), the page's self-containment, the CLI and the report.
The page's JavaScript itself runs in tests/test_browser_interactive.py.
"""

from __future__ import annotations

import base64
import hashlib
import json
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest

import urdfkin
from urdfkin.cli import main
from urdfkin.errors import AmbiguousTipError, InvalidInputError
from urdfkin.lie import se3
from urdfkin.viz.html_export import export_html, read_page_commands
from urdfkin.viz.interactive import MAX_SCRIPT_BYTES, script_source
from urdfkin.viz.limits import ExportLimits
from urdfkin.viz.link_motion import plan_link_motion
from urdfkin.viz.meshcat_scene import ROOT, build_scene, pose_robot
from urdfkin.viz.shown import describe

CASES = Path(__file__).parent / "urdf_cases"
GRIPPER = CASES / "mimic_gripper.urdf"
NO_MESHES = ExportLimits(max_mesh_bytes=0)  # every mesh skipped: the kinematics alone, quickly


def page_data(page: str) -> dict:
    return json.loads(re.search(r'<script type="application/json" id="urdfkin-data">(.*?)</script>', page, re.S).group(1))


def evaluate_motion(motion, chain, q) -> dict:
    """Link poses from the plan, evaluated here (as the page's script does): F = base, chain links, driven."""
    frames = [np.eye(4), *chain.link_poses(q)]
    for d in motion.driven:
        frames.append(frames[d.parent] @ d.C @ se3.exp(d.twist * d.multiplier * q[d.index]))
    return {link: frames[f] if X is None else frames[f] @ X for link, f, X in motion.nodes}


@pytest.mark.parametrize("robot, tip, driven", [
    (GRIPPER, "tool", {"finger_a", "finger_b"}),   # mimics of the chain's prismatic j3, off the chain
    ("panda", "panda_leftfinger", {"panda_rightfinger"}),  # finger_joint2 mimics the chain's finger_joint1
    ("pincher", None, set()),                      # the gripper is off the chain and follows no chain joint
])
def test_every_link_moves_where_pinocchio_puts_it(robot, tip, driven):
    """Every URDF link, on the chain or not, at random configurations: the plan (made at the shown q)
    against Pinocchio's forward kinematics of the whole tree at each q."""
    posed = pose_robot(robot, tip=tip)
    chain = posed.chain
    motion = plan_link_motion(chain, posed.document, posed.poses, posed.Q[0])
    assert {d.link for d in motion.driven} == driven
    assert {link for link, _, _ in motion.nodes} == set(posed.document.links)
    for q in chain.sample(4, rng=7):
        reference = pose_robot(robot, tip=tip, q=q).poses
        for link, T in evaluate_motion(motion, chain, q).items():
            np.testing.assert_allclose(T, reference[link][0], atol=1e-12, err_msg=link)


def test_off_chain_links_that_do_not_follow_q_stay_rigid():
    """The gripper's sensor (fixed joint) and flap (a joint of its own, held at 0) ride on link l1."""
    posed = pose_robot(GRIPPER, tip="tool")
    motion = plan_link_motion(posed.chain, posed.document, posed.poses, posed.Q[0])
    frames = {link: f for link, f, _ in motion.nodes}
    l1 = 1 + posed.chain.link_names.index("l1")
    assert frames["sensor"] == frames["flap"] == frames["l1"] == l1 and frames["base_link"] == 0


def test_default_configuration_is_clipped_into_the_limits():
    """Issue 15: the Panda's joint 4 is limited to [−3.0718, −0.0698], so q = 0 is outside; the page shows
    q = 0 clipped into the limits and says so."""
    chain = urdfkin.load("panda", tip="panda_hand")
    shown = describe(chain)
    expected = np.zeros(7)
    expected[3] = chain.upper[3]
    np.testing.assert_array_equal(shown.q, expected)
    assert shown.within_limits and not shown.zero_within_limits and shown.clipped == ["panda_joint4"]
    scene = build_scene("panda", tip="panda_hand", on_mesh_error="skip", limits=NO_MESHES)
    tool = next(c for c in scene.commands if c["type"] == "set_transform" and c["path"] == f"{ROOT}/tool")
    np.testing.assert_allclose(np.array(tool["matrix"]).reshape(4, 4).T, chain.fk(expected), atol=1e-12)
    assert "panda_joint4" in scene.caption and "clipped" in scene.caption and "within the joint limits" in scene.caption
    assert describe(chain, np.zeros(7)).outside == ["panda_joint4 = 0 not in [-3.0718, -0.0698]"]


def test_static_page_says_what_it_shows(tmp_path):
    export_html(GRIPPER, tmp_path / "a.html", tip="tool")
    caption = re.search(r'<div id="urdfkin-caption">(.*?)</div>', (tmp_path / "a.html").read_text()).group(1)
    assert "q = (0 rad, 0.05 m, 0 rad)" in caption and "j3 at a limit" in caption and "within the joint limits" in caption
    export_html(GRIPPER, tmp_path / "b.html", tip="tool", q=[0.5, 0.0, 0.0])
    assert "OUTSIDE the joint limits: j3 = 0 not in [0.05, 0.2]" in (tmp_path / "b.html").read_text()


def test_interactive_page_data_and_self_containment(tmp_path):
    out = tmp_path / "g.html"
    export_html(GRIPPER, out, tip="tool", interactive=True)
    page = out.read_text()
    chain = urdfkin.load(GRIPPER, tip="tool")
    data = page_data(page)
    np.testing.assert_array_equal(data["S"], chain.screw_axes)
    np.testing.assert_array_equal(data["M"], chain.home)
    np.testing.assert_array_equal(data["link_homes"], chain.link_homes)
    assert (data["index"], data["multiplier"], data["offset"]) == ([0, 0, 1, 2], [1, -0.5, 1, 1], [0, 0.2, 0, 0])
    assert [j["name"] for j in data["joints"]] == ["j1", "j3", "j4"] and data["home"] == [0, 0.05, 0]
    assert data["joints"][2]["continuous"] and (data["joints"][2]["min"], data["joints"][2]["max"]) == (-np.pi, np.pi)
    # three inline scripts, each allowed by its hash, nothing loaded from anywhere
    csp = re.search(r'http-equiv="Content-Security-Policy" content="([^"]+)"', page).group(1)
    scripts = re.findall(r"<script>(.*?)</script>", page, re.S)
    hashes = ["'sha256-" + base64.b64encode(hashlib.sha256(s.encode()).digest()).decode() + "'" for s in scripts]
    assert len(scripts) == 3 and csp.startswith("script-src " + " ".join(hashes) + ";")
    assert "default-src 'none'" in csp and scripts[2] == script_source()
    assert not re.search(r"<(script|link|img|iframe)[^>]*\s(src|href)\s*=", page, re.I)
    assert len(script_source().encode()) <= MAX_SCRIPT_BYTES
    for k in range(3):
        assert f'id="urdfkin-slider-{k}"' in page
    assert 'id="urdfkin-state"' in page and 'id="urdfkin-message"' in page


def test_hostile_names_are_escaped(tmp_path):
    urdf = tmp_path / "evil.urdf"
    urdf.write_text('<robot name="evil"><link name="a"/><link name="b&lt;img src=x&gt;"/>'
                    '<joint name="j&lt;/script&gt;&lt;b&gt;" type="revolute"><parent link="a"/><child link="b&lt;img src=x&gt;"/>'
                    '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
    export_html(urdf, tmp_path / "e.html", interactive=True)
    page = (tmp_path / "e.html").read_text()
    assert "<b>" not in page and "<img src=x>" not in page and page.count("</script>") == 4
    assert page_data(page)["joints"][0]["name"] == "j</script><b>"


def test_interactive_needs_a_chain_and_no_trajectory(tmp_path):
    with pytest.raises(AmbiguousTipError, match="tool0"):
        export_html("ur5", tmp_path / "u.html", interactive=True, on_mesh_error="skip", limits=NO_MESHES)
    with pytest.raises(InvalidInputError, match="exclude each other"):
        export_html("pincher", tmp_path / "p.html", interactive=True, trajectory=np.zeros((3, 4)))
    assert not list(tmp_path.iterdir())


def test_interactive_page_of_a_bare_chain(tmp_path):
    """A chain without a URDF (the planar RRR of §6) is a stick figure whose links the sliders move."""
    S3 = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 3.5, 0, 0], [0, 0, 1, 7, 0, 0]], float)
    M = np.array([[0, -1, 0, 0], [1, 0, 0, 9.5], [0, 0, 1, 0], [0, 0, 0, 1]], float)
    chain = urdfkin.Chain(S3, M, name="rrr")
    export_html(chain, tmp_path / "rrr.html", interactive=True)
    data = page_data((tmp_path / "rrr.html").read_text())
    assert [(path.rsplit("/", 1)[1], frame) for path, frame, _ in data["nodes"]] == [("link1", 1), ("link2", 2), ("link3", 3)]


def test_cli_interactive(capsys, tmp_path):
    page = tmp_path / "g.html"
    assert main(["export-html", str(GRIPPER), str(page), "--tip", "tool", "--interactive"]) == 0
    out, err = capsys.readouterr()
    assert str(page) in out and "j3 at a limit" in err and "urdfkin-slider-2" in page.read_text()
    assert main(["export-html", "pincher", str(tmp_path / "t.html"), "--interactive", "--trajectory", str(page)]) == 2
    assert "exclude each other" in capsys.readouterr().err
    assert not (tmp_path / "t.html").exists()


def test_report_page_is_interactive_with_key_numbers(tmp_path):
    """analyze: the page has sliders and the report's numbers; q = 0 outside the limits is said (issue 15)."""
    from urdfkin.report import analyze

    r = analyze(GRIPPER, "tool", out_dir=tmp_path, samples=50, validation_samples=5)
    page = (tmp_path / "report.html").read_text()
    assert r["page"]["interactive"] and "urdfkin-slider-0" in page
    summary = re.search(r'<table class="uk-num uk-summary" id="urdfkin-summary">(.*?)</table>', page).group(1)
    assert "passed" in summary and "OUTSIDE the joint limits" in summary
    assert f"{r['workspace']['max_reach']:.4f} m" in summary
    assert r["shown"]["clipped"] == ["j3"] and r["shown"]["within_limits"] and not r["shown"]["zero_within_limits"]
    md = (tmp_path / "report.md").read_text()
    assert "**outside the joint limits**" in md and "| shown: q = 0 clipped into the limits |" in md
    assert "Shown: q = (0 rad, 0.05 m, 0 rad) (q = 0 clipped into the joint limits: j3 at a limit" in md
    chain = urdfkin.load(GRIPPER, tip="tool")
    from urdfkin.dexterity import manipulability

    w, _ = manipulability(chain.jacobian(np.array(r["shown"]["q"]), "world_aligned"))
    assert r["manipulability"]["shown"]["yoshikawa"] == pytest.approx(float(w))


def test_the_script_is_package_data():
    """A non-editable install ships interactive.js (pyproject's package-data for urdfkin.viz)."""
    config = tomllib.loads((Path(__file__).parent.parent / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert "urdfkin.viz" in config["packages"] and "urdfkin.cli" in config["packages"]
    assert "*.js" in config["package-data"]["urdfkin.viz"]


def test_page_commands_unchanged_by_interactivity(tmp_path):
    """The interactive page draws the same scene (same commands) as the static one, plus its panel."""
    export_html("pincher", tmp_path / "s.html")
    export_html("pincher", tmp_path / "i.html", interactive=True)
    assert read_page_commands((tmp_path / "s.html").read_text()) == read_page_commands((tmp_path / "i.html").read_text())


def test_legend_and_slider_colours_are_the_axes_colours(tmp_path):
    """The legend's swatch i has the colour the scene gives screw axis i (its rods' material)."""
    export_html(GRIPPER, tmp_path / "g.html", tip="tool", interactive=True)
    page = (tmp_path / "g.html").read_text()
    legend = re.search(r'<div class="uk-legend">(.*?)</div>\n<pre', page, re.S).group(1)
    swatches = re.findall(r'background:#([0-9a-f]{6})"></span> axis (\d+)', legend)
    drawn = {}
    for c in read_page_commands(page):
        match = re.search(r"/axis(\d+)(/shaft)?$", c["path"])
        if c["type"] == "set_object" and match:
            drawn[int(match.group(1))] = c["object"]["materials"][0]["color"]
    assert len(swatches) == 4 and {int(i): int(h, 16) for h, i in swatches} == drawn
    rows = re.findall(r'<div class="uk-row" id="urdfkin-row-(\d)"[^>]*><span class="uk-swatch" style="background:#([0-9a-f]{6})"', page)
    assert [(int(k), int(h, 16)) for k, h in rows] == [(0, drawn[1]), (1, drawn[3]), (2, drawn[4])]  # j1, j3, j4


def test_animation_caption_counts_configurations_outside_the_limits(tmp_path):
    Q = np.zeros((3, 4))
    Q[1, 3] = 3.0  # the pincher's joints are limited to ±2.618 rad
    result = export_html("pincher", tmp_path / "a.html", trajectory=Q)
    assert result.caption.endswith("Animation of 3 configurations, 1 OUTSIDE the joint limits.")
    assert result.caption in (tmp_path / "a.html").read_text()
