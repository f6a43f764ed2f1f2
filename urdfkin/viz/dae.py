"""Sanitising COLLADA (``.dae``) meshes before they are embedded in a page.

A ``.dae`` file is XML that names texture images (``<image><init_from>``) anywhere: a relative path,
``../../secret.png``, ``file:///etc/...`` or ``http://...``.  The viewer would fetch them relative to the
page.  Here every image reference is replaced by a token: an image found inside the mesh roots (same
rules as meshes, :func:`urdfkin.viz.meshes.resolve`, relative to the ``.dae``'s directory), a PNG or
JPEG no larger than ``max_texture_bytes``, is embedded as a ``data:`` URI under that token; any other is
replaced by a 1×1 grey placeholder and reported in the warnings.  The page's Content-Security-Policy
blocks any other fetch, so the sanitised text is all the viewer can see.

The XML is refused (MeshFormatError) if it holds a DOCTYPE or entity declarations, is not well
formed, nests deeper than :data:`MAX_DAE_NESTING` or holds more than ``ExportLimits.max_dae_elements``
elements.  An image's URI is the whole text of its ``<init_from>`` (what the viewer reads), and the
whole ``<init_from>`` (text and children) is replaced by the token; the time budget is checked while
the XML is parsed and walked.  Mesh primitives with different inputs (some
with texture coordinates, some without) are given the inputs they share (:func:`harmonise_inputs`):
Meshcat's viewer merges them and would otherwise drop the whole mesh.  The output is re-serialised from the parsed
tree (element namespaces dropped: the viewer's loader matches tag names), so what was checked is
exactly what is embedded.
"""

from __future__ import annotations

import base64
import struct
import urllib.parse
import xml.etree.ElementTree as ET
import zlib
from pathlib import Path
from xml.parsers import expat

import numpy as np

from urdfkin.viz.limits import DEFAULT_LIMITS, Budget, ExportLimits
from urdfkin.viz.meshes import MeshError, MeshFormatError, MeshRoots, make_roots, read_bounded, resolve

MAX_DAE_NESTING = 200
PARSE_CHUNK = 1 << 20
"""Bytes fed to the XML parser between two checks of the element count and the time."""
"""Deepest element nesting accepted in a .dae (exporters nest ~15 deep)."""
TOKEN_PREFIX = "urdfkin-texture-"
PLACEHOLDER_GREY = 160
IMAGE_TYPES = {b"\x89PNG\r\n\x1a\n": "image/png", b"\xff\xd8\xff": "image/jpeg"}


class TextureRefused(MeshError):
    """A texture left out of a page (internal: becomes a warning, the placeholder is used)."""


def _placeholder_png() -> str:
    """A 1×1 grey PNG as a data: URI (stands in for every refused texture)."""
    def chunk(kind: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    raw = b"\x00" + bytes([PLACEHOLDER_GREY] * 3)
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 1, 1, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


PLACEHOLDER_URI = _placeholder_png()


def _check_safe_xml(data: bytes, filename: str) -> None:
    """Refuse DOCTYPE and entity declarations (expat pass without element callbacks: C speed)."""
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)

    def refuse(*_):
        raise MeshFormatError(filename, f"DOCTYPE or entity declaration at line {parser.CurrentLineNumber} "
                                        "refused in a .dae")

    parser.StartDoctypeDeclHandler = refuse
    parser.EntityDeclHandler = refuse
    parser.UnparsedEntityDeclHandler = refuse
    try:
        parser.Parse(data, True)
    except expat.ExpatError as exc:
        raise MeshFormatError(filename, f"not valid XML: {expat.ErrorString(exc.code)} at line {exc.lineno}") from None


def _local(tag) -> str:
    return tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""


