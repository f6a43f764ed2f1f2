"""The child process of :mod:`urdfkin.model.xacro`: expands one ``.xacro`` file under limits.

Run as ``python -I xacro_child.py`` (isolated: no current folder, no PYTHONPATH on ``sys.path``) with
a JSON request on stdin; imports only the standard library and xacrodoc (never urdfkin).  In order:

1. resource limits on this process: address space (``RLIMIT_AS``), CPU time (``RLIMIT_CPU``: SIGXCPU
   ends it), size of any file written (``RLIMIT_FSIZE``: stdout is a file), no core dump;
2. import xacrodoc and expand a small document once, so that every module is loaded;
3. an audit hook (:pep:`578`) that refuses, from then on, opening a file outside the roots (the
   ``.xacro`` file's folder and the package directories), opening any file for writing, listing a
   folder outside the roots, and starting processes or network connections;
4. ``$(find pkg)`` answered from the package table of the request only;
5. the expansion, written to stdout (exit 0), or one JSON error object on stdout (exit 3):
   ``{"kind": "missing" | "outside" | "package" | "memory" | "too_large" | "forbidden" | "xacro",
   "message": ...}``.

This confines what a well-behaved expansion reads; it is not a sandbox against a hostile one (xacro
evaluates Python expressions): expanding an untrusted xacro file is like running its code.
"""

import json
import os
import resource
import sys

EXIT_ERROR = 3
OUTPUT_SLACK = 1 << 16
"""Bytes allowed beyond max_bytes in a file this process writes (the JSON error, xacro's messages)."""
WARM_UP = """<?xml version="1.0"?>
<robot name="warm_up" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="r" value="${radians(90) * 2 + pi}"/>
  <xacro:arg name="a" default="1"/>
  <xacro:macro name="m" params="n *body"><link name="${n}"><xacro:insert_block name="body"/></link></xacro:macro>
  <xacro:m n="l$(arg a)"><visual><geometry><box size="${r} 1 1"/></geometry></visual></xacro:m>
  <xacro:if value="${r > 0}"><link name="extra"/></xacro:if>
</robot>
"""
FORBIDDEN_EVENTS = ("os.system", "os.exec", "os.posix_spawn", "os.spawn", "os.fork", "os.forkpty",
                    "os.kill", "os.killpg", "os.remove", "os.rename", "os.rmdir", "os.mkdir", "os.chmod",
                    "os.chown", "os.symlink", "os.link", "os.truncate", "os.utime", "os.putenv",
                    "subprocess.Popen", "socket.connect", "socket.bind", "socket.getaddrinfo",
                    "ctypes.dlopen", "ctypes.cdata", "urllib.Request", "webbrowser.open", "shutil.rmtree")
_refused = []  # (kind, message) of what the audit hook refused, reported even if xacro swallows the error


class Refused(Exception):
    """Raised by the audit hook; also recorded in ``_refused``."""


def reply_error(kind, message):
    sys.stdout.buffer.write(json.dumps({"kind": kind, "message": str(message)}).encode("utf-8"))
    sys.stdout.flush()
    os._exit(EXIT_ERROR)


def causes(exc):
    """``exc`` and the exceptions it wraps (``__cause__``, ``__context__``, xacro's ``exc``)."""
    seen, todo = [], [exc]
    while todo:
        e = todo.pop()
        if e is None or any(e is s for s in seen):
            continue
        seen.append(e)
        todo += [e.__cause__, e.__context__, getattr(e, "exc", None)]
    return [e for e in seen if isinstance(e, BaseException)]


