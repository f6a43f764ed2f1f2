"""The safe mesh resolver: every mesh file an exported page embeds is found, and confined, here.

A URDF names its meshes with ``package://pkg/path``, ``file:///abs/path``, absolute paths or paths
relative to the URDF.  Followed blindly, these read any file on disk into a page meant to be shared
(``package://pkg/../../../home/me/.ssh/id_rsa``, ``file:///etc/shadow``).  Here a mesh is read only
if its canonical path (symlinks resolved) lies inside one of the **mesh roots** the user gave:

- the ``package_dirs`` passed in (the CLI's ``--package-dir``);
- the entries of ``ROS_PACKAGE_PATH``;
- the directory of the URDF file (not the directory above it);
- for example-robot-data robots, the package directories of its loader; for a ``.xacro`` file, the
  package directories it was expanded with.

``package://pkg/rest`` looks for the package ``pkg`` as ``root/pkg`` or as a root named ``pkg``, and must
also stay inside that package directory (``package://pkg/../other/x.stl`` is refused even when ``other``
is a root).  ``file://`` URIs are local absolute paths (percent-decoded; host empty or ``localhost``);
other schemes (``http://``, ``model://`` ...) are refused.  Nothing outside the roots is opened, and
whether such a file exists is never probed.

Formats: ``.stl`` (binary or ASCII) and ``.obj`` (``v``/``f`` only: ``mtllib`` and its textures are
never read), both parsed here into triangles, and ``.dae``
(its texture references go through the same roots, see :mod:`urdfkin.viz.dae`).
"""

from __future__ import annotations

import array
import errno
import io
import os
import re
import stat
import urllib.parse
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from urdfkin.errors import UrdfkinError
from urdfkin.model.robots import KIND_EXAMPLE_ROBOT_DATA, KIND_XACRO, ros_package_path

from urdfkin.viz.limits import DEFAULT_LIMITS, Budget, ExportLimits

PACKAGE_SCHEME = "package://"
FILE_SCHEME = "file"
LOCAL_HOSTS = ("", "localhost")
MESH_FORMATS = {".stl": "stl", ".obj": "obj", ".dae": "dae"}
"""File suffix (compared in lower case) → format name understood by the Meshcat viewer."""

_SCHEME = re.compile(r"^([A-Za-z][A-Za-z0-9+.\-]*)://")


# ----------------------------------------------------------------------------------------- errors


class MeshError(UrdfkinError, ValueError):
    """A mesh (or texture) reference that cannot be used; ``filename`` as written, ``problem``."""

    def __init__(self, filename: str, problem: str):
        self.filename = filename
        self.problem = problem
        super().__init__(f"mesh {filename!r}: {problem}")


class MeshUriError(MeshError):
    """Empty, malformed, or with a scheme other than ``package://`` and local ``file://``."""


class MeshOutsideRootsError(MeshError):
    """Resolves (after canonicalisation) outside every mesh root, or escapes its package."""


class MeshNotFoundError(MeshError):
    """Inside the roots but missing or not a regular file, or its package is in no root."""


class MeshTooLargeError(MeshError):
    """Larger than ``ExportLimits.max_mesh_bytes``."""


class MeshFormatError(MeshError):
    """Not ``.stl``, ``.obj`` or ``.dae``, or content refused (unsafe or invalid ``.dae`` XML)."""


# ----------------------------------------------------------------------------------------- roots


@dataclass(frozen=True)
class MeshRoots:
    """The directories meshes may be read from (canonical, existing) and the URDF's directory.

    ``base_dir`` (canonical, or None) is where relative mesh paths start; it is one of ``roots``
    when given.
    """

    roots: tuple[Path, ...]
    base_dir: Path | None = None

    def contains(self, path: Path) -> bool:
        """Whether the canonical ``path`` lies inside one of the roots."""
        return any(_inside(path, root) for root in self.roots)


def _canonical(path) -> Path:
    return Path(os.path.realpath(os.path.expanduser(os.fspath(path))))


def _canonical_mesh(filename: str, path) -> Path:
    """:func:`_canonical` of the path a mesh reference names; MeshUriError (naming ``filename``) when
    the path cannot be canonicalised (a NUL character, an over-long name ...)."""
    if "\x00" in os.fspath(path):
        raise MeshUriError(filename, "NUL character in the path")
    try:
        return _canonical(path)
    except (ValueError, OSError) as exc:
        raise MeshUriError(filename, f"the path cannot be resolved: {exc}") from None


