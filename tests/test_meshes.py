"""The safe mesh resolver (urdfkin.viz.meshes) and the .dae sanitiser (urdfkin.viz.dae).

Layout of every test tree (tmp_path):
    roots/pkg/meshes/ok.stl, ok.dae, tex.png      <- inside the package
    roots/other/x.stl                              <- another package in the same root
    outside/marker.stl, marker.png, secret.txt     <- outside every root
"""

from __future__ import annotations

import base64
import os
from pathlib import Path

import pytest

from urdfkin.viz import dae, meshes
from urdfkin.viz.limits import ExportLimits, ExportTooLargeError
from urdfkin.viz.meshes import (
    MeshFormatError,
    MeshNotFoundError,
    MeshOutsideRootsError,
    MeshTooLargeError,
    MeshUriError,
    load_mesh,
    make_roots,
    mesh_roots,
    resolve,
)

MARKER = b"URDFKIN-OUTSIDE-MARKER-7f3a9c"
PNG = b"\x89PNG\r\n\x1a\n" + b"inside-texture-bytes"

DAE = """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_images>
    <image id="inside"><init_from>tex.png</init_from></image>
    <image id="up"><init_from>{up}</init_from></image>
    <image id="abs"><init_from>file://{outside}/marker.png</init_from></image>
    <image id="web"><init_from>http://example.com/x.png</init_from></image>
    <image id="obfuscated"><init_from>&#46;&#46;/&#46;&#46;/&#46;&#46;/outside/marker.png</init_from></image>
    <image id="v15"><init_from><ref>{outside}/marker.png</ref></init_from></image>
    <image id="notimage"><init_from>fake.png</init_from></image>
  </library_images>
  <library_effects><effect id="e"><profile_COMMON><newparam sid="s"><surface type="2D">
    <init_from>inside</init_from></surface></newparam></profile_COMMON></effect></library_effects>
</COLLADA>
"""


@pytest.fixture
def tree(tmp_path):
    root = tmp_path / "roots"
    pkg = root / "pkg" / "meshes"
    pkg.mkdir(parents=True)
    (pkg / "ok.stl").write_bytes(b"solid inside\nendsolid inside\n")
    (pkg / "tex.png").write_bytes(PNG)
    (pkg / "fake.png").write_bytes(b"not an image " + MARKER)
    (root / "other").mkdir()
    (root / "other" / "x.stl").write_bytes(b"solid other\nendsolid other\n")
    out = tmp_path / "outside"
    out.mkdir()
    for name in ("marker.stl", "marker.png", "secret.txt"):
        (out / name).write_bytes(b"\x89PNG\r\n\x1a\n" + MARKER if name.endswith(".png") else MARKER)
    (pkg / "ok.dae").write_text(DAE.format(up="../../../outside/marker.png", outside=out))
    return {"root": root, "pkg": root / "pkg", "out": out, "tmp": tmp_path}


# ------------------------------------------------------------------------------ resolve: allowed


def test_package_uri_resolves_inside_its_package(tree):
    roots = make_roots([tree["root"]])
    assert resolve("package://pkg/meshes/ok.stl", roots) == (tree["pkg"] / "meshes" / "ok.stl").resolve()


def test_package_uri_with_empty_host(tree):
    """package:///pkg/... (example-robot-data's talos_full) is package://pkg/..., still confined."""
    roots = make_roots([tree["root"]])
    assert resolve("package:///pkg/meshes/ok.stl", roots).name == "ok.stl"
    with pytest.raises(MeshNotFoundError):
        resolve("package:////etc/passwd", roots)  # package 'etc' is in no root


def test_root_that_is_the_package_itself(tree):
    roots = make_roots([tree["pkg"]])
    assert resolve("package://pkg/meshes/ok.stl", roots).name == "ok.stl"


