"""One headless Chromium driven over the DevTools protocol through a pipe: open a page once, then
evaluate expressions in it, change its URL fragment, read its DOM and take screenshots, as often as
needed (the browser tests check many configurations of one interactive page this way).

The browser is started as :mod:`urdfkin.viz.browser` starts it (headless, SwiftShader WebGL, no
network services, a throw-away profile, its own session, ``DISPLAY`` removed) with
``--remote-debugging-pipe``: commands go to its file descriptor 3 and answers come from its
descriptor 4, as NUL-terminated JSON messages; no port is opened.  :meth:`DevToolsPage.close` (or
leaving the ``with`` block) kills the browser's process group and removes the profile.  The page's
console messages, uncaught exceptions and browser log entries (e.g. Content-Security-Policy refusals)
are collected in :attr:`DevToolsPage.console`.
"""

from __future__ import annotations

import base64
import fcntl
import json
import os
import select
import shutil
import tempfile
import time
from pathlib import Path

from urdfkin.viz.browser import DEFAULT_TIMEOUT_S, FLAGS, BrowserError, kill_group, require_chromium

COMMAND_FD, ANSWER_FD = 3, 4
"""The descriptors Chromium's --remote-debugging-pipe reads commands from and writes answers to."""
FIRST_FREE_FD = 10
READ_CHUNK = 1 << 20
FRAMES_SETTLE = 2
"""Animation frames waited for after a change, so that the viewer has drawn it."""
_SETTLE = ("new Promise(function (done) { var k = %d; (function next() { if (k-- <= 0) done(true); "
           "else requestAnimationFrame(next); })(); })")


_SET_HASH = ("new Promise(function (done) { var h = %s; if (location.hash === h) { done(true); return; } "
             "window.addEventListener('hashchange', function () { setTimeout(done, 0, true); }, {once: true}); "
             "setTimeout(done, 1000, false); location.hash = h; })")
"""Set the fragment and wait for its hashchange event (or 1 s, when the browser sees no change)."""


class _Spawned:
    """The browser process started with posix_spawn, with the pid/wait() that kill_group needs."""

    def __init__(self, pid: int):
        self.pid = pid
        self.returncode = None

    def wait(self):
        if self.returncode is None:
            try:
                _, status = os.waitpid(self.pid, 0)
                self.returncode = os.waitstatus_to_exitcode(status)
            except ChildProcessError:
                self.returncode = -1
        return self.returncode


