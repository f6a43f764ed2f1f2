"""Limits on what an exported page may read, embed and cost, and the errors raised when one is hit.

A page embeds every mesh it draws, so a huge URDF, a huge mesh or a long trajectory would otherwise
take an export past any reasonable time and memory.  :class:`ExportLimits` bounds each input; the
export checks them as it goes and stops with an :class:`ExportLimitError` that names the limit, the
value that hit it and how to raise it.  The defaults keep an export of any example-robot-data robot
well inside 20 s and 2 GB (the embedded bytes bound the page: base64 adds a third).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from urdfkin.errors import UrdfkinError

MiB = 1024 * 1024
TIME_CHECK_EVERY = 4096
"""Units of work (lines, elements) between two time checks in :meth:`Budget.tick`."""


@dataclass(frozen=True)
class ExportLimits:
    """Bounds on one export (pass ``ExportLimits(max_seconds=60)`` etc. to change one).

    Attributes:
        max_mesh_bytes: largest mesh file read (bytes); a bigger one is refused (MeshTooLargeError).
        max_texture_bytes: largest texture image embedded from a ``.dae`` (bytes); bigger ones are left out.
        max_total_bytes: most bytes embedded in one page (ExportTooLargeError): what is embedded, i.e.
            triangle data of STL/OBJ meshes, sanitised ``.dae`` text and base64 texture URIs.
        max_triangles: most triangles of one STL or OBJ mesh, counted before they are built
            (ExportTooLargeError).
        max_dae_elements: most XML elements in one ``.dae`` (MeshFormatError).
        max_visuals: most ``<visual>`` elements drawn (ExportTooLargeError).
        max_frames: most configurations in a trajectory (ExportTooLargeError).
        max_animation_keys: most keyframes (moving nodes × frames) in an animation (ExportTooLargeError).
        max_seconds: wall-clock budget of the export (ExportTimeoutError).
        max_urdf_bytes: largest URDF file read (bytes), passed on to the safe reader.
    """

    max_mesh_bytes: int = 32 * MiB
    max_texture_bytes: int = 8 * MiB
    max_total_bytes: int = 160 * MiB
    max_triangles: int = 4_000_000
    max_dae_elements: int = 2_000_000
    max_visuals: int = 5000
    max_frames: int = 5000
    max_animation_keys: int = 400_000
    max_seconds: float = 20.0
    max_urdf_bytes: int = 20 * MiB


DEFAULT_LIMITS = ExportLimits()


class ExportLimitError(UrdfkinError):
    """An export stopped at one of its :class:`ExportLimits`.

    Attributes: ``limit`` (the ExportLimits field), ``value`` (what was reached), ``maximum``.
    """

    def __init__(self, limit: str, value, maximum, what: str):
        self.limit, self.value, self.maximum = limit, value, maximum
        super().__init__(f"{what}: {value} exceeds the limit {limit} = {maximum} "
                         f"(raise it with the Python API option ExportLimits({limit}=...))")


class ExportTooLargeError(ExportLimitError):
    """Too many visuals, frames or keyframes, or too many bytes to embed."""


class ExportTimeoutError(ExportLimitError):
    """The export ran past ``max_seconds``."""


class Budget:
    """Tracks one export against its limits: elapsed time and embedded bytes."""

    def __init__(self, limits: ExportLimits = DEFAULT_LIMITS):
        self.limits = limits
        self.start = time.monotonic()
        self.embedded_bytes = 0
        self._ticks = 0

    def check_time(self, doing: str) -> None:
        """Raise ExportTimeoutError if the export has run longer than ``max_seconds``."""
        elapsed = time.monotonic() - self.start
        if elapsed > self.limits.max_seconds:
            raise ExportTimeoutError("max_seconds", f"{elapsed:.1f} s", self.limits.max_seconds,
                                     f"export timed out while {doing}")

    def add_bytes(self, count: int, what: str) -> None:
        """Count ``count`` more embedded bytes; ExportTooLargeError past ``max_total_bytes``."""
        self.embedded_bytes += int(count)
        if self.embedded_bytes > self.limits.max_total_bytes:
            raise ExportTooLargeError("max_total_bytes", self.embedded_bytes, self.limits.max_total_bytes,
                                      f"embedding {what}")

    def tick(self, doing: str, count: int = 1) -> None:
        """Count ``count`` units of work and check the time every :data:`TIME_CHECK_EVERY` units
        (for loops over lines or elements that are too cheap to time one by one)."""
        self._ticks += count
        if self._ticks >= TIME_CHECK_EVERY:
            self._ticks = 0
            self.check_time(doing)

    def check_count(self, limit: str, value: int, what: str) -> None:
        """ExportTooLargeError if ``value`` exceeds the limit field ``limit``."""
        maximum = getattr(self.limits, limit)
        if value > maximum:
            raise ExportTooLargeError(limit, value, maximum, what)
