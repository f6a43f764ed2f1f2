"""Tests of urdfkin.model.intake: the bad-URDF corpus, generated limits, example-robot-data, fuzzing.

Reference values come from the corpus table (tests/bad_urdf/expected.py, derived by hand from the
files), from Pinocchio and yourdfpy computed here, and from an rpy -> matrix written here.
"""

from __future__ import annotations

import copy
import dataclasses
import importlib.util
import io
import math
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from urdfkin import errors as E
from urdfkin.model import intake
from urdfkin.model.intake import (
    DEFAULT_MAX_BYTES,
    DEFAULT_MAX_DEPTH,
    DEFAULT_MAX_LINKS,
    UrdfDocument,
    parse_urdf,
    read_urdf,
)

HERE = Path(__file__).parent
CORPUS = HERE / "bad_urdf"
_spec = importlib.util.spec_from_file_location("bad_urdf_expected", CORPUS / "expected.py")
EXPECTED = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(EXPECTED)

TUTORIAL_ARMS = sorted((HERE.parent / "urdf").glob("*.urdf"))
ERD_ROBOTS = Path(sys.prefix) / "lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots"
ERD_FILES = sorted(ERD_ROBOTS.glob("**/*.urdf"))
# example-robot-data files that are broken upstream: file name -> (error class, problem substring)
ERD_REFUSED = {
    "ur3.urdf": (E.RootElementError, "missing or empty 'name'"),  # Pinocchio refuses it too
    "falcon.urdf": (E.UnknownLinkError, "child link 'Z_propeller' does not exist"),  # Pinocchio too
    # eight <mimic joint="index_q1"> whose leader is called Left_index_q1; Pinocchio loads it only
    # by ignoring every mimic (its default), and refuses it with mimic=True
    "alex_psyonic_hands.urdf": (E.MimicError, "leader joint 'index_q1' does not exist"),
}
NQ = {"revolute": 1, "prismatic": 1, "continuous": 2, "floating": 7, "planar": 4, "fixed": 0}
TOL = 1e-12


# ------------------------------------------------------------------------------ independent helpers


def rpy_matrix(rpy) -> np.ndarray:
    """URDF fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cx, sx, cy, sy, cz, sz = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


def origin_matrix(joint) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rpy_matrix(joint.rpy)
    T[:3, 3] = joint.xyz
    return T


def as_read(lower, upper) -> tuple[float, float]:
    """Limits as urdfkin reads them: lower > upper means no limit (README, urdfkin.model.quirks)."""
    return (-math.inf, math.inf) if lower > upper else (float(lower), float(upper))


def assert_matches_pinocchio(doc: UrdfDocument, source: Path | bytes):
    """Pinocchio's model of the same file (or text) has our moving joints, parents, nq, placements,
    axes and limits."""
    model = pin.buildModelFromUrdf(str(source)) if isinstance(source, Path) else pin.buildModelFromXML(source.decode())
    data = model.createData()
    moving = {j.name: j for j in doc.joints if j.type != "fixed"}
    names = list(model.names)[1:]
    assert sorted(names) == sorted(moving)
    assert model.nq == sum(NQ[j.type] for j in doc.joints)
    pin.computeJointJacobians(model, data, pin.neutral(model))
    for i, name in enumerate(names, start=1):
        joint = moving[name]
        # placement in the parent Pinocchio joint = fixed-joint origins since the moving ancestor, then own
        placement, link, ancestor = origin_matrix(joint), joint.parent, "universe"
        while link in doc.parent_joint:
            pj = doc.parent_joint[link]
            if pj.type != "fixed":
                ancestor = pj.name
                break
            placement = origin_matrix(pj) @ placement
            link = pj.parent
        assert model.names[model.parents[i]] == ancestor, name
        assert np.allclose(model.jointPlacements[i].homogeneous, placement, atol=1e-9), name
        if joint.type in ("revolute", "continuous", "prismatic"):
            jacobian = np.reshape(pin.getJointJacobian(model, data, i, pin.LOCAL), (6, model.nv))
            column = jacobian[:, model.joints[i].idx_v]  # Pinocchio order (v, ω)
            expected = np.r_[joint.axis, np.zeros(3)] if joint.type == "prismatic" else np.r_[np.zeros(3), joint.axis]
            assert np.allclose(column, expected, atol=1e-9), name
        if joint.type in ("revolute", "prismatic"):
            iq = model.joints[i].idx_q
            assert as_read(model.lowerPositionLimit[iq], model.upperPositionLimit[iq]) == (joint.lower, joint.upper), name


def assert_matches_yourdfpy(doc: UrdfDocument, source: Path | bytes):
    """yourdfpy's reading of the same file (or text) has our joints, links, origins, axes, limits, mimics."""
    robot = yourdfpy.URDF.load(str(source) if isinstance(source, Path) else io.BytesIO(source),
                               build_scene_graph=False, load_meshes=False,
                               build_collision_scene_graph=False, load_collision_meshes=False).robot
    assert robot.name == doc.name
    assert [link.name for link in robot.links] == list(doc.links)
    assert [j.name for j in robot.joints] == [j.name for j in doc.joints]
    for theirs, ours in zip(robot.joints, doc.joints):
        assert (theirs.type, theirs.parent, theirs.child) == (ours.type, ours.parent, ours.child)
        origin = np.eye(4) if theirs.origin is None else theirs.origin
        assert np.allclose(origin, origin_matrix(ours), atol=1e-12), ours.name
        if ours.type in intake.AXIS_TYPES:
            assert np.allclose(theirs.axis / np.linalg.norm(theirs.axis), ours.axis, atol=1e-12), ours.name
        if ours.type in intake.LIMITED_TYPES:
            assert as_read(theirs.limit.lower or 0.0, theirs.limit.upper or 0.0) == (ours.lower, ours.upper), ours.name
        if ours.mimic is not None:
            assert (theirs.mimic.joint, theirs.mimic.multiplier or 1.0, theirs.mimic.offset or 0.0) == tuple(ours.mimic)


