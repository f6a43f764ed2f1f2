"""URDF intake: the safe reading and structural validation in front of every URDF loader.

Nothing else in urdfkin reads raw URDF XML first.  :func:`read_urdf` reads a file with size limits,
parses it with expat refusing DOCTYPE internal subsets, external DTDs and entity declarations
(billion laughs, ``SYSTEM "file:///etc/passwd"``), then checks the structure and returns a
:class:`UrdfDocument`, the independent reading of the kinematic tree (no Pinocchio) used for
cross-checks.  Every refusal is a :class:`~urdfkin.errors.UrdfkinError` subclass naming the file,
the element (with its line) and the problem; see ``urdfkin/errors.py`` under "intake errors".

Rules, beyond well-formed XML (URDF spec: https://wiki.ros.org/urdf/XML):
- root ``<robot name=...>``; at least one link; unique link, joint and top-level
  material names (urdfdom refuses duplicate materials);
- each joint names an existing parent and child link; a link has at most one parent joint; exactly
  one root link; no loops; at most ``max_links`` links (and joints), tree depth at most ``max_depth``,
  at most ``max_dofs`` joint degrees of freedom;
- joint types revolute, continuous, prismatic, fixed, floating, planar;
- every number (origins, axes, limits, dynamics, calibration, safety controller, mimic, inertial,
  geometry sizes, mesh scales, colours) is a plain decimal and finite; mass >= 0;
- the axis of a revolute/continuous/prismatic/planar joint is non-zero and, if ``<axis>`` is given,
  has its (spec-required) xyz (recorded normalised; urdfdom turns ``<axis/>`` into a zero axis); the
  axis of fixed and floating joints is ignored, as the spec says, and may be zero or absent;
- revolute and prismatic joints need ``<limit>`` (the spec requires it; urdfdom, hence Pinocchio,
  refuses the file without it, with a message that does not say why) with lower <= upper; a
  ``<limit>`` needs effort and velocity (as urdfdom); lower/upper default to 0 (spec);
- ``<mimic>``: the leader exists, is not the joint itself, is a 1-dof joint (revolute, continuous,
  prismatic) and is not itself a mimic joint (Pinocchio refuses mimic chains); no mimic cycles;
  only 1-dof joints mimic.  A ``<mimic>`` on a *fixed* joint couples nothing and is ignored
  (example-robot-data's reduced Talos models keep them); it is listed in
  :attr:`UrdfDocument.ignored_mimics`.  ``ignore_broken_mimic=True`` also ignores (and lists) a
  mimic whose leader does not exist, as Pinocchio does by default (example-robot-data's
  ``alex_psyonic_hands.urdf`` has eight).
- a ``<visual>``/``<collision>`` has one ``<geometry>`` holding one box (size), cylinder (radius,
  length), sphere (radius) or mesh (filename), as the spec says (yourdfpy fails on anything else);
- ``<safety_controller>`` has k_velocity and ``<dynamics>`` damping or friction (spec, urdfdom);
- elements that may appear once in a joint or inertial (origin, axis, limit, mimic, mass...) do.
- the text is UTF-8 (or ASCII) and has no processing instruction: urdfdom's TinyXML2 reads no other
  encoding and fails on ``<?target ...?>`` (the ``<?xml ...?>`` declaration is fine).

Real-world quirks that Pinocchio and yourdfpy read and whose meaning is clear (whitespace before the
declaration, a repeated identical element, a non-geometry element after the shape in ``<geometry>``,
a four-number mesh scale ending in 1, ``lower > upper`` meaning "no limit") are read with one
:class:`~urdfkin.errors.UrdfQuirkWarning` each: see :mod:`urdfkin.model.quirks` for the rules.  The
document keeps the text it was read from (:attr:`UrdfDocument.data`), so that what is checked here is
what Pinocchio and yourdfpy build.

Known difference with urdfdom: XML normalises tabs and newlines in attribute values to spaces, so
``xyz="1<TAB>0 0"`` is accepted here while urdfdom (which does not normalise) refuses it.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from urdfkin.constants import MIN_AXIS_NORM  # a shorter joint axis counts as the zero vector
from urdfkin import errors as E
from urdfkin.model import quirks as Q
from urdfkin.model.xml_safe import Node as _Node, parse_xml as _parse_xml

DEFAULT_MAX_BYTES = 20 * 1024 * 1024
"""Largest file read_urdf reads (bytes); example-robot-data's largest URDF is ~0.2 MB."""
DEFAULT_MAX_LINKS = 2000
"""Most links (and joints) accepted."""
DEFAULT_MAX_DOFS = 250
"""Most joint degrees of freedom accepted: Pinocchio's createData() grows about cubically with them
(measured here: 300 DOF 1 s and 1.8 GB, 500 DOF 21 s and 7.8 GB); example-robot-data's largest has 101."""
JOINT_DOFS = {"revolute": 1, "continuous": 1, "prismatic": 1, "planar": 3, "floating": 6, "fixed": 0}
DEFAULT_MAX_DEPTH = 1000
"""Most joints between the root and any link; Pinocchio 4.1 segfaults beyond ~4000."""

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
LIMITED_TYPES = frozenset({"revolute", "prismatic"})
ONE_DOF_TYPES = frozenset({"revolute", "continuous", "prismatic"})
AXIS_TYPES = frozenset({"revolute", "continuous", "prismatic", "planar"})
DEFAULT_AXIS = (1.0, 0.0, 0.0)  # URDF spec default

_DECIMAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?", re.ASCII)
# numeric attributes checked wherever these elements appear under a link or material: name -> size
_GEOMETRY_NUMBERS = {
    "origin": {"xyz": 3, "rpy": 3}, "box": {"size": 3}, "cylinder": {"radius": 1, "length": 1},
    "sphere": {"radius": 1}, "mesh": {"scale": 3},
    "color": {"rgba": 4},
}
_SHAPES = {"box": ("size",), "cylinder": ("radius", "length"), "sphere": ("radius",), "mesh": ("filename",)}
"""URDF spec geometry shapes and their required attributes (yourdfpy raises KeyError without them)."""
_JOINT_SCALARS = {
    "dynamics": ("damping", "friction"), "calibration": ("rising", "falling"),
    "safety_controller": ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"),
}
_INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


class Mimic(NamedTuple):
    """``q_follower = multiplier * q_leader + offset`` (radians or meters)."""

    leader: str
    multiplier: float
    offset: float


@dataclass(frozen=True, eq=False)
class JointSpec:
    """One URDF joint as written in the file.

    ``xyz`` (3,) meters and ``rpy`` (3,) radians: the joint origin, child-joint frame in parent-link
    coordinates at q = 0.  ``axis`` (3,): unit vector in the joint frame (spec default (1, 0, 0);
    meaningless for fixed and floating joints).  ``lower``/``upper``: position limits for revolute and
    prismatic joints, -inf/+inf for the others.  ``mimic``: a :class:`Mimic` or None.
    Arrays are read-only float64.
    """

    name: str
    type: str
    parent: str
    child: str
    xyz: np.ndarray
    rpy: np.ndarray
    axis: np.ndarray
    lower: float
    upper: float
    mimic: Mimic | None = None