def test_relative_and_dotdot_that_stay_inside(tree):
    roots = make_roots([tree["root"]], base_dir=tree["pkg"] / "meshes")
    assert resolve("ok.stl", roots).name == "ok.stl"
    assert resolve("../meshes/ok.stl", roots).name == "ok.stl"
    assert resolve("package://pkg/meshes/../meshes/ok.stl", roots).name == "ok.stl"


def test_absolute_and_file_uri_inside(tree):
    roots = make_roots([tree["root"]])
    path = tree["pkg"] / "meshes" / "ok.stl"
    assert resolve(str(path), roots) == path.resolve()
    assert resolve(path.resolve().as_uri(), roots) == path.resolve()
    assert resolve("file://localhost" + str(path.resolve()), roots) == path.resolve()


def test_ros_package_path_is_a_root(tree):
    roots = mesh_roots(None, env={"ROS_PACKAGE_PATH": f"/nonexistent{os.pathsep}{tree['root']}"})
    assert resolve("package://pkg/meshes/ok.stl", roots).name == "ok.stl"
    assert not mesh_roots(None, env={}).roots


# ------------------------------------------------------------------------------ resolve: refused


@pytest.mark.parametrize("name", [
    "package://pkg/../../outside/marker.stl",
    "package://pkg/meshes/../../../outside/marker.stl",
    "package://pkg/../other/x.stl",  # inside a root, but escapes its package
])
def test_package_escape_is_refused(tree, name):
    with pytest.raises(MeshOutsideRootsError, match="escapes its package"):
        resolve(name, make_roots([tree["root"]]))


def test_absolute_path_outside_is_refused(tree):
    with pytest.raises(MeshOutsideRootsError):
        resolve(str(tree["out"] / "marker.stl"), make_roots([tree["root"]]))
    with pytest.raises(MeshOutsideRootsError):
        resolve("/dev/zero", make_roots([tree["root"]]))  # refused before anything is opened


def test_file_uri_outside_is_refused(tree):
    with pytest.raises(MeshOutsideRootsError):
        resolve((tree["out"] / "marker.stl").as_uri(), make_roots([tree["root"]]))
    with pytest.raises(MeshOutsideRootsError):  # percent-encoded dots are still dots
        resolve("file://" + str(tree["root"]) + "/%2e%2e/outside/marker.stl", make_roots([tree["root"]]))


def test_relative_dotdot_outside_is_refused(tree):
    roots = make_roots([], base_dir=tree["pkg"] / "meshes")
    with pytest.raises(MeshOutsideRootsError):
        resolve("../../../outside/marker.stl", roots)


def test_symlink_leading_outside_is_refused(tree):
    link = tree["pkg"] / "meshes" / "link.stl"
    link.symlink_to(tree["out"] / "marker.stl")
    with pytest.raises(MeshOutsideRootsError):
        resolve("package://pkg/meshes/link.stl", make_roots([tree["root"]]))


@pytest.mark.parametrize("name, problem", [
    ("http://example.com/a.stl", "not supported"),
    ("https://example.com/a.stl", "not supported"),
    ("model://pkg/a.stl", "not supported"),
    ("file://otherhost/etc/passwd", "only local files"),
    ("", "empty"),
    ("package://", "expected package://"),
    ("package://pkg", "expected package://"),
    ("a\x00.stl", "NUL"),
])
def test_bad_uris(tree, name, problem):
    with pytest.raises(MeshUriError, match=problem):
        resolve(name, make_roots([tree["root"]], base_dir=tree["pkg"]))


def test_relative_without_urdf_directory(tree):
    with pytest.raises(MeshUriError, match="relative"):
        resolve("meshes/ok.stl", make_roots([tree["root"]]))


def test_missing_files_and_packages(tree):
    roots = make_roots([tree["root"]])
    with pytest.raises(MeshNotFoundError, match="does not exist"):
        resolve("package://pkg/meshes/missing.stl", roots)
    with pytest.raises(MeshNotFoundError, match="package 'nopkg'"):
        resolve("package://nopkg/a.stl", roots)
    with pytest.raises(MeshNotFoundError):  # a directory is not a mesh
        resolve("package://pkg/meshes", roots)