class DevToolsPage:
    """A headless Chromium showing one page at a time (use as a context manager).

    Args:
        size: (width, height) of the viewport in CSS pixels (device scale 1).
        timeout: seconds any one step (start, load, evaluation, screenshot) may take.
        chromium: the executable (default: :func:`urdfkin.viz.browser.find_chromium`).
    """

    def __init__(self, size=(1200, 800), *, timeout: float = DEFAULT_TIMEOUT_S, chromium: str | None = None):
        exe = require_chromium(chromium)
        self.size, self.timeout, self.console = tuple(size), float(timeout), []
        self._buffer, self._next_id, self._session = b"", 0, None
        self._profile = tempfile.mkdtemp(prefix="urdfkin-chromium-")
        self._log = tempfile.TemporaryFile()
        command_r, self._command_w = os.pipe()
        self._answer_r, answer_w = os.pipe()
        ends = [fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, FIRST_FREE_FD) for fd in (command_r, answer_w)]
        env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
        args = [exe, *FLAGS, f"--user-data-dir={self._profile}", "--remote-debugging-pipe",
                f"--window-size={self.size[0]},{self.size[1]}", "about:blank"]
        try:
            self._proc = _Spawned(os.posix_spawn(exe, args, env, setsid=True, file_actions=[
                (os.POSIX_SPAWN_DUP2, ends[0], COMMAND_FD), (os.POSIX_SPAWN_DUP2, ends[1], ANSWER_FD),
                (os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
                (os.POSIX_SPAWN_DUP2, self._log.fileno(), 2)]))
        except OSError as exc:
            self._cleanup()
            raise BrowserError(f"cannot start {exe}: {exc}") from None
        finally:
            for fd in (command_r, answer_w, *ends):
                os.close(fd)
        try:
            targets = self._call("Target.getTargets")["targetInfos"]
            page = next(t["targetId"] for t in targets if t["type"] == "page")
            self._session = self._call("Target.attachToTarget", {"targetId": page, "flatten": True})["sessionId"]
            for method in ("Page.enable", "Runtime.enable", "Log.enable"):
                self._call(method)
            self._call("Emulation.setDeviceMetricsOverride",
                       {"width": self.size[0], "height": self.size[1], "deviceScaleFactor": 1, "mobile": False})
        except BaseException:
            self.close()
            raise

    # ------------------------------------------------------------------ protocol
    def _send(self, method: str, params=None) -> int:
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params or {}}
        if self._session is not None:
            message["sessionId"] = self._session
        data = json.dumps(message).encode() + b"\0"
        try:
            while data:
                data = data[os.write(self._command_w, data):]
        except BrokenPipeError:
            raise BrowserError(f"Chromium exited before {method}: " + self._log_tail()) from None
        return self._next_id

    def _receive(self, done, what: str) -> dict:
        """Messages until ``done(message)``; events on the way are recorded (console, exceptions)."""
        deadline = time.monotonic() + self.timeout
        while True:
            while b"\0" in self._buffer:
                raw, self._buffer = self._buffer.split(b"\0", 1)
                message = json.loads(raw)
                self._record(message)
                if done(message):
                    return message
            left = deadline - time.monotonic()
            ready, _, _ = select.select([self._answer_r], [], [], max(left, 0))
            if not ready:
                raise BrowserError(f"Chromium did not finish {what} within {self.timeout} s")
            chunk = os.read(self._answer_r, READ_CHUNK)
            if not chunk:
                raise BrowserError(f"Chromium exited while {what}: " + self._log_tail())
            self._buffer += chunk

    def _call(self, method: str, params=None) -> dict:
        sent = self._send(method, params)
        answer = self._receive(lambda m: m.get("id") == sent, method)
        if "error" in answer:
            raise BrowserError(f"{method}: {answer['error'].get('message', answer['error'])}")
        return answer.get("result", {})

    def _record(self, message: dict) -> None:
        method, params = message.get("method"), message.get("params", {})
        if method == "Runtime.consoleAPICalled":
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in params.get("args", []))
            self.console.append(f"console.{params.get('type')}: {text}")
        elif method == "Runtime.exceptionThrown":
            details = params.get("exceptionDetails", {})
            self.console.append("Uncaught " + details.get("exception", {}).get("description", details.get("text", "")))
        elif method == "Log.entryAdded":
            entry = params.get("entry", {})
            self.console.append(f"log.{entry.get('level')}: {entry.get('text')}")

    def _log_tail(self) -> str:
        self._log.seek(0)
        return " | ".join(self._log.read().decode("utf-8", "replace").strip().splitlines()[-3:])

    # ------------------------------------------------------------------ pages
    def open(self, page, fragment: str | None = None) -> None:
        """Load ``page`` (a path or URL) afresh, with the URL ``fragment`` (without '#'), and wait
        until it has loaded and drawn."""
        url = page if "://" in str(page) else Path(page).resolve().as_uri()
        if fragment is not None:
            url += "#" + fragment
        for target in ("about:blank", url):  # a fresh document even when only the fragment differs
            self._call("Page.navigate", {"url": target})
            self._receive(lambda m: m.get("method") == "Page.loadEventFired", f"loading {target}")
        self.settle()

    def evaluate(self, expression: str):
        """The value of a JavaScript expression in the page (promises are awaited); JSON-like values."""
        result = self._call("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                                 "awaitPromise": True})
        if "exceptionDetails" in result:
            details = result["exceptionDetails"]
            raise BrowserError("the page raised " + details.get("exception", {}).get("description", details.get("text", "")))
        return result.get("result", {}).get("value")

    def settle(self, frames: int = FRAMES_SETTLE) -> None:
        """Wait for ``frames`` animation frames (the viewer draws on the next frame after a change)."""
        self.evaluate(_SETTLE % int(frames))

    def set_fragment(self, fragment: str, settle: bool = False) -> None:
        """Change the URL fragment in place (as a user editing the link would) and wait until the page's
        ``hashchange`` handlers have run (and, with ``settle``, until it has drawn)."""
        self.evaluate(_SET_HASH % json.dumps("#" + fragment))
        if settle:
            self.settle()

    def text(self, element_id: str) -> str | None:
        """The text content of the element with ``element_id`` (None if there is none)."""
        return self.evaluate(f"(function () {{ var e = document.getElementById({json.dumps(element_id)}); "
                             "return e === null ? null : e.textContent; })()")

    def screenshot(self, png_path) -> Path:
        """A PNG of the viewport."""
        data = self._call("Page.captureScreenshot", {"format": "png"})["data"]
        png_path = Path(png_path)
        png_path.write_bytes(base64.b64decode(data))
        return png_path

    # ------------------------------------------------------------------ end
    def close(self) -> None:
        """Kill the browser's process group and remove its profile (idempotent)."""
        proc = getattr(self, "_proc", None)
        if proc is not None:
            kill_group(proc)
            self._proc = None
        self._cleanup()

    def _cleanup(self) -> None:
        for name in ("_command_w", "_answer_r"):
            fd = getattr(self, name, None)
            if fd is not None:
                try:
                    os.close(fd)
                except OSError:
                    pass
                setattr(self, name, None)
        if getattr(self, "_log", None) is not None:
            self._log.close()
            self._log = None
        shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
