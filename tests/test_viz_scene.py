"""Meshcat scenes: what is drawn where (urdfkin.viz.meshcat_scene).

Reference values come from the tutorial and errata (the Pincher of §10.5, the planar RRR of §5-§6),
or are derived in the test; node poses are read back from the scene's own commands.
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfkin
from urdfkin.chain import Chain
from urdfkin.viz.meshcat_scene import ROOT, build_scene

S = np.sqrt(0.5)


def node_poses(scene) -> dict:
    """path -> 4x4 transform of every set_transform (meshcat sends column-major matrices)."""
    return {c["path"]: np.array(c["matrix"]).reshape(4, 4).T for c in scene.commands if c["type"] == "set_transform"}


def world(scene, path) -> np.ndarray:
    """Pose of node ``path`` in the base frame: the product of the transforms below the root."""
    poses = node_poses(scene)
    T = np.eye(4)
    parts = path[len(ROOT):].strip("/").split("/")
    for k in range(1, len(parts) + 1):
        T = T @ poses.get(ROOT + "/" + "/".join(parts[:k]), np.eye(4))
    return T


def rod_line(scene, path):
    """(center (3,), direction (3,)) in the base frame of a rod drawn at ``path`` (cylinder axis = y)."""
    T = world(scene, path)
    return T[:3, 3], T[:3, 1]


def test_pincher_tool_frame_at_figure_10_2():
    q = np.radians([-45, -45, -45, 0])
    scene = build_scene("pincher", q=q)
    T = world(scene, f"{ROOT}/tool")
    # errata: tool at 24.4246·√½, 24.4246·√½, 10.5·√½ cm with rotation [[√½,0,√½],[−√½,0,√½],[0,−1,0]]
    np.testing.assert_allclose(T[:3, 3], [0.244246 * S, 0.244246 * S, 0.105 * S], atol=1e-6)
    np.testing.assert_allclose(T[:3, :3], [[S, 0, S], [-S, 0, S], [0, -1, 0]], atol=1e-12)
    assert np.allclose(world(scene, f"{ROOT}/base"), np.eye(4))


def test_pincher_screw_axes_at_rest():
    """§10.5: joint 1 about z through 0, joint 2 about x through 0, joints 3, 4 about x through
    (0, 0, 0.105) and (0, 0, 0.21)."""
    scene = build_scene("pincher")
    expected = [([0, 0, 1], [0, 0, 0]), ([1, 0, 0], [0, 0, 0]), ([1, 0, 0], [0, 0, 0.105]), ([1, 0, 0], [0, 0, 0.21])]
    links = ["link1", "link2", "link3", "link4"]
    for i, ((w, p), link) in enumerate(zip(expected, links)):
        c, d = rod_line(scene, f"{ROOT}/links/{link}/axis{i + 1}")
        assert abs(abs(d @ w) - 1) < 1e-12, i
        np.testing.assert_allclose(np.cross(c - p, w), 0, atol=1e-12)


def test_planar_3r_axes_follow_the_arm():
    """At q, joint 2's axis is parallel to z through (−3.5 sin θ1, 3.5 cos θ1); joint 3's through
    (−3.5 sin θ1 − 3.5 sin α, 3.5 cos θ1 + 3.5 cos α), α = θ1 + θ2 (Eq. 5.3)."""
    q = np.radians([-30, -45, -90])
    t1, a = q[0], q[0] + q[1]
    scene = build_scene("planar_3r", q=q)
    points = [(0, 0), (-3.5 * np.sin(t1), 3.5 * np.cos(t1)),
              (-3.5 * np.sin(t1) - 3.5 * np.sin(a), 3.5 * np.cos(t1) + 3.5 * np.cos(a))]
    for i, (link, p) in enumerate(zip(["link1", "link2", "link3"], points)):
        c, d = rod_line(scene, f"{ROOT}/links/{link}/axis{i + 1}")
        np.testing.assert_allclose(abs(d[2]), 1, atol=1e-12)
        np.testing.assert_allclose(c[:2], p, atol=1e-12)
    # Figure 5.1: tool at (5.777788, 1.522141), θ = −75°
    T = world(scene, f"{ROOT}/tool")
    np.testing.assert_allclose(T[:2, 3], [5.777788, 1.522141], atol=1e-6)
    np.testing.assert_allclose(np.degrees(np.arctan2(T[1, 0], T[0, 0])), -75, atol=1e-9)


def test_link_nodes_agree_with_the_chain():
    chain = urdfkin.load("pincher")
    q = chain.sample(1, rng=3)[0]
    scene = build_scene("pincher", q=q)
    for link, P in zip(chain.link_names, chain.link_poses(q)):
        np.testing.assert_allclose(world(scene, f"{ROOT}/links/{link}"), P, atol=1e-12)


def test_prismatic_axis_is_an_arrow_along_v():
    chain = urdfkin.load("scara")
    k = chain.joint_types.index("P")
    scene = build_scene("scara")
    link = chain.link_names[k]
    c, d = rod_line(scene, f"{ROOT}/links/{link}/axis{k + 1}/shaft")
    np.testing.assert_allclose(d, chain.screw_axes[k, 3:], atol=1e-12)
    assert f"{ROOT}/links/{link}/axis{k + 1}/head" in node_poses(scene)


def test_visual_geometry_and_colours_from_the_urdf():
    scene = build_scene("pincher")
    objs = {c["path"]: c["object"] for c in scene.commands if c["type"] == "set_object"}
    box = objs[f"{ROOT}/links/link3/visual0"]["geometries"][0]
    assert (box["type"], box["width"], box["height"], box["depth"]) == ("BoxGeometry", 0.02, 0.035, 0.105)
    assert objs[f"{ROOT}/links/link3/visual0"]["materials"][0]["color"] == 0xE6801A  # orange 0.9 0.5 0.1
    np.testing.assert_allclose(node_poses(scene)[f"{ROOT}/links/link3/visual0"][:3, 3], [0, 0, 0.0525])


def test_link_frames_are_optional():
    plain = build_scene("pincher")
    framed = build_scene("pincher", link_frames=True)
    assert not any("/frame/" in c["path"] and "/links/" in c["path"] for c in plain.commands)
    assert {f"{ROOT}/links/{l}/frame/x" for l in ("link1", "tool")} <= set(node_poses(framed))


def test_trajectory_animation_tracks():
    chain = urdfkin.load("planar_3r")
    Q = np.radians(np.linspace([0, 0, 0], [-30, -45, -90], 7))
    scene = build_scene(chain, trajectory=Q, fps=10)
    (anim,) = [c for c in scene.commands if c["type"] == "set_animation"]
    tracks = {a["path"]: a["clip"] for a in anim["animations"]}
    assert scene.frames == 7 and tracks[f"{ROOT}/tool"]["fps"] == 10
    keys = [k["value"] for k in tracks[f"{ROOT}/tool"]["tracks"][0]["keys"]]
    t1, a, b = Q[:, 0], Q[:, 0] + Q[:, 1], Q.sum(axis=1)
    x = -3.5 * np.sin(t1) - 3.5 * np.sin(a) - 2.5 * np.sin(b)  # Eq. 5.3 with the errata's 2.5
    y = 3.5 * np.cos(t1) + 3.5 * np.cos(a) + 2.5 * np.cos(b)
    np.testing.assert_allclose(np.array(keys)[:, :2], np.c_[x, y], atol=1e-6)
    assert f"{ROOT}/links/base_link" not in tracks  # only moving nodes are animated


def test_bare_chain_is_a_stick_figure():
    # the planar RRR of §6 from its unit twists: (0,0,1), (3.5,0,1), (7,0,1) in 2D
    S3 = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 3.5, 0, 0], [0, 0, 1, 7, 0, 0]], float)
    M = np.array([[0, -1, 0, 0], [1, 0, 0, 9.5], [0, 0, 1, 0], [0, 0, 0, 1]], float)
    chain = Chain(S3, M, name="rrr")
    scene = build_scene(chain, q=np.radians([-30, -45, -90]))
    paths = node_poses(scene)
    # joint 1's axis passes through the base origin: bones joint 1 → 2 → 3 → tool, one per link
    assert sorted(p for p in paths if p.endswith("/bone")) == [f"{ROOT}/links/link{i}/bone" for i in (1, 2, 3)]
    np.testing.assert_allclose(world(scene, f"{ROOT}/tool")[:2, 3], [5.777788, 1.522141], atol=1e-6)
    # the joint-3 sphere sits on joint 3's axis at q
    t1, a = np.radians(-30), np.radians(-75)
    np.testing.assert_allclose(world(scene, f"{ROOT}/links/link3/joint")[:2, 3],
                               [-3.5 * np.sin(t1) - 3.5 * np.sin(a), 3.5 * np.cos(t1) + 3.5 * np.cos(a)], atol=1e-12)


def test_robot_without_a_tip_draws_every_joint():
    """ur5 has several leaves: without a tip the whole tree is drawn with every 1-dof joint's axis."""
    scene = build_scene("ur5", on_mesh_error="skip")
    axes = [p for p in node_poses(scene) if "/axis" in p and p.count("/") == 5]
    assert len(axes) == 6
    assert f"{ROOT}/tool" not in node_poses(scene)
    with pytest.raises(urdfkin.errors.AmbiguousTipError):
        build_scene("ur5", q=np.zeros(6))