def assert_consistent(doc: UrdfDocument):
    """Invariants of every accepted document (independent of what the file said)."""
    assert len(doc.joints) == len(doc.links) - 1
    assert set(doc.children) == set(doc.links) and doc.root in doc.links and doc.root not in doc.parent
    assert set(doc.leaves) == {link for link, kids in doc.children.items() if not kids}
    for j in doc.joints:
        assert j.type in intake.JOINT_TYPES and j.parent in doc.links and j.child in doc.links
        for a in (j.xyz, j.rpy, j.axis):
            assert a.shape == (3,) and np.all(np.isfinite(a)) and not a.flags.writeable
        assert abs(np.linalg.norm(j.axis) - 1.0) < TOL and j.lower <= j.upper
        assert doc.parent_joint[j.child] is j and doc.parent[j.child] == j.parent
        if j.mimic is not None:
            assert doc.joint(j.mimic.leader).type in intake.ONE_DOF_TYPES
    for leaf in doc.leaves:
        path = doc.path_to(leaf)
        links = [doc.root] + [j.child for j in path]
        assert links[-1] == leaf and [j.parent for j in path] == links[:-1]


def chain_urdf(n_joints: int) -> str:
    """A serial chain l0 -> l1 -> ... of ``n_joints`` revolute joints."""
    links = "".join(f'<link name="l{i}"/>' for i in range(n_joints + 1))
    joints = "".join(
        f'<joint name="j{i}" type="revolute"><parent link="l{i}"/><child link="l{i + 1}"/>'
        f'<origin xyz="0 0 0.01"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        for i in range(n_joints))
    return f'<?xml version="1.0"?>\n<robot name="chain">{links}{joints}</robot>\n'


def star_urdf(n_links: int) -> str:
    """One root with ``n_links - 1`` fixed children (depth 1)."""
    links = "".join(f'<link name="l{i}"/>' for i in range(n_links))
    joints = "".join(f'<joint name="j{i}" type="fixed"><parent link="l0"/><child link="l{i}"/></joint>'
                     for i in range(1, n_links))
    return f'<robot name="star">{links}{joints}</robot>'


# ------------------------------------------------------------------------------------------ corpus


def test_corpus_table_covers_every_file():
    files = {p.name for p in CORPUS.glob("*.urdf")}
    assert files == set(EXPECTED.REFUSED) | set(EXPECTED.ACCEPTED)
    assert not set(EXPECTED.REFUSED) & set(EXPECTED.ACCEPTED)
    assert len(EXPECTED.REFUSED) >= 40


@pytest.fixture
def loaders_poisoned(monkeypatch):
    """Make any call into Pinocchio's or yourdfpy's URDF readers fail the test."""
    def forbidden(*args, **kwargs):
        raise AssertionError("a URDF loader was reached")
    for name in ("buildModelFromUrdf", "buildModelFromXML", "buildGeomFromUrdf", "buildModelsFromUrdf"):
        if hasattr(pin, name):
            monkeypatch.setattr(pin, name, forbidden)
    monkeypatch.setattr(yourdfpy.URDF, "load", forbidden)


@pytest.mark.parametrize("name", sorted(EXPECTED.REFUSED))
def test_refused(name, loaders_poisoned):
    cls, element, problem = EXPECTED.REFUSED[name]
    path = CORPUS / name
    with pytest.raises(E.UrdfkinError) as info:
        read_urdf(path)
    err = info.value
    assert type(err) is cls, f"{name}: {type(err).__name__}: {err}"
    message = str(err)
    assert message.startswith(str(path)), message  # names the file first
    assert element in message and problem in message, message
    if isinstance(err, E.UrdfStructureError):
        assert err.source == str(path) and element in err.element and problem in err.problem


@pytest.mark.parametrize("name", sorted(EXPECTED.ACCEPTED))
def test_accepted(name):
    facts = EXPECTED.ACCEPTED[name]
    path = CORPUS / name
    doc = read_urdf(path)
    assert doc.path == path and doc.source == str(path)
    for key in ("name", "root", "links", "leaves"):
        if key in facts:
            assert getattr(doc, key) == facts[key], key
    assert tuple(j for j, _ in doc.ignored_mimics) == facts.get("ignored", ())
    for link, kids in facts.get("children", {}).items():
        assert doc.children[link] == kids
    for link, joints in facts.get("paths", {}).items():
        assert tuple(j.name for j in doc.path_to(link)) == joints
    if facts.get("joints") == {}:
        assert doc.joints == ()
    for jname, jfacts in facts.get("joints", {}).items():
        joint = doc.joint(jname)
        for key, value in jfacts.items():
            got = getattr(joint, key)
            if key in ("xyz", "rpy", "axis"):
                assert np.allclose(got, value, atol=TOL, rtol=0), (jname, key, got)
            elif key == "mimic":
                assert (got if got is None else tuple(got)) == value, (jname, got)
            else:
                assert got == value, (jname, key, got)
    assert_consistent(doc)
    assert_matches_pinocchio(doc, path)
    assert_matches_yourdfpy(doc, path)


# -------------------------------------------------------------------------- generated limits, files


def test_deep_chain_5000_refused_before_pinocchio(tmp_path, loaders_poisoned):
    path = tmp_path / "deep.urdf"
    path.write_text(chain_urdf(5000))
    with pytest.raises(E.TooManyLinksError, match=f"more than max_links = {DEFAULT_MAX_LINKS} links"):
        read_urdf(path)
    with pytest.raises(E.TreeTooDeepError, match=f"link 'l{DEFAULT_MAX_DEPTH + 1}'.*max_depth = {DEFAULT_MAX_DEPTH}"):
        read_urdf(path, max_links=10_000)


def test_depth_limit_is_exact():
    assert parse_urdf(chain_urdf(50), max_depth=50).path_to("l50")[-1].name == "j49"
    with pytest.raises(E.TreeTooDeepError, match="link 'l50'"):
        parse_urdf(chain_urdf(50), max_depth=49)


def test_chain_at_default_max_depth_loads_in_pinocchio(tmp_path):
    """The depth limit is safely below Pinocchio's crash depth (it segfaults near 4000)."""
    path = tmp_path / "deep_ok.urdf"
    path.write_text(chain_urdf(DEFAULT_MAX_DEPTH))
    doc = read_urdf(path, max_dofs=DEFAULT_MAX_DEPTH)  # depth alone (the DOF limit is tested separately)
    assert len(doc.path_to(f"l{DEFAULT_MAX_DEPTH}")) == DEFAULT_MAX_DEPTH
    code = f"import pinocchio as pin; m = pin.buildModelFromUrdf({str(path)!r}); assert m.nq == {DEFAULT_MAX_DEPTH}"
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=60)
    assert run.returncode == 0, run.stderr.decode()[-500:]


