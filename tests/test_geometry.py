"""urdfkin.geometry: joint axes as lines, pair relations, spherical wrists, parallel runs, the family.

Reference geometry is computed here independently: from Pinocchio's joint placements at q = 0 (data.oMi
and each joint's local axis) for example-robot-data arms, from published DH tables for the Puma 560,
and by hand for synthetic lines.
"""

import re

import numpy as np
import pinocchio as pin
import pytest

import urdfkin
from urdfkin import geometry
from urdfkin.chain import Chain
from urdfkin.geometry import (
    INTERSECT_REL_TOL,
    PARALLEL_TOL,
    SCALE_FLOOR,
    AxisLine,
    axis_lines,
    describe,
    intersection_point,
    relate,
    robot_scale,
)
from urdfkin.lie import screws
from urdfkin.model.robots import resolve_robot

INDEPENDENT_TOL = 1e-6  # m and rad: the relations below are exact to ~1e-12, far from this threshold

# Puma 560, standard DH (Corke, Robotics Toolbox for Python, models/DH/Puma560.py, after Corke &
# Armstrong-Hélouvry 1994): rows (θ, d, a, α)
PUMA560 = np.array([[0, 0.672, 0, np.pi / 2], [0, 0, 0.4318, 0], [0, 0.15005, 0.0203, -np.pi / 2],
                    [0, 0.4318, 0, np.pi / 2], [0, 0, 0, -np.pi / 2], [0, 0, 0, 0]])


def pinocchio_axes(robot: str, joint_names):
    """(point, direction) of each joint at q = 0 from Pinocchio's joint placements and the joints' local
    axes, read from the URDF independently of urdfkin's conversion."""
    model = pin.buildModelFromUrdf(str(resolve_robot(robot).urdf_path))
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    out = []
    for name in joint_names:
        jid = model.getJointId(name)
        short = model.joints[jid].shortname()
        if re.fullmatch(r"JointModel(R|RUB)[XYZ]", short):  # revolute / continuous about a local axis
            local = np.eye(3)["XYZ".index(short[-1])]
        else:
            local = np.asarray(model.joints[jid].extract().axis, dtype=float)
        M = data.oMi[jid]
        out.append((np.array(M.translation), M.rotation @ local / np.linalg.norm(local)))
    return out


def independent_relation(a, b) -> str:
    """parallel / coincident / intersecting / skew of two lines (point, unit direction), by hand."""
    (pa, da), (pb, db) = a, b
    n = np.cross(da, db)
    if np.linalg.norm(n) < INDEPENDENT_TOL:
        return "coincident" if np.linalg.norm(np.cross(pb - pa, da)) < INDEPENDENT_TOL else "parallel"
    return "intersecting" if abs((pb - pa) @ n) / np.linalg.norm(n) < INDEPENDENT_TOL else "skew"


def check_pairs_against(chain, lines):
    g = describe(chain)
    expected = [independent_relation(a, b) for a, b in zip(lines, lines[1:])]
    assert [p.relation for p in g.pairs] == expected
    for p, a, b in zip(g.pairs, lines, lines[1:]):
        if p.relation == "intersecting":  # the point lies on both independent lines
            for point, direction in (a, b):
                r = p.point - point
                assert np.linalg.norm(r - (r @ direction) * direction) < 1e-9
    return g, expected


def test_ur5_three_parallel_inner_axes():
    chain = urdfkin.load("ur5", tip="tool0")
    lines = pinocchio_axes("ur5", chain.joint_names)
    g, expected = check_pairs_against(chain, lines)
    assert expected == ["intersecting", "parallel", "parallel", "intersecting", "intersecting"]
    assert g.parallel_runs == [(1, 2, 3)]
    assert "6R" in g.family and "three parallel inner axes" in g.family
    assert not g.spherical_wrists
    # the parallel distances are the upper-arm and forearm lengths: |offset ⊥ axis| between the Pinocchio joints
    for k, pair in ((1, g.pairs[1]), (2, g.pairs[2])):
        (pa, da), (pb, _) = lines[k], lines[k + 1]
        r = pb - pa
        assert pair.distance == pytest.approx(np.linalg.norm(r - (r @ da) * da), abs=1e-12)