def _parse(data: bytes, filename: str, limits: ExportLimits, budget: Budget) -> ET.Element:
    """The element tree of ``data``, parsed in chunks: MeshFormatError past ``max_dae_elements``
    elements, the time checked as it goes."""
    parser = ET.XMLPullParser(events=("start",))
    root, elements = None, 0
    try:
        for at in range(0, len(data), PARSE_CHUNK):
            parser.feed(data[at:at + PARSE_CHUNK])
            for _, el in parser.read_events():
                root = el if root is None else root
                elements += 1
            if elements > limits.max_dae_elements:
                raise MeshFormatError(filename, f"more than max_dae_elements = {limits.max_dae_elements} "
                                                "XML elements (an ExportLimits option of the Python API)")
            budget.check_time(f"parsing the .dae {filename!r}")
        parser.close()
    except ET.ParseError as exc:
        raise MeshFormatError(filename, f"not valid XML: {exc}") from None
    if root is None:
        raise MeshFormatError(filename, "not valid XML: no element found")
    return root


def _strip_namespaces(root: ET.Element, filename: str, budget: Budget) -> None:
    """Drop element namespaces in place and check the nesting depth (iteratively)."""
    todo = [(root, 1)]
    while todo:
        budget.tick(f"reading the .dae {filename!r}")
        el, depth = todo.pop()
        if depth > MAX_DAE_NESTING:
            raise MeshFormatError(filename, f"elements nested more than {MAX_DAE_NESTING} deep")
        el.tag = _local(el.tag)
        todo.extend((child, depth + 1) for child in el)


def _image_uri(init: ET.Element) -> str:
    """The URI an image's <init_from> gives the viewer: all its text (three.js reads ``textContent``),
    so <init_from>uri</init_from> (COLLADA 1.4), <init_from><ref>uri</ref></init_from> (1.5) and any
    mix of text and children read as one string."""
    return "".join(init.itertext()).strip()


def _set_token(init: ET.Element, token: str) -> None:
    """Replace the whole content of ``init`` (text, children and their tails) by ``token``."""
    for child in list(init):
        init.remove(child)
    init.text = token


