"""The tutorial's arms as URDF files (urdf/*.urdf) and robot-name resolution (urdfkin.model.robots).

Expected values come from the tutorial and errata.md (Sections 5, 6, 8.1, 9, 10.5) or from closed
forms written out here; the poses are computed by Pinocchio inside the tests, never by urdfkin.
Units: metres, radians.
"""

from __future__ import annotations

import contextlib
import io
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from urdfkin.errors import InvalidInputError, UnknownRobotError, UrdfReadError
from urdfkin.model.robots import (
    TUTORIAL_ARMS,
    RobotSource,
    example_robot_names,
    example_robot_unmapped,
    resolve_robot,
    tutorial_urdf_path,
)
from urdfkin.lie.screws import pin_to_twist

ATOL = 1e-9
TOOL = "tool"
SQRT_HALF = np.sqrt(0.5)
DEG = np.pi / 180.0
MIN_EXAMPLE_ROBOTS = 50


# ----------------------------------------------------------------------------- helpers
def _model(name: str) -> pin.Model:
    return pin.buildModelFromUrdf(str(tutorial_urdf_path(name)))


def _tool_pose(model: pin.Model, q) -> np.ndarray:
    """T_base_tool (4, 4) computed by Pinocchio at configuration q."""
    data = model.createData()
    pin.forwardKinematics(model, data, np.asarray(q, dtype=float))
    pin.updateFramePlacements(model, data)
    return data.oMf[model.getFrameId(TOOL, pin.BODY)].homogeneous


def _space_screw_axes(model: pin.Model) -> np.ndarray:
    """Screw axes at q = 0 in base coordinates, (n, 6) rows (ω, v), from Pinocchio's WORLD Jacobian."""
    data = model.createData()
    q0 = pin.neutral(model)
    pin.computeJointJacobians(model, data, q0)
    pin.updateFramePlacements(model, data)
    J = pin.getFrameJacobian(model, data, model.getFrameId(TOOL, pin.BODY), pin.WORLD)
    return pin_to_twist(J.T)


def _planar_pose(T: np.ndarray) -> tuple[float, float, float]:
    """(x, y, θ) of a transform whose rotation is about z."""
    return T[0, 3], T[1, 3], np.arctan2(T[1, 0], T[0, 0])


def _rot_z(theta: float) -> np.ndarray:
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _ancestor_joints(model: pin.Model, joint_id: int) -> set[int]:
    ids = set()
    while joint_id > 0:
        ids.add(joint_id)
        joint_id = model.parents[joint_id]
    return ids


# ----------------------------------------------------------------------------- the files
@pytest.mark.parametrize("name", TUTORIAL_ARMS)
def test_tutorial_file_is_valid_urdf_with_limits_inertias_and_primitive_visuals(name):
    path = tutorial_urdf_path(name)
    model = pin.buildModelFromUrdf(str(path))
    assert model.existFrame(TOOL)
    geoms = pin.buildGeomFromUrdf(model, str(path), pin.VISUAL)
    assert geoms.ngeoms > 0

    urdf = yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=False)
    assert urdf.base_link == "base_link"
    assert urdf.joint_map["tool_joint"].type == "fixed"
    assert urdf.joint_map["tool_joint"].child == TOOL
    movable = [j for j in urdf.robot.joints if j.type != "fixed"]
    chain_joints = sorted((j.name for j in movable), key=lambda s: int(s.removeprefix("joint")))
    assert chain_joints == [f"joint{i}" for i in range(1, len(movable) + 1)]
    for joint in movable:
        lim = joint.limit
        assert None not in (lim.lower, lim.upper, lim.effort, lim.velocity), joint.name
        assert lim.lower < lim.upper and lim.effort > 0 and lim.velocity > 0, joint.name
    for link in urdf.robot.links:
        assert link.inertial is not None and link.inertial.mass > 0, link.name
        assert link.visuals, link.name
        for vis in link.visuals:
            g = vis.geometry
            assert g.mesh is None and (g.box or g.cylinder or g.sphere), link.name