def test_panda_is_7r_redundant():
    chain = urdfkin.load("panda", tip="panda_link8")
    g, expected = check_pairs_against(chain, pinocchio_axes("panda", chain.joint_names))
    assert "skew" in expected and "intersecting" in expected
    assert g.family.startswith("7R redundant")


def test_kinova_spherical_wrist_from_pinocchio_placements():
    chain = urdfkin.load("kinova", tip="j2s6s200_end_effector")
    lines = pinocchio_axes("kinova", chain.joint_names)
    g, _ = check_pairs_against(chain, lines)
    assert "spherical wrist" in g.family
    (i, j, k, point), = g.spherical_wrists
    assert (i, j, k) == (3, 4, 5)
    for p, d in lines[3:]:  # the wrist centre lies on axes 4, 5 and 6
        r = point - p
        assert np.linalg.norm(r - (r @ d) * d) < 1e-9


def test_puma_spherical_wrist_at_the_dh_wrist_centre():
    chain = urdfkin.from_dh(PUMA560)
    g = describe(chain)
    # from the table: a1 = 0 (axes 1, 2 meet), α2 = 0 (2 ∥ 3), a3 = 0.0203 with α3 = −90° (skew),
    # a4 = a5 = 0 and d5 = 0 (axes 4, 5, 6 meet at the wrist centre, the origin of DH frame 4)
    assert [p.relation for p in g.pairs] == ["intersecting", "parallel", "skew", "intersecting", "intersecting"]
    assert g.pairs[2].distance == pytest.approx(0.0203, abs=1e-12)
    assert g.pairs[1].distance == pytest.approx(0.4318, abs=1e-12)
    (i, j, k, point), = g.spherical_wrists
    wrist_centre = urdfkin.dh.dh_frames_at_rest(PUMA560)[3][:3, 3]
    assert (i, j, k) == (3, 4, 5)
    np.testing.assert_allclose(point, wrist_centre, atol=1e-12)
    assert g.family == "6R, spherical wrist, axes 2 ∥ 3"


def test_tutorial_planar_arm_and_pincher():
    assert describe(urdfkin.load("planar_3r")).family == "3R, all axes parallel (planar)"
    g = describe(urdfkin.load("pincher"))
    assert [p.relation for p in g.pairs] == ["intersecting", "parallel", "parallel"]
    np.testing.assert_allclose(g.pairs[0].point, [0, 0, 0], atol=1e-12)  # errata: axes 1, 2 through the origin
    assert [p.distance for p in g.pairs[1:]] == pytest.approx([0.105, 0.105])  # 10.5 cm between axes 2, 3, 4


def test_mimic_chains_are_described_as_mimic():
    chain = urdfkin.load("romeo", tip="LThumb3Link")
    g = describe(chain)
    assert g.mimic and "mimic" in g.family and len(g.lines) == chain.m > chain.n


def test_axis_lines_points_are_nearest_the_origin_and_prismatic_lines_pass_the_link_origin():
    chain = urdfkin.load("scara")  # RRRP
    for line, xi, home in zip(axis_lines(chain), chain.screw_axes, chain.link_homes):
        assert line.point @ line.direction == pytest.approx(0.0, abs=1e-12)
        if line.kind == "R":
            np.testing.assert_allclose(line.point, screws.axis_point(xi), atol=1e-12)
        else:
            assert line.distance_to(home[:3, 3]) < 1e-12
            np.testing.assert_allclose(line.direction, xi[3:], atol=1e-12)


