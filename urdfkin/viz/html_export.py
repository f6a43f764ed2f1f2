"""Self-contained static HTML pages of Meshcat scenes, written atomically; no server, no browser.

Design: ``meshcat.Visualizer`` starts a ZMQ/tornado server subprocess and asks it for
``static_html()``; that server only msgpack-packs each command and base64-embeds it in a page next to
the viewer's ``main.min.js``.  We do the same directly: :mod:`urdfkin.viz.meshcat_scene` builds the
commands (in meshcat's wire format, :mod:`urdfkin.viz.scene_parts`) and :func:`page_parts` writes
them into a page with the bundled ``meshcat/viewer/dist/main.min.js`` (three.js and the viewer,
inlined).  So no server process is ever started (nothing to leak or to stop on error), no port is
opened, no display is needed and no browser is launched; meshcat's Python code is not even imported.

A static page says in a caption which configuration it shows and whether it is within the joint limits.
An interactive page (``interactive=True``, :mod:`urdfkin.viz.interactive`) adds a panel of joint
sliders and live numbers beside the scene, and a third inline script that computes the forward
kinematics in the browser.

The page is self-contained and says so to the browser: a Content-Security-Policy allows only the
page's inline scripts (by SHA-256 hash), inline styles, and ``data:``/``blob:`` images; every
other load (scripts, fetches, textures by URL, fonts, frames) is refused.  Commands are decoded
synchronously in order (no ``fetch`` of data URIs), each in its own ``try``: a mesh the viewer cannot
parse is logged to the console (``urdfkin_failed`` counts them) without stopping the rest.  Pages are
written to a temporary file in the target directory, flushed to disk, then renamed over the target:
a reader never sees half a page, and a failed export leaves no file.
"""

from __future__ import annotations

import base64
import contextlib
import hashlib
import html
import importlib.util
import os
import re
import tempfile
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from urdfkin.errors import InvalidInputError, UrdfkinError

from urdfkin.viz.limits import DEFAULT_LIMITS, ExportLimits
from urdfkin.viz.meshcat_scene import DEFAULT_FPS, Scene, build_scene

TRAJECTORY_SUFFIXES = (".npy", ".csv")
MAX_TRAJECTORY_BYTES = 64 * 1024 * 1024
CSP_FIXED = ("default-src 'none'; style-src 'unsafe-inline'; img-src data: blob:; "
             "connect-src data: blob:; font-src data:; base-uri 'none'; form-action 'none'")

_DECODER = """function urdfkin_b64(s) {
  const raw = atob(s); const out = new Uint8Array(raw.length);
  for (let i = 0; i < raw.length; i++) out[i] = raw.charCodeAt(i);
  return out;
}
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
var urdfkin_failed = 0;
function urdfkin_run(s) {
  try { viewer.handle_command_bytearray(urdfkin_b64(s)); }
  catch (e) { urdfkin_failed += 1; console.error("urdfkin: a scene command failed: " + e); }
}
"""


class TrajectoryFileError(UrdfkinError, ValueError):
    """A trajectory file that cannot be read: wrong suffix, too big, not a numeric table."""


@dataclass
class ExportResult:
    """What :func:`export_html` wrote: ``path``, its size in ``bytes``, ``frames`` of animation
    (0 when static), ``warnings`` (meshes or textures left out), the wall time ``seconds`` and the
    ``caption`` (which configuration is shown, whether within the joint limits)."""

    path: Path
    bytes: int
    frames: int = 0
    warnings: list[str] = field(default_factory=list)
    seconds: float = 0.0
    caption: str = ""


def viewer_js_path() -> Path:
    """The bundled Meshcat viewer ``main.min.js`` (located without importing meshcat)."""
    spec = importlib.util.find_spec("meshcat")
    if spec is None or not spec.submodule_search_locations:
        raise UrdfkinError("the meshcat package is not installed (pip install meshcat)")
    path = Path(list(spec.submodule_search_locations)[0], "viewer", "dist", "main.min.js")
    if not path.is_file():
        raise UrdfkinError(f"meshcat's viewer bundle {path} is missing")
    return path


def _command_script(scene: Scene) -> list[str]:
    import umsgpack

    pieces = [_DECODER]
    for cmd in scene.commands:
        packed = base64.b64encode(umsgpack.packb(cmd)).decode("ascii")
        pieces.append(f'urdfkin_run("{packed}");\n')
    return pieces


def _sha256(pieces: list[str]) -> str:
    h = hashlib.sha256()
    for p in pieces:
        h.update(p.encode("utf-8"))
    return "'sha256-" + base64.b64encode(h.digest()).decode("ascii") + "'"


