"""What is checked is what is built: Pinocchio, yourdfpy and the page's visuals are built from the bytes
intake checked, not from the file read again; meshes are opened without following a swapped symlink."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from urdfkin.model import loading, sources
from urdfkin.model.loading import open_robot
from urdfkin.model.validation import validate
from urdfkin.viz import meshes
from urdfkin.viz.meshes import MeshOutsideRootsError, load_mesh, make_roots
from urdfkin.viz.urdf_visuals import document_visuals


def arm(length: float, box: str = "0.1 0.1 0.1", extra_joint: bool = False) -> str:
    """base -> upper (revolute about y at height ``length``), optionally -> fore."""
    text = (f'<robot name="arm"><link name="base"><visual><geometry><box size="{box}"/></geometry></visual></link>'
            '<link name="upper"/>'
            f'<joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>'
            f'<origin xyz="0 0 {length}"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
    if extra_joint:
        text += ('<link name="fore"/><joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>'
                 '<origin xyz="0 0 0.7"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
    return text + "</robot>"


@pytest.fixture
def swapped_after_intake(tmp_path, monkeypatch):
    """A URDF that is replaced by another robot right after intake has read and checked it."""
    path = tmp_path / "arm.urdf"
    path.write_text(arm(0.5))
    real = sources.read_source

    def read_then_swap(source, **kwargs):
        doc = real(source, **kwargs)
        path.write_text(arm(2.0, box="9 9 9", extra_joint=True))  # another robot, same file name
        return doc

    monkeypatch.setattr(loading, "read_source", read_then_swap)
    return path


def test_pinocchio_builds_the_checked_bytes(swapped_after_intake):
    robot = open_robot(swapped_after_intake)
    assert [j.name for j in robot.document.joints] == ["shoulder"]
    for model in (robot.model, robot.check_model):
        assert model.nq == 1 and list(model.names)[1:] == ["shoulder"]
        np.testing.assert_allclose(model.jointPlacements[1].translation, [0, 0, 0.5])


def test_yourdfpy_reads_the_checked_bytes(swapped_after_intake):
    robot = open_robot(swapped_after_intake)
    report = validate(robot.chain("upper"), samples=3)  # the file now says 2.0 m and has an extra joint
    assert report.passed and not report.yourdfpy_problems, report.to_dict()


def test_page_visuals_come_from_the_checked_bytes(swapped_after_intake):
    robot = open_robot(swapped_after_intake)
    (visual,) = document_visuals(robot.document)
    assert visual.size == (0.1, 0.1, 0.1)


# --------------------------------------------------------------------------------------- meshes


STL = (b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
       b"endfacet\nendsolid t\n")


@pytest.fixture
def mesh_tree(tmp_path):
    root = tmp_path / "root"
    (root / "pkg" / "meshes").mkdir(parents=True)
    (root / "pkg" / "meshes" / "part.stl").write_bytes(STL)
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "part.stl").write_bytes(STL.replace(b"vertex 1 0 0", b"vertex 7 7 7"))  # "the secret"
    return root, outside


def swap_after_resolve(monkeypatch, swap):
    """Run ``swap(checked_path)`` between the mesh resolver's check and the open."""
    real = meshes.resolve

    def resolve_then_swap(*args, **kwargs):
        path = real(*args, **kwargs)
        swap(path)
        return path

    monkeypatch.setattr(meshes, "resolve", resolve_then_swap)


def test_mesh_reads_when_nothing_changes(mesh_tree):
    root, _ = mesh_tree
    mesh = load_mesh("package://pkg/meshes/part.stl", make_roots([root]))
    assert np.frombuffer(mesh.data, np.float32).reshape(-1, 3)[1].tolist() == [1, 0, 0]


def test_mesh_swapped_for_a_symlink_is_refused(mesh_tree, monkeypatch):
    root, outside = mesh_tree

    def to_symlink(path):
        path.unlink()
        path.symlink_to(outside / "part.stl")

    swap_after_resolve(monkeypatch, to_symlink)
    with pytest.raises(MeshOutsideRootsError, match="changed after it was checked"):
        load_mesh("package://pkg/meshes/part.stl", make_roots([root]))


def test_mesh_replaced_by_another_file_is_refused(mesh_tree, monkeypatch, tmp_path):
    """Swapped between the open's lstat and open: another inode than the one checked."""
    root, outside = mesh_tree
    real_open = os.open

    def swap_then_open(path, flags, *args, **kwargs):
        if str(path).endswith("part.stl"):
            os.replace(outside / "part.stl", path)
        return real_open(path, flags, *args, **kwargs)

    monkeypatch.setattr(meshes.os, "open", swap_then_open)
    with pytest.raises(MeshOutsideRootsError, match="another file was opened"):
        load_mesh("package://pkg/meshes/part.stl", make_roots([root]))


def test_mesh_folder_swapped_for_a_symlink_is_refused(mesh_tree, monkeypatch):
    """O_NOFOLLOW guards only the last component: a folder on the path swapped for a symlink to a
    folder with a file of the same name is caught by comparing the opened file with the checked one."""
    root, outside = mesh_tree

    def folder_to_symlink(path: Path):
        folder = path.parent
        folder.rename(folder.with_name("meshes_old"))
        folder.symlink_to(outside, target_is_directory=True)

    swap_after_resolve(monkeypatch, folder_to_symlink)
    with pytest.raises(MeshOutsideRootsError, match="changed after it was checked"):
        load_mesh("package://pkg/meshes/part.stl", make_roots([root]))