def test_too_many_links():
    assert len(parse_urdf(star_urdf(DEFAULT_MAX_LINKS)).links) == DEFAULT_MAX_LINKS
    with pytest.raises(E.TooManyLinksError, match="robot 'star'.*max_links"):
        parse_urdf(star_urdf(DEFAULT_MAX_LINKS + 1))
    assert len(parse_urdf(star_urdf(30), max_links=30).leaves) == 29
    with pytest.raises(E.TooManyLinksError):
        parse_urdf(star_urdf(30), max_links=29)


def test_oversize_file(tmp_path, loaders_poisoned):
    big = tmp_path / "big.urdf"
    with big.open("wb") as f:  # sparse: costs no disk; refused from its size before any read
        f.truncate(DEFAULT_MAX_BYTES + 1)
    with pytest.raises(E.UrdfTooLargeError, match=f"{big}: file is {DEFAULT_MAX_BYTES + 1} bytes.*{DEFAULT_MAX_BYTES}"):
        read_urdf(big)
    small = CORPUS / "ok_extras.urdf"
    size = small.stat().st_size
    assert read_urdf(small, max_bytes=size).name == "extras"
    with pytest.raises(E.UrdfTooLargeError, match=str(small)):
        read_urdf(small, max_bytes=size - 1)


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(E.UrdfFileError, match=f"{tmp_path / 'nope.urdf'}: cannot read the file"):
        read_urdf(tmp_path / "nope.urdf")
    with pytest.raises(E.UrdfFileError, match="not a regular file"):
        read_urdf(tmp_path)
    with pytest.raises(E.UrdfFileError, match="not a regular file"):
        read_urdf("/dev/zero")  # a device is never read (it would never end)