def set_limits(request):
    memory = int(request["memory_bytes"])
    cpu = int(request["cpu_seconds"])
    size = int(request["max_bytes"]) + OUTPUT_SLACK
    resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
    resource.setrlimit(resource.RLIMIT_FSIZE, (size, size))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def install_hook(roots):
    roots = [os.path.realpath(r) for r in roots]
    busy = []

    def inside(path):
        real = os.path.realpath(os.fsdecode(path))
        return any(real == r or real.startswith(r.rstrip(os.sep) + os.sep) for r in roots)

    def shown(path):
        path = os.fsdecode(path)
        real = os.path.realpath(path)
        return path if real == path else f"{path} (resolves to {real})"

    def refuse(kind, message):
        _refused.append((kind, message))
        raise Refused(message)

    def hook(event, args):
        if busy:  # os.path.realpath inside the hook
            return
        busy.append(1)
        try:
            if event == "open":
                path, mode, flags = args
                if path is None or isinstance(path, int):
                    return
                writing = bool(mode and any(c in str(mode) for c in "wax+")) or bool(
                    flags & (os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_TRUNC | os.O_APPEND))
                if writing:
                    refuse("forbidden", f"the expansion tried to write {os.fsdecode(path)}")
                if not inside(path):
                    refuse("outside", f"{shown(path)} is outside the file's folder and the package "
                                      f"directories ({', '.join(roots)})")
            elif event in ("os.listdir", "os.scandir", "glob.glob", "glob.glob/2"):
                path = args[0] if args and args[0] is not None else "."
                if isinstance(path, int) or inside(path):
                    return
                refuse("outside", f"{shown(path)} is outside the file's folder and the package directories "
                                  f"({', '.join(roots)})")
            elif event in FORBIDDEN_EVENTS:
                refuse("forbidden", f"the expansion tried {event}, which is refused")
        finally:
            busy.pop()

    sys.addaudithook(hook)


def main():
    request = json.loads(sys.stdin.buffer.read().decode("utf-8"))
    set_limits(request)
    try:
        import glob  # noqa: F401  (loaded before the audit hook: xacro globs includes)
        import xml.dom.expatbuilder  # noqa: F401  (minidom imports it on first parse)
        import xml.dom.minidom  # noqa: F401
        import yaml  # noqa: F401  (xacro.load_yaml imports it on first use)

        import xacro
        from xacro import substitution_args
        from xacrodoc import XacroDoc
    except ImportError as exc:
        reply_error("missing", f"{exc} (install it with pip install 'urdfkin[xacro]')")
    try:
        XacroDoc.from_string(WARM_UP, resolve_packages=False).to_urdf_string()
    except MemoryError:
        reply_error("memory", f"the memory limit of {request['memory_bytes']} bytes is too small for xacro")

    packages = dict(request["packages"])

    def find(pkg):
        if pkg not in packages:
            _refused.append(("package", f"$(find {pkg}): package {pkg!r} is in none of the package directories "
                                        f"({', '.join(request['package_roots']) or 'none given'}); add the "
                                        "folder that holds it with --package-dir / package_dirs"))
            raise Refused(pkg)
        return packages[pkg]

    substitution_args._eval_find = find  # as xacrodoc does; answers from the request's table only
    xacro.all_includes = []
    path = request["path"]
    install_hook(request["roots"])
    try:
        xacro.init_stacks(path)  # relative includes resolve against the file's folder
        doc = XacroDoc.from_file(path, walk_up=False, subargs=dict(request["args"]), resolve_packages=False)
        text = doc.to_urdf_string()
    except MemoryError:
        reply_error("memory", f"the expansion ran out of its memory limit of {request['memory_bytes']} bytes")
    except RecursionError:
        reply_error("xacro", "the expansion recursed too deep (a macro that calls itself?)")
    except BaseException as exc:  # noqa: BLE001  (whatever xacro raises is reported, one line)
        if _refused:
            reply_error(*_refused[0])
        if any(isinstance(e, MemoryError) for e in causes(exc)):  # xacro wraps it in a XacroException
            reply_error("memory", f"the expansion ran out of its memory limit of {request['memory_bytes']} bytes")
        lines = [line.strip() for line in str(exc).splitlines() if line.strip()]
        reply_error("xacro", f"{type(exc).__name__}: {lines[0] if lines else ''}")
    if _refused:  # refused, but xacro carried on (e.g. an optional include)
        reply_error(*_refused[0])
    data = text.encode("utf-8")
    if len(data) > int(request["max_bytes"]):
        reply_error("too_large", f"the expansion is {len(data)} bytes, more than the limit of {request['max_bytes']}")
    sys.stdout.buffer.write(data)
    sys.stdout.flush()


if __name__ == "__main__":
    main()
