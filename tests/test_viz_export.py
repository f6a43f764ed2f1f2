"""Static HTML export (urdfkin.viz.html_export): self-contained, atomic, bounded, no server, no leaks."""

from __future__ import annotations

import base64
import os
import re
import subprocess
import sys
import textwrap
import time
import webbrowser

import numpy as np
import pytest

from urdfkin.errors import UrdfkinError
from urdfkin.viz.html_export import (
    TrajectoryFileError,
    export_html,
    load_trajectory,
    read_page_commands,
    render_html,
)
from urdfkin.viz.limits import ExportLimits, ExportTimeoutError, ExportTooLargeError
from urdfkin.viz.meshcat_scene import build_scene
from urdfkin.viz.meshes import MeshOutsideRootsError

MARKER = b"URDFKIN-SECRET-MARKER-51c0ffee"
INSIDE = b"URDFKIN-INSIDE-MESH-a11ce"
PNG_HEAD = b"\x89PNG\r\n\x1a\n"


def _strings(obj):
    """Every str and bytes inside decoded commands (data: URIs decoded too)."""
    if isinstance(obj, dict):
        for v in obj.values():
            yield from _strings(v)
    elif isinstance(obj, (list, tuple)):
        for v in obj:
            yield from _strings(v)
    elif isinstance(obj, str):
        yield obj.encode("utf-8", "replace")
        if obj.startswith("data:") and "," in obj:
            yield base64.b64decode(obj.split(",", 1)[1])
    elif isinstance(obj, bytes):
        yield obj
    elif hasattr(obj, "data") and isinstance(getattr(obj, "data"), bytes):  # umsgpack.Ext
        yield obj.data


def leaked(page: str, marker: bytes) -> bool:
    """Whether ``marker`` appears in the page: raw, in any decoded command, or base64-encoded."""
    if marker.decode() in page:
        return True
    blob = b"\n".join(_strings(read_page_commands(page)))
    if marker in blob:
        return True
    return any(base64.b64encode(b"x" * k + marker)[4:-4].decode() in page for k in range(3))


def _child_pids() -> set[int]:
    me = os.getpid()
    pids = set()
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as f:
                    if int(f.read().rsplit(")", 1)[1].split()[1]) == me:
                        pids.add(int(entry))
            except (OSError, IndexError, ValueError):
                pass
    return pids


@pytest.fixture
def evil_robot(tmp_path):
    """A URDF in roots/pkg/urdf/ whose visuals reach for files outside every root in every way."""
    out = tmp_path / "outside"
    out.mkdir()
    (out / "marker.stl").write_bytes(MARKER * 4)
    (out / "marker.png").write_bytes(PNG_HEAD + MARKER)
    (out / "marker.dae").write_text(f"<COLLADA><asset>{MARKER.decode()}</asset></COLLADA>")
    pkg = tmp_path / "roots" / "pkg"
    (pkg / "urdf").mkdir(parents=True)
    (pkg / "meshes").mkdir()
    (pkg / "meshes" / "ok.stl").write_bytes(b"solid ok\nendsolid ok\n")
    (pkg / "meshes" / "ok.obj").write_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (pkg / "meshes" / "link.stl").symlink_to(out / "marker.stl")
    (pkg / "meshes" / "tex.dae").write_text(
        f'<COLLADA version="1.4.1"><asset><contributor><author>{INSIDE.decode()}</author></contributor></asset>'
        '<library_images>'
        f'<image id="a"><init_from>../../../outside/marker.png</init_from></image>'
        f'<image id="b"><init_from>file://{out}/marker.png</init_from></image>'
        f'<image id="c"><init_from>{out}/marker.png</init_from></image>'
        "</library_images></COLLADA>")
    bad = [
        str(out / "marker.stl"),
        (out / "marker.stl").as_uri(),
        "../../../outside/marker.stl",
        "package://pkg/../../outside/marker.stl",
        "package://pkg/meshes/link.stl",
        f"file://{pkg}/../../outside/marker.dae",
    ]
    good = ["package://pkg/meshes/ok.stl", "package://pkg/meshes/tex.dae", "../meshes/ok.obj"]
    visuals = "".join(
        f'<visual><geometry><mesh filename="{name}"/></geometry></visual>' for name in good + bad)
    (pkg / "urdf" / "evil.urdf").write_text(textwrap.dedent(f"""\
        <robot name="evil">
          <link name="base">{visuals}</link>
          <link name="arm"><visual><geometry><box size="0.1 0.1 0.5"/></geometry></visual></link>
          <link name="hand"/>
          <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
            <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
          <joint name="k" type="revolute"><parent link="arm"/><child link="hand"/>
            <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        </robot>"""))
    return {"urdf": pkg / "urdf" / "evil.urdf", "root": tmp_path / "roots", "bad": bad}