# ------------------------------------------------------------------------------ reading


def test_size_limit_and_format(tree):
    roots = make_roots([tree["root"]])
    with pytest.raises(MeshTooLargeError):
        load_mesh("package://pkg/meshes/ok.stl", roots, limits=ExportLimits(max_mesh_bytes=10))
    (tree["pkg"] / "meshes" / "x.ply").write_bytes(b"ply")
    with pytest.raises(MeshFormatError, match="unsupported mesh format"):
        load_mesh("package://pkg/meshes/x.ply", roots)
    one = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n"
    (tree["pkg"] / "meshes" / "one.stl").write_bytes(one)
    embedded = 3 * 3 * 4  # one triangle: three float32 vertices
    with pytest.raises(ExportTooLargeError, match="max_total_bytes"):
        load_mesh("package://pkg/meshes/one.stl", roots, limits=ExportLimits(max_total_bytes=embedded - 1))
    assert len(load_mesh("package://pkg/meshes/one.stl", roots, limits=ExportLimits(max_total_bytes=embedded)).data) == embedded
    stl = load_mesh("package://pkg/meshes/ok.stl", roots, limits=ExportLimits(max_total_bytes=0))
    assert stl.format == "stl" and stl.data == b""  # an ASCII STL without facets embeds nothing


def test_stl_binary_and_ascii(tree):
    import struct

    import numpy as np

    tri = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 0], [0, 1, 0], [0, 0, 2]], np.float32)
    records = b"".join(struct.pack("<3f", 0, 0, 0) + t.tobytes() + b"\0\0" for t in tri.reshape(2, 9))
    binary = b"solid but binary".ljust(80, b" ") + struct.pack("<I", 2) + records  # header may say 'solid'
    ascii_stl = b"solid t\n" + b"".join(
        b"facet normal 0 0 0\nouter loop\n" + b"".join(b"vertex %g %g %g\n" % tuple(v) for v in t)
        + b"endloop\nendfacet\n" for t in tri.reshape(2, 3, 3)) + b"endsolid t\n"
    for data in (binary, ascii_stl):
        np.testing.assert_array_equal(meshes.stl_triangles(data, "t.stl"), tri)
    for bad in (b"\x00" * 83, b"not an stl", ascii_stl.replace(b"vertex 0 0 2", b"vertex 0 nan 2"),
                ascii_stl.replace(b"vertex 0 0 2\n", b"")):
        with pytest.raises(MeshFormatError):
            meshes.stl_triangles(bad, "t.stl")


def test_obj_faces():
    import numpy as np

    obj = b"# c\nmtllib secret.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\nf -4 -3 -1\n"
    tri = meshes.obj_triangles(obj, "q.obj")
    np.testing.assert_array_equal(tri, np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 0, 0], [1, 1, 0], [0, 1, 0],
                                                 [0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32))  # quad fanned
    for bad in (b"v 0 0 0\nf 1 2 3\n", b"v 0 0\nf 1 1 1\n", b"v a b c\n", b"v 0 0 0\nv 1 1 1\nf 1 2\n"):
        with pytest.raises(MeshFormatError):
            meshes.obj_triangles(bad, "q.obj")


def test_dae_primitives_get_shared_inputs(tree):
    """Meshcat's viewer drops a .dae whose primitives differ in inputs: TEXCOORD only on one of two
    <triangles> is removed, with its column of the index list."""
    text = ('<COLLADA><library_geometries><geometry><mesh>'
            '<triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/>'
            '<input semantic="TEXCOORD" source="#t" offset="1" set="0"/><p>0 10 1 11 2 12</p></triangles>'
            '<triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>3 4 5</p></triangles>'
            '</mesh></geometry></library_geometries></COLLADA>')
    (tree["pkg"] / "meshes" / "mixed.dae").write_text(text)
    mesh = load_mesh("package://pkg/meshes/mixed.dae", make_roots([tree["root"]]))
    assert "TEXCOORD" not in mesh.data and "<p>0 1 2</p>" in mesh.data and "<p>3 4 5</p>" in mesh.data
    assert any("different inputs" in w for w in mesh.warnings)