def _inside(path: Path, root: Path) -> bool:
    return path == root or path.is_relative_to(root)


def make_roots(dirs: Iterable, base_dir=None) -> MeshRoots:
    """MeshRoots from directories (missing ones and files are dropped, duplicates merged)."""
    out: list[Path] = []
    base = _canonical(base_dir) if base_dir is not None else None
    for d in [*dirs, *([base] if base is not None else [])]:
        c = _canonical(d)
        if c.is_dir() and c not in out:
            out.append(c)
    return MeshRoots(tuple(out), base if base is not None and base.is_dir() else None)


def mesh_roots(source=None, package_dirs: Sequence = (), *, use_ros_package_path: bool = True,
               env=None) -> MeshRoots:
    """The mesh roots of a robot: ``package_dirs``, ``ROS_PACKAGE_PATH``, the URDF's directory and,
    for example-robot-data robots, the package directories of its loader.

    Args:
        source: a :class:`urdfkin.model.robots.RobotSource` (or None for no URDF).
        package_dirs: directories the user gave (``--package-dir``).
        use_ros_package_path: include ``ROS_PACKAGE_PATH`` (from ``env``, default ``os.environ``).
    """
    dirs = list(package_dirs)
    if use_ros_package_path:
        dirs += ros_package_path(env)
    base_dir = None
    if source is not None:
        base_dir = Path(source.urdf_path).parent
        if source.kind in (KIND_EXAMPLE_ROBOT_DATA, KIND_XACRO):  # a xacro's package dirs hold its meshes too
            dirs += list(source.package_dirs)
    return make_roots(dirs, base_dir)


def _as_roots(roots, base_dir) -> MeshRoots:
    if isinstance(roots, MeshRoots):
        return roots if base_dir is None else make_roots(roots.roots, base_dir)
    return make_roots(roots, base_dir)


# ----------------------------------------------------------------------------------------- resolve


def resolve(filename: str, roots, *, base_dir=None) -> Path:
    """The canonical path of the mesh ``filename`` inside the mesh ``roots``.

    Args:
        filename: as written in the URDF (``package://``, ``file://``, absolute or relative path).
        roots: a :class:`MeshRoots` or a sequence of directories.
        base_dir: where relative paths start (default: ``roots.base_dir``); made a root too.

    Returns:
        The canonical path of an existing regular file inside the roots.

    Raises:
        MeshUriError, MeshOutsideRootsError, MeshNotFoundError (see the module docstring).
    """
    roots = _as_roots(roots, base_dir)
    if not isinstance(filename, str) or not filename.strip():
        raise MeshUriError(str(filename), "empty mesh filename")
    if "\x00" in filename:
        raise MeshUriError(filename, "NUL character in the filename")
    if filename.startswith(PACKAGE_SCHEME):
        return _resolve_package(filename, roots)
    match = _SCHEME.match(filename)
    if match:
        candidate = _file_uri_path(filename, match.group(1).lower())
    else:
        candidate = Path(filename)
        if not candidate.is_absolute():
            if roots.base_dir is None:
                raise MeshUriError(filename, "relative mesh path, but there is no URDF directory to start from")
            candidate = roots.base_dir / candidate
    return _checked(filename, _canonical_mesh(filename, candidate), roots)


def _file_uri_path(filename: str, scheme: str) -> Path:
    if scheme != FILE_SCHEME:
        raise MeshUriError(filename, f"{scheme}:// is not supported (only package://, file:// and paths); "
                                     "nothing is fetched from the network")
    try:
        parts = urllib.parse.urlsplit(filename)
    except ValueError as exc:
        raise MeshUriError(filename, f"malformed URI: {exc}") from None
    if parts.netloc.lower() not in LOCAL_HOSTS:
        raise MeshUriError(filename, f"file:// with host {parts.netloc!r}: only local files "
                                     "(file:///absolute/path) are read")
    decoded = urllib.parse.unquote(parts.path)
    if "\x00" in decoded:
        raise MeshUriError(filename, "NUL character in the path")
    path = Path(decoded)
    if not path.is_absolute():
        raise MeshUriError(filename, "a file:// URI needs an absolute path")
    return path