def test_safe_node_names():
    from urdfkin.viz.scene_parts import Names

    names = Names()
    assert names("a/b<img src=x>") == "a_b_img_src_x_"
    assert names("a_b_img_src_x_") != names("a/b<img src=x>")


def test_quaternions_of_animation_keys():
    """three.js (x, y, z, w) quaternions: R = I + 2w[v]× + 2[v]×² for unit q = (v, w) (w ≥ 0)."""
    from urdfkin.lie import so3
    from urdfkin.viz.scene_parts import quaternion_xyzw

    rng = np.random.default_rng(0)
    angles = np.r_[rng.uniform(0, np.pi, 200), [0.0, np.pi, np.pi - 1e-9, 1e-9]]
    for angle in angles:
        T = np.eye(4)
        T[:3, :3] = so3.exp(angle * so3_unit(rng))
        x, y, z, w = quaternion_xyzw(T)
        V = so3.hat([x, y, z])
        np.testing.assert_allclose(np.eye(3) + 2 * w * V + 2 * V @ V, T[:3, :3], atol=1e-9)
        assert w >= 0 and abs(np.linalg.norm([x, y, z, w]) - 1) < 1e-12


def so3_unit(rng) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def _hostile_urdf(tmp_path, filenames) -> str:
    """A two-link URDF in tmp_path whose base link draws the mesh ``filenames``."""
    visuals = "".join(f'<visual><geometry><mesh filename="{f}"/></geometry></visual>' for f in filenames)
    path = tmp_path / "hostile.urdf"
    path.write_text(f"""<robot name="hostile">
  <link name="base">{visuals}</link><link name="arm"/>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>""")
    return str(path)


def test_nul_in_a_mesh_uri_is_skipped_with_its_name(tmp_path):
    """A %00 in a file:// URI is a mesh error like any other (not a ValueError escaping "skip")."""
    (tmp_path / "ok.obj").write_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    bad = f"file://{tmp_path}/ok%00.obj"
    scene = build_scene(_hostile_urdf(tmp_path, [bad, "ok.obj"]), on_mesh_error="skip")
    (warning,) = scene.warnings
    assert repr(bad) in warning and "NUL" in warning
    assert scene.embedded_bytes == 3 * 3 * 4  # the good mesh's one triangle is drawn


def test_fan_blow_up_stops_the_scene(tmp_path):
    from urdfkin.viz.limits import ExportLimits, ExportTooLargeError

    (tmp_path / "fan.obj").write_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf " + b"1 2 " * 500 + b"3\n")
    urdf = _hostile_urdf(tmp_path, ["fan.obj"])
    for limits, what in ((ExportLimits(max_triangles=100), "max_triangles"),
                         (ExportLimits(max_total_bytes=4000), "max_total_bytes")):
        with pytest.raises(ExportTooLargeError, match=what):
            build_scene(urdf, on_mesh_error="skip", limits=limits)