def test_uppercase_suffix(tree):
    (tree["pkg"] / "meshes" / "UP.STL").write_bytes(b"solid u\nendsolid u\n")
    assert load_mesh("package://pkg/meshes/UP.STL", make_roots([tree["root"]])).format == "stl"


# ------------------------------------------------------------------------------ dae textures


def test_dae_textures_inside_are_embedded_outside_are_not(tree):
    mesh = load_mesh("package://pkg/meshes/ok.dae", make_roots([tree["root"]]))
    assert mesh.format == "dae"
    embedded = [uri for uri in mesh.resources.values() if uri != dae.PLACEHOLDER_URI]
    assert embedded == ["data:image/png;base64," + base64.b64encode(PNG).decode()]
    assert len(mesh.resources) == 7 and len(mesh.warnings) == 6
    everything = mesh.data + "".join(mesh.resources.values())
    decoded = b"".join(base64.b64decode(u.split(",", 1)[1]) for u in mesh.resources.values())
    assert MARKER.decode() not in everything and MARKER not in decoded
    assert "outside" not in mesh.data and "example.com" not in mesh.data
    # the surface's <init_from> names an image id, not a file: left as it was
    assert "<init_from>inside</init_from>" in mesh.data


def test_dae_with_entities_is_refused(tree):
    evil = ('<?xml version="1.0"?><!DOCTYPE c [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
            "<COLLADA><asset>&x;</asset></COLLADA>")
    (tree["pkg"] / "meshes" / "evil.dae").write_text(evil)
    with pytest.raises(MeshFormatError, match="DOCTYPE or entity"):
        load_mesh("package://pkg/meshes/evil.dae", make_roots([tree["root"]]))


def test_dae_not_collada_or_not_xml(tree):
    (tree["pkg"] / "meshes" / "a.dae").write_text("<html/>")
    (tree["pkg"] / "meshes" / "b.dae").write_text("<COLLADA>")
    with pytest.raises(MeshFormatError, match="COLLADA"):
        load_mesh("package://pkg/meshes/a.dae", make_roots([tree["root"]]))
    with pytest.raises(MeshFormatError, match="not valid XML"):
        load_mesh("package://pkg/meshes/b.dae", make_roots([tree["root"]]))


def test_dae_too_deep(tree):
    deep = "<COLLADA>" + "<a>" * (dae.MAX_DAE_NESTING + 5) + "</a>" * (dae.MAX_DAE_NESTING + 5) + "</COLLADA>"
    (tree["pkg"] / "meshes" / "deep.dae").write_text(deep)
    with pytest.raises(MeshFormatError, match="nested"):
        load_mesh("package://pkg/meshes/deep.dae", make_roots([tree["root"]]))


def test_texture_size_limit(tree):
    mesh = load_mesh("package://pkg/meshes/ok.dae", make_roots([tree["root"]]),
                     limits=ExportLimits(max_texture_bytes=4))
    assert set(mesh.resources.values()) == {dae.PLACEHOLDER_URI}
    assert any("more than the limit" in w for w in mesh.warnings)


def test_example_robot_data_meshes_resolve():
    """Every mesh of a few example-robot-data robots resolves inside the loader's own roots."""
    from urdfkin.model.robots import resolve_robot
    from urdfkin.viz.urdf_visuals import read_visuals

    for robot in ("ur5", "panda", "anymal_c"):
        source = resolve_robot(robot)
        roots = mesh_roots(source, use_ros_package_path=False)
        _, visuals = read_visuals(source.urdf_path)
        files = [v.filename for v in visuals if v.kind == "mesh"]
        assert files, robot
        for name in files:
            assert isinstance(resolve(name, roots), Path)