@pytest.mark.parametrize("name", TUTORIAL_ARMS)
def test_yourdfpy_and_pinocchio_agree_on_the_tool(name):
    """A second, independent reading of each file: yourdfpy's tool pose equals Pinocchio's."""
    path = str(tutorial_urdf_path(name))
    model = pin.buildModelFromUrdf(path)
    urdf = yourdfpy.URDF.load(path, build_scene_graph=True, load_meshes=False)
    pin.seed(7)
    for _ in range(3):
        q = pin.randomConfiguration(model)
        urdf.update_cfg({joint: q[model.joints[model.getJointId(joint)].idx_q]
                         for joint in urdf.actuated_joint_names})
        np.testing.assert_allclose(urdf.get_transform(TOOL, "base_link"), _tool_pose(model, q), atol=ATOL)


def test_planar_2r_matches_eq_8_1():
    model = _model("planar_2r")
    assert model.nq == 2
    L = 1.0
    for q in ([0.0, 0.0], [0.3, -1.2], [2.0, 0.7]):
        x, y, theta = _planar_pose(_tool_pose(model, q))
        assert x == pytest.approx(L * np.cos(q[0]) + L * np.cos(q[0] + q[1]), abs=ATOL)
        assert y == pytest.approx(L * np.sin(q[0]) + L * np.sin(q[0] + q[1]), abs=ATOL)
        # the tool frame is aligned with link 2
        assert np.cos(theta - q[0] - q[1]) == pytest.approx(1.0, abs=ATOL)


def test_planar_3r_rest_pose_and_joint_axes():
    model = _model("planar_3r")
    expected = np.array([[0, -1, 0, 0], [1, 0, 0, 9.5], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=float)
    np.testing.assert_allclose(_tool_pose(model, np.zeros(3)), expected, atol=ATOL)
    # joint axes at rest at (0, 0), (0, 3.5), (0, 7): 2D unit twists (0,0,1), (3.5,0,1), (7,0,1),
    # i.e. 3D twists (ω, p × ω) with ω = z
    S = _space_screw_axes(model)
    expected_S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 3.5, 0, 0], [0, 0, 1, 7, 0, 0]], dtype=float)
    np.testing.assert_allclose(S, expected_S, atol=ATOL)


def test_planar_3r_figure_5_1():
    model = _model("planar_3r")
    q = np.array([-30.0, -45.0, -90.0]) * DEG
    T = _tool_pose(model, q)
    x, y, theta = _planar_pose(T)
    assert (x, y) == pytest.approx((5.777788, 1.522141), abs=1e-6)
    assert theta == pytest.approx(-75.0 * DEG, abs=ATOL)
    np.testing.assert_allclose(T[:3, :3], _rot_z(-75.0 * DEG), atol=ATOL)
    # the errata's closed form (Eq. 5.3 corrected) at a few more configurations
    for q in ([0.4, -0.2, 1.1], [-2.0, 1.5, 0.3]):
        a, b = q[0] + q[1], q[0] + q[1] + q[2]
        x, y, theta = _planar_pose(_tool_pose(model, q))
        assert x == pytest.approx(-3.5 * np.sin(q[0]) - 3.5 * np.sin(a) - 2.5 * np.sin(b), abs=ATOL)
        assert y == pytest.approx(3.5 * np.cos(q[0]) + 3.5 * np.cos(a) + 2.5 * np.cos(b), abs=ATOL)
        assert np.cos(theta - (b + np.pi / 2)) == pytest.approx(1.0, abs=ATOL)


