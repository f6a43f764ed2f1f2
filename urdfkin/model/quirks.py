"""Real-world URDF quirks that intake reads anyway, with one warning each.

Third-party URDFs carry constructs the URDF spec does not allow but that Pinocchio's reader (urdfdom),
yourdfpy and other engines read, and whose kinematics is unambiguous.  Intake
(:mod:`urdfkin.model.intake`) reads them, and each gives one :class:`~urdfkin.errors.UrdfQuirkWarning`
naming the file, the line and what was tolerated.  What stays refused is where the readers disagree or
the meaning is not clear.  The rules (what Pinocchio 4.1 and yourdfpy 0.0.58 do, checked on files in
``tests/urdf_quirks/``):

- whitespace or blank lines before the ``<?xml ...?>`` declaration: removed (expat and yourdfpy's lxml
  refuse it, urdfdom reads it); line numbers in messages stay those of the file;
- a repeated element that may appear once (``<axis>``, ``<origin>``, ``<limit>`` ...) *identical* to
  the first (same attributes, same children): the repetition is ignored, as every reader takes the
  first; two *different* ones stay a :class:`~urdfkin.errors.DuplicateElementError`;
- non-geometry elements (e.g. a ``<material>``) inside ``<geometry>`` after its one shape: ignored, as
  urdfdom and yourdfpy read the first element as the shape.  Before the shape they stay an error
  (urdfdom then drops the visual, yourdfpy fails);
- ``<mesh scale="1 1 1 1">``, four numbers where three are meant, when the fourth is 1 or all four
  are equal: the first three are the scale (urdfdom drops such a visual with an error, yourdfpy keeps
  a 4-vector); any other fourth number stays an error;
- ``lower > upper`` in a revolute or prismatic joint's ``<limit>``: read as *no limit*, PyBullet's
  convention (Pinocchio and yourdfpy keep the inverted numbers, which no configuration satisfies); the
  warning says to swap them if they were meant as limits.

The text handed on to Pinocchio and yourdfpy (:attr:`UrdfDocument.data`) is the checked text with the
repairs that they need applied: the leading whitespace removed and four-number scales cut to three, so
that every reader builds the same model from the same bytes.
"""

from __future__ import annotations

import math
import re
import warnings
from dataclasses import dataclass, field

from urdfkin.errors import UrdfQuirkWarning
from urdfkin.model.xml_safe import Node

_LEADING_SPACE = b" \t\r\n"
_DECLARATION = re.compile(rb"<\?xml[ \t\r\n]")
_UTF8_BOM = b"\xef\xbb\xbf"
# a start tag, quote-aware (a '>' may stand inside an attribute value); expat has accepted it already
_START_TAG = re.compile(rb"""<[^\s/>]+(?:\s+[^\s=/>]+\s*=\s*(?:"[^"]*"|'[^']*'))*\s*/?>""")
_ATTRIBUTE = re.compile(rb"""\s([^\s=/>]+)\s*=\s*(?:"([^"]*)"|'([^']*)')""")

INVERTED_LIMIT_CONVENTION = "PyBullet's convention"
"""Whose convention reading ``lower > upper`` as "no limit" follows (named in the warning)."""


@dataclass
class Quirks:
    """What one reading tolerated: messages (line, what) and byte repairs (start, end, replacement)."""

    source: str
    tolerated: list[tuple[int | None, str]] = field(default_factory=list)
    repairs: list[tuple[int, int, bytes]] = field(default_factory=list)

    def tolerate(self, line: int | None, what: str) -> None:
        self.tolerated.append((line, what))

    def messages(self) -> tuple[str, ...]:
        """One line per tolerated construct: ``"<file>: line <n>: <what>"``."""
        return tuple(str(UrdfQuirkWarning(self.source, line, what)) for line, what in self.tolerated)

    def warn(self, stacklevel: int = 3) -> None:
        """Issue one UrdfQuirkWarning per tolerated construct."""
        for line, what in self.tolerated:
            warnings.warn(UrdfQuirkWarning(self.source, line, what), stacklevel=stacklevel)

    def repaired(self, data: bytes) -> bytes:
        """``data`` with the byte repairs applied (they do not overlap)."""
        out, at = [], 0
        for start, end, replacement in sorted(self.repairs):
            out += [data[at:start], replacement]
            at = end
        out.append(data[at:])
        return b"".join(out)


def strip_before_declaration(data: bytes, quirks: Quirks) -> tuple[bytes, int]:
    """``data`` without whitespace in front of an ``<?xml ...?>`` declaration, and the number of lines
    removed (0 when there was nothing to remove)."""
    bom = _UTF8_BOM if data.startswith(_UTF8_BOM) else b""
    body = data[len(bom):]
    text = body.lstrip(_LEADING_SPACE)
    if text is body or not text or not _DECLARATION.match(text):
        return data, 0
    removed = body[: len(body) - len(text)]
    lines = removed.count(b"\n")
    quirks.tolerate(1 + lines, f"{len(removed)} whitespace character(s) before the <?xml ...?> declaration "
                               "ignored (the declaration must start the file)")
    return bom + text, lines


def identical(a: Node, b: Node) -> bool:
    """Whether two elements have the same tag, attributes and (recursively) children."""
    return (a.tag == b.tag and a.attrib == b.attrib and len(a.children) == len(b.children)
            and all(identical(x, y) for x, y in zip(a.children, b.children)))


def attribute_span(data: bytes, node: Node, attr: str) -> tuple[int, int]:
    """Byte span (start, end) of the raw value of attribute ``attr`` of ``node`` (between the quotes)."""
    tag = _START_TAG.match(data, node.offset)
    if tag is None:  # cannot happen for a tag expat accepted
        raise ValueError(f"no start tag at byte {node.offset}")
    for m in _ATTRIBUTE.finditer(data, tag.start(), tag.end()):
        if m.group(1).decode("utf-8", "replace") == attr:
            group = 2 if m.group(2) is not None else 3
            return m.start(group), m.end(group)
    raise ValueError(f"no attribute {attr!r} in the start tag at byte {node.offset}")


def unlimited_joints(document) -> list[str]:
    """Revolute and prismatic joints of an intake document that were read as unlimited (lower > upper)."""
    return [j.name for j in document.joints if j.type in ("revolute", "prismatic") and j.lower == -math.inf]


def read_limits_as_intake(model, document) -> None:
    """Give a Pinocchio ``model`` of ``document`` the limits intake read: ±inf for the joints whose
    ``lower > upper`` was read as no limit (Pinocchio keeps the inverted numbers)."""
    for name in unlimited_joints(document):
        if model.existJointName(name):
            i = model.joints[model.getJointId(name)].idx_q
            model.lowerPositionLimit[i], model.upperPositionLimit[i] = -math.inf, math.inf


def four_number_scale(values: list[float]) -> bool:
    """Whether a 4-number mesh scale clearly means its first three: the fourth is 1 or all are equal."""
    return len(values) == 4 and (values[3] == 1.0 or len(set(values)) == 1)