def test_no_outside_file_reaches_the_page(evil_robot, tmp_path):
    out = tmp_path / "page.html"
    result = export_html(evil_robot["urdf"], out, package_dirs=[evil_robot["root"]], on_mesh_error="skip")
    page = out.read_text()
    assert not leaked(page, MARKER)
    assert leaked(page, INSIDE)  # the allowed .dae is embedded: the check sees what meshes carry
    refused = [w for w in result.warnings if w.startswith("link 'base' visual")]
    assert len(refused) == len(evil_robot["bad"])
    assert all("outside the mesh roots" in w or "escapes its package" in w for w in refused)
    textures = [w for w in result.warnings if "texture" in w]
    assert len(textures) == 3 and all("outside the mesh roots" in w for w in textures)


def test_outside_mesh_raises_by_default_and_writes_nothing(evil_robot, tmp_path):
    out = tmp_path / "page.html"
    with pytest.raises(MeshOutsideRootsError):
        export_html(evil_robot["urdf"], out, package_dirs=[evil_robot["root"]])
    assert not out.exists() and not list(tmp_path.glob(".page.html.*"))


def test_package_needs_a_root(evil_robot, tmp_path):
    """Without --package-dir, package://pkg is not found: the URDF's own directory is the only root."""
    result = export_html(evil_robot["urdf"], tmp_path / "p.html", on_mesh_error="skip")
    assert any("package 'pkg' is in none of the mesh roots" in w for w in result.warnings)
    assert not leaked((tmp_path / "p.html").read_text(), MARKER)


def test_page_is_self_contained(tmp_path):
    out = tmp_path / "pincher.html"
    export_html("pincher", out)
    page = out.read_text()
    assert "MeshCat.Viewer" in page and "THREE" in page  # the viewer bundle is inlined
    assert not re.search(r"<(script|link|img|iframe)[^>]*\s(src|href)\s*=", page, re.I)
    urls = set(re.findall(r"https?://[^\s\"'<>)]+", page))
    assert urls <= {"http://www.w3.org/1999/xhtml"}, urls  # an XML namespace name, never fetched
    csp = re.search(r'http-equiv="Content-Security-Policy" content="([^"]+)"', page).group(1)
    assert "default-src 'none'" in csp and "unsafe-inline" not in csp.split("style-src")[0]


def test_export_is_deterministic(tmp_path):
    q = np.radians([-45, -45, -45, 0])
    a, b = tmp_path / "a.html", tmp_path / "b.html"
    export_html("pincher", a, q=q)
    export_html("pincher", b, q=q)
    assert a.read_bytes() == b.read_bytes()


def test_atomic_write_keeps_the_old_page_on_error(tmp_path):
    out = tmp_path / "page.html"
    out.write_text("old page")
    with pytest.raises(UrdfkinError):
        export_html("pincher", out, q=[1.0, 2.0])  # wrong number of joints
    assert out.read_text() == "old page" and sorted(p.name for p in tmp_path.iterdir()) == ["page.html"]


def test_no_server_no_browser_no_subprocess(tmp_path, monkeypatch):
    before = _child_pids()

    def forbidden(*args, **kwargs):
        raise AssertionError("the export started a process or opened a browser")

    monkeypatch.setattr(subprocess, "Popen", forbidden)
    monkeypatch.setattr(webbrowser, "open", forbidden)
    monkeypatch.delenv("DISPLAY", raising=False)
    export_html("pincher", tmp_path / "ok.html", trajectory=np.zeros((3, 4)))
    with pytest.raises(UrdfkinError):
        export_html("pincher", tmp_path / "bad.html", q=[np.nan] * 4)
    assert _child_pids() <= before


def test_trajectory_from_files(tmp_path):
    Q = np.radians([[0, 0, 0, 0], [-45, -45, -45, 0], [10, 20, 30, 40]])
    np.save(tmp_path / "t.npy", Q)
    np.savetxt(tmp_path / "t.csv", np.degrees(Q), delimiter=",", header="j1,j2,j3,j4")
    np.testing.assert_array_equal(load_trajectory(tmp_path / "t.npy"), Q)
    r = export_html("pincher", tmp_path / "a.html", trajectory=tmp_path / "t.csv", deg=True)
    assert r.frames == 3
    (anim,) = [c for c in read_page_commands((tmp_path / "a.html").read_text()) if c["type"] == "set_animation"]
    tool = next(a for a in anim["animations"] if a["path"].endswith("/tool"))
    z = [k["value"][2] for k in tool["clip"]["tracks"][0]["keys"]]
    np.testing.assert_allclose(z[:2], [0.275, 0.105 * np.sqrt(0.5)], atol=1e-6)  # §10.5 rest, Fig. 10.2


