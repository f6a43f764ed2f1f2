"""Matplotlib drawing of planar arms, frames and arrows for the tutorial's figures.

Figures are made with ``matplotlib.figure.Figure`` and the Agg canvas directly (no pyplot, no global
backend switch, no display).  Everything drawn is computed by urdfkin: joint points and tool poses from
:class:`urdfkin.planar.PlanarView`, link frames from ``Chain.link_poses``.  Units: meters, radians.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from urdfkin.planar import PlanarView

JOINT_COLORS = ("tab:red", "tab:green", "tab:blue")
"""Joint 1, 2, 3 colours of Figure 7.2 (further joints cycle through matplotlib's palette)."""
FRAME_COLORS = ("tab:red", "tab:green")  # x, y axes of a 2D frame
LINK_COLOR, JOINT_FACE = "0.35", "white"
LINK_WIDTH, JOINT_SIZE = 6.0, 9.0
MANY_JOINTS = 4  # beyond this many joints links and joints are drawn thinner (∝ 1/√n)
FRAME_RATIO = 0.12
"""Frame arrows are this fraction of the arm's reach long."""
DPI = 120


def new_figure(width: float = 6.0, height: float = 5.0):
    """A Figure on an Agg canvas (nothing global touched)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def joint_color(j: int) -> str:
    return JOINT_COLORS[j] if j < len(JOINT_COLORS) else f"C{j % 10}"


def reach(chain) -> float:
    """A length scale of the arm: the farthest joint point or tool from the base at rest (meters)."""
    view = PlanarView(chain)
    pts = np.vstack([view.joint_points(np.zeros(chain.n)), chain.home[None, :2, 3]])
    return max(float(np.max(np.linalg.norm(pts, axis=1))), 1e-3)


def arm_points(chain, q) -> np.ndarray:
    """The polyline of the arm at q: base origin, each joint point, the tool origin, (n + 2, 2)."""
    view = PlanarView(chain)
    return np.vstack([[0.0, 0.0], view.joint_points(q), view.transform(q)[:2, 2]])


def draw_frame(ax, T, length: float, label: str | None = None, alpha: float = 1.0) -> None:
    """A 2D frame T (3, 3) as x (red) and y (green) arrows of ``length``, with an optional label."""
    T = np.asarray(T, float)
    o = T[:2, 2]
    for k, color in enumerate(FRAME_COLORS):
        d = T[:2, k] * length
        ax.annotate("", xy=o + d, xytext=o, alpha=alpha,
                    arrowprops={"arrowstyle": "-|>", "color": color, "lw": 1.6, "alpha": alpha})
    if label:
        off = -0.35 * length * (T[:2, 0] + T[:2, 1])
        ax.text(*(o + off), label, ha="center", va="center", fontsize=10, alpha=alpha)


def se2_of(T4) -> np.ndarray:
    """The planar part (3, 3) of a pose T (4, 4) in the plane z = const."""
    T = np.eye(3)
    T[:2, :2] = T4[:2, :2]
    T[:2, 2] = T4[:2, 3]
    return T


def draw_arm(ax, chain, q, *, color=LINK_COLOR, alpha: float = 1.0, frames: bool = True,
             link_frames: bool = False, label: str | None = None, points=None) -> np.ndarray:
    """Draw the planar arm at q: links as thick segments, joints as circles, base S and tool T frames.

    ``points`` (k, 2) overrides the polyline (to draw transformed links); returns the polyline drawn.
    """
    pts = arm_points(chain, q) if points is None else np.asarray(points, float)
    scale = FRAME_RATIO * reach(chain)
    thin = min(1.0, np.sqrt(MANY_JOINTS / max(chain.n, 1)))  # slimmer drawing for many joints
    ax.plot(pts[:, 0], pts[:, 1], "-", color=color, lw=LINK_WIDTH * thin, solid_capstyle="round", alpha=alpha,
            label=label, zorder=2)
    ax.plot(pts[1:-1, 0], pts[1:-1, 1], "o", ms=JOINT_SIZE * thin, mfc=JOINT_FACE, mec="black", alpha=alpha,
            zorder=3)
    if frames and points is None:
        draw_frame(ax, np.eye(3), scale, "S", alpha)
        draw_frame(ax, PlanarView(chain).transform(q), scale, "T", alpha)
    if link_frames and points is None:
        for k, T in enumerate(chain.link_poses(q)):
            draw_frame(ax, se2_of(T), 0.7 * scale, str(k + 1), alpha)
    return pts


def finish(ax, title: str | None = None, pts=None, margin: float = 0.12) -> None:
    """Equal axes, a light grid, meters on the axes, limits around ``pts`` (k, 2) if given."""
    ax.set_aspect("equal")
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if pts is not None:
        pts = np.asarray(pts, float).reshape(-1, 2)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        pad = margin * max(float(np.max(hi - lo)), 1e-3)
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
    if title:
        ax.set_title(title, fontsize=10)


def save_png(fig, path) -> Path:
    """Save ``fig`` as a PNG at ``path``, atomically (see :func:`urdfkin.viz.html_export.write_atomic`)."""
    from urdfkin.viz.html_export import write_atomic

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    write_atomic(path, [buf.getvalue()])
    return Path(path)