def test_unreadable_file(tmp_path, monkeypatch):
    path = tmp_path / "locked.urdf"
    path.write_text(star_urdf(2))

    def refuse(self, *args, **kwargs):  # what open() does on a mode-000 file (root ignores modes)
        raise PermissionError(13, "Permission denied", str(self))
    monkeypatch.setattr(Path, "open", refuse)
    with pytest.raises(E.UrdfFileError, match=f"{path}: cannot read the file: Permission denied"):
        read_urdf(path)


def test_errors_are_urdfkin_errors_with_data():
    with pytest.raises(E.UrdfReadError) as info:
        parse_urdf("<robot", source="inline")
    assert (info.value.source, info.value.line) == ("inline", 1)
    with pytest.raises(E.UrdfStructureError) as info:
        parse_urdf('<robot name="r"><link name="a"/><link name="a"/></robot>', source="inline")
    assert info.value.element == "link 'a' (line 1)" and "first defined at line 1" in info.value.problem
    with pytest.raises(E.UrdfXmlError, match="not encodable"):
        parse_urdf('<robot name="\ud800"/>')


def test_document_api_and_immutability():
    doc = read_urdf(CORPUS / "ok_branching.urdf")
    assert [j.name for j in doc.path_to("l_hand")] == ["l_shoulder", "l_wrist"] and doc.path_to("torso") == []
    with pytest.raises(E.UnknownFrameError, match="l_hnad.*nearest: l_hand"):
        doc.path_to("l_hnad")
    with pytest.raises(E.UnknownFrameError, match="nearest: neck"):
        doc.joint("nek")
    with pytest.raises(dataclasses.FrozenInstanceError):
        doc.root = "head"
    with pytest.raises(TypeError):
        doc.children["torso"] = ()
    with pytest.raises(ValueError):
        doc.joint("neck").axis[0] = 2.0
    assert parse_urdf((CORPUS / "ok_branching.urdf").read_bytes()).path is None