def test_bad_trajectory_files(tmp_path):
    np.save(tmp_path / "obj.npy", np.array([{"a": 1}], dtype=object))
    (tmp_path / "t.txt").write_text("1,2")
    (tmp_path / "nan.csv").write_text("1,nan\n")
    (tmp_path / "words.csv").write_text("a,b\n")
    for name in ("obj.npy", "t.txt", "nan.csv", "words.csv", "missing.csv"):
        with pytest.raises(TrajectoryFileError):
            load_trajectory(tmp_path / name)
    with pytest.raises(UrdfkinError, match="4 joint variables"):
        export_html("pincher", tmp_path / "x.html", trajectory=np.zeros((5, 3)))


@pytest.mark.parametrize("limits, error, what", [
    (ExportLimits(max_frames=10), ExportTooLargeError, "max_frames"),
    (ExportLimits(max_animation_keys=50), ExportTooLargeError, "max_animation_keys"),
    (ExportLimits(max_visuals=5), ExportTooLargeError, "max_visuals"),
    (ExportLimits(max_seconds=0.0), ExportTimeoutError, "max_seconds"),
    (ExportLimits(max_urdf_bytes=100), UrdfkinError, "more than the limit"),
])
def test_limits_give_clear_errors(tmp_path, limits, error, what):
    trajectory = np.linspace(np.zeros(4), np.ones(4), 20)  # 20 frames moving 6 links and the tool
    with pytest.raises(error, match=what):
        export_html("pincher", tmp_path / "x.html", trajectory=trajectory, limits=limits)
    assert not (tmp_path / "x.html").exists()


def test_total_bytes_limit(tmp_path):
    with pytest.raises(ExportTooLargeError, match="max_total_bytes"):
        export_html("ur5", tmp_path / "x.html", tip="tool0", limits=ExportLimits(max_total_bytes=1_000_000))


def _tree_urdf(path, links: int, moving: int) -> None:
    """A binary tree of ``links`` links, each with a box; the first ``moving`` joints revolute, the rest fixed."""
    body = ['<robot name="tree">', '<link name="l0"/>']
    for i in range(1, links):
        kind = "revolute" if i <= moving else "fixed"
        body.append(f'<link name="l{i}"><visual><geometry><box size="0.01 0.01 0.01"/></geometry></visual></link>'
                    f'<joint name="j{i}" type="{kind}"><parent link="l{(i - 1) // 2}"/><child link="l{i}"/>'
                    f'<origin xyz="0.01 0 0"/><axis xyz="0 0 1"/>'
                    f'<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
    path.write_text("\n".join(body + ["</robot>"]))


def test_10000_link_tree_is_refused_quickly(tmp_path):
    _tree_urdf(tmp_path / "big.urdf", 10_000, 10_000)
    start = time.monotonic()
    with pytest.raises(UrdfkinError, match="max_links"):
        export_html(tmp_path / "big.urdf", tmp_path / "big.html")
    assert time.monotonic() - start < 20


def test_2000_link_tree_exports_within_time_and_memory(tmp_path):
    """The largest tree intake accepts (2000 links, 2000 boxes; 10 moving joints, since Pinocchio's Data
    alone grows as nv³): the whole-tree scene well inside 20 s and 2 GB (measured in a child process)."""
    _tree_urdf(tmp_path / "t.urdf", 2000, 10)
    code = textwrap.dedent(f"""
        import resource, sys, time
        from urdfkin.viz.html_export import export_html
        t = time.monotonic()
        r = export_html({str(tmp_path / "t.urdf")!r}, {str(tmp_path / "t.html")!r})
        print(time.monotonic() - t, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, r.bytes)
        print(sorted(m for m in ("meshcat", "zmq", "tornado", "IPython") if m in sys.modules))
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    numbers, imported = out.stdout.splitlines()
    seconds, rss_kb, size = (float(x) for x in numbers.split())
    assert seconds < 20 and rss_kb < 2 * 1024 * 1024 and size > 0
    assert imported == "[]"  # meshcat's server side (zmq, tornado) is never even imported


def test_render_html_escapes_the_title():
    scene = build_scene("pincher")
    page = render_html(scene, title="<script>alert(1)</script>")
    assert "<title>&lt;script&gt;alert(1)&lt;/script&gt;</title>" in page


def test_atomic_write_keeps_the_mode_of_an_existing_page(tmp_path):
    from urdfkin.viz.html_export import write_atomic

    out = tmp_path / "page.html"
    out.write_text("old")
    os.chmod(out, 0o600)
    write_atomic(out, ["new"])
    assert out.read_text() == "new" and (out.stat().st_mode & 0o777) == 0o600


def test_atomic_write_with_a_name_at_name_max(tmp_path):
    from urdfkin.viz.html_export import write_atomic

    name = "p" * (os.pathconf(tmp_path, "PC_NAME_MAX") - len(".html")) + ".html"
    assert write_atomic(tmp_path / name, ["page"]) == 4
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]


def test_export_to_a_directory_is_a_clear_error(tmp_path):
    from urdfkin.errors import InvalidInputError

    with pytest.raises(InvalidInputError, match="is a directory"):
        export_html("pincher", tmp_path)
    assert list(tmp_path.iterdir()) == []