def test_relations_of_synthetic_lines():
    scale = 1.0
    z = np.array([0.0, 0.0, 1.0])
    a = AxisLine(np.zeros(3), z, "R")
    skew = relate(a, AxisLine(np.array([0.0, 0.3, 0.0]), np.array([1.0, 0, 0]), "R"), scale=scale)
    assert skew.relation == "skew" and skew.distance == pytest.approx(0.3)
    np.testing.assert_allclose(skew.normal, [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(skew.foot_i, [0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(skew.foot_j, [0, 0.3, 0], atol=1e-15)
    meet = relate(a, AxisLine(np.array([0.0, 0.0, 0.5]), np.array([0, 1.0, 0]), "R"), scale=scale)
    assert meet.relation == "intersecting" and meet.distance == 0.0
    np.testing.assert_allclose(meet.point, [0, 0, 0.5], atol=1e-15)
    assert meet.angle == pytest.approx(np.pi / 2)
    par = relate(a, AxisLine(np.array([0.2, 0.0, 0.0]), -z, "R"), scale=scale)
    assert par.relation == "parallel" and par.distance == pytest.approx(0.2) and par.angle == pytest.approx(np.pi)
    same = relate(a, AxisLine(np.zeros(3), -z, "R"), scale=scale)
    assert same.relation == "coincident" and same.point is None and same.distance == 0.0
    # a prismatic line has no place: never coincident or intersecting
    assert relate(a, AxisLine(np.zeros(3), z, "P"), scale=scale).relation == "parallel"
    assert relate(a, AxisLine(np.zeros(3), np.array([1.0, 0, 0]), "P"), scale=scale).relation == "skew"
    np.testing.assert_allclose(intersection_point(a, AxisLine(np.array([1.0, 2, 3]), np.array([1.0, 0, 0]), "R")),
                               [0, 1, 3])  # feet (0, 0, 3) and (0, 2, 3)
    assert intersection_point(a, AxisLine(np.array([1.0, 0, 0]), z, "R")) is None


@pytest.mark.parametrize("size", [0.01, 1.0, 100.0])
def test_tolerances_are_relative_to_the_robot_and_reported(size):
    """Two axes whose common normal is 0.5× the tolerance meet; at 2× they are skew, at every robot size."""
    def chain_with_gap(gap):
        S = np.array([screws.revolute_twist([0, 0, 1], [0, 0, 0]),
                      screws.revolute_twist([1, 0, 0], [0, gap, 0])])
        home = np.eye(4)
        home[:3, 3] = [0, 0, size]
        return Chain(S, home)

    tol = INTERSECT_REL_TOL * size
    assert robot_scale(chain_with_gap(0.0)) == pytest.approx(size)
    assert describe(chain_with_gap(0.5 * tol)).pairs[0].relation == "intersecting"
    assert describe(chain_with_gap(2.0 * tol)).pairs[0].relation == "skew"
    g = describe(chain_with_gap(0.0))
    assert g.tolerances == {"parallel_rad": PARALLEL_TOL, "intersect_rel": INTERSECT_REL_TOL,
                            "intersect_m": pytest.approx(tol)}
    assert "Tolerances: parallel ≤ 1e-05 rad" in g.markdown() and f"{tol:.3g} m" in g.markdown()


def test_parallel_tolerance_and_scale_floor():
    def two_axes(angle):
        S = np.array([screws.revolute_twist([0, 0, 1], [0, 0, 0]),
                      screws.revolute_twist([0, np.sin(angle), np.cos(angle)], [0.3, 0, 0])])
        return Chain(S, np.eye(4))

    assert describe(two_axes(0.5 * PARALLEL_TOL)).pairs[0].relation == "parallel"
    assert describe(two_axes(2 * PARALLEL_TOL)).pairs[0].relation == "skew"
    # every axis through the origin and the tip there too: the scale is the floor, not 0
    S = np.array([screws.revolute_twist([0, 0, 1], [0, 0, 0]), screws.revolute_twist([1, 0, 0], [0, 0, 0])])
    assert robot_scale(Chain(S, np.eye(4))) == SCALE_FLOOR


def test_to_dict_is_json_ready():
    import json

    d = describe(urdfkin.load("ur5", tip="tool0")).to_dict()
    text = json.dumps(d, allow_nan=False)
    assert json.loads(text)["family"] == d["family"]
    assert [p["relation"] for p in d["pairs"]][:2] == ["intersecting", "parallel"]
    assert geometry.markdown(d).startswith("Kinematic family: **6R")
