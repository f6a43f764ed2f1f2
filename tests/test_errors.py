"""The error tree: every input error is a ValueError, every unknown name a LookupError (errors.py)."""

import inspect

import pytest

import urdfkin
from urdfkin import errors
from urdfkin.viz import html_export, meshes

# Errors that are not about the input's values: a resource limit of an export, a missing browser.
NOT_INPUT = {"ExportLimitError", "ExportTooLargeError", "ExportTimeoutError", "BrowserError"}
UNKNOWN_NAMES = {"UnknownNameError", "UnknownRobotError", "UnknownFrameError", "UnknownLinkError"}


def _error_classes():
    for module in (errors, meshes, html_export):
        for name, cls in inspect.getmembers(module, inspect.isclass):
            if issubclass(cls, errors.UrdfkinError) and cls is not errors.UrdfkinError and name not in NOT_INPUT:
                yield name, cls


def test_every_input_error_is_a_value_error_and_every_unknown_name_a_lookup_error():
    classes = dict(_error_classes())
    assert {"UnknownRobotError", "UrdfReadError", "AmbiguousTipError", "MeshFormatError", "TrajectoryFileError"} <= set(classes)
    not_value = sorted(name for name, cls in classes.items() if not issubclass(cls, ValueError))
    assert not_value == []
    not_lookup = sorted(name for name in UNKNOWN_NAMES if not issubclass(classes[name], LookupError))
    assert not_lookup == []


def test_the_loader_raises_them(tmp_path):
    with pytest.raises(LookupError, match="did you mean ur5"):
        urdfkin.load("ur55")
    with pytest.raises(ValueError, match="leaves"):
        urdfkin.load("ur5")
    with pytest.raises(ValueError):
        urdfkin.load(tmp_path / "missing.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='r'><link name='a'/><joint name='j' type='fixed'><parent link='a'/>"
                   "<child link='b'/></joint></robot>")
    with pytest.raises(LookupError, match="'b'"):
        urdfkin.load(bad)


def test_an_unknown_tip_lists_the_nearest_frames():
    with pytest.raises(LookupError, match=r"nearest: panda_hand\b"):
        urdfkin.load("panda", tip="panda_hnd")
    # nothing close: still the nearest few, never a bare "no frame named"
    with pytest.raises(LookupError, match=r"no frame named 'qqqq' \(nearest: \w+"):
        urdfkin.load("ur5", tip="qqqq")


def test_a_bad_obj_face_keeps_its_own_message():
    """MeshFormatError is now a ValueError: the OBJ reader's ``except ValueError`` must not re-word it."""
    with pytest.raises(meshes.MeshFormatError, match="fewer than three vertices"):
        meshes.obj_triangles(b"v 0 0 0\nv 1 0 0\nf 1 2\n", "m.obj")
    with pytest.raises(meshes.MeshFormatError, match="not numbers"):
        meshes.obj_triangles(b"v 0 0 x\n", "m.obj")