def test_broken_mimic_can_be_ignored_explicitly():
    doc = read_urdf(CORPUS / "mimic_missing_leader.urdf", ignore_broken_mimic=True)
    assert doc.joint("elbow").mimic is None
    assert doc.ignored_mimics == (("elbow", "leader joint 'sholder' does not exist"),)
    with pytest.raises(E.MimicError, match="itself"):  # only a missing leader is ever ignored
        read_urdf(CORPUS / "mimic_self.urdf", ignore_broken_mimic=True)


# --------------------------------------------------------------------------- real robot descriptions


@pytest.mark.skipif(not TUTORIAL_ARMS, reason="the tutorial arms (urdf/*.urdf) are not written yet")
@pytest.mark.parametrize("path", TUTORIAL_ARMS, ids=lambda p: p.name)
def test_tutorial_arms_accepted(path):
    doc = read_urdf(path)
    assert_consistent(doc)
    assert_matches_pinocchio(doc, path)
    assert_matches_yourdfpy(doc, path)


def test_example_robot_data_all(capsys):
    assert len(ERD_FILES) >= 70
    start = time.perf_counter()
    accepted, refused = [], {}
    for path in ERD_FILES:
        try:
            accepted.append((path, read_urdf(path)))
        except E.UrdfkinError as err:
            refused[path.name] = err
    elapsed = time.perf_counter() - start
    assert set(refused) == set(ERD_REFUSED), {k: str(v) for k, v in refused.items()}
    for name, err in refused.items():
        cls, problem = ERD_REFUSED[name]
        assert type(err) is cls and problem in str(err), str(err)
    alex = next(p for p in ERD_FILES if p.name == "alex_psyonic_hands.urdf")
    doc = read_urdf(alex, ignore_broken_mimic=True)
    assert len(doc.ignored_mimics) == 8
    accepted.append((alex, doc))
    for path, doc in accepted:
        assert_consistent(doc)
        assert_matches_pinocchio(doc, path)
        assert_matches_yourdfpy(doc, path)
    with capsys.disabled():
        print(f"\nexample-robot-data: {len(ERD_FILES)} URDFs read in {elapsed:.2f} s, "
              f"{len(refused)} refused by default: {sorted(refused)}")


def test_biggest_example_robot_data_read_time(capsys):
    biggest = max(ERD_FILES, key=lambda p: p.stat().st_size)
    times = []
    for _ in range(5):
        start = time.perf_counter()
        read_urdf(biggest)
        times.append(time.perf_counter() - start)
    with capsys.disabled():
        print(f"\n{biggest.name} ({biggest.stat().st_size} bytes): read_urdf best {min(times) * 1e3:.1f} ms")
    assert min(times) < 1.0


# ------------------------------------------------------------------------------------------ fuzzing

FUZZ_BASES = [(CORPUS / n).read_text(encoding="utf-8")
              for n in ("ok_mimic.urdf", "ok_extras.urdf", "ok_floating_root.urdf", "ok_branching.urdf")]
ATTRS = ["name", "type", "link", "xyz", "rpy", "lower", "upper", "effort", "velocity", "joint",
         "multiplier", "offset", "value", "ixx", "size", "radius", "scale", "rgba"]
VALUES = st.one_of(
    st.sampled_from(["", "nan", "inf", "-inf", "1e999", "0 0 0", "1 2", "1 2 3 4", "x", "base", "upper", "fore",
                     "shoulder", "elbow", "finger_l", "torso", "revolute", "continuous", "prismatic", "fixed",
                     "floating", "planar", "spherical", "-1", "1e-300", "&amp;", "${pi}"]),
    st.text(max_size=12),
    st.floats().map(repr),
    st.lists(st.floats(-10, 10), min_size=3, max_size=3).map(lambda v: " ".join(map(repr, v))),
)
OPS = ["del_attr", "set_attr", "dup_elem", "del_elem", "rename", "move", "garbage", "truncate"]


