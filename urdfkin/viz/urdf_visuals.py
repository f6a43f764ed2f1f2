"""The ``<visual>`` elements of a URDF: what a scene draws for each link.

:func:`read_visuals` reads the file once, bounded by ``max_urdf_bytes``, hands the bytes to
:func:`urdfkin.model.intake.parse_urdf` (the safe reader: no DTD, no entities, every number checked finite)
and, only if intake accepts them, reads the visuals from the *same* bytes with the same safe parser
(:func:`urdfkin.model.xml_safe.parse_xml`).  Nothing is opened here:
mesh filenames are returned as written and resolved later by :mod:`urdfkin.viz.meshes`.

Geometry is in the link frame: ``T_link_visual`` (4, 4) from the visual's ``<origin>`` (meters,
roll-pitch-yaw radians, R = Rz(yaw) Ry(pitch) Rx(roll) as the URDF spec says).  Colours are RGBA in
[0, 1], from the visual's ``<material>`` (inline ``<color>`` or a named top-level material); textures
named by URDF materials are never read.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from urdfkin.model import intake
from urdfkin.lie import so3
from urdfkin.errors import UrdfFileError, UrdfTooLargeError
from urdfkin.model.xml_safe import parse_xml

from urdfkin.viz.limits import DEFAULT_LIMITS, ExportLimits, ExportTooLargeError

GEOMETRY_KINDS = ("box", "cylinder", "sphere", "capsule", "mesh")


@dataclass(frozen=True)
class Visual:
    """One ``<visual>`` of a link.

    Attributes:
        link: the link's name; ``index``: its position among the link's visuals.
        T_link_visual: (4, 4) pose of the geometry in the link frame.
        kind: ``"box"``, ``"cylinder"`` (axis z, URDF), ``"sphere"``, ``"capsule"`` or ``"mesh"``.
        size: box (x, y, z); cylinder and capsule (radius, length); sphere (radius,). Meters.
        filename: the mesh filename as written (mesh only); ``scale``: (3,) mesh scale.
        rgba: (4,) colour in [0, 1], or None when the URDF gives none.
        line: line of the ``<visual>`` in the file.
    """

    link: str
    index: int
    T_link_visual: np.ndarray
    kind: str
    size: tuple[float, ...] = ()
    filename: str | None = None
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    rgba: tuple[float, float, float, float] | None = None
    line: int = 0


def origin_transform(xyz, rpy) -> np.ndarray:
    """T (4, 4) of a URDF ``<origin xyz rpy>``: R = Rz(yaw) Ry(pitch) Rx(roll), translation xyz."""
    r, p, y = (float(v) for v in rpy)
    R = so3.exp([0.0, 0.0, y]) @ so3.exp([0.0, p, 0.0]) @ so3.exp([r, 0.0, 0.0])
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = np.asarray(xyz, dtype=float)
    return T


def _floats(text: str | None, default) -> tuple[float, ...]:
    # intake has checked every number of <origin>, geometry sizes, scales and colours.
    return tuple(float(t) for t in text.split()) if text is not None else tuple(default)


def _material_rgba(node) -> tuple | None:
    color = next((c for c in node.children if c.tag == "color"), None)
    return None if color is None else _floats(color.attrib.get("rgba"), (0.5, 0.5, 0.5, 1))


def _visual(link: str, index: int, node, materials: dict) -> Visual | None:
    """The Visual of a ``<visual>`` node of xml_safe's tree, or None if it has no geometry."""
    xyz, rpy, kind, size, filename, scale, rgba = (0, 0, 0), (0, 0, 0), None, (), None, (1, 1, 1), None
    for child in node.children:
        if child.tag == "origin":
            xyz = _floats(child.attrib.get("xyz"), (0, 0, 0))
            rpy = _floats(child.attrib.get("rpy"), (0, 0, 0))
        elif child.tag == "geometry" and kind is None:
            shape = next((g for g in child.children if g.tag in GEOMETRY_KINDS), None)
            if shape is None:
                continue
            kind, a = shape.tag, shape.attrib
            if kind == "box":
                size = _floats(a.get("size"), (0, 0, 0))
            elif kind in ("cylinder", "capsule"):
                size = _floats(a.get("radius"), (0,)) + _floats(a.get("length"), (0,))
            elif kind == "sphere":
                size = _floats(a.get("radius"), (0,))
            else:
                filename, scale = a.get("filename", ""), _floats(a.get("scale"), (1, 1, 1))
        elif child.tag == "material":
            rgba = _material_rgba(child)
            if rgba is None:
                rgba = materials.get(child.attrib.get("name"))
    if kind is None:
        return None
    return Visual(link=link, index=index, T_link_visual=origin_transform(xyz, rpy), kind=kind,
                  size=tuple(float(x) for x in size), filename=filename,
                  scale=tuple(float(x) for x in scale),
                  rgba=None if rgba is None else tuple(float(c) for c in rgba), line=node.line)


def read_visuals(path, *, limits: ExportLimits = DEFAULT_LIMITS,
                 ignore_broken_mimic: bool = True) -> tuple[intake.UrdfDocument, list[Visual]]:
    """The intake document and the visuals (file order) of the URDF at ``path``.

    Raises the intake errors for a file intake refuses, and ExportTooLargeError for more than
    ``limits.max_visuals`` visuals.  Visuals without geometry are dropped.
    """
    path = Path(path)
    source = os.fspath(path)
    try:
        size = path.stat().st_size
        if size > limits.max_urdf_bytes:
            raise UrdfTooLargeError(source, f"file is {size} bytes, more than the limit of "
                                                     f"{limits.max_urdf_bytes}")
        with path.open("rb") as f:
            data = f.read(limits.max_urdf_bytes + 1)
    except OSError as exc:
        raise UrdfFileError(source, f"cannot read the file: {exc.strerror or exc}") from None
    if len(data) > limits.max_urdf_bytes:
        raise UrdfTooLargeError(source, "file grew beyond the limit while read")
    doc = intake.parse_urdf(data, source=source, path=path, ignore_broken_mimic=ignore_broken_mimic)
    return doc, document_visuals(doc, limits=limits)


def document_visuals(doc: intake.UrdfDocument, *, limits: ExportLimits = DEFAULT_LIMITS) -> list[Visual]:
    """The visuals (file order) of an intake document, read from the bytes intake checked
    (``doc.data``, tolerated quirks repaired), never from the file again.

    ExportTooLargeError for more than ``limits.max_visuals`` visuals; visuals without geometry are dropped."""
    source = doc.source
    if len(doc.data) > limits.max_urdf_bytes:
        raise UrdfTooLargeError(source, f"URDF text is {len(doc.data)} bytes, more than the limit of "
                                        f"{limits.max_urdf_bytes}")
    root = parse_xml(doc.data, source, len(doc.links))  # the same bytes intake accepted
    materials = {}
    for node in root.children:
        if node.tag == "material" and _material_rgba(node) is not None:
            materials[node.attrib.get("name", "")] = _material_rgba(node)
    visuals, count = [], 0
    for node in root.children:
        if node.tag != "link":
            continue
        link = node.attrib.get("name", "")
        for index, child in enumerate(c for c in node.children if c.tag == "visual"):
            count += 1
            if count > limits.max_visuals:
                raise ExportTooLargeError("max_visuals", count, limits.max_visuals,
                                          f"{source}: reading <visual> elements")
            vis = _visual(link, index, child, materials)
            if vis is not None:
                visuals.append(vis)
    return visuals
