"""A progress bar on a text stream (stderr): fraction done, samples, rate and ETA.

On a terminal it redraws one line (carriage return) at most every REDRAW_S seconds; elsewhere (a log
file, a test's captured stderr) it writes a full line at most every LOG_EVERY_S seconds. The last
update always prints.
"""

from __future__ import annotations

import sys
import time

REDRAW_S = 0.2
LOG_EVERY_S = 10.0
BAR_WIDTH = 24


def _duration(seconds: float) -> str:
    if not seconds < 1e7:
        return "?"
    s = int(round(seconds))
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class ProgressBar:
    """Call with (done, total) samples; ``start`` samples were done before this run (resumed)."""

    def __init__(self, stream=None, label: str = "workspace", start: int = 0, clock=time.monotonic):
        self.stream = sys.stderr if stream is None else stream
        self.label = label
        self.start = start
        self.clock = clock
        self.t0 = clock()
        self.last = -1e300
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def line(self, done: int, total: int, now: float) -> str:
        elapsed = max(now - self.t0, 1e-9)
        rate = (done - self.start) / elapsed
        fraction = done / total if total else 1.0
        filled = int(BAR_WIDTH * fraction)
        eta = (total - done) / rate if rate > 0 else float("inf")
        bar = "#" * filled + "." * (BAR_WIDTH - filled)
        return (f"urdfkin: {self.label} {100 * fraction:5.1f}% [{bar}] {done:.3g}/{total:.3g} samples, "
                f"{rate:.3g}/s, ETA {_duration(eta) if done < total else '0:00'}")

    def __call__(self, done: int, total: int) -> None:
        now = self.clock()
        final = done >= total
        if not final and now - self.last < (REDRAW_S if self.tty else LOG_EVERY_S):
            return
        self.last = now
        text = self.line(done, total, now)
        if self.tty:
            self.stream.write("\r" + text + ("\n" if final else ""))
        else:
            self.stream.write(text + "\n")
        self.stream.flush()
