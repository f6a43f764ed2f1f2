"""Matplotlib drawing of planar arms, frames and arrows for the tutorial's figures.

Figures are made with ``matplotlib.figure.Figure`` and the Agg canvas directly (no pyplot, no global
backend switch, no display).  Everything drawn is computed by urdfkin: joint points and tool poses from
:class:`urdfkin.planar.PlanarView`, link frames from ``Chain.link_poses``.  Units: meters, radians.
"""

from __future__ import annotations

import io
import weakref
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
EDGE_PAD_IN = 0.1
"""Padding (inches) around the panels: mathtext accents (the bar of ξ̄ in titles) reach above the text
box that the layout measures, and were cut at the figure's edge with matplotlib's 0.04 in."""
LABEL_PAD = 0.2
"""A frame label's anchor ± this fraction of the frame's arrow length is kept inside the limits (the
text's own size, roughly, for a one- or two-character label at 10 pt)."""
PANEL_OVERHEAD_IN = (0.75, 0.95)
"""Inches of a panel that are not plot area: (y tick labels + y label, title + x tick labels + x label);
:func:`fit_figure` sizes figures from them so equal-aspect panels fill the figure."""
EXTRA_TITLE_LINE_IN = 0.22
LEGEND_HEIGHT_IN = 0.75
"""Height of a figure-level legend below the panels (a title line and one row of entries)."""
MAX_HEIGHT_IN = 8.0

_EXTENTS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()  # Axes → points finish() keeps in view


def note_points(ax, pts) -> None:
    """Remember points (k, 2) [m] that :func:`finish` must keep inside ``ax``'s limits: arrow tips and
    label anchors, which matplotlib does not count (an annotation whose tip leaves the limits vanishes)."""
    _EXTENTS.setdefault(ax, []).append(np.asarray(pts, float).reshape(-1, 2))


def noted_points(ax) -> np.ndarray:
    """Every point :func:`note_points` recorded for ``ax``, (k, 2) (k = 0 when none)."""
    parts = _EXTENTS.get(ax, [])
    return np.vstack(parts) if parts else np.zeros((0, 2))


def arrow(ax, tail, head, color, lw: float = 1.6, alpha: float = 1.0, zorder: float = 4, label=None) -> None:
    """An arrow tail → head (data coordinates, m) whose both ends :func:`finish` keeps in view;
    ``label`` adds a legend entry (a proxy line of the same colour)."""
    tail, head = np.asarray(tail, float), np.asarray(head, float)
    ax.annotate("", xy=head, xytext=tail, zorder=zorder,
                arrowprops={"arrowstyle": "-|>", "color": color, "lw": lw, "alpha": alpha,
                            "shrinkA": 0, "shrinkB": 0, "mutation_scale": 8 + 2.5 * lw})
    if label is not None:
        ax.plot([], [], "-", color=color, lw=lw, label=label)
    note_points(ax, [tail, head])


def new_figure(width: float = 6.0, height: float = 5.0):
    """A Figure on an Agg canvas (nothing global touched)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    fig.get_layout_engine().set(h_pad=EDGE_PAD_IN, w_pad=EDGE_PAD_IN)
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
    """A 2D frame T (3, 3) as x (red) and y (green) arrows of ``length``, with an optional label;
    arrow tips and label are kept inside the limits by :func:`finish`."""
    T = np.asarray(T, float)
    o = T[:2, 2]
    for k, color in enumerate(FRAME_COLORS):
        arrow(ax, o, o + T[:2, k] * length, color, alpha=alpha)
    if label:
        at = o - 0.35 * length * (T[:2, 0] + T[:2, 1])
        ax.text(*at, label, ha="center", va="center", fontsize=10, alpha=alpha, zorder=5)
        pad = LABEL_PAD * length
        note_points(ax, at + pad * np.array([[-1, -1], [1, 1]]))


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


def limits(pts, margin: float = 0.08) -> tuple[tuple[float, float], tuple[float, float]]:
    """(xlim, ylim) around points (k, 2), padded by ``margin`` times the larger extent."""
    pts = np.asarray(pts, float).reshape(-1, 2)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = margin * max(float(np.max(hi - lo)), 1e-3)
    return (lo[0] - pad, hi[0] + pad), (lo[1] - pad, hi[1] + pad)


def finish(ax, title: str | None = None, pts=None, margin: float = 0.08, lims=None) -> None:
    """Equal axes, a light grid, meters on the axes; limits ``lims`` ((xlim, ylim), e.g. shared by the
    panels of a figure: :func:`finish_panels`), else around ``pts`` (k, 2) and every arrow tip and
    label noted on ``ax`` (:func:`note_points`)."""
    ax.set_aspect("equal")
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if lims is None and pts is not None:
        lims = limits(np.vstack([np.asarray(pts, float).reshape(-1, 2), noted_points(ax)]), margin)
    if lims is not None:
        ax.set_xlim(*lims[0])
        ax.set_ylim(*lims[1])
    if title:
        ax.set_title(title, fontsize=10)


def finish_panels(fig, axes, titles, pts, margin: float = 0.08, width: float | None = None) -> None:
    """:func:`finish` every panel of ``axes`` (one row) with the same limits, around ``pts`` and every
    panel's noted points, then :func:`fit_figure`."""
    everything = np.vstack([np.asarray(pts, float).reshape(-1, 2)] + [noted_points(ax) for ax in axes])
    lims = limits(everything, margin)
    for ax, title in zip(axes, titles):
        finish(ax, title, lims=lims)
    fit_figure(fig, axes, width)


def fit_figure(fig, axes, width: float | None = None) -> None:
    """Size ``fig`` (a row of equal-aspect panels ``axes``, limits set) so the panels fill it: the height
    follows the data's aspect (capped at MAX_HEIGHT_IN, then the width shrinks instead)."""
    axes = list(axes)
    width = fig.get_figwidth() if width is None else width
    ow, oh = PANEL_OVERHEAD_IN
    lines = max((ax.get_title().count("\n") for ax in axes), default=0)
    oh += EXTRA_TITLE_LINE_IN * lines
    ratio = max(abs(np.diff(ax.get_ylim())[0] / np.diff(ax.get_xlim())[0]) for ax in axes)
    panel = width / len(axes) - ow
    height = panel * ratio + oh
    if height > MAX_HEIGHT_IN:
        height = MAX_HEIGHT_IN
        width = len(axes) * ((height - oh) / ratio + ow)
    fig.set_size_inches(width, height)


def save_png(fig, path) -> Path:
    """Save ``fig`` as a PNG at ``path``, atomically (see :func:`urdfkin.viz.html_export.write_atomic`)."""
    from urdfkin.viz.html_export import write_atomic

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    write_atomic(path, [buf.getvalue()])
    return Path(path)