@st.composite
def mutated_urdf(draw) -> bytes:
    """A valid corpus URDF after 1-4 random mutations of its elements, attributes or bytes."""
    root = ET.fromstring(draw(st.sampled_from(FUZZ_BASES)))
    text_ops = []
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(OPS))
        parents = [(p, c) for p in root.iter() for c in p]
        elems = list(root.iter())
        elem = draw(st.sampled_from(elems))
        if op == "del_attr" and elem.attrib:
            del elem.attrib[draw(st.sampled_from(sorted(elem.attrib)))]
        elif op == "set_attr":
            elem.set(draw(st.sampled_from(sorted(elem.attrib) + ATTRS)), draw(VALUES))
        elif op in ("dup_elem", "del_elem", "move") and parents:
            parent, child = draw(st.sampled_from(parents))
            if op == "dup_elem":
                parent.append(copy.deepcopy(child))
            else:
                parent.remove(child)
                if op == "move":
                    draw(st.sampled_from(list(root.iter()))).append(child)
        elif op == "rename":
            elem.tag = draw(st.sampled_from(["link", "joint", "robot", "origin", "axis", "limit", "mimic",
                                             "parent", "child", "inertial", "mass", "visual", "x"]))
        elif op in ("garbage", "truncate"):
            text_ops.append(op)
    data = ET.tostring(root, encoding="utf-8")
    for op in text_ops:
        at = draw(st.integers(0, len(data)))
        data = data[:at] if op == "truncate" else data[:at] + draw(st.binary(max_size=8)) + data[at:]
    return data


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated_urdf())
@pytest.mark.filterwarnings("ignore::urdfkin.errors.UrdfQuirkWarning")  # mutations make quirks too
def test_fuzz_intake_returns_document_or_urdfkin_error(data):
    """Never another exception; and whatever intake accepts, Pinocchio and yourdfpy read the same way."""
    try:
        doc = parse_urdf(data, source="fuzz")
    except E.UrdfkinError as err:
        assert str(err).startswith("fuzz")
        return
    assert_consistent(doc)
    assert_matches_pinocchio(doc, doc.data)  # the checked bytes, as open_robot hands them on
    assert_matches_yourdfpy(doc, doc.data)


def test_too_many_degrees_of_freedom_is_refused_before_pinocchio():
    """Pinocchio's createData() grows ~cubically with the DOF (500 DOF: 21 s, 7.8 GB): refuse early."""
    from urdfkin.errors import TooManyDofsError
    from urdfkin.model.intake import DEFAULT_MAX_DOFS

    def star(n):  # n revolute joints, each on its own branch off the root
        links = "".join(f'<link name="l{i}"/>' for i in range(n))
        joints = "".join(
            f'<joint name="j{i}" type="revolute"><parent link="root"/><child link="l{i}"/>'
            f'<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>' for i in range(n))
        return f'<robot name="star"><link name="root"/>{links}{joints}</robot>'

    assert len(parse_urdf(star(DEFAULT_MAX_DOFS)).joints) == DEFAULT_MAX_DOFS
    with pytest.raises(TooManyDofsError, match="max_dofs"):
        parse_urdf(star(DEFAULT_MAX_DOFS + 1))


@pytest.mark.parametrize("jtype", ["revolute", "continuous", "prismatic"])
@pytest.mark.parametrize("attr", ["effort", "velocity"])
def test_negative_effort_or_velocity_of_a_moving_joint_is_refused(jtype, attr):
    """Pinocchio turns effort and velocity into ranges [−x, x] and raises a bare ValueError on x < 0
    (found by the fuzz test): intake names the file, the joint and the attribute instead."""
    limit = {"lower": "-1", "upper": "1", "effort": "1", "velocity": "1", attr: "-1"}
    attrs = " ".join(f'{k}="{v}"' for k, v in limit.items())
    urdf = (f'<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="{jtype}">'
            f'<parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit {attrs}/></joint></robot>')
    with pytest.raises(E.BadNumberError, match=rf"^neg\.urdf.*joint 'j'.*{attr}=-1: must not be negative"):
        parse_urdf(urdf, source="neg.urdf")


def test_negative_effort_of_a_fixed_joint_is_still_read():
    """Pinocchio ignores a fixed joint's <limit>, so intake does not refuse the file for it."""
    urdf = ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="fixed">'
            '<parent link="a"/><child link="b"/><limit effort="-1" velocity="-1"/></joint></robot>')
    assert len(parse_urdf(urdf, source="fixed.urdf").joints) == 1