# ------------------------------------------------------------------------------ hostile inputs (security review)


def _fan_obj(indices: int) -> bytes:
    """A tiny OBJ whose one face ``f 1 2 1 2 ... 3`` fans into ``indices - 2`` triangles."""
    return b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf " + b"1 2 " * ((indices - 1) // 2) + b"3\n"


def test_obj_fan_is_capped_by_max_triangles(tree):
    from urdfkin.viz.limits import Budget

    data = _fan_obj(1001)  # 999 triangles from a ~2 KB file
    (tree["pkg"] / "meshes" / "fan.obj").write_bytes(data)
    roots = make_roots([tree["root"]])
    with pytest.raises(ExportTooLargeError, match="max_triangles"):
        load_mesh("package://pkg/meshes/fan.obj", roots, limits=ExportLimits(max_triangles=998))
    with pytest.raises(ExportTooLargeError, match="max_triangles"):
        meshes.obj_triangles(data, "fan.obj", Budget(ExportLimits(max_triangles=10)))
    mesh = load_mesh("package://pkg/meshes/fan.obj", roots, limits=ExportLimits(max_triangles=999))
    assert len(mesh.data) == 999 * 3 * 3 * 4


def test_total_bytes_counts_what_is_embedded_not_the_file(tree):
    """A 2 KB OBJ that embeds 36 KB of triangles is refused by a 10 KB page budget."""
    from urdfkin.viz.limits import Budget

    data = _fan_obj(1001)
    (tree["pkg"] / "meshes" / "fan.obj").write_bytes(data)
    roots = make_roots([tree["root"]])
    limit = 10_000
    assert len(data) < limit < 999 * 36
    with pytest.raises(ExportTooLargeError, match="max_total_bytes"):
        load_mesh("package://pkg/meshes/fan.obj", roots, limits=ExportLimits(max_total_bytes=limit))
    for name in ("fan.obj", "ok.dae"):
        budget = Budget()
        mesh = load_mesh(f"package://pkg/meshes/{name}", roots, budget=budget)
        embedded = len(mesh.data) + sum(len(uri) for uri in mesh.resources.values())
        assert embedded <= budget.embedded_bytes <= embedded + 8, name  # the page carries these bytes


@pytest.mark.parametrize("name, problem", [
    ("file:///tmp/a%00.stl", "NUL character in the path"),
    ("file://[::1/a.stl", "malformed"),
])
def test_undecodable_file_uris_are_mesh_uri_errors(tree, name, problem):
    roots = make_roots([tree["root"]], base_dir=tree["pkg"])
    with pytest.raises(MeshUriError, match=problem) as err:
        resolve(name, roots)
    assert err.value.filename == name
    with pytest.raises(MeshUriError, match=problem):
        load_mesh(name, roots)


def test_nul_in_texture_uri_is_a_warning(tree):
    text = ('<COLLADA><library_images><image id="n"><init_from>file:///tmp/x%00.png</init_from></image>'
            '<image id="m"><init_from>x%00.png</init_from></image></library_images></COLLADA>')
    (tree["pkg"] / "meshes" / "nul.dae").write_text(text)
    mesh = load_mesh("package://pkg/meshes/nul.dae", make_roots([tree["root"]]))
    assert set(mesh.resources.values()) == {dae.PLACEHOLDER_URI}
    assert len(mesh.warnings) == 2 and all("NUL" in w for w in mesh.warnings)