STATIC_STYLE = ("body { margin: 0; } #meshcat-pane { width: 100vw; height: 100vh; overflow: hidden; }\n"
                "#urdfkin-caption { position: absolute; left: 0; bottom: 0; max-width: 70vw; padding: 3px 8px; "
                "font: 12px system-ui, sans-serif; color: #fff; background: rgba(0, 0, 0, 0.45); }")


def page_parts(scene: Scene, title: str | None = None, summary=None) -> list[str]:
    """The page as a list of strings (concatenate them for the HTML).  A scene built with
    ``interactive=True`` gets the slider panel and its script; ``summary`` ((label, value) pairs)
    is shown in that panel (the report's key numbers)."""
    viewer = viewer_js_path().read_text(encoding="utf-8")
    if "</script" in viewer.lower():
        raise UrdfkinError("meshcat's main.min.js contains '</script' and cannot be inlined")
    commands = _command_script(scene)
    scripts = [_sha256([viewer]), _sha256(commands)]
    title = html.escape(title if title is not None else f"urdfkin: {scene.name}")
    if scene.interactive is not None:
        from urdfkin.viz import interactive

        script = interactive.script_source()
        scripts.append(_sha256([script]))
        style = interactive.STYLE
        body = ['<div id="urdfkin-scene"><div id="meshcat-pane"></div></div>\n',
                interactive.panel_html(scene.interactive, summary),
                interactive.data_block(scene.interactive)]
        tail = ["</script>\n<script>", script, "</script>\n</body>\n</html>\n"]
    else:
        style = STATIC_STYLE
        body = ['<div id="meshcat-pane"></div>\n',
                f'<div id="urdfkin-caption">{html.escape(scene.caption)}</div>\n' if scene.caption else ""]
        tail = ["</script>\n</body>\n</html>\n"]
    csp = f"script-src {' '.join(scripts)}; {CSP_FIXED}"
    head = (f'<!DOCTYPE html>\n<html>\n<head>\n<meta charset="utf-8">\n'
            f'<meta http-equiv="Content-Security-Policy" content="{csp}">\n<title>{title}</title>\n'
            f'<style>{style}</style>\n</head>\n<body>\n')
    return [head, *body, "<script>", viewer, "</script>\n<script>", *commands, *tail]


def render_html(scene: Scene, title: str | None = None, summary=None) -> str:
    """The self-contained HTML page of ``scene``."""
    return "".join(page_parts(scene, title, summary))


_COMMAND = re.compile(r'urdfkin_run\("([A-Za-z0-9+/=]*)"\);')


def read_page_commands(page: str) -> list[dict]:
    """The Meshcat commands embedded in a page written here, decoded (for inspection and tests)."""
    import umsgpack

    return [umsgpack.unpackb(base64.b64decode(m)) for m in _COMMAND.findall(page)]


TEMP_PREFIX, TEMP_SUFFIX = ".urdfkin-", ".tmp"
"""Name of the temporary file a page is written to before the rename (short: any target name fits)."""
NEW_FILE_MODE = 0o666


def _check_target(path: Path) -> None:
    """InvalidInputError unless ``path`` can be a file written in an existing directory."""
    if path.is_dir():
        raise InvalidInputError(f"{path} is a directory: give the path of the .html file to write")
    if not path.parent.is_dir():
        raise InvalidInputError(f"{path}: the directory {path.parent} does not exist")


@contextlib.contextmanager
def atomic_file(path):
    """A binary file object whose contents replace ``path`` atomically when the block ends without error
    (a temporary file in the same directory, flushed to disk, then renamed); on error nothing is left.

    An existing file keeps its permission bits; a new one gets 0o666 less the umask."""
    path = Path(path)
    _check_target(path)
    try:
        mode = path.stat().st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        mode = NEW_FILE_MODE & ~umask
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=TEMP_PREFIX, suffix=TEMP_SUFFIX)
    try:
        with os.fdopen(fd, "wb") as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_atomic(path, pieces) -> int:
    """Write ``pieces`` (str, written as UTF-8, or bytes) to ``path`` atomically (:func:`atomic_file`);
    returns the bytes written."""
    written = 0
    with atomic_file(path) as f:
        for piece in pieces:
            data = piece if isinstance(piece, bytes) else piece.encode("utf-8")
            f.write(data)
            written += len(data)
    return written