@dataclass(frozen=True, eq=False)
class UrdfDocument:
    """A validated URDF kinematic tree (read-only mappings, names in file order).

    ``parent``: link -> parent link; ``parent_joint``: link -> its parent :class:`JointSpec` (the root
    has neither); ``children``: link -> child links (every link, leaves map to ());
    ``ignored_mimics``: (joint, reason) pairs of ``<mimic>`` elements that were ignored.
    ``data``: the UTF-8 text that was checked, with the repairs of tolerated quirks applied (see
    :mod:`urdfkin.model.quirks`): hand *these* bytes to Pinocchio and yourdfpy, never the file again.
    ``tolerated``: one message per tolerated quirk (each was also issued as a UrdfQuirkWarning).
    """

    path: Path | None
    source: str
    name: str
    links: tuple[str, ...]
    joints: tuple[JointSpec, ...]
    root: str
    parent: Mapping[str, str]
    parent_joint: Mapping[str, JointSpec]
    children: Mapping[str, tuple[str, ...]]
    leaves: tuple[str, ...]
    ignored_mimics: tuple[tuple[str, str], ...] = ()
    data: bytes = b""
    tolerated: tuple[str, ...] = ()

    @property
    def text(self) -> str:
        """:attr:`data` as a str (what ``pin.buildModelFromXML`` takes)."""
        return self.data.decode("utf-8")

    def joint(self, name: str) -> JointSpec:
        """The joint called ``name`` (UnknownFrameError, with near names, if there is none)."""
        for j in self.joints:
            if j.name == name:
                return j
        raise E.UnknownFrameError(self.name, name, [j.name for j in self.joints])

    def path_to(self, link: str) -> list[JointSpec]:
        """Joints from the root down to ``link`` (empty for the root)."""
        if link not in self.children:
            raise E.UnknownFrameError(self.name, link, self.links)
        path = []
        while link in self.parent_joint:
            path.append(self.parent_joint[link])
            link = self.parent[link]
        return path[::-1]


def read_urdf(path: str | os.PathLike, *, max_bytes: int = DEFAULT_MAX_BYTES,
              max_links: int = DEFAULT_MAX_LINKS, max_depth: int = DEFAULT_MAX_DEPTH,
              max_dofs: int = DEFAULT_MAX_DOFS, ignore_broken_mimic: bool = False) -> UrdfDocument:
    """Read and validate the URDF file at ``path``; see the module docstring for the rules.

    Raises UrdfReadError subclasses (missing, unreadable, too big, not XML, unsafe XML) and
    UrdfStructureError subclasses (invalid structure), each naming the file.
    """
    path = Path(path)
    source = str(path)
    try:
        st = path.stat()
    except OSError as exc:
        raise E.UrdfFileError(source, f"cannot read the file: {exc.strerror or exc}") from None
    if not path.is_file():
        raise E.UrdfFileError(source, "not a regular file")
    if st.st_size > max_bytes:
        raise E.UrdfTooLargeError(source, f"file is {st.st_size} bytes, more than the limit of {max_bytes}")
    try:
        with path.open("rb") as f:
            data = f.read(max_bytes + 1)
    except OSError as exc:
        raise E.UrdfFileError(source, f"cannot read the file: {exc.strerror or exc}") from None
    if len(data) > max_bytes:
        raise E.UrdfTooLargeError(source, f"file grew beyond the limit of {max_bytes} bytes while read")
    return parse_urdf(data, source=source, path=path, max_links=max_links, max_depth=max_depth,
                      max_dofs=max_dofs, ignore_broken_mimic=ignore_broken_mimic)


def parse_urdf(data: bytes | str, *, source: str = "<string>", path: Path | None = None,
               max_links: int = DEFAULT_MAX_LINKS, max_depth: int = DEFAULT_MAX_DEPTH,
               max_dofs: int = DEFAULT_MAX_DOFS, ignore_broken_mimic: bool = False) -> UrdfDocument:
    """Validate URDF text (bytes, or str encoded as UTF-8); ``source`` names it in errors."""
    if isinstance(data, str):
        try:
            data = data.encode("utf-8")
        except UnicodeEncodeError as exc:
            raise E.UrdfXmlError(source, f"text is not encodable as UTF-8: {exc.reason}") from None
    quirks = Q.Quirks(source)
    data, lines_removed = Q.strip_before_declaration(data, quirks)
    root = _parse_xml(data, source, max_links, line_offset=lines_removed)
    doc = _Builder(source, max_depth, ignore_broken_mimic, quirks, data).build(root, path)
    dofs = sum(JOINT_DOFS[j.type] for j in doc.joints)
    if dofs > max_dofs:
        raise E.TooManyDofsError(source, f"robot {doc.name!r}",
                                 f"{dofs} joint degrees of freedom, more than max_dofs = {max_dofs}")
    quirks.warn()
    return dataclasses.replace(doc, data=quirks.repaired(data), tolerated=quirks.messages())


