"""Interactive pages in a real headless Chromium (software WebGL): the page's own JavaScript computes the
forward kinematics, and the tool pose it writes into #urdfkin-state matches Chain.fk to 1e-12; every
link node is drawn where Pinocchio puts it; the URL fragment #q=... opens and follows configurations;
the sliders, buttons, camera and bad-input message work.

One browser and one page load per robot (urdfkin.viz.devtools), then fragment changes: loading a page
costs seconds (the Meshcat bundle, the meshes), a configuration a few milliseconds.  The ur5 and panda
pages are written without their meshes (ExportLimits(max_mesh_bytes=0), on_mesh_error="skip"): the
kinematics and the link nodes are the same, and the page loads several times faster.  Without Chromium
these tests skip, unless URDFKIN_REQUIRE_BROWSER=1.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import numpy as np
import pytest

import urdfkin
from urdfkin.dexterity import manipulability
from urdfkin.viz.browser import dump_dom
from urdfkin.viz.devtools import DevToolsPage
from urdfkin.viz.html_export import export_html
from urdfkin.viz.limits import ExportLimits
from urdfkin.viz.meshcat_scene import ROOT, VIEW_DIRECTION, pose_robot
from urdfkin.viz.scene_parts import Names
from urdfkin.viz.shown import describe

SIZE = (1000, 700)
CONFIGURATIONS = 6  # one opened afresh, five by changing the fragment
GRIPPER = Path(__file__).parent / "urdf_cases" / "mimic_gripper.urdf"
BAD_CONSOLE = ("Content Security Policy", "Refused to", "urdfkin: a scene command failed", "Uncaught",
               "script failed")
CHANGED = 24  # a pixel differs when one channel differs by more than this (0..255)
ROBOTS = {  # name: (robot, tip, export options)
    "pincher": ("pincher", None, {}),
    "gripper": (GRIPPER, "tool", {}),  # prismatic j3, mimic j2 on the chain, mimic fingers off it
    "ur5": ("ur5", "tool0", {"limits": ExportLimits(max_mesh_bytes=0), "on_mesh_error": "skip"}),
    "panda": ("panda", "panda_hand", {"limits": ExportLimits(max_mesh_bytes=0), "on_mesh_error": "skip"}),
}




@pytest.fixture(scope="module")
def browser(chromium):
    with DevToolsPage(SIZE, chromium=chromium) as page:
        yield page


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    d = tmp_path_factory.mktemp("interactive")
    for name, (robot, tip, options) in ROBOTS.items():
        export_html(robot, d / f"{name}.html", tip=tip, interactive=True, **options)
    return d


def fragment(q) -> str:
    return "q=" + ",".join(repr(float(x)) for x in q)


def state(browser) -> dict:
    return json.loads(browser.text("urdfkin-state"))


def node_poses(browser, paths) -> dict:
    """The pose (4, 4) of Meshcat nodes as the viewer holds them (relative to their parent node)."""
    got = browser.evaluate(
        "(function (paths) { var out = {}; paths.forEach(function (p) {"
        " var o = viewer.scene_tree.find(p.split('/').filter(Boolean)).object; o.updateMatrix();"
        " out[p] = Array.from(o.matrix.elements); }); return out; })(" + json.dumps(paths) + ")")
    return {p: np.array(m).reshape(4, 4).T for p, m in got.items()}


def scene_poses(browser, paths) -> dict:
    """The pose (4, 4) of Meshcat nodes in the robot's base frame (relative to the scene's root node)."""
    got = browser.evaluate(
        "(function (root, paths) { viewer.scene.updateMatrixWorld(true);"
        " var inv = viewer.scene_tree.find(root).object.matrixWorld.clone().invert(), out = {};"
        " paths.forEach(function (p) { var o = viewer.scene_tree.find(p.split('/').filter(Boolean)).object;"
        " out[p] = Array.from(inv.clone().multiply(o.matrixWorld).elements); }); return out; })("
        + json.dumps(ROOT.strip("/").split("/")) + ", " + json.dumps(paths) + ")")
    return {p: np.array(m).reshape(4, 4).T for p, m in got.items()}


def moved_axes(chain, q) -> np.ndarray:
    """App. C: axis i at q is Ad(P_{i−1}) ξ̄_i, P_{i−1} = link_poses[i−1] link_homes[i−1]⁻¹ (m, 6)."""
    from urdfkin.lie import se3

    L = chain.link_poses(q)
    P = [np.eye(4)] + [L[i] @ se3.inverse(chain.link_homes[i]) for i in range(chain.m - 1)]
    return np.array([se3.adjoint(P[i]) @ chain.screw_axes[i] for i in range(chain.m)])


def check_axes(browser, chain, paths, q):
    """Each screw axis is drawn along its moved twist: a revolute axis as a rod along ω' through a point p
    with p × ω' = v'; a prismatic one as an arrow along v'."""
    rods = {i: paths[chain.link_names[i]] + f"/axis{i + 1}" + ("/shaft" if not np.any(xi[:3]) else "")
            for i, xi in enumerate(chain.screw_axes)}
    drawn = scene_poses(browser, list(rods.values()))
    for i, xi in enumerate(moved_axes(chain, q)):
        T = drawn[rods[i]]
        direction, point = T[:3, 1], T[:3, 3]  # a rod's axis is its local y
        if np.any(chain.screw_axes[i, :3]):
            w = xi[:3] * np.sign(direction @ xi[:3])
            np.testing.assert_allclose(direction, w, atol=1e-9, err_msg=f"axis {i + 1}")
            np.testing.assert_allclose(np.cross(point, w), xi[3:] * np.sign(direction @ xi[:3]), atol=1e-9)
        else:
            np.testing.assert_allclose(direction, xi[3:], atol=1e-9, err_msg=f"axis {i + 1}")


