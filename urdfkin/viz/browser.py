"""Screenshots and DOM dumps of exported pages in headless Chromium (software WebGL), off-screen and offline.

Used by the browser tests and by anyone who wants a PNG of a Meshcat page, or the DOM an interactive
page computed (``dump_dom(page, fragment="q=0.1,0.2,...")`` then ``#urdfkin-state``); for many
steps in one page, :mod:`urdfkin.viz.devtools`.  The browser runs
headless (no display: ``DISPLAY`` is removed from its environment), with SwiftShader for WebGL,
background networking, component updates and sync off, in a throw-away profile directory; it is
started in its own process group and that group is killed when the run ends, also on timeout or
error.  The page's console messages are returned (Chromium logs them to stderr).
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from urdfkin.errors import UrdfkinError

CHROMIUM_ENV = "URDFKIN_CHROMIUM"
"""Environment variable naming the Chromium executable (default: found on PATH)."""
CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
DEFAULT_SIZE = (800, 600)
DEFAULT_BUDGET_MS = 3000
DEFAULT_TIMEOUT_S = 60.0
FLAGS = (
    "--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--disable-default-apps", "--disable-extensions", "--no-first-run", "--no-default-browser-check",
    "--mute-audio", "--hide-scrollbars", "--enable-logging=stderr", "--v=0",
)
CONSOLE_MARK = ":CONSOLE"
KILL_WAIT_S, KILL_POLL_S = 5.0, 0.02


class BrowserError(UrdfkinError):
    """Chromium is missing, failed, or wrote no screenshot."""


@dataclass
class Screenshot:
    """A rendered page: the PNG ``path`` and the page's ``console`` messages (one line each)."""

    path: Path
    console: list[str] = field(default_factory=list)


def find_chromium() -> str | None:
    """The Chromium executable: ``$URDFKIN_CHROMIUM``, else the first of CHROMIUM_NAMES on PATH."""
    explicit = os.environ.get(CHROMIUM_ENV)
    if explicit:
        return shutil.which(explicit)
    return next((p for p in (shutil.which(n) for n in CHROMIUM_NAMES) if p), None)


def _group_alive(pgid: int) -> bool:
    """Whether a process of group ``pgid`` is still running (zombies, already dead, do not count)."""
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":
            return True
    return False


def kill_group(proc) -> None:
    """Kill the browser's process group (it was started in its own session) and wait until it is gone."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()
    deadline = time.monotonic() + KILL_WAIT_S
    while os.path.isdir("/proc") and _group_alive(proc.pid) and time.monotonic() < deadline:
        time.sleep(KILL_POLL_S)


def require_chromium(chromium: str | None = None) -> str:
    """``chromium`` if given, else the one :func:`find_chromium` finds; BrowserError if there is none."""
    exe = chromium or find_chromium()
    if exe is None:
        raise BrowserError(f"no Chromium found (install Debian's chromium, or set {CHROMIUM_ENV})")
    return exe


def screenshot(html_path, png_path, *, size=DEFAULT_SIZE, budget_ms: int = DEFAULT_BUDGET_MS,
               timeout: float = DEFAULT_TIMEOUT_S, chromium: str | None = None) -> Screenshot:
    """Render the page ``html_path`` to the PNG ``png_path`` after ``budget_ms`` of virtual time.

    Raises:
        BrowserError: no Chromium, a timeout, or no screenshot written.
    """
    exe = require_chromium(chromium)
    html_path, png_path = Path(html_path).resolve(), Path(png_path).resolve()
    png_path.unlink(missing_ok=True)
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    with tempfile.TemporaryDirectory(prefix="urdfkin-chromium-") as profile:
        args = [exe, *FLAGS, f"--user-data-dir={profile}", f"--window-size={size[0]},{size[1]}",
                f"--virtual-time-budget={int(budget_ms)}", f"--screenshot={png_path}", html_path.as_uri()]
        proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                                start_new_session=True)
        try:
            _, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise BrowserError(f"Chromium did not finish rendering {html_path} within {timeout} s") from None
        finally:
            kill_group(proc)
    console = _console(err)
    if not png_path.is_file():
        tail = err.decode("utf-8", "replace").strip().splitlines()[-3:]
        raise BrowserError(f"Chromium wrote no screenshot of {html_path} (exit {proc.returncode}): "
                           + " | ".join(tail))
    return Screenshot(png_path, console)


def _console(err: bytes) -> list[str]:
    return [line for line in err.decode("utf-8", "replace").splitlines() if CONSOLE_MARK in line]


@dataclass
class DomDump:
    """A page's DOM after its scripts ran (``html``, serialised by Chromium) and its ``console``."""

    html: str
    console: list[str] = field(default_factory=list)


def dump_dom(html_path, *, fragment: str | None = None, size=DEFAULT_SIZE, budget_ms: int = DEFAULT_BUDGET_MS,
             timeout: float = DEFAULT_TIMEOUT_S, chromium: str | None = None) -> DomDump:
    """Chromium's ``--dump-dom`` of the page ``html_path`` opened with the URL ``fragment`` (no '#').

    Raises:
        BrowserError: no Chromium, a timeout, or an empty dump.
    """
    exe = require_chromium(chromium)
    url = Path(html_path).resolve().as_uri() + ("" if fragment is None else "#" + fragment)
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    with tempfile.TemporaryDirectory(prefix="urdfkin-chromium-") as profile:
        args = [exe, *FLAGS, f"--user-data-dir={profile}", f"--window-size={size[0]},{size[1]}",
                f"--virtual-time-budget={int(budget_ms)}", "--dump-dom", url]
        proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                                start_new_session=True)
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise BrowserError(f"Chromium did not finish loading {url} within {timeout} s") from None
        finally:
            kill_group(proc)
    page = out.decode("utf-8", "replace")
    if not page.strip():
        tail = err.decode("utf-8", "replace").strip().splitlines()[-3:]
        raise BrowserError(f"Chromium dumped no DOM of {url} (exit {proc.returncode}): " + " | ".join(tail))
    return DomDump(page, _console(err))
