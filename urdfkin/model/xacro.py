"""``.xacro`` input: expand a xacro file into URDF text in a confined, limited subprocess.

Many robots ship only as ``robot.urdf.xacro``.  :func:`expand_xacro` expands one with xacrodoc (a
maintained, pure-Python expander on PyPI built on ROS's own ``xacro`` package; ``pip install
'urdfkin[xacro]'``), then :func:`urdfkin.model.sources.read_source` hands the text to intake, as for
any URDF.  xacro evaluates Python expressions and reads the files it includes, so the expansion runs
in a child process (:mod:`urdfkin.model.xacro_child`, ``python -I``) that

- has limits on its CPU time, its wall-clock time, its memory (address space) and its output size
  (:class:`XacroLimits`), set with ``resource.setrlimit`` in the child;
- may read files only inside the **roots**: the xacro file's folder and the package directories
  (``--package-dir`` / ``package_dirs``, then the folders on ``ROS_PACKAGE_PATH``); an
  ``<xacro:include>`` (or ``load_yaml``) outside them is an :class:`~urdfkin.errors.XacroOutsideRootsError`;
- answers ``$(find pkg)`` with ``root/pkg`` or a root named ``pkg`` (the rule of ``package://``
  meshes, :mod:`urdfkin.viz.meshes`), the package directories first; any other package is a
  :class:`~urdfkin.errors.XacroPackageNotFoundError`;
- writes no file, starts no process and opens no network connection (refused by an audit hook);
- gets an environment with no variables but ``PATH`` and ``LANG`` (so ``$(env ...)`` finds nothing).

That confines a well-behaved file, it does not sandbox a hostile one: expanding an untrusted xacro is
like running its code.  Mesh references come out as written (``package://`` kept, relative paths made
``file://`` absolute by xacrodoc) and are resolved later by the mesh resolver, within its own roots.
"""

from __future__ import annotations

import importlib.util
import json
import os
import signal
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from urdfkin import errors as E
from urdfkin.model.intake import DEFAULT_MAX_BYTES
from urdfkin.model.robots import ros_package_path

CHILD = Path(__file__).with_name("xacro_child.py")
CHILD_EXIT_ERROR = 3
"""Exit code of the child when it reports an error (a JSON object on its stdout)."""
EXPANDER_MODULE = "xacrodoc"
INSTALL_HINT = "pip install 'urdfkin[xacro]' (or pip install xacrodoc)"
CHILD_ENV = {"PATH": os.defpath, "LANG": "C.UTF-8", "PYTHONDONTWRITEBYTECODE": "1"}


@dataclass(frozen=True)
class XacroLimits:
    """Limits of one expansion.

    ``cpu_seconds``: CPU time of the child (RLIMIT_CPU); ``wall_seconds``: wall-clock time before it is
    killed (a child blocked on I/O uses no CPU); ``memory_bytes``: its address space (RLIMIT_AS; the
    interpreter with xacrodoc needs ~25 MB, a PR2-sized expansion ~100 MB); ``max_bytes``: the largest
    expansion accepted (intake's file limit).
    """

    cpu_seconds: int = 30
    wall_seconds: float = 60.0
    memory_bytes: int = 1 << 30
    max_bytes: int = DEFAULT_MAX_BYTES


DEFAULT_XACRO_LIMITS = XacroLimits()


def xacro_available() -> bool:
    """Whether the expander (xacrodoc) is installed."""
    return importlib.util.find_spec(EXPANDER_MODULE) is not None


def package_table(package_roots) -> dict[str, str]:
    """Package name → folder for ``$(find pkg)``: each root's own name and the names of the folders in
    it; the first root that has a name wins (roots most specific first)."""
    table: dict[str, str] = {}
    for root in package_roots:
        entries = [root]
        try:
            entries += sorted(p for p in root.iterdir() if p.is_dir())
        except OSError:
            pass
        for folder in entries:
            table.setdefault(folder.name, str(folder))
    return table


def _canonical_dirs(dirs) -> list[Path]:
    out: list[Path] = []
    for d in dirs:
        c = Path(os.path.realpath(os.path.expanduser(os.fspath(d))))
        if c.is_dir() and c not in out:
            out.append(c)
    return out