def check_console(browser):
    bad = [line for line in browser.console if any(m in line for m in BAD_CONSOLE)]
    assert not bad, bad


@pytest.mark.parametrize("name", list(ROBOTS))
def test_browser_fk_matches_the_chain(browser, pages, name):
    """At random configurations within the limits: q read back exactly, T and the space Jacobian as
    Chain.fk / Chain.jacobian to 1e-12, w as urdfkin.dexterity; every link node (chain links, links
    off the chain, mimic-driven fingers) and the tool node where Pinocchio's FK of the tree puts them."""
    robot, tip, _ = ROBOTS[name]
    chain = urdfkin.load(robot, tip=tip)
    names = Names()
    links = pose_robot(robot, tip=tip).document.links
    paths = {link: f"{ROOT}/links/{names(link)}" for link in links}
    Q = chain.sample(CONFIGURATIONS, rng=11)
    browser.console.clear()
    for k, q in enumerate(Q):
        if k == 0:
            browser.open(pages / f"{name}.html", fragment(q))
        else:
            browser.set_fragment(fragment(q))
        s = state(browser)
        assert s["q"] == [float(x) for x in q]  # the link's values exactly: full double precision
        np.testing.assert_allclose(np.array(s["T"]), chain.fk(q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(np.array(s["J"]), chain.jacobian(q, "space"), rtol=0, atol=1e-12)
        w, _ = manipulability(chain.jacobian(q, "world_aligned"))
        assert s["w"] == pytest.approx(float(w), rel=1e-9, abs=1e-15)
        drawn = node_poses(browser, [*paths.values(), f"{ROOT}/tool"])
        reference = pose_robot(robot, tip=tip, q=q).poses
        for link, path in paths.items():
            np.testing.assert_allclose(drawn[path], reference[link][0], rtol=0, atol=1e-12, err_msg=link)
        np.testing.assert_allclose(drawn[f"{ROOT}/tool"], chain.fk(q), rtol=0, atol=1e-12)
        check_axes(browser, chain, paths, q)
    # no fragment: home, the default configuration (q = 0 clipped into the limits, issue 15), said so
    browser.set_fragment("")
    home = describe(chain)
    s = state(browser)
    assert s["q"] == [float(x) for x in home.q] and bool(chain.within_limits(home.q))
    np.testing.assert_allclose(np.array(s["T"]), chain.fk(home.q), rtol=0, atol=1e-12)
    w, _ = manipulability(chain.jacobian(home.q, "world_aligned"))  # 0 at the pincher's and ur5's home
    assert s["w"] == pytest.approx(float(w), rel=1e-9, abs=1e-15)
    assert browser.text("urdfkin-limits") == "within the joint limits"
    assert all(f"{joint} at a limit" in browser.text("urdfkin-caption") for joint in home.clipped)
    browser.evaluate("document.getElementById('urdfkin-zero').click(); true")
    assert state(browser)["q"] == [0.0] * chain.n
    outside = [j for j, lo, hi in zip(chain.joint_names, chain.lower, chain.upper) if not lo <= 0 <= hi]
    assert browser.text("urdfkin-limits") == (
        "outside the joint limits: " + ", ".join(outside) if outside else "within the joint limits")
    assert outside == (["panda_joint4"] if name == "panda" else ["j3"] if name == "gripper" else [])


def test_dump_dom_gives_the_state(chromium, pages):
    """The plain way: chromium --dump-dom of page.html#q=... holds the computed tool pose."""
    chain = urdfkin.load("pincher")
    q = chain.sample(1, rng=5)[0]
    dom = dump_dom(pages / "pincher.html", fragment=fragment(q), budget_ms=500, chromium=chromium)
    s = json.loads(re.search(r'<pre id="urdfkin-state" hidden="">(.*?)</pre>', dom.html, re.S).group(1))
    assert s["q"] == [float(x) for x in q]
    np.testing.assert_allclose(np.array(s["T"]), chain.fk(q), rtol=0, atol=1e-12)


def pixels(path) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB"), dtype=int)


def scene_rect(browser) -> tuple[int, int, int, int]:
    r = browser.evaluate("(function () { var r = document.getElementById('meshcat-pane').getBoundingClientRect();"
                         " return [r.left, r.top, r.right, r.bottom]; })()")
    return tuple(int(round(x)) for x in r)


PROJECTED_BOX = """(function () {
  var THREE = MeshCat.THREE, root = viewer.scene_tree.find(%s).object, cam = viewer.camera;
  viewer.scene.updateMatrixWorld(true); cam.updateMatrixWorld(true); cam.updateProjectionMatrix();
  var box = new THREE.Box3().setFromObject(root), out = [];
  for (var k = 0; k < 8; k++) {
    var p = new THREE.Vector3(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y, k & 4 ? box.max.z : box.min.z);
    p.project(cam); out.push([p.x, p.y, p.z]);
  }
  return out; })()"""


def projected_box(browser) -> np.ndarray:
    """The 8 corners of the robot's bounding box (as drawn) in normalised device coordinates."""
    return np.array(browser.evaluate(PROJECTED_BOX % json.dumps(ROOT.strip("/").split("/"))))


def box_pixels(ndc, rect) -> tuple[int, int, int, int]:
    left, top, right, bottom = rect
    x = left + (ndc[:, 0] + 1) / 2 * (right - left)
    y = top + (1 - ndc[:, 1]) / 2 * (bottom - top)
    return int(np.floor(x.min())), int(np.floor(y.min())), int(np.ceil(x.max())), int(np.ceil(y.max()))


def test_view_panel_and_configurations_in_the_pincher_page(browser, pages, tmp_path):
    chain = urdfkin.load("pincher")
    browser.open(pages / "pincher.html")
    rect = scene_rect(browser)
    left, top, right, bottom = rect
    # the whole robot in view at home: its projected bounding box inside the frame, and no robot pixel
    # on the frame's border (against the same view with the robot hidden)
    ndc = projected_box(browser)
    assert np.all(np.abs(ndc[:, :2]) <= 1) and np.all(np.abs(ndc[:, 2]) < 1)
    # seen from the three-quarter direction, looking at the centre of the robot's box (the origin)
    camera = np.array(browser.evaluate("(function () { viewer.scene.updateMatrixWorld(true);"
                                       " var p = viewer.camera.getWorldPosition(new MeshCat.THREE.Vector3());"
                                       " p.applyMatrix4(viewer.scene.matrixWorld.clone().invert());"  # Meshcat's z-up
                                       " return [p.x, p.y, p.z]; })()"))
    np.testing.assert_allclose(camera / np.linalg.norm(camera), np.array(VIEW_DIRECTION) / np.linalg.norm(VIEW_DIRECTION),
                               atol=1e-9)
    center = browser.evaluate("(function () { var b = new MeshCat.THREE.Box3().setFromObject(viewer.scene_tree.find(%s)"
                              ".object), c = b.getCenter(new MeshCat.THREE.Vector3()); return [c.x, c.y, c.z]; })()"
                              % json.dumps(ROOT.strip("/").split("/")))
    np.testing.assert_allclose(center, 0, atol=1e-9)
    home = pixels(browser.screenshot(tmp_path / "home.png"))
    browser.evaluate(f"viewer.scene_tree.find({json.dumps(ROOT.strip('/').split('/'))}).object.visible = false; "
                     "viewer.set_dirty(); true")
    browser.settle()
    empty = pixels(browser.screenshot(tmp_path / "empty.png"))
    robot = np.abs(home - empty).max(axis=-1) > CHANGED
    in_scene = robot[top:bottom, left:right]
    assert in_scene.mean() > 0.02  # the robot covers part of the view
    border = np.concatenate([in_scene[:3].ravel(), in_scene[-3:].ravel(), in_scene[:, :3].ravel(), in_scene[:, -3:].ravel()])
    assert not border.any()
    # the slider panel is visible beside the scene, each slider is on top where it is drawn
    panel = browser.evaluate("(function () { var r = document.getElementById('urdfkin-panel').getBoundingClientRect();"
                             " return [r.left, r.top, r.right, r.bottom]; })()")
    assert panel[0] >= right - 1 and panel[2] <= SIZE[0] + 1 and panel[2] - panel[0] > 200
    hits = browser.evaluate("(function () { var ok = []; for (var k = 0; k < %d; k++) {"
                            " var e = document.getElementById('urdfkin-slider-' + k), r = e.getBoundingClientRect();"
                            " ok.push(r.width > 50 && r.bottom <= innerHeight &&"
                            " document.elementFromPoint((r.left + r.right) / 2, (r.top + r.bottom) / 2) === e); }"
                            " return ok; })()" % chain.n)
    assert hits == [True] * chain.n
    # another configuration: the picture differs where the arm is (inside the projected boxes of both)
    browser.evaluate(f"viewer.scene_tree.find({json.dumps(ROOT.strip('/').split('/'))}).object.visible = true; true")
    q = np.radians([60, -50, -40, 30])
    browser.set_fragment(fragment(q), settle=True)
    posed = pixels(browser.screenshot(tmp_path / "posed.png"))
    x0, y0, x1, y1 = box_pixels(np.vstack([ndc, projected_box(browser)]), rect)
    diff = (np.abs(home - posed).max(axis=-1) > CHANGED)[top:bottom, left:right]
    assert diff.mean() > 0.01
    ys, xs = np.nonzero(diff)
    inside = (xs + left >= x0 - 2) & (xs + left <= x1 + 2) & (ys + top >= y0 - 2) & (ys + top <= y1 + 2)
    assert inside.mean() > 0.99
    check_console(browser)


BAD_FRAGMENTS = [("q=1,2", "has 2 values"), ("q=0.1,nan,0,0", "not a finite number"),
                 ("q=0.1,abc,0,0", "not a finite number"), ("view=top", "is not #q=")]


def test_bad_fragments_sliders_and_buttons(browser, pages):
    """Opened with a bad #q= (wrong count, NaN, text, another key), or changed to one, the page shows home
    and a visible message, the robot still drawn; a good fragment clears the message.  Then the panel:
    a slider moved, a value typed in degrees, the buttons."""
    for k, (bad, says) in enumerate(BAD_FRAGMENTS):
        if k == 0:
            browser.open(pages / "pincher.html", bad)
        else:
            browser.set_fragment(bad)
        assert state(browser)["q"] == [0.0] * 4, bad
        text = browser.text("urdfkin-message")
        assert says in text and "Showing home" in text, text
        visible = browser.evaluate("(function () { var e = document.getElementById('urdfkin-message');"
                                   " var r = e.getBoundingClientRect(); return !e.hidden && r.height > 10 && r.width > 100; })()")
        assert visible, bad
        mesh = "viewer.scene_tree.find(['meshcat', 'urdfkin', 'links', 'link3', 'visual0', '<object>']).object"
        assert browser.evaluate(f"{mesh}.type + ' ' + {mesh}.visible") == "Mesh true"
        browser.set_fragment(fragment([0.1, 0.2, 0.3, 0.4]))  # a good link clears the message
        assert browser.text("urdfkin-message") == "" and state(browser)["q"] == [0.1, 0.2, 0.3, 0.4]
    check_console(browser)
    chain = urdfkin.load("pincher")
    # a slider moved as a user does: the state follows, and the fragment is rewritten to match
    browser.evaluate("(function () { var e = document.getElementById('urdfkin-slider-1'); e.value = '-0.7';"
                     " e.dispatchEvent(new Event('input')); })(); true")
    browser.evaluate("new Promise(function (done) { setTimeout(done, 400, true); })")
    s = state(browser)
    assert s["q"] == [0.1, -0.7, 0.3, 0.4]
    np.testing.assert_allclose(np.array(s["T"]), chain.fk(np.array(s["q"])), rtol=0, atol=1e-12)
    assert browser.evaluate("location.hash") == "#q=0.1,-0.7,0.3,0.4"
    assert browser.evaluate("document.getElementById('urdfkin-value-1').value") == "-40.11"  # degrees
    # a value typed in degrees
    browser.evaluate("(function () { var e = document.getElementById('urdfkin-value-2'); e.value = '30';"
                     " e.dispatchEvent(new Event('change')); })(); true")
    assert state(browser)["q"][2] == pytest.approx(np.radians(30), abs=1e-15)
    # random within the limits, then home
    browser.evaluate("document.getElementById('urdfkin-random').click(); true")
    assert bool(chain.within_limits(np.array(state(browser)["q"])))
    browser.evaluate("document.getElementById('urdfkin-home').click(); true")
    assert state(browser)["q"] == [0.0] * 4
    check_console(browser)


def test_devtools_page_leaves_no_process(chromium):
    """Closing the page (also after its browser died) kills the browser's whole process group."""
    import signal

    from urdfkin.viz.browser import BrowserError, _group_alive

    page = DevToolsPage((320, 240), chromium=chromium)
    group = page._proc.pid
    assert page.evaluate("1 + 1") == 2 and _group_alive(group)
    page.close()
    assert not _group_alive(group)
    page = DevToolsPage((320, 240), chromium=chromium)
    group = page._proc.pid
    os.kill(group, signal.SIGKILL)  # the browser's main process dies
    with pytest.raises(BrowserError):
        page.evaluate("1 + 1")
    page.close()
    assert not _group_alive(group)
