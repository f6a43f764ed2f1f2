"""Safe XML parsing for URDF intake: expat with every DTD feature refused, size and nesting limits.

Refuses DOCTYPE internal subsets, external DTDs and entity declarations (billion laughs,
``SYSTEM "file:///etc/passwd"``), processing instructions and non-UTF-8 encodings; keeps only the
``<robot>`` element and its link, joint and material subtrees as :class:`Node` trees, with line numbers.
Structural validation of what is kept is :mod:`urdfkin.model.intake`'s job.
"""

from __future__ import annotations

from xml.parsers import expat

from urdfkin import errors as E

MAX_XML_NESTING = 100
"""Deepest element nesting accepted (URDFs nest ~7 deep)."""
MAX_XML_ELEMENTS = 1_000_000
"""Most XML elements accepted (URDFs average ~55 bytes per element)."""

_ENCODINGS = frozenset({"utf-8", "utf8", "us-ascii", "ascii"})
_UTF16_BOMS = (b"\xff\xfe", b"\xfe\xff")
_TOP_LEVEL_KEPT = frozenset({"link", "joint", "material"})


class Node:
    """An XML element kept for validation: tag, attributes, children, line of its start tag and the
    byte offset of its ``<`` in the parsed bytes (where :mod:`urdfkin.model.quirks` repairs it)."""

    __slots__ = ("tag", "attrib", "children", "line", "offset")

    def __init__(self, tag: str, attrib: dict[str, str], line: int, offset: int = -1):
        self.tag, self.attrib, self.children, self.line, self.offset = tag, attrib, [], line, offset


def parse_xml(data: bytes, source: str, max_links: int, line_offset: int = 0) -> Node:
    """Parse with expat, refusing DTD features; keep only <robot> and its link/joint/material subtrees.

    ``line_offset``: lines removed in front of ``data`` (blank lines before the ``<?xml?>``
    declaration), added to every line number reported, so that lines are those of the file."""
    if not data.strip():
        raise E.UrdfXmlError(source, "the file is empty, not XML")
    if data.startswith(_UTF16_BOMS):
        raise E.UrdfXmlError(source, "UTF-16 text refused: URDF files are UTF-8 (urdfdom reads no other)", 1)
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack: list[Node | None] = []
    root: list[Node] = []
    counts = {"elements": 0, "link": 0, "joint": 0}

    def line() -> int:
        return parser.CurrentLineNumber + line_offset

    def unsafe(problem: str):
        raise E.UrdfUnsafeXmlError(source, problem, line())

    def doctype(name, system_id, public_id, has_internal_subset):
        if has_internal_subset or system_id or public_id:
            what = f"external DTD {system_id or public_id!r}" if (system_id or public_id) else "an internal subset"
            unsafe(f"DOCTYPE {name!r} with {what} refused (entities and DTDs are not allowed in a URDF)")

    def xml_decl(version, encoding, standalone):
        if encoding and encoding.lower().replace("_", "-") not in _ENCODINGS:
            raise E.UrdfXmlError(source, f"encoding {encoding!r} refused: URDF files are UTF-8 "
                                         "(urdfdom reads no other)", line())

    def processing_instruction(target, _data):
        raise E.UrdfXmlError(source, f"processing instruction <?{target} ...?> refused: urdfdom "
                                     "(Pinocchio's reader) fails on it", line())

    def entity(name, *_):
        unsafe(f"entity declaration {name!r} refused")

    def start(tag, attrib):
        counts["elements"] += 1
        if counts["elements"] > MAX_XML_ELEMENTS:
            unsafe(f"more than {MAX_XML_ELEMENTS} XML elements")
        if len(stack) >= MAX_XML_NESTING:
            unsafe(f"elements nested more than {MAX_XML_NESTING} deep")
        parent = stack[-1] if stack else None
        if not stack:
            node = Node(tag, attrib, line(), parser.CurrentByteIndex)
            root.append(node)
        elif parent is None or (parent is root[0] and tag not in _TOP_LEVEL_KEPT):
            node = None  # subtree irrelevant to kinematics (gazebo, transmission...): counted, not kept
        else:
            node = Node(tag, attrib, line(), parser.CurrentByteIndex)
            parent.children.append(node)
            if parent is root[0] and tag in counts:
                counts[tag] += 1
                if counts[tag] > max_links:
                    raise E.TooManyLinksError(source, f"robot {root[0].attrib.get('name', '')!r}",
                                              f"more than max_links = {max_links} {tag}s")
        stack.append(node)

    parser.XmlDeclHandler = xml_decl
    parser.StartDoctypeDeclHandler = doctype
    parser.EntityDeclHandler = entity
    parser.UnparsedEntityDeclHandler = entity
    parser.ProcessingInstructionHandler = processing_instruction
    parser.StartElementHandler = start
    parser.EndElementHandler = lambda tag: stack.pop()
    try:
        parser.Parse(data, True)
    except expat.ExpatError as exc:
        raise E.UrdfXmlError(source, f"not valid XML: {expat.ErrorString(exc.code)} at column "
                                     f"{exc.offset}", exc.lineno + line_offset) from None
    return root[0]