def _resolve_package(filename: str, roots: MeshRoots) -> Path:
    # package:///pkg/x (an empty host, as in example-robot-data's talos_full) reads as package://pkg/x,
    # as Pinocchio's resolver does
    package, _, rest = filename[len(PACKAGE_SCHEME):].lstrip("/").partition("/")
    if not package or package in (".", "..") or not rest.strip("/"):
        raise MeshUriError(filename, "expected package://<package>/<path>")
    candidates = []
    for root in roots.roots:
        for pkg_dir in (root / package, root if root.name == package else None):
            if pkg_dir is not None and pkg_dir.is_dir() and pkg_dir not in candidates:
                candidates.append(pkg_dir)
    if not candidates:
        shown = ", ".join(str(r) for r in roots.roots) or "(none)"
        raise MeshNotFoundError(filename, f"package {package!r} is in none of the mesh roots ({shown}); "
                                          "add its parent directory with --package-dir / package_dirs")
    missing = None
    for pkg_dir in candidates:
        real_pkg = _canonical_mesh(filename, pkg_dir)
        target = _canonical_mesh(filename, pkg_dir / rest)
        if not _inside(target, real_pkg):
            raise MeshOutsideRootsError(filename, f"escapes its package directory {real_pkg}")
        try:
            return _checked(filename, target, roots)
        except MeshNotFoundError as err:
            missing = err
    raise missing


def _checked(filename: str, real: Path, roots: MeshRoots) -> Path:
    if not roots.contains(real):
        raise MeshOutsideRootsError(filename, "resolves outside the mesh roots (the URDF's directory, "
                                              "--package-dir, ROS_PACKAGE_PATH); refused")
    if not real.is_file():
        raise MeshNotFoundError(filename, f"{real} does not exist or is not a regular file")
    return real


# ----------------------------------------------------------------------------------------- read


@dataclass
class MeshFile:
    """A mesh read for embedding.

    ``format`` is ``"stl"``, ``"obj"`` or ``"dae"``; ``data`` is bytes for stl and obj (float32 vertex
    positions, three per triangle: :func:`stl_triangles`, :func:`obj_triangles`) or the sanitised XML
    text of a dae; ``resources`` maps the texture names left in a dae to ``data:`` URIs;
    ``warnings`` lists what was left out (textures outside the roots, too big ...).
    """

    path: Path
    format: str
    data: bytes | str
    resources: dict[str, str] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)


def mesh_format(filename: str) -> str:
    """The format of a mesh from its suffix; MeshFormatError for anything but .stl, .obj, .dae."""
    try:
        suffix = Path(urllib.parse.urlsplit(filename).path if "://" in filename else filename).suffix.lower()
    except ValueError as exc:
        raise MeshUriError(filename, f"malformed URI: {exc}") from None
    if suffix not in MESH_FORMATS:
        raise MeshFormatError(filename, f"unsupported mesh format {suffix or '(no suffix)'!r} "
                                        f"(supported: {', '.join(MESH_FORMATS)})")
    return MESH_FORMATS[suffix]


def read_bounded(path: Path, limit: int, filename: str, error=MeshTooLargeError) -> bytes:
    """The bytes of the checked file ``path`` (canonical, from :func:`resolve`), refusing (``error``) a
    file larger than ``limit`` bytes.

    The file is opened without following a symbolic link (``O_NOFOLLOW``), and the opened file must be
    the one checked: a regular file with the device and inode that ``lstat`` gave, and (where
    ``/proc/self/fd`` exists) at the checked path.  A file swapped for a symlink, or a folder on its
    path swapped for one, between the check and the open is refused (MeshOutsideRootsError)."""
    changed = f"{path} changed after it was checked"
    try:
        checked = os.lstat(path)
    except OSError as exc:
        raise MeshNotFoundError(filename, f"cannot read {path}: {exc.strerror or exc}") from None
    if not stat.S_ISREG(checked.st_mode):
        raise MeshOutsideRootsError(filename, f"{changed} (it is no longer a regular file); refused")
    if checked.st_size > limit:
        raise error(filename, f"{checked.st_size} bytes, more than the limit of {limit}")
    try:
        fd = os.open(path, os.O_RDONLY | _NOFOLLOW | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise MeshOutsideRootsError(filename, f"{changed} (it is now a symbolic link); refused") from None
        raise MeshNotFoundError(filename, f"cannot read {path}: {exc.strerror or exc}") from None
    with os.fdopen(fd, "rb") as f:
        opened = os.fstat(f.fileno())
        if (opened.st_dev, opened.st_ino) != (checked.st_dev, checked.st_ino) or not stat.S_ISREG(opened.st_mode):
            raise MeshOutsideRootsError(filename, f"{changed} (another file was opened); refused")
        where = _opened_path(f.fileno())
        if where is not None and where != os.fspath(path):
            raise MeshOutsideRootsError(filename, f"{changed} (the file opened is {where}); refused")
        try:
            data = f.read(limit + 1)
        except OSError as exc:
            raise MeshNotFoundError(filename, f"cannot read {path}: {exc.strerror or exc}") from None
    if len(data) > limit:
        raise error(filename, f"grew beyond the limit of {limit} bytes while read")
    return data


_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)
_PROC_FD = Path("/proc/self/fd")