def test_planar_redundant_has_ten_half_metre_links():
    model = _model("planar_redundant")
    assert model.nq == 10
    np.testing.assert_allclose(_tool_pose(model, np.zeros(10)), pin.SE3(np.eye(3), np.array([5.0, 0, 0])).homogeneous,
                               atol=ATOL)
    S = _space_screw_axes(model)
    # joint j about z through ((j-1) * 0.5, 0): twist (0,0,1, p × z) = (0,0,1, 0, -(j-1)*0.5, 0)
    expected = np.array([[0, 0, 1, 0, -0.5 * j, 0] for j in range(10)], dtype=float)
    np.testing.assert_allclose(S, expected, atol=ATOL)
    q = np.linspace(-0.5, 0.4, 10)
    angles = np.cumsum(q)
    x, y, theta = _planar_pose(_tool_pose(model, q))
    assert (x, y) == pytest.approx((0.5 * np.cos(angles).sum(), 0.5 * np.sin(angles).sum()), abs=ATOL)
    assert np.cos(theta - angles[-1]) == pytest.approx(1.0, abs=ATOL)


def test_pincher_rest_pose_and_twists_of_section_10_5():
    model = _model("pincher")
    np.testing.assert_allclose(_tool_pose(model, np.zeros(model.nq)),
                               pin.SE3(np.eye(3), np.array([0, 0, 0.275])).homogeneous, atol=ATOL)
    # ξ1 = (0,0,1,0,0,0), ξ2 = (1,0,0,0,0,0), ξ3 = (1,0,0,0,10.5,0) cm, ξ4 = (1,0,0,0,21,0) cm
    expected = np.array([[0, 0, 1, 0, 0, 0], [1, 0, 0, 0, 0, 0],
                         [1, 0, 0, 0, 0.105, 0], [1, 0, 0, 0, 0.21, 0]], dtype=float)
    S = _space_screw_axes(model)
    np.testing.assert_allclose(S[:4], expected, atol=ATOL)
    np.testing.assert_allclose(S[4:], 0.0, atol=ATOL)  # the gripper does not move the tool


def test_pincher_figure_10_2():
    model = _model("pincher")
    q = np.zeros(model.nq)
    q[:4] = np.array([-45.0, -45.0, -45.0, 0.0]) * DEG
    T = _tool_pose(model, q)
    # errata: (24.4246·√½, 24.4246·√½, 10.5·√½) cm, where 24.4246 = (21 sin 45° + 21 + 13) / 2
    reach = (0.21 * SQRT_HALF + 0.21 + 0.13) / 2
    assert reach == pytest.approx(0.244246, abs=1e-6)
    np.testing.assert_allclose(T[:3, 3], [reach * SQRT_HALF, reach * SQRT_HALF, 0.105 * SQRT_HALF], atol=ATOL)
    np.testing.assert_allclose(T[:3, 3], [0.1727, 0.1727, 0.0742], atol=5e-5)  # printed (17.27, 17.27, 7.42) cm
    R = np.array([[SQRT_HALF, 0, SQRT_HALF], [-SQRT_HALF, 0, SQRT_HALF], [0, -1, 0]])
    np.testing.assert_allclose(T[:3, :3], R, atol=ATOL)


def test_pincher_gripper_is_a_branch_off_link4():
    model = _model("pincher")
    tool_joint = model.frames[model.getFrameId(TOOL, pin.BODY)].parentJoint
    chain = _ancestor_joints(model, tool_joint)
    assert {model.names[j] for j in chain} == {"joint1", "joint2", "joint3", "joint4"}
    gripper = [j for j in range(1, model.njoints) if j not in chain]
    assert [model.names[j] for j in gripper] == ["joint5", "joint6"]
    for j in gripper:
        assert model.names[model.parents[j]] == "joint4"  # attached to link4
        assert model.joints[j].shortname().startswith("JointModelP")  # prismatic
    limits = np.array([model.lowerPositionLimit[:4], model.upperPositionLimit[:4]])
    np.testing.assert_allclose(limits, [[-150 * DEG] * 4, [150 * DEG] * 4], atol=ATOL)