def expand_xacro(path, *, package_dirs=(), args=None, limits: XacroLimits = DEFAULT_XACRO_LIMITS,
                 use_ros_package_path: bool = True) -> bytes:
    """The URDF text (UTF-8 bytes) of the ``.xacro`` file at ``path``, expanded in a confined child.

    Args:
        path: the ``.xacro`` file.
        package_dirs: folders where includes and ``$(find pkg)`` may look, besides the file's folder.
        args: ``<xacro:arg>`` values, a mapping name → str (``name:=value`` on the command line).
        limits: time, memory and size limits (:class:`XacroLimits`).
        use_ros_package_path: also look in the folders on ``ROS_PACKAGE_PATH``.

    Raises:
        XacroUnavailableError (xacrodoc is not installed), XacroOutsideRootsError,
        XacroPackageNotFoundError, XacroLimitError, XacroExpansionError; UrdfFileError (not a file).
    """
    path = Path(os.path.realpath(os.path.expanduser(os.fspath(path))))
    source = str(path)
    if not path.is_file():
        raise E.UrdfFileError(source, "not a regular file")
    if not xacro_available():
        raise E.XacroUnavailableError(source, f"expanding a .xacro file needs {EXPANDER_MODULE}: {INSTALL_HINT}")
    package_roots = _canonical_dirs([*package_dirs, *(ros_package_path() if use_ros_package_path else [])])
    roots = _canonical_dirs([path.parent, *package_roots])
    request = {
        "path": source, "roots": [str(r) for r in roots], "package_roots": [str(r) for r in package_roots],
        "packages": package_table([*package_roots, path.parent]),
        "args": {str(k): str(v) for k, v in dict(args or {}).items()},
        "memory_bytes": int(limits.memory_bytes), "cpu_seconds": int(limits.cpu_seconds),
        "max_bytes": int(limits.max_bytes),
    }
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        try:
            proc = subprocess.run([sys.executable, "-I", str(CHILD)], input=json.dumps(request).encode("utf-8"),
                                  stdout=out, stderr=err, cwd=path.parent, env=dict(CHILD_ENV),
                                  timeout=limits.wall_seconds, check=False)
        except subprocess.TimeoutExpired:
            raise E.XacroLimitError(source, f"xacro: the expansion ran longer than the limit of "
                                            f"{limits.wall_seconds:g} s and was stopped") from None
        out.seek(0)
        data = out.read(limits.max_bytes + 1)
        err.seek(0)
        diagnostics = err.read(4096).decode("utf-8", "replace")
    if proc.returncode == 0:
        if len(data) > limits.max_bytes:
            raise E.XacroLimitError(source, f"xacro: the expansion is more than the limit of {limits.max_bytes} bytes")
        return data
    if proc.returncode == CHILD_EXIT_ERROR:
        _raise_reported(source, data, limits)
    raise _died(source, proc.returncode, diagnostics, limits)


_REPORTED = {"missing": E.XacroUnavailableError, "outside": E.XacroOutsideRootsError,
             "package": E.XacroPackageNotFoundError, "memory": E.XacroLimitError,
             "too_large": E.XacroLimitError, "forbidden": E.XacroOutsideRootsError,
             "xacro": E.XacroExpansionError}


def _raise_reported(source: str, data: bytes, limits: XacroLimits):
    try:
        report = json.loads(data.decode("utf-8"))
        cls, message = _REPORTED[report["kind"]], str(report["message"])
    except (ValueError, KeyError, TypeError, UnicodeDecodeError):
        raise E.XacroExpansionError(source, "xacro: the expander failed without a readable report") from None
    raise cls(source, f"xacro: {message}")


def _died(source: str, code: int, diagnostics: str, limits: XacroLimits) -> E.XacroError:
    """The error of a child that ended with ``code`` without reporting."""
    if code == -signal.SIGXCPU:
        return E.XacroLimitError(source, f"xacro: the expansion used more than its CPU time limit of "
                                         f"{limits.cpu_seconds} s and was stopped")
    if code == -signal.SIGXFSZ:
        return E.XacroLimitError(source, f"xacro: the expansion wrote more than the limit of {limits.max_bytes} bytes")
    if code in (-signal.SIGKILL, -signal.SIGSEGV, -signal.SIGABRT):
        return E.XacroLimitError(source, f"xacro: the expander died (signal {-code}), probably at its memory "
                                         f"limit of {limits.memory_bytes} bytes")
    last = [line.strip() for line in diagnostics.splitlines() if line.strip()]
    return E.XacroExpansionError(source, f"xacro: the expander failed (exit code {code})"
                                         + (f": {last[-1]}" if last else ""))