# ----------------------------------------------------------------------------------- structure


def _at(owner: str, node: _Node) -> str:
    """Element label of a sub-element, e.g. "joint 'elbow' <axis> (line 12)"."""
    return f"{owner} <{node.tag}> (line {node.line})"


class _Builder:
    """Checks the kept XML tree and builds the UrdfDocument; one instance per document."""

    def __init__(self, source: str, max_depth: int, ignore_broken_mimic: bool, quirks: Q.Quirks | None = None,
                 data: bytes = b""):
        self.src, self.max_depth, self.ignore_broken_mimic = source, max_depth, ignore_broken_mimic
        self.quirks = Q.Quirks(source) if quirks is None else quirks
        self.data = data  # the parsed bytes, where the repairs of tolerated quirks are located

    # ---- fields
    def numbers(self, where: str, node: _Node, attr: str, count: int, default=None, required=False,
                extra_ok=None):
        """The ``count`` finite numbers of attribute ``attr`` of ``node`` (a list), or ``default``.

        ``extra_ok(values)``: when given, ``count + 1`` numbers are returned (not refused) if it is true
        of them (the caller tolerates the quirk)."""
        text = node.attrib.get(attr)
        if text is None:
            if required:
                raise E.MissingFieldError(self.src, where, f"missing attribute {attr!r}")
            return None if default is None else list(default)
        shown = f"{attr}={text[:60]!r}"
        tokens = [t for t in text.split(" ") if t]  # urdfdom splits on spaces only
        if len(tokens) != count and not (extra_ok is not None and len(tokens) == count + 1):
            raise E.BadNumberError(self.src, where, f"{shown}: expected {count} number(s), found {len(tokens)}")
        values = []
        for tok in tokens:
            try:
                value = float(tok)
            except ValueError:
                raise E.BadNumberError(self.src, where, f"{shown}: {tok[:30]!r} is not a number") from None
            if not math.isfinite(value):
                raise E.NonFiniteValueError(self.src, where, f"{shown}: {tok[:30]!r} is not finite")
            if not _DECIMAL.fullmatch(tok):
                raise E.BadNumberError(self.src, where, f"{shown}: {tok[:30]!r} is not a plain decimal number")
            values.append(value)
        if len(values) != count and not extra_ok(values):
            raise E.BadNumberError(self.src, where, f"{shown}: expected {count} number(s), found {len(tokens)}")
        return values

    def scalar(self, where, node, attr, default=None, required=False) -> float | None:
        v = self.numbers(where, node, attr, 1, None if default is None else [default], required)
        return None if v is None else float(v[0])

    def once(self, owner: str, node: _Node, tag: str, required: bool = False) -> _Node | None:
        """The single child ``<tag>`` of ``node`` (None if absent and not required).  Repetitions
        identical to the first are tolerated (every reader takes the first); a different one is not."""
        found = [c for c in node.children if c.tag == tag]
        for other in found[1:]:
            if not Q.identical(found[0], other):
                raise E.DuplicateElementError(self.src, _at(owner, other),
                                              f"second <{tag}> (the first is at line {found[0].line}), "
                                              "different from the first")
            self.quirks.tolerate(other.line, f"{owner} <{tag}>: repeated <{tag}> identical to the first "
                                             f"(line {found[0].line}) ignored")
        if not found and required:
            raise E.MissingFieldError(self.src, f"{owner} (line {node.line})", f"missing <{tag}>")
        return found[0] if found else None

    def name_of(self, kind: str, node: _Node) -> str:
        name = node.attrib.get("name", "")
        if not name.strip():
            raise E.MissingFieldError(self.src, f"{kind} (line {node.line})", "missing or empty 'name' attribute")
        return name

    def check_geometry(self, owner: str, nodes: list[_Node]):
        """Finite numbers in every origin/geometry/colour in and below ``nodes`` (of a visual, material...)."""
        todo = [(owner, n) for n in nodes]
        while todo:
            label, n = todo.pop()
            for attr, count in _GEOMETRY_NUMBERS.get(n.tag, {}).items():
                if n.tag == "mesh" and attr == "scale":
                    self.mesh_scale(label, n)
                else:
                    self.numbers(_at(label, n), n, attr, count)
            todo.extend((f"{label} <{n.tag}>", c) for c in n.children)

    def mesh_scale(self, label: str, node: _Node) -> None:
        """A mesh scale: three numbers, or four of which the first three are meant (tolerated, repaired)."""
        values = self.numbers(_at(label, node), node, "scale", 3, extra_ok=Q.four_number_scale)
        if values is not None and len(values) == 4:
            start, end = Q.attribute_span(self.data, node, "scale")
            kept = " ".join(node.attrib["scale"].split()[:3])
            self.quirks.repairs.append((start, end, kept.encode("utf-8")))
            self.quirks.tolerate(node.line, f"{label} <mesh>: scale {node.attrib['scale']!r} has four numbers; "
                                            f"the first three ({kept}) are used")

    def origin(self, owner: str, node: _Node) -> tuple[list[float], list[float]]:
        o = self.once(owner, node, "origin")
        if o is None:
            return [0.0] * 3, [0.0] * 3
        where = _at(owner, o)
        return self.numbers(where, o, "xyz", 3, (0, 0, 0)), self.numbers(where, o, "rpy", 3, (0, 0, 0))

    # ---- links
    def check_link(self, owner: str, node: _Node):
        for child in node.children:
            if child.tag in ("visual", "collision"):
                sub = f"{owner} <{child.tag}>"
                self.once(sub, child, "origin")
                geometry = self.once(sub, child, "geometry", required=True)
                shapes = geometry.children
                if len(shapes) > 1 and shapes[0].tag in _SHAPES and not any(s.tag in _SHAPES for s in shapes[1:]):
                    # the one shape first, then e.g. a <material>: urdfdom and yourdfpy read the first element
                    extra = ", ".join(f"<{s.tag}>" for s in shapes[1:])
                    self.quirks.tolerate(shapes[1].line, f"{sub} <geometry>: {extra} after the "
                                                         f"<{shapes[0].tag}> ignored (not a geometry)")
                    shapes = shapes[:1]
                if len(shapes) != 1 or shapes[0].tag not in _SHAPES:
                    found = ", ".join(f"<{s.tag}>" for s in shapes) or "nothing"
                    first = (" (the shape must come first: urdfdom and yourdfpy read the first element as the "
                             "shape)" if sum(s.tag in _SHAPES for s in shapes) == 1 else "")
                    raise E.InvalidGeometryError(self.src, _at(sub, geometry), f"needs exactly one of "
                                                 f"{', '.join(_SHAPES)}; found {found}{first}")
                for attr in _SHAPES[shapes[0].tag]:
                    if not shapes[0].attrib.get(attr, "").strip():
                        raise E.MissingFieldError(self.src, _at(f"{sub} <geometry>", shapes[0]),
                                                  f"missing or empty attribute {attr!r}")
                self.check_geometry(sub, child.children)
            elif child.tag == "inertial":
                sub = f"{owner} <inertial>"
                self.origin(sub, child)
                mass = self.once(sub, child, "mass", required=True)
                if self.scalar(_at(sub, mass), mass, "value", required=True) < 0:
                    raise E.InvalidInertialError(self.src, _at(owner, child), f"negative mass {mass.attrib['value']!r}")
                inertia = self.once(sub, child, "inertia", required=True)
                for attr in _INERTIA:
                    self.scalar(_at(sub, inertia), inertia, attr, required=True)

    # ---- joints
    def link_ref(self, owner: str, node: _Node, tag: str, links: Mapping[str, int]) -> str:
        ref = self.once(owner, node, tag, required=True)
        name = ref.attrib.get("link")
        if name is None:
            raise E.MissingFieldError(self.src, _at(owner, ref), "missing attribute 'link'")
        if name not in links:
            hint = E.nearest_names(name, links)
            raise E.UnknownLinkError(self.src, _at(owner, ref), f"{tag} link {name!r} does not exist"
                                     + (f" (nearest: {', '.join(hint)})" if hint else ""))
        return name

    def joint(self, node: _Node, links: Mapping[str, int]) -> tuple[JointSpec, _Node | None]:
        """The JointSpec of a <joint> (mimic leader unchecked) and its <mimic> node."""
        name = self.name_of("joint", node)
        owner = f"joint {name!r}"
        jtype = node.attrib.get("type")
        if jtype is None:
            raise E.MissingFieldError(self.src, f"{owner} (line {node.line})", "missing attribute 'type'")
        if jtype not in JOINT_TYPES:
            raise E.UnknownJointTypeError(self.src, f"{owner} (line {node.line})",
                                          f"unknown joint type {jtype!r} (valid: {', '.join(JOINT_TYPES)})")
        parent = self.link_ref(owner, node, "parent", links)
        child = self.link_ref(owner, node, "child", links)
        xyz, rpy = self.origin(owner, node)
        axis_node = self.once(owner, node, "axis")
        axis = DEFAULT_AXIS  # <axis> without xyz: urdfdom silently makes it (0, 0, 0); the spec requires xyz
        if axis_node is not None:
            axis = self.numbers(_at(owner, axis_node), axis_node, "xyz", 3, DEFAULT_AXIS, required=jtype in AXIS_TYPES)
        norm = float(np.linalg.norm(axis))
        if norm < MIN_AXIS_NORM:
            if jtype in AXIS_TYPES:
                raise E.ZeroAxisError(self.src, _at(owner, axis_node), f"the axis of a {jtype} joint is zero")
            axis = DEFAULT_AXIS
        else:
            axis = np.asarray(axis, dtype=float) / norm
        lower, upper = -math.inf, math.inf
        limit = self.once(owner, node, "limit")
        if limit is not None:
            where = _at(owner, limit)
            lo, hi = self.scalar(where, limit, "lower", 0.0), self.scalar(where, limit, "upper", 0.0)
            for attr in ("effort", "velocity"):
                bound = self.scalar(where, limit, attr, required=True)
                if bound < 0 and jtype in ONE_DOF_TYPES:  # Pinocchio makes the range [−bound, bound] and refuses it
                    raise E.BadNumberError(self.src, where, f"<limit> {attr}={bound:g}: must not be negative "
                                                            f"(it bounds |{attr}| of a {jtype} joint)")
            if jtype in LIMITED_TYPES:
                lower, upper = lo, hi
                if lo > hi:  # Pinocchio and yourdfpy keep the inverted numbers; PyBullet reads "no limit"
                    self.quirks.tolerate(limit.line, f"{owner} <limit>: lower limit {lo:g} is above upper limit {hi:g}: "
                                                     f"read as no limit ({Q.INVERTED_LIMIT_CONVENTION}); if "
                                                     "they are limits, swap them in the file")
                    lower, upper = -math.inf, math.inf
        elif jtype in LIMITED_TYPES:
            raise E.MissingLimitError(self.src, f"{owner} (line {node.line})",
                                      f"a {jtype} joint needs <limit> (lower, upper, effort, velocity)")
        for tag, attrs in _JOINT_SCALARS.items():
            sub = self.once(owner, node, tag)
            if sub is None:
                continue
            for attr in attrs:  # the spec (and urdfdom) require k_velocity
                self.scalar(_at(owner, sub), sub, attr, required=attr == "k_velocity")
            if tag == "dynamics" and not sub.attrib.keys() & set(attrs):
                raise E.MissingFieldError(self.src, _at(owner, sub), "needs damping or friction (urdfdom "
                                          "refuses an empty <dynamics>)")
        mimic_node = self.once(owner, node, "mimic")
        mimic = None
        if mimic_node is not None:
            where = _at(owner, mimic_node)
            leader = mimic_node.attrib.get("joint")
            if not leader:
                raise E.MissingFieldError(self.src, where, "missing attribute 'joint' (the leader)")
            mimic = Mimic(leader, self.scalar(where, mimic_node, "multiplier", 1.0),
                          self.scalar(where, mimic_node, "offset", 0.0))
            if jtype in ("floating", "planar"):
                raise E.MimicError(self.src, where, f"a {jtype} joint cannot mimic (only 1-dof joints can)")
        arrays = [np.array(a, dtype=float) for a in (xyz, rpy, axis)]
        for a in arrays:
            a.flags.writeable = False
        return JointSpec(name, jtype, parent, child, *arrays, lower, upper, mimic), mimic_node

    # ---- document
    def build(self, root: _Node, path: Path | None) -> UrdfDocument:
        src = self.src
        if root.tag != "robot":
            raise E.RootElementError(src, f"<{root.tag}> (line {root.line})",
                                     "the root element must be <robot>")
        robot = root.attrib.get("name", "")
        if not robot.strip():
            raise E.RootElementError(src, f"<robot> (line {root.line})", "missing or empty 'name' attribute")
        links: dict[str, int] = {}
        for node in (c for c in root.children if c.tag == "link"):
            name = self.name_of("link", node)
            if name in links:
                raise E.DuplicateNameError(src, f"link {name!r} (line {node.line})",
                                           f"duplicate link name (first defined at line {links[name]})")
            links[name] = node.line
            self.check_link(f"link {name!r}", node)
        if not links:
            raise E.NoLinksError(src, f"robot {robot!r}", "the robot has no <link>")
        materials: dict[str, int] = {}
        for node in (c for c in root.children if c.tag == "material"):
            name = node.attrib.get("name", "")
            if name in materials:  # urdfdom refuses the file
                raise E.DuplicateNameError(src, f"material {name!r} (line {node.line})",
                                           f"duplicate material name (first defined at line {materials[name]})")
            materials[name] = node.line
            self.check_geometry(f"material {name!r}", node.children)
        joints: dict[str, tuple[JointSpec, _Node, _Node | None]] = {}
        for node in (c for c in root.children if c.tag == "joint"):
            spec, mimic_node = self.joint(node, links)
            if spec.name in joints:
                raise E.DuplicateNameError(src, f"joint {spec.name!r} (line {node.line})",
                                           f"duplicate joint name (first defined at line {joints[spec.name][1].line})")
            joints[spec.name] = (spec, node, mimic_node)
        parent_joint = self.tree(robot, links, joints)
        specs, ignored = self.mimics(joints)
        parent_joint = {link: specs[j.name] for link, j in parent_joint.items()}
        children: dict[str, list[str]] = {name: [] for name in links}
        for spec in specs.values():
            children[spec.parent].append(spec.child)
        (root_link,) = (name for name in links if name not in parent_joint)
        return UrdfDocument(
            path=path, source=src, name=robot, links=tuple(links), joints=tuple(specs.values()),
            root=root_link, parent=MappingProxyType({c: j.parent for c, j in parent_joint.items()}),
            parent_joint=MappingProxyType(parent_joint),
            children=MappingProxyType({k: tuple(v) for k, v in children.items()}),
            leaves=tuple(k for k, v in children.items() if not v), ignored_mimics=tuple(ignored))

    def tree(self, robot: str, links: dict[str, int], joints: dict) -> dict[str, JointSpec]:
        """Check one parent per link, one root, no loop, depth <= max_depth; link -> parent joint."""
        src = self.src
        parent_joint: dict[str, JointSpec] = {}
        for spec, node, _ in joints.values():
            if spec.parent == spec.child:
                raise E.KinematicLoopError(src, f"joint {spec.name!r} (line {node.line})",
                                           f"parent and child are the same link {spec.child!r}")
            if spec.child in parent_joint:
                first = parent_joint[spec.child]
                raise E.MultipleParentsError(src, f"link {spec.child!r} (line {links[spec.child]})",
                                             f"is the child of two joints, {first.name!r} (line "
                                             f"{joints[first.name][1].line}) and {spec.name!r} (line {node.line})")
            parent_joint[spec.child] = spec
        roots = [name for name in links if name not in parent_joint]
        if len(roots) > 1:
            shown = ", ".join(repr(r) for r in roots[:5]) + (" ..." if len(roots) > 5 else "")
            raise E.MultipleRootsError(src, f"robot {robot!r}",
                                       f"{len(roots)} links have no parent joint ({shown}); a URDF has one root")
        depth = {roots[0]: 0} if roots else {}
        children: dict[str, list[str]] = {}
        for child, spec in parent_joint.items():
            children.setdefault(spec.parent, []).append(child)
        todo = list(depth)
        while todo:
            link = todo.pop()
            for child in children.get(link, ()):
                depth[child] = depth[link] + 1
                if depth[child] > self.max_depth:
                    raise E.TreeTooDeepError(src, f"link {child!r} (line {links[child]})",
                                             f"is more than max_depth = {self.max_depth} joints below the root")
                todo.append(child)
        if len(depth) < len(links):  # some link never reached from the root: follow parents to a cycle
            link = next(name for name in links if name not in depth)
            seen: list[str] = []
            while link not in seen:
                seen.append(link)
                link = parent_joint[link].parent
            cycle = [link] + seen[seen.index(link):][::-1]
            raise E.KinematicLoopError(src, f"link {link!r} (line {links[link]})",
                                       "the joints form a loop: " + " -> ".join(repr(c) for c in cycle))
        return parent_joint

    def mimics(self, joints: dict) -> tuple[dict[str, JointSpec], list[tuple[str, str]]]:
        """Check every <mimic>; return name -> JointSpec (ignored mimics set to None) and the ignored ones."""
        specs = {name: spec for name, (spec, _, _) in joints.items()}
        ignored: list[tuple[str, str]] = []
        for name, (spec, _, node) in joints.items():
            if spec.mimic is None:
                continue
            where = _at(f"joint {name!r}", node)
            reason = None
            if spec.type == "fixed":
                reason = "a fixed joint has no variable to couple"
            elif spec.mimic.leader not in specs:
                if not self.ignore_broken_mimic:
                    hint = E.nearest_names(spec.mimic.leader, specs)
                    raise E.MimicError(self.src, where, f"mimic leader joint {spec.mimic.leader!r} does not exist"
                                       + (f" (nearest: {', '.join(hint)})" if hint else ""))
                reason = f"leader joint {spec.mimic.leader!r} does not exist"
            if reason is not None:
                ignored.append((name, reason))
                specs[name] = dataclasses.replace(spec, mimic=None)
        followers = {name: spec.mimic.leader for name, spec in specs.items() if spec.mimic is not None}
        for name, leader in followers.items():  # cycles first (a self-mimic is a cycle of one)
            where = _at(f"joint {name!r}", joints[name][2])
            if leader == name:
                raise E.MimicError(self.src, where, "a joint cannot mimic itself")
            seen = [name]
            while seen[-1] in followers and len(seen) <= len(followers):
                seen.append(followers[seen[-1]])
                if seen[-1] == name:
                    raise E.MimicCycleError(self.src, where, "mimic joints form a cycle: "
                                            + " -> ".join(repr(c) for c in seen))
        for name, leader_name in followers.items():
            where = _at(f"joint {name!r}", joints[name][2])
            leader = specs[leader_name]
            if leader.type not in ONE_DOF_TYPES:
                raise E.MimicError(self.src, where, f"mimic leader {leader.name!r} is a {leader.type} joint; "
                                   "only revolute, continuous and prismatic joints can be mimicked")
            if leader.mimic is not None:
                raise E.MimicError(self.src, where, f"mimic leader {leader.name!r} itself mimics "
                                   f"{leader.mimic.leader!r}; chains of mimic joints are not supported")
        return specs, ignored