def test_scara_rrrp():
    model = _model("scara")
    assert [model.joints[j].shortname()[len("JointModel"):][0] for j in range(1, 5)] == ["R", "R", "R", "P"]
    base_height, l1, l2, quill = 0.5, 0.4, 0.3, 0.25  # as documented in scara.urdf
    for q in ([0, 0, 0, 0], [0.5, -1.0, 0.3, 0.15], [-2.0, 2.2, -3.0, 0.2]):
        T = _tool_pose(model, q)
        yaw = q[0] + q[1] + q[2]
        expected_p = [l1 * np.cos(q[0]) + l2 * np.cos(q[0] + q[1]),
                      l1 * np.sin(q[0]) + l2 * np.sin(q[0] + q[1]),
                      base_height - quill - q[3]]  # joint 4 slides along -z
        np.testing.assert_allclose(T[:3, 3], expected_p, atol=ATOL)
        np.testing.assert_allclose(T[:3, :3], _rot_z(yaw), atol=ATOL)
    assert (model.lowerPositionLimit[3], model.upperPositionLimit[3]) == pytest.approx((0.0, 0.2))


# ----------------------------------------------------------------------------- resolution
@pytest.mark.parametrize("name", TUTORIAL_ARMS)
def test_resolve_tutorial_arm(name):
    src = resolve_robot(name)
    assert isinstance(src, RobotSource)
    assert (src.name, src.kind, src.free_flyer) == (name, "tutorial", False)
    assert src.urdf_path == tutorial_urdf_path(name) and src.urdf_path.is_file()
    assert src.urdf_path.name == f"{name}.urdf"
    assert pin.buildModelFromUrdf(str(src.urdf_path)).existFrame(TOOL)


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_resolve_example_robot_data_arm_matches_its_loader(name):
    from example_robot_data import robots_loader

    src = resolve_robot(name)
    assert (src.name, src.kind, src.free_flyer) == (name, "example-robot-data", False)
    assert src.urdf_path.is_file()
    model = pin.buildModelFromUrdf(str(src.urdf_path))
    assert model.nq >= 6
    # the loader itself (builds a RobotWrapper: done here only, as the independent reference)
    with contextlib.redirect_stdout(io.StringIO()):
        loader = robots_loader.ROBOTS[name]()
    assert Path(loader.df_path).resolve() == src.urdf_path
    assert loader.robot.model.nq == model.nq
    geoms = pin.buildGeomFromUrdf(model, str(src.urdf_path), pin.VISUAL,
                                  package_dirs=[str(p) for p in src.package_dirs])
    assert geoms.ngeoms > 0


def test_example_robot_names_are_many_and_all_files_exist():
    names = example_robot_names()
    assert len(names) >= MIN_EXAMPLE_ROBOTS
    assert {"ur5", "panda", "talos_arm", "double_pendulum"} <= set(names)
    for name in names:
        src = resolve_robot(name)
        assert src.kind == "example-robot-data" and src.urdf_path.is_file(), name
        assert src.urdf_path.suffix == ".urdf", name
    assert resolve_robot("talos").free_flyer and not resolve_robot("talos_arm").free_flyer
    unmapped = example_robot_unmapped()
    assert "cassie" in unmapped and "SDF" in unmapped["cassie"]
    assert not set(unmapped) & set(names)


def test_resolve_file_path(tmp_path):
    target = tmp_path / "arms" / "my_arm.urdf"
    target.parent.mkdir()
    shutil.copy(tutorial_urdf_path("planar_2r"), target)
    for ref in (target, str(target)):
        src = resolve_robot(ref)
        assert (src.name, src.kind, src.urdf_path) == ("my_arm", "file", target.resolve())
        assert src.package_dirs == (target.parent.resolve(), tmp_path.resolve())
    assert pin.buildModelFromUrdf(str(src.urdf_path)).nq == 2


def test_bare_known_name_wins_over_a_file_of_that_name(tmp_path, monkeypatch):
    """'pincher' means the tutorial arm even beside a file called pincher; './pincher' is the file."""
    shutil.copy(tutorial_urdf_path("planar_2r"), tmp_path / "pincher")
    monkeypatch.chdir(tmp_path)
    assert resolve_robot("pincher").kind == "tutorial"
    src = resolve_robot("./pincher")
    assert src.kind == "file" and src.urdf_path == (tmp_path / "pincher").resolve()
    (tmp_path / "myarm").write_text("<robot name='m'><link name='a'/></robot>")
    assert resolve_robot("myarm").kind == "file"  # not a known name: an existing file is used


