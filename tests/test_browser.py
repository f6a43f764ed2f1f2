"""Exported pages rendered in a real headless Chromium (software WebGL): the robot is visible, two
configurations give different pictures, the animation plays, nothing is fetched.

Without Chromium these tests skip, unless URDFKIN_REQUIRE_BROWSER=1 (set by .ci/run), which turns a
missing browser into a failure.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from urdfkin.viz.browser import screenshot
from urdfkin.viz.html_export import export_html, render_html
from urdfkin.viz.meshcat_scene import Scene, build_scene

SIZE = (640, 480)
CHANGED = 24  # a pixel differs when one channel differs by more than this (0..255)
BAD_CONSOLE = ("Content Security Policy", "Refused to", "urdfkin: a scene command failed", "Uncaught")




def pixels(path) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB"), dtype=int)


def changed(a: np.ndarray, b: np.ndarray) -> float:
    """Fraction of pixels that differ between two screenshots."""
    return float(np.mean(np.abs(a - b).max(axis=-1) > CHANGED))


def warm(a: np.ndarray) -> float:
    """Fraction of reddish/orange pixels: Meshcat's background is a blue gradient (r < b everywhere)."""
    return float(np.mean(a[..., 0] > a[..., 2] + 60))


def dark(a: np.ndarray) -> float:
    """Fraction of near-black pixels (the background's darkest blue is (25, 25, 112))."""
    return float(np.mean(a.max(axis=-1) < 40))


def shoot(chromium, page, png, budget_ms=2500):
    shot = screenshot(page, png, size=SIZE, budget_ms=budget_ms, chromium=chromium)
    bad = [line for line in shot.console if any(m in line for m in BAD_CONSOLE)]
    assert not bad, bad
    return pixels(shot.path)


def background_of(scene) -> Scene:
    """The same view without the robot: only the camera, grid and axes commands."""
    return Scene("background", [c for c in scene.commands if c["path"].startswith(("/Cameras", "/Grid", "/Axes"))])


CUBE = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float) * 0.1
CUBE_FACES = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
              (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]


def mesh_robot(d):
    """A two-joint robot whose links are a binary STL cube and an OBJ cube, in a package beside it."""
    import struct

    (d / "meshes").mkdir()
    tris = b"".join(struct.pack("<12fH", 0, 0, 0, *CUBE[list(f)].ravel(), 0) for f in CUBE_FACES)
    (d / "meshes" / "cube.stl").write_bytes(b"\0" * 80 + struct.pack("<I", len(CUBE_FACES)) + tris)
    obj = "".join(f"v {x} {y} {z}\n" for x, y, z in CUBE) + "".join(
        f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in CUBE_FACES)
    (d / "meshes" / "cube.obj").write_text(obj)
    joint = '<joint name="{0}" type="revolute"><parent link="{1}"/><child link="{2}"/><origin xyz="0.3 0 0"/>' \
            '<axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>'
    link = '<link name="{0}"><visual><geometry><mesh filename="meshes/cube.{1}"/></geometry>' \
           '<material name="{0}"><color rgba="0.9 0.4 0.1 1"/></material></visual></link>'
    (d / "cubes.urdf").write_text("<robot name='cubes'>" + link.format("a", "stl") + link.format("b", "obj")
                                   + "<link name='c'/>" + joint.format("j1", "a", "b") + joint.format("j2", "b", "c")
                                   + "</robot>")
    return d / "cubes.urdf"


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    d = tmp_path_factory.mktemp("pages")
    rest = build_scene("pincher")
    (d / "background.html").write_text(render_html(background_of(rest)))
    cubes = mesh_robot(d)
    (d / "cubes_background.html").write_text(render_html(background_of(build_scene(cubes))))
    export_html(cubes, d / "cubes.html")
    export_html("pincher", d / "rest.html")
    export_html("pincher", d / "posed.html", q=np.radians([-45, -45, -45, 0]))
    export_html("pincher", d / "anim.html", trajectory=np.radians(np.linspace([0, 0, 0, 0], [90, -60, 40, 30], 60)))
    export_html("ur5", d / "ur5.html", tip="tool0", q=[0, -1, 1, 0, 1, 0])
    return d


@pytest.fixture(scope="module")
def background(chromium, pages):
    return shoot(chromium, pages / "background.html", pages / "background.png")


def test_robot_visible_and_configurations_differ(chromium, pages, background):
    rest = shoot(chromium, pages / "rest.html", pages / "rest.png")
    posed = shoot(chromium, pages / "posed.html", pages / "posed.png")
    assert warm(background) == 0
    for img in (rest, posed):
        assert changed(img, background) > 0.02  # the robot covers part of the view
        assert warm(img) > 0.002  # its orange link and red axes are drawn
    assert changed(rest, posed) > 0.01


def test_meshes_render(chromium, pages, background):
    ur5 = shoot(chromium, pages / "ur5.html", pages / "ur5.png", budget_ms=4000)
    assert changed(ur5, background) > 0.02


def test_stl_and_obj_meshes_render(chromium, pages):
    empty = shoot(chromium, pages / "cubes_background.html", pages / "cubes_background.png")
    cubes = shoot(chromium, pages / "cubes.html", pages / "cubes.png")
    assert changed(cubes, empty) > 0.02 and warm(cubes) > warm(empty) + 0.02  # two orange cubes
    assert dark(cubes) < dark(empty) + 0.005  # lit, not black (an STL's zero facet normals are not used)


def test_animation_plays_in_the_static_page(chromium, pages):
    early = shoot(chromium, pages / "anim.html", pages / "early.png", budget_ms=300)
    late = shoot(chromium, pages / "anim.html", pages / "late.png", budget_ms=1800)
    assert changed(early, late) > 0.005


def test_network_loads_are_refused(chromium, pages):
    """The page's Content-Security-Policy blocks any fetch (the console check above is not vacuous)."""
    page = (pages / "rest.html").read_text().replace("<body>", '<body><img src="http://127.0.0.1:9/x.png">', 1)
    (pages / "fetching.html").write_text(page)
    shot = screenshot(pages / "fetching.html", pages / "fetching.png", size=SIZE, budget_ms=500, chromium=chromium)
    assert any("Content Security Policy" in line and "x.png" in line for line in shot.console), shot.console


def _urdfkin_browser_pids() -> set[str]:
    pids = set()
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                if b"urdfkin-chromium-" in f.read():
                    pids.add(pid)
        except OSError:
            pass
    return pids


def test_timeout_stops_every_browser_process(chromium, pages):
    """No browser process started by a timed-out screenshot survives it (processes of other test
    runs on the same machine are left out of the count)."""
    from urdfkin.viz.browser import BrowserError

    before = _urdfkin_browser_pids()
    with pytest.raises(BrowserError, match="did not finish"):
        screenshot(pages / "ur5.html", pages / "never.png", size=SIZE, budget_ms=4000, timeout=0.2, chromium=chromium)
    survivors = _urdfkin_browser_pids() - before
    assert not survivors
