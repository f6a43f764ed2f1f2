"""The real-world quirk corpus (tests/urdf_quirks/): each file is read with one warning per quirk, or
refused, as its table says (tests/urdf_quirks/expected.py, read off the files by hand).

That Pinocchio and yourdfpy read each tolerated file is checked here too (the reason to read it), as is
what they are handed: the checked, repaired bytes, from which they build what intake read."""

from __future__ import annotations

import importlib.util
import io
import math
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

import urdfkin
from urdfkin import errors as E
from urdfkin.cli import main
from urdfkin.model.intake import parse_urdf, read_urdf
from urdfkin.model.loading import open_robot
from urdfkin.model.validation import validate
from urdfkin.viz.urdf_visuals import document_visuals

CORPUS = Path(__file__).parent / "urdf_quirks"
_spec = importlib.util.spec_from_file_location("urdf_quirks_expected", CORPUS / "expected.py")
EXPECTED = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(EXPECTED)
TOLERATED, REFUSED = EXPECTED.TOLERATED, EXPECTED.REFUSED


def yourdfpy_robot(data: bytes):
    return yourdfpy.URDF.load(io.BytesIO(data), build_scene_graph=False, load_meshes=False,
                              build_collision_scene_graph=False, load_collision_meshes=False).robot


def as_read(lower, upper):
    """The documented convention: lower > upper is no limit."""
    return (-math.inf, math.inf) if lower > upper else (float(lower), float(upper))


def read_with_warnings(path):
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        doc = read_urdf(path)
    return doc, [w.message for w in record if isinstance(w.message, E.UrdfQuirkWarning)]


def test_table_covers_every_file():
    files = {p.name for p in CORPUS.glob("*.urdf")}
    assert files == set(TOLERATED) | set(REFUSED)
    assert not set(TOLERATED) & set(REFUSED)


@pytest.mark.parametrize("name", sorted(TOLERATED))
def test_tolerated_with_one_warning_each(name):
    path = CORPUS / name
    expected_warnings, joints = TOLERATED[name]
    doc, got = read_with_warnings(path)
    assert len(got) == len(expected_warnings), [str(w) for w in got]
    for w, (line, what) in zip(sorted(got, key=lambda w: w.line), sorted(expected_warnings)):
        assert w.source == str(path) and w.line == line and what in w.what, str(w)
        assert str(w) == f"{path}: line {line}: {w.what}" and "\n" not in str(w)
    assert sorted(doc.tolerated) == sorted(str(w) for w in got)
    for jname, facts in joints.items():
        joint = doc.joint(jname)
        for key, value in facts.items():
            got_value = getattr(joint, key)
            if key in ("xyz", "axis"):
                np.testing.assert_allclose(got_value, value, atol=1e-15)
            else:
                assert got_value == value, (jname, key, got_value)


@pytest.mark.parametrize("name", sorted(TOLERATED))
def test_the_other_readers_read_it_and_are_handed_the_checked_bytes(name):
    """Pinocchio reads the file as written (why it is tolerated), and Pinocchio and yourdfpy read the
    checked bytes with the same elbow joint as intake (limits by the documented convention)."""
    path = CORPUS / name
    doc, _ = read_with_warnings(path)
    raw = pin.buildModelFromUrdf(str(path))
    built = pin.buildModelFromXML(doc.text)
    elbow = doc.joint("elbow")
    for model in (raw, built):
        jid = model.getJointId("elbow")
        np.testing.assert_allclose(model.jointPlacements[jid].translation, elbow.xyz, atol=1e-15)
        iq = model.joints[jid].idx_q
        assert as_read(model.lowerPositionLimit[iq], model.upperPositionLimit[iq]) == (elbow.lower, elbow.upper)
    theirs = {j.name: j for j in yourdfpy_robot(doc.data).joints}["elbow"]
    np.testing.assert_allclose(theirs.axis, elbow.axis, atol=1e-15)
    assert as_read(theirs.limit.lower, theirs.limit.upper) == (elbow.lower, elbow.upper)


@pytest.mark.parametrize("name", sorted(TOLERATED))
def test_tolerated_file_loads_and_validates(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", E.UrdfQuirkWarning)
        chain = urdfkin.load(CORPUS / name, tip="fore")
        report = validate(CORPUS / name, tip="fore", samples=3, seed=1)
    facts = TOLERATED[name][1]["elbow"]
    assert (chain.lower[1], chain.upper[1]) == (facts["lower"], facts["upper"])
    assert report.passed, report.to_dict()


@pytest.mark.parametrize("name", sorted(EXPECTED.MESH_SCALES))
def test_four_number_mesh_scale_is_handed_on_as_three(name, capfd):
    """urdfdom drops a visual whose scale has four numbers (with an error on stderr) and yourdfpy keeps a
    4-vector: both get the repaired three, as do urdfkin's pages."""
    path = CORPUS / name
    doc, _ = read_with_warnings(path)
    scale = EXPECTED.MESH_SCALES[name]
    (visual,) = document_visuals(doc)
    assert visual.scale == scale
    base = {link.name: link for link in yourdfpy_robot(doc.data).links}["base"]
    np.testing.assert_allclose(base.visuals[0].geometry.mesh.scale, scale)
    capfd.readouterr()
    pin.buildModelFromXML(doc.text)
    assert "Mesh scale" not in capfd.readouterr().err
    pin.buildModelFromUrdf(str(path))  # the file as written: urdfdom complains (the reason for the repair)
    assert "Mesh scale was specified, but could not be parsed" in capfd.readouterr().err


def test_repaired_bytes_need_no_second_repair():
    doc, _ = read_with_warnings(CORPUS / "several_quirks.urdf")
    again = parse_urdf(doc.data, source="again")
    assert len(doc.tolerated) == 4
    assert not any("whitespace" in t or "four numbers" in t for t in again.tolerated), again.tolerated
    assert doc.data.startswith(b"<?xml")


def test_inverted_limits_reach_pinocchio_as_no_limit():
    with pytest.warns(E.UrdfQuirkWarning, match="read as no limit"):
        robot = open_robot(CORPUS / "inverted_limits_revolute.urdf")
    for model in (robot.model, robot.check_model):
        iq = model.joints[model.getJointId("elbow")].idx_q
        assert (model.lowerPositionLimit[iq], model.upperPositionLimit[iq]) == (-math.inf, math.inf)


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_refused(name):
    cls, element, problem = REFUSED[name]
    path = CORPUS / name
    with pytest.raises(E.UrdfkinError) as info:
        read_urdf(path)
    err = info.value
    assert type(err) is cls, f"{name}: {type(err).__name__}: {err}"
    message = str(err)
    assert message.startswith(str(path)) and element in message and problem in message, message


def test_cli_prints_each_warning_on_one_line(capsys):
    path = CORPUS / "several_quirks.urdf"
    assert main(["info", str(path), "--tip", "fore"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 4, err
    lines = sorted(int(e.split(": line ")[1].split(":")[0]) for e in err)
    assert lines == [2, 6, 6, 23]
    assert all(e.startswith(f"urdfkin: warning: {path}: line ") for e in err), err


def test_warning_classes():
    assert issubclass(E.UrdfQuirkWarning, E.UrdfkinWarning) and issubclass(E.UrdfkinWarning, UserWarning)