def test_directory_named_like_a_robot_does_not_shadow_it(tmp_path, monkeypatch):
    (tmp_path / "ur5").mkdir()
    monkeypatch.chdir(tmp_path)
    assert resolve_robot("ur5").kind == "example-robot-data"


@pytest.mark.parametrize(
    "typo, suggestion",
    [("pincer", "pincher"), ("planar3r", "planar_3r"), ("ur55", "ur5"), ("PINCHER", "pincher"), ("falcon", "falcon_bravo7_gripper")],
)
def test_unknown_name_suggests_the_nearest(typo, suggestion):
    with pytest.raises(UnknownRobotError) as info:
        resolve_robot(typo)
    assert suggestion in str(info.value)
    assert {"pincher", "ur5", "panda"} <= set(info.value.valid)


def test_tutorial_urdf_path_rejects_other_names():
    with pytest.raises(UnknownRobotError):
        tutorial_urdf_path("ur5")


@pytest.mark.parametrize("ref", ["no/such/arm.urdf", "missing.urdf", Path("pincher_missing")])
def test_missing_path_is_a_read_error(tmp_path, monkeypatch, ref):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(UrdfReadError) as info:
        resolve_robot(ref)
    assert str(ref) in str(info.value) and "does not exist" in str(info.value)


def test_directory_is_a_read_error(tmp_path):
    with pytest.raises(UrdfReadError) as info:
        resolve_robot(tmp_path)
    assert str(tmp_path) in str(info.value) and "directory" in str(info.value)


@pytest.mark.parametrize("ref", ["", "  ", 42, None])
def test_empty_or_non_path_reference_is_invalid_input(ref):
    with pytest.raises(InvalidInputError):
        resolve_robot(ref)


def test_import_is_light():
    code = (
        "import sys, urdfkin; before = set(sys.modules); import urdfkin.model.robots; "
        "new = set(sys.modules) - before; "
        "heavy = sorted(m for m in new if m.split('.')[0] in ('pinocchio', 'example_robot_data', 'numpy')); "
        "assert not heavy, heavy"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_special_files_are_named_for_what_they_are(tmp_path):
    with pytest.raises(UrdfReadError, match="not a regular file"):
        resolve_robot("/dev/null")
    link = tmp_path / "dangling.urdf"
    link.symlink_to(tmp_path / "missing.urdf")
    with pytest.raises(UrdfReadError, match="broken symbolic link"):
        resolve_robot(str(link))


def test_tutorial_arms_load_from_the_repository_root():
    """Python started in the checkout imports the source tree, where urdfkin.arms does not exist;
    the arms must still be found (in urdf/)."""
    root = Path(__file__).resolve().parent.parent
    code = "import urdfkin; print(urdfkin.load('pincher').n)"
    run = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.strip() == "4"


def test_an_example_robot_data_alias_warns_which_file_it_loads():
    """example-robot-data 5.0.0 maps "ur3" to the UR5 loader: resolving it warns and names the real UR3
    models; "ur5" itself and "ur3_limited" resolve without a warning. The reference is example-robot-data's
    own table (the loader class), not urdfkin's."""
    import warnings

    from example_robot_data import robots_loader

    from urdfkin.errors import UrdfkinWarning
    from urdfkin.model.robots import resolve_robot

    assert robots_loader.ROBOTS["ur3"] is robots_loader.ROBOTS["ur5"]  # the alias this test is about
    with pytest.warns(UrdfkinWarning, match=r"ur3: example-robot-data loads it with the ur5 loader.*ur3_limited"):
        source = resolve_robot("ur3")
    assert source.urdf_path == resolve_robot("ur5").urdf_path
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        resolve_robot("ur5")
        resolve_robot("ur3_limited")