def test_mixed_content_init_from_is_cleared_whole(tree):
    """Text around or after a COLLADA 1.5 <ref> is what the viewer reads too (textContent): none
    of it may survive, and the URI checked is the whole text."""
    out = tree["out"]
    text = ("<COLLADA><library_images>"
            f'<image id="a"><init_from>file://{out}/marker.png#<ref></ref></init_from></image>'
            f'<image id="b"><init_from><ref>tex.png</ref>file://{out}/marker.png<x/>tail</init_from></image>'
            '<image id="c"><init_from>te<ref>x.png</ref></init_from></image>'
            f'<image id="d"><init_from>tex.png</init_from><init_from>file://{out}/marker.png</init_from></image>'
            "</library_images></COLLADA>")
    (tree["pkg"] / "meshes" / "mixed.dae").write_text(text)
    mesh = load_mesh("package://pkg/meshes/mixed.dae", make_roots([tree["root"]]))
    assert "file:" not in mesh.data and "outside" not in mesh.data and "tail" not in mesh.data
    import xml.etree.ElementTree as ET

    for image in ET.fromstring(mesh.data).iter("image"):
        (init,) = image.findall("init_from")
        assert len(init) == 0 and init.text in mesh.resources
    tex = "data:image/png;base64," + base64.b64encode(PNG).decode()
    by_id = {im.get("id"): mesh.resources[im.find("init_from").text] for im in ET.fromstring(mesh.data).iter("image")}
    assert by_id == {"a": dae.PLACEHOLDER_URI, "b": dae.PLACEHOLDER_URI, "c": tex, "d": tex}


def test_dae_element_count_limit(tree):
    (tree["pkg"] / "meshes" / "many.dae").write_text("<COLLADA>" + "<a/>" * 50 + "</COLLADA>")
    roots = make_roots([tree["root"]])
    with pytest.raises(MeshFormatError, match="max_dae_elements"):
        load_mesh("package://pkg/meshes/many.dae", roots, limits=ExportLimits(max_dae_elements=20))
    assert load_mesh("package://pkg/meshes/many.dae", roots, limits=ExportLimits(max_dae_elements=51)).format == "dae"


def _expired_budget():
    from urdfkin.viz.limits import Budget

    budget = Budget(ExportLimits(max_seconds=1.0))
    budget.start -= 10.0  # as if the export had already run 10 s
    return budget


def test_time_limit_is_checked_inside_one_mesh(tree):
    """A single big mesh cannot run past max_seconds: the time is checked while it is read."""
    from urdfkin.viz.limits import TIME_CHECK_EVERY, ExportTimeoutError

    obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\n" + b"f 1 2 3\n" * (TIME_CHECK_EVERY + 10)
    with pytest.raises(ExportTimeoutError, match="max_seconds"):
        meshes.obj_triangles(obj, "big.obj", _expired_budget())
    (tree["pkg"] / "meshes" / "big.obj").write_bytes(obj)
    (tree["pkg"] / "meshes" / "big.dae").write_text("<COLLADA>" + "<a/>" * 10 + "</COLLADA>")
    roots = make_roots([tree["root"]])
    for name in ("big.obj", "big.dae"):
        with pytest.raises(ExportTimeoutError, match="max_seconds"):
            load_mesh(f"package://pkg/meshes/{name}", roots, budget=_expired_budget())


def test_time_limit_is_checked_while_harmonising(tree):
    import xml.etree.ElementTree as ET

    from urdfkin.viz.limits import TIME_CHECK_EVERY, ExportTimeoutError

    prim = '<triangles><input semantic="VERTEX" offset="0"/>{}<p>0 0 0</p></triangles>'
    uv = '<input semantic="TEXCOORD" offset="0"/>'
    root = ET.fromstring("<COLLADA>" + "".join(prim.format(uv if k % 2 else "")
                                               for k in range(TIME_CHECK_EVERY + 10)) + "</COLLADA>")
    with pytest.raises(ExportTimeoutError, match="max_seconds"):
        dae.harmonise_inputs(root, "h.dae", _expired_budget())


def test_limit_errors_say_where_the_option_lives():
    from urdfkin.viz.limits import Budget

    with pytest.raises(ExportTooLargeError, match="Python API"):
        Budget(ExportLimits(max_total_bytes=1)).add_bytes(2, "x")