def _texture_uri(uri: str, filename: str, dae_dir: Path, roots: MeshRoots, limits: ExportLimits,
                 budget: Budget) -> str:
    """The data: URI of an allowed texture; TextureRefused otherwise."""
    text = uri.strip()
    if text.lower().startswith("file:") and not text.lower().startswith("file://"):
        text = "file://" + text[len("file:"):]  # file:/abs/path
    if "://" not in text:
        text = urllib.parse.unquote(text)
    try:
        path = resolve(text, roots, base_dir=dae_dir)
        data = read_bounded(path, limits.max_texture_bytes, text, error=TextureRefused)
    except MeshError as err:
        raise TextureRefused(uri, err.problem) from None
    mime = next((m for magic, m in IMAGE_TYPES.items() if data.startswith(magic)), None)
    if mime is None:
        raise TextureRefused(uri, "not a PNG or JPEG image")
    prefix = f"data:{mime};base64,"
    budget.add_bytes(len(prefix) + 4 * ((len(data) + 2) // 3), f"texture {uri!r} of {filename!r}")
    return prefix + base64.b64encode(data).decode("ascii")


MESH_PRIMITIVES = ("triangles", "polylist", "polygons", "tristrips", "trifans")
"""COLLADA primitives the viewer turns into one mesh; it merges them, so they need the same inputs."""


def _input_key(inp: ET.Element) -> tuple[str, str]:
    return inp.get("semantic", ""), inp.get("set", "")


def _drop_input(prim: ET.Element, inp: ET.Element, filename: str) -> None:
    """Remove one <input> of a primitive, and its column of the <p> (and <h>) index lists if it had
    an offset of its own."""
    stride = max(int(i.get("offset", "0")) for i in prim.findall("input")) + 1
    gone = int(inp.get("offset", "0"))
    prim.remove(inp)
    if any(int(i.get("offset", "0")) == gone for i in prim.findall("input")):
        return  # another input reads the same indices
    for lst in (el for el in prim.iter() if el.tag in ("p", "h")):
        try:
            idx = np.array((lst.text or "").split(), dtype=np.int64)
        except ValueError:
            raise MeshFormatError(filename, f"<{lst.tag}> of a <{prim.tag}> holds something other than integers") from None
        if idx.size % stride:
            raise MeshFormatError(filename, f"<{lst.tag}> of a <{prim.tag}>: {idx.size} indices, not a multiple of {stride}")
        lst.text = " ".join(map(str, np.delete(idx.reshape(-1, stride), gone, axis=1).ravel()))
    for i in prim.findall("input"):
        if int(i.get("offset", "0")) > gone:
            i.set("offset", str(int(i.get("offset")) - 1))


def harmonise_inputs(root: ET.Element, filename: str, budget: Budget | None = None) -> list[str]:
    """Give every mesh primitive the inputs they all share (e.g. drop TEXCOORD when only some have it).

    The viewer merges a mesh file's primitives into one geometry and fails on primitives with
    different attributes (the mesh then goes missing); returns a warning when inputs were dropped.
    With a ``budget``, the time is checked as primitives are visited (ExportTimeoutError).
    """
    budget = budget if budget is not None else Budget()
    prims = [el for el in root.iter() if el.tag in MESH_PRIMITIVES]
    keys = [frozenset(_input_key(i) for i in p.findall("input")) for p in prims]
    if len(set(keys)) <= 1:
        return []
    common = frozenset.intersection(*keys)
    if ("VERTEX", "") not in common:
        return []
    for prim in prims:
        budget.tick(f"harmonising the primitives of {filename!r}")
        for inp in [i for i in prim.findall("input") if _input_key(i) not in common]:
            _drop_input(prim, inp, filename)
    kept = ", ".join(sorted(k[0] + k[1] for k in common))
    return [f"{filename}: primitives with different inputs; kept only the shared ones ({kept}), "
            "so some texture coordinates are left out"]


def sanitize_dae(data: bytes, filename: str, path: Path, roots, *, limits: ExportLimits = DEFAULT_LIMITS,
                 budget: Budget | None = None) -> tuple[str, dict[str, str], list[str]]:
    """Sanitise the COLLADA text ``data`` of the mesh ``filename`` (read from canonical ``path``).

    Returns:
        (xml text with every image reference replaced by a token, token → data: URI, warnings).

    Raises:
        MeshFormatError: unsafe or invalid XML, or not a COLLADA document.
    """
    budget = budget if budget is not None else Budget(limits)
    roots = roots if isinstance(roots, MeshRoots) else make_roots(roots)
    _check_safe_xml(data, filename)
    root = _parse(data, filename, limits, budget)
    _strip_namespaces(root, filename, budget)
    if root.tag != "COLLADA":
        raise MeshFormatError(filename, f"root element <{root.tag}> is not <COLLADA>")
    resources: dict[str, str] = {}
    warnings: list[str] = harmonise_inputs(root, filename, budget)
    for k, image in enumerate(list(root.iter("image"))):
        budget.check_time(f"embedding the textures of {filename!r}")
        inits = image.findall("init_from")
        if not inits:
            continue
        for extra in inits[1:]:  # the viewer reads the first; the others are dropped, not left as URLs
            image.remove(extra)
        token = f"{TOKEN_PREFIX}{k}"
        try:
            resources[token] = _texture_uri(_image_uri(inits[0]), filename, path.parent, roots, limits, budget)
        except TextureRefused as err:
            resources[token] = PLACEHOLDER_URI
            budget.add_bytes(len(PLACEHOLDER_URI), f"texture placeholder in {filename!r}")
            warnings.append(f"{filename}: texture {err.filename!r} left out: {err.problem}")
        _set_token(inits[0], token)
    text = ET.tostring(root, encoding="unicode")
    budget.add_bytes(len(text.encode("utf-8")), f"mesh {filename!r}")
    _check_tokens(text, resources, filename)
    return text, resources, warnings


def _check_tokens(text: str, resources: dict[str, str], filename: str) -> None:
    """Post-condition: every image's <init_from> in the output holds one of our tokens and nothing else."""
    for image in ET.fromstring(text).iter("image"):
        for init in image.findall("init_from"):
            if len(init) or _image_uri(init) not in resources:
                raise MeshFormatError(filename, "internal error: an image reference survived sanitising")