def _opened_path(fd: int) -> str | None:
    """Where the open file ``fd`` is, from ``/proc/self/fd`` (Linux), or None where that is unknown."""
    try:
        return os.readlink(_PROC_FD / str(fd))
    except OSError:
        return None


STL_HEADER, STL_RECORD = 84, 50
TRIANGLE_BYTES = 3 * 3 * 4
LONG_LINE = 1 << 16
"""OBJ face lines longer than this (bytes) have their indices counted before they are split."""
"""Embedded bytes per triangle: three float32 vertex positions."""
_STL_VERTEX = re.compile(rb"vertex\s+(\S+)\s+(\S+)\s+(\S+)")


def _charge_triangles(count: int, filename: str, budget: Budget | None) -> None:
    """Check ``count`` triangles against ``max_triangles`` and charge their bytes to the page's budget,
    before they are built."""
    if budget is None:
        return
    budget.check_count("max_triangles", count, f"mesh {filename!r}")
    budget.add_bytes(count * TRIANGLE_BYTES, f"mesh {filename!r}")


def stl_triangles(data: bytes, filename: str, budget: Budget | None = None) -> np.ndarray:
    """The triangles of a binary or ASCII STL as float32 vertex positions (3 N, 3), meters.

    The file's facet normals are ignored (exporters often leave them zero, which renders black); the
    viewer computes flat normals from the triangles.  MeshFormatError for anything else.  With a
    ``budget``, N is checked against ``max_triangles`` and its bytes charged (ExportTooLargeError).
    """
    if len(data) >= STL_HEADER:
        count = int(np.frombuffer(data, "<u4", 1, 80)[0])
        if STL_HEADER + STL_RECORD * count == len(data):
            _charge_triangles(count, filename, budget)
            record = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
            v = np.frombuffer(data, record, count, STL_HEADER)["v"].reshape(-1, 3)
            return _finite_triangles(v, filename)
    if data.lstrip()[:5].lower() == b"solid":
        found = _STL_VERTEX.findall(data)
        if len(found) % 3:
            raise MeshFormatError(filename, f"ASCII STL with {len(found)} vertices, not a multiple of 3")
        _charge_triangles(len(found) // 3, filename, budget)
        try:
            v = np.array(found, dtype=np.float32).reshape(-1, 3)
        except ValueError:
            raise MeshFormatError(filename, "ASCII STL with a vertex that is not three numbers") from None
        return _finite_triangles(v, filename)
    raise MeshFormatError(filename, "neither a binary STL (size 84 + 50 n) nor an ASCII STL ('solid ...')")


def obj_triangles(data: bytes, filename: str, budget: Budget | None = None) -> np.ndarray:
    """The faces of a Wavefront OBJ, fan-triangulated, as float32 vertex positions (3 N, 3).

    Only ``v`` and ``f`` lines are read (indices 1-based or negative; ``v/vt/vn`` forms take the
    first); normals, texture coordinates, groups and ``mtllib`` (hence its textures) are ignored: the
    viewer computes flat normals, and one colour comes from the URDF.  MeshFormatError for bad data.
    With a ``budget``, the time is checked as lines are read, and the triangle count (a face of k
    indices makes k - 2) is checked against ``max_triangles`` as faces are read, and its bytes
    charged, before any triangle is built (ExportTooLargeError, ExportTimeoutError).
    """
    limit = budget.limits.max_triangles if budget is not None else None
    verts, flat, lengths, triangles = array.array("d"), array.array("q"), array.array("q"), 0
    try:
        for line in io.BytesIO(data):
            if budget is not None:
                budget.tick(f"reading the OBJ mesh {filename!r}")
            head = line.split(None, 1)
            if not head:
                continue
            if head[0] == b"v":
                tokens = line.split(None, 4)  # the three coordinates, without splitting a huge line
                if len(tokens) < 4:
                    raise MeshFormatError(filename, "OBJ with a vertex of fewer than three coordinates")
                verts.extend(float(t) for t in tokens[1:4])
            elif head[0] == b"f":
                if limit is not None and len(line) > LONG_LINE:  # count before splitting a huge face
                    budget.check_count("max_triangles", triangles + _token_count(line) - 3, f"mesh {filename!r}")
                face = [int(t.split(b"/")[0]) for t in line.split()[1:]]
                if len(face) < 3:
                    raise MeshFormatError(filename, f"OBJ face {face} has fewer than three vertices")
                triangles += len(face) - 2
                if limit is not None and triangles > limit:
                    budget.check_count("max_triangles", triangles, f"mesh {filename!r}")
                flat.extend(face)
                lengths.append(len(face))
    except MeshError:  # a ValueError too: raised above with its own message
        raise
    except ValueError:  # float() / int() of a token
        raise MeshFormatError(filename, "OBJ with a 'v' or 'f' line that is not numbers") from None
    V = np.frombuffer(verts, dtype=np.float64).reshape(-1, 3)
    count = len(V)
    F = np.array(flat, dtype=np.int64)
    F = np.where(F > 0, F - 1, count + F)  # 1-based, or negative from the end; 0 is invalid
    L = np.array(lengths, dtype=np.int64)
    bad = (F < 0) | (F >= count)
    if bad.any():
        starts = np.cumsum(L) - L
        k = int(np.searchsorted(starts, int(np.argmax(bad)), side="right")) - 1
        face = list(flat[starts[k]:starts[k] + min(int(L[k]), 6)])
        raise MeshFormatError(filename, f"OBJ face {face} refers to a missing vertex (there are {count})")
    if triangles == 0:
        return np.zeros((0, 3), dtype=np.float32)
    _charge_triangles(triangles, filename, budget)
    return _finite_triangles(V[_fan_indices(F, L).ravel()], filename)


def _token_count(line: bytes) -> int:
    """The number of whitespace-separated tokens of ``line``, without splitting it (vectorised)."""
    b = np.frombuffer(line, dtype=np.uint8)
    space = np.isin(b, np.frombuffer(b" \t\r\n\v\f", dtype=np.uint8))
    return int(np.count_nonzero(~space[1:] & space[:-1])) + int(b.size > 0 and not space[0])


def _fan_indices(F: np.ndarray, L: np.ndarray) -> np.ndarray:
    """Fan triangulation (T, 3) of faces given as concatenated vertex indices ``F`` and face lengths
    ``L`` (each >= 3): face (a, b, c, d ...) gives (a, b, c), (a, c, d) ..."""
    per_face = L - 2
    starts = np.cumsum(L) - L
    face = np.repeat(np.arange(len(L)), per_face)
    k = np.arange(int(per_face.sum())) - np.repeat(np.cumsum(per_face) - per_face, per_face) + 1
    first = starts[face]
    return np.stack([F[first], F[first + k], F[first + k + 1]], axis=1)


def _finite_triangles(v: np.ndarray, filename: str) -> np.ndarray:
    if not np.all(np.isfinite(v)):
        raise MeshFormatError(filename, "vertex coordinates are NaN or infinite")
    return np.ascontiguousarray(v, dtype=np.float32)


def load_mesh(filename: str, roots, *, limits: ExportLimits = DEFAULT_LIMITS,
              budget: Budget | None = None) -> MeshFile:
    """Resolve (:func:`resolve`), size-check and read the mesh ``filename`` for embedding.

    The page's byte budget is charged with what is embedded (triangle bytes, sanitised .dae text and
    its texture data: URIs), not with the file's size.  Raises the MeshError subclasses, and the
    ExportLimitError subclasses when a limit (bytes, triangles, time) is hit.
    """
    budget = budget if budget is not None else Budget(limits)
    fmt = mesh_format(filename)
    roots = _as_roots(roots, None)
    path = resolve(filename, roots)
    data = read_bounded(path, limits.max_mesh_bytes, filename)
    if fmt == "stl":
        return MeshFile(path, fmt, stl_triangles(data, filename, budget).tobytes())
    if fmt == "obj":
        return MeshFile(path, fmt, obj_triangles(data, filename, budget).tobytes())
    from urdfkin.viz.dae import sanitize_dae

    text, resources, warnings = sanitize_dae(data, filename, path, roots, limits=limits, budget=budget)
    return MeshFile(path, fmt, text, resources, warnings)