def load_trajectory(path) -> np.ndarray:
    """Configurations (N, n) from a ``.npy`` array (no pickles) or a ``.csv`` table (one row each,
    comma-separated, ``#`` comments, an optional header row of joint names), in the file's units.
    A 1-D ``.npy`` array must be written as (N, n); it is refused rather than guessed at."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in TRAJECTORY_SUFFIXES:
        raise TrajectoryFileError(f"{path}: a trajectory is a .npy or .csv file, not {suffix or 'no suffix'!r}")
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise TrajectoryFileError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if size > MAX_TRAJECTORY_BYTES:
        raise TrajectoryFileError(f"{path}: {size} bytes, more than the limit of {MAX_TRAJECTORY_BYTES}")
    try:
        if suffix == ".npy":
            Q = np.load(path, allow_pickle=False)
        else:
            with warnings.catch_warnings():  # an empty file is reported below, not by numpy's warning
                warnings.simplefilter("ignore", UserWarning)
                Q = np.loadtxt(path, delimiter=",", comments="#", ndmin=2, dtype=float, skiprows=_header_rows(path))
        Q = np.asarray(Q, dtype=float)
    except (OSError, ValueError, TypeError) as exc:
        raise TrajectoryFileError(f"{path}: not a numeric table: {str(exc).splitlines()[0] if str(exc) else exc}") from None
    if Q.ndim != 2 or Q.shape[0] == 0:
        raise TrajectoryFileError(f"{path}: expected one configuration per row, got shape {Q.shape}")
    if not np.all(np.isfinite(Q)):
        raise TrajectoryFileError(f"{path}: contains NaN or inf")
    return Q


def _header_rows(path: Path) -> int:
    """1 when the first non-comment line of a CSV is a header (a cell that is not a number), else 0."""
    with path.open("r", encoding="utf-8", errors="replace") as f:
        for line in f:
            text = line.split("#", 1)[0].strip()
            if not text:
                continue
            try:
                [float(cell) for cell in text.split(",")]
            except ValueError:
                return 1
            return 0
    return 0


def export_html(robot_or_chain, out_path, tip=None, q=None, trajectory=None, package_dirs=(), *,
                base=None, locked=None, deg: bool = False, link_frames: bool = False,
                fps: float = DEFAULT_FPS, on_mesh_error: str = "raise",
                limits: ExportLimits = DEFAULT_LIMITS, title: str | None = None, interactive: bool = False,
                summary=None, overlay=(), frame_points=None) -> ExportResult:
    """Write the self-contained Meshcat page of a robot or chain to ``out_path``, atomically.

    Args:
        robot_or_chain: robot reference (name, URDF path) or :class:`~urdfkin.chain.Chain`.
        out_path: the ``.html`` file (its directory must exist).
        tip, base, locked: the chain (see :func:`urdfkin.load`); ignored for a Chain.
        q: (n,) configuration shown (default: q = 0 clipped into the joint limits, said in the page);
            trajectory: (N, n) array, or a ``.npy``/``.csv`` path, animated.
        package_dirs: extra mesh roots (``--package-dir``).
        deg: ``q`` and ``trajectory`` give revolute joints in degrees.
        link_frames, fps, on_mesh_error, limits: see :func:`urdfkin.viz.meshcat_scene.build_scene`.
        interactive: joint sliders and live numbers, the forward kinematics computed in the page
            (:mod:`urdfkin.viz.interactive`); ``q`` is then its ``home``; excludes ``trajectory``.
        summary: (label, value) pairs shown in the interactive panel (the report's key numbers).
        overlay: further lowered Meshcat commands drawn after the robot (e.g. a workspace point cloud
            from :func:`urdfkin.viz.scene_parts.point_cloud` under :data:`~urdfkin.viz.meshcat_scene.ROOT`,
            whose coordinates are the chain's base frame); frame_points: (k, 3) points the camera should
            frame as well (base frame).

    Raises:
        The loader's errors, InvalidInputError, TrajectoryFileError, MeshError subclasses (when
        ``on_mesh_error="raise"``) and ExportLimitError subclasses.  On error no file is left behind
        (an existing ``out_path`` is untouched).
    """
    start = time.monotonic()
    out_path = Path(out_path)
    _check_target(out_path)
    if trajectory is not None and isinstance(trajectory, (str, os.PathLike)):
        trajectory = load_trajectory(trajectory)
    if deg and (q is not None or trajectory is not None):
        from urdfkin.chain import Chain
        from urdfkin.model.loading import load

        if not isinstance(robot_or_chain, Chain):  # loaded once: the scene below reuses this chain
            robot_or_chain = load(robot_or_chain, tip, base=base, locked=locked)
        chain = robot_or_chain
        q = None if q is None else chain.from_degrees(chain.check_q(q))
        trajectory = None if trajectory is None else chain.from_degrees(chain.check_q(trajectory))
    scene = build_scene(robot_or_chain, tip=tip, base=base, locked=locked, q=q, trajectory=trajectory,
                        package_dirs=package_dirs, link_frames=link_frames, fps=fps,
                        on_mesh_error=on_mesh_error, limits=limits, interactive=interactive, frame_points=frame_points)
    scene.commands.extend(overlay)
    written = write_atomic(out_path, page_parts(scene, title, summary))
    return ExportResult(out_path, written, scene.frames, list(scene.warnings), time.monotonic() - start,
                        scene.caption)
