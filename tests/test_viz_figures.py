"""The tutorial's figures (urdfkin.viz.figures*): the numbers each one draws, against the tutorial, the
errata or a derivation written here; and the PNGs written by write_figures."""

from __future__ import annotations

import numpy as np
import pytest

from urdfkin.errors import InvalidInputError
from urdfkin.viz import figures_3d as f3
from urdfkin.viz import figures_planar as fp
from urdfkin.viz.figures import FIGURES, figure_filename, write_figures

T0 = np.array([[0, -1, 0], [1, 0, 9.5], [0, 0, 1]], float)  # T_t^s(0) of §6.2
S = np.sqrt(0.5)


def rot_about(point_y: float, theta: float) -> np.ndarray:
    """§6.2's T_s^s(θ) for a joint at (0, point_y): [[c, −s, p s], [s, c, p (1 − c)], [0, 0, 1]]."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, point_y * s], [s, c, point_y * (1 - c)], [0, 0, 1]])


def eq_7_1(q) -> np.ndarray:
    t1, a, b = q[0], q[0] + q[1], q.sum()
    return np.array([
        [-3.5 * np.cos(t1) - 3.5 * np.cos(a) - 2.5 * np.cos(b), -3.5 * np.cos(a) - 2.5 * np.cos(b), -2.5 * np.cos(b)],
        [-3.5 * np.sin(t1) - 3.5 * np.sin(a) - 2.5 * np.sin(b), -3.5 * np.sin(a) - 2.5 * np.sin(b), -2.5 * np.sin(b)],
        [1, 1, 1]])


def segment_distance(p, a, b) -> float:
    t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
    return float(np.linalg.norm(p - (a + t * (b - a))))


def test_figure_2_1_rest_and_single_joints():
    d = fp.figure_2_1()
    np.testing.assert_allclose(d.data["rest"], [[0, 0], [0, 0], [0, 3.5], [0, 7], [0, 9.5]], atol=1e-12)
    assert sorted(d.data["configurations"]) == ["theta1", "theta2", "theta3"]


def test_figure_5_1_tool_pose():
    pose = fp.figure_5_1().data["tool_pose"]
    np.testing.assert_allclose(pose[:2], [5.777788, 1.522141], atol=1e-6)
    np.testing.assert_allclose(np.degrees(pose[2]), -75.0, atol=1e-9)


def test_figure_6_1_twist_of_joint_3():
    for deg, moved in fp.figure_6_1().data["moved"].items():
        np.testing.assert_allclose(moved["tool"], rot_about(7.0, np.radians(deg)) @ T0, atol=1e-12)
        np.testing.assert_allclose(moved["points"][3], [0, 7], atol=1e-12)  # joint 3 stays on its axis


def test_figure_6_2_twist_of_joint_2_after_joint_3():
    d = fp.figure_6_2()
    t3 = np.radians(fp.FIG_6_2_THETA3_DEG)
    for deg, moved in d.data["moved"].items():
        expected = rot_about(3.5, np.radians(deg)) @ rot_about(7.0, t3) @ T0  # Eq. 6.3 with θ1 = 0
        np.testing.assert_allclose(moved["tool"], expected, atol=1e-12)


def test_figure_7_1_straight_in_joint_space_curved_for_the_tool():
    d = fp.figure_7_1()
    q, tool = d.data["q"], d.data["tool"]
    direction = np.radians(fp.FIG_7_1_GOAL_DEG) - np.radians(fp.FIG_7_1_START_DEG)
    steps = q - q[0]
    np.testing.assert_allclose(np.cross(steps, direction), 0, atol=1e-12)  # collinear in q
    assert d.data["converged"]
    chord_gap = max(segment_distance(p, tool[0], tool[-1]) for p in tool)
    assert chord_gap > 1.0  # meters: the tool does not move straight


def test_figure_7_2_jacobian_columns():
    J = fp.figure_7_2().data["jacobians"]
    for side, deg in fp.FIG_7_2_DEG.items():
        np.testing.assert_allclose(J[side], eq_7_1(np.radians(deg)), atol=1e-12)


def test_figure_7_3_straight_cartesian_segments():
    d = fp.figure_7_3()
    corners = np.vstack([d.data["start"], d.data["waypoints"][:, :2]])
    steps = d.data["steps_per_segment"]
    for k, p in enumerate(d.data["tool"]):
        seg = min(max((k - 1) // steps, 0), len(corners) - 2)
        assert segment_distance(p, corners[seg], corners[seg + 1]) < 0.01, k  # meters
    np.testing.assert_allclose(d.data["tool"][-1], corners[-1], atol=2e-3)


def test_figure_8_1_two_solutions_of_the_errata():
    sols = np.degrees(fp.figure_8_1().data["solutions"])
    expected = np.array([[-63.56884, 74.00758, -100.43874], [10.43874, -74.00758, -26.43116]])
    order = np.argsort(sols[:, 0])
    np.testing.assert_allclose(sols[order], expected, atol=1e-4)


def test_figure_9_1_redundant_arc():
    d = fp.figure_9_1()
    phi = np.radians(fp.FIG_9_1_DEG)
    k = np.arange(1, 11)
    tip = 0.5 * np.array([np.cos(k * phi).sum(), np.sin(k * phi).sum()])  # link k points at angle k·φ
    np.testing.assert_allclose(d.data["points"][-1], tip, atol=1e-12)


def test_figure_9_2_transpose_converges_slowly():
    d = fp.figure_9_2()
    h = d.data["history"]
    assert d.data["success"] and len(h) > 100  # slow: hundreds of iterations
    assert h[-1] < 1e-6 < h[0] and np.all(np.diff(h[10:]) <= 1e-12)
    np.testing.assert_allclose(d.data["tool"][-1], d.data["target"][:2], atol=1e-6)


def test_figure_b_1_circular_arc():
    d = fp.figure_b_1()
    np.testing.assert_allclose(d.data["centre"], [0, 2], atol=1e-12)  # v⊥/ω = (0, 1)/0.5
    assert d.data["radius"] == 2.0
    r = np.linalg.norm(d.data["poses"][:, :2, 2] - [0, 2], axis=1)
    np.testing.assert_allclose(r, 2.0, atol=1e-12)


def test_figures_10_1_and_10_2_pincher():
    rest = f3.figure_10_1().data
    np.testing.assert_allclose(rest["T_base_tool"], np.r_[np.c_[np.eye(3), [0, 0, 0.275]], [[0, 0, 0, 1]]], atol=1e-12)
    np.testing.assert_allclose(rest["link_origins_cm"]["link3"], [0, 0, 10.5], atol=1e-9)
    T = f3.figure_10_2().data["T_base_tool"]
    np.testing.assert_allclose(T[:3, 3] * 100, [24.4246 * S, 24.4246 * S, 10.5 * S], atol=1e-4)
    np.testing.assert_allclose(T[:3, :3], [[S, 0, S], [-S, 0, S], [0, -1, 0]], atol=1e-12)


def test_write_figures(tmp_path):
    assert list(FIGURES) == ["2.1", "5.1", "6.1", "6.2", "7.1", "7.2", "7.3", "8.1", "9.1", "9.2", "10.1", "10.2", "B.1"]
    paths = write_figures(tmp_path / "out", ["5.1", "10.2", "B.1"])
    assert [p.name for p in paths] == ["figure_5_1.png", "figure_10_2.png", "figure_B_1.png"]
    for p in paths:
        data = p.read_bytes()
        assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 10_000
    assert sorted(x.name for x in (tmp_path / "out").iterdir()) == sorted(p.name for p in paths)  # no temp files
    assert figure_filename("B.1") == "figure_B_1.png"
    with pytest.raises(InvalidInputError, match="unknown figure"):
        write_figures(tmp_path, ["3.1"])
