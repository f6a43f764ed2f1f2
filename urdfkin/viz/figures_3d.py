"""The tutorial's 3D figures 10.1 and 10.2: the Pincher arm at rest and at q = (−45°, −45°, −45°, 0).

Drawn with matplotlib 3D from the URDF itself: each ``<visual>`` box and cylinder (spheres as points)
posed by the scene's forward kinematics (:func:`urdfkin.viz.meshcat_scene.pose_robot`: Pinocchio over
the whole tree, the chain's q), the base frame S and tool frame T = ``chain.fk(q)`` as RGB arrows.
Plotted in centimeters, as the tutorial's §10.5.  Meshes are not drawn here (use the Meshcat page).
"""

from __future__ import annotations

import numpy as np

from urdfkin.viz.figures_planar import Drawn
from urdfkin.viz.plot2d import new_figure

CM_PER_M = 100.0
FIG_10_2_DEG = (-45.0, -45.0, -45.0, 0.0)
FRAME_LENGTH_CM = 5.0
CYLINDER_SIDES = 16
VIEW = {"elev": 18.0, "azim": -50.0}
DEFAULT_FACE = (0.7, 0.7, 0.72, 1.0)
AXIS_RGB = ("tab:red", "tab:green", "tab:blue")
AXES_RECT = (0.0, 0.0, 1.0, 0.9)
"""Where the 3D axes sits in the figure (left, bottom, width, height as fractions): the title above it."""
TICK_BINS = (3, 3, 5)
"""At most this many tick intervals on x, y, z."""
LABEL_ZORDER = 1000
"""Frame labels above every face: mplot3d re-orders collections by depth above the axes (zorder ~ 10+)."""
ZOOMS = np.round(np.arange(1.0, 0.55, -0.05), 2)
"""Box zooms tried, largest first, until the axis labels lie inside the figure."""


def box_faces(size) -> list[np.ndarray]:
    """The 6 faces (4, 3) of a box of ``size`` (x, y, z) centred at the origin."""
    h = np.asarray(size, float) / 2
    c = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    quads = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [c[list(f)] for f in quads]


def cylinder_faces(radius: float, length: float, sides: int = CYLINDER_SIDES) -> list[np.ndarray]:
    """Side quads and the two caps of a cylinder along z centred at the origin (a prism of ``sides``)."""
    a = np.linspace(0, 2 * np.pi, sides + 1)
    ring = np.c_[radius * np.cos(a), radius * np.sin(a)]
    lo, hi = np.c_[ring, np.full(len(a), -length / 2)], np.c_[ring, np.full(len(a), length / 2)]
    sides_q = [np.array([lo[k], lo[k + 1], hi[k + 1], hi[k]]) for k in range(sides)]
    return sides_q + [lo[:-1], hi[:-1]]


def _transform(T, pts) -> np.ndarray:
    return pts @ T[:3, :3].T + T[:3, 3]


def draw_robot_3d(ax, posed, frame: int = 0) -> dict:
    """Draw the URDF visuals of a :class:`~urdfkin.viz.meshcat_scene.PosedRobot` at keyframe ``frame``
    in centimeters; returns link → origin (cm)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    for vis in posed.visuals:
        T = posed.poses[vis.link][frame] @ vis.T_link_visual
        color = vis.rgba or DEFAULT_FACE
        if vis.kind == "box":
            faces = box_faces(vis.size)
        elif vis.kind in ("cylinder", "capsule"):
            faces = cylinder_faces(vis.size[0], vis.size[1])
        else:
            if vis.kind == "sphere":
                p = T[:3, 3] * CM_PER_M
                ax.scatter(*p, color=color[:3], s=12, depthshade=False)
            continue
        polys = [_transform(T, f) * CM_PER_M for f in faces]
        ax.add_collection3d(Poly3DCollection(polys, facecolor=color[:3], edgecolor=(0, 0, 0, 0.25),
                                             linewidth=0.3, alpha=color[3]))
    return {link: P[frame][:3, 3] * CM_PER_M for link, P in posed.poses.items()}


def draw_frame_3d(ax, T, label: str, length: float = FRAME_LENGTH_CM) -> None:
    """An RGB triad for the pose T (4, 4) (meters), drawn in centimeters."""
    o = T[:3, 3] * CM_PER_M
    for k, color in enumerate(AXIS_RGB):
        d = T[:3, k] * length
        ax.quiver(*o, *d, color=color, linewidth=2, arrow_length_ratio=0.2)
    ax.text(*(o - 0.25 * length * (T[:3, 0] + T[:3, 1])), label, fontsize=10, zorder=LABEL_ZORDER,
            bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none", "alpha": 0.7})


def _figure(robot: str, q, title: str, tip=None) -> Drawn:
    from urdfkin.viz.meshcat_scene import pose_robot

    posed = pose_robot(robot, tip=tip, q=q)
    fig = new_figure(6, 6.5)
    fig.set_layout_engine(None)  # constrained layout moves a 3D axes on every draw: place it once
    ax = fig.add_axes(AXES_RECT, projection="3d")
    origins = draw_robot_3d(ax, posed)
    T = posed.tips[0]
    draw_frame_3d(ax, np.eye(4), "S")
    draw_frame_3d(ax, T, "T")
    pts = np.vstack([*origins.values(), T[:3, 3] * CM_PER_M, np.zeros(3)])
    lo, hi = pts.min(axis=0) - FRAME_LENGTH_CM, pts.max(axis=0) + FRAME_LENGTH_CM
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(hi - lo)
    ax.view_init(**VIEW)
    from matplotlib.ticker import MaxNLocator

    for axis, bins in zip((ax.xaxis, ax.yaxis, ax.zaxis), TICK_BINS):  # few ticks: a narrow box's would collide
        axis.set_major_locator(MaxNLocator(nbins=bins, steps=[1, 2, 5, 10]))
    ax.set_xlabel("x [cm]")
    ax.set_ylabel("y [cm]")
    ax.set_zlabel("z [cm]", labelpad=8)
    p = T[:3, 3] * CM_PER_M
    ax.set_title(f"{title}\ntool at ({p[0]:.1f}, {p[1]:.1f}, {p[2]:.1f}) cm", fontsize=10)
    fit_labels(fig, ax, hi - lo)
    return Drawn(fig, {"q": np.asarray(posed.Q[0]), "T_base_tool": T, "link_origins_cm": origins})


def outside_labels(fig, ax) -> list[str]:
    """The axis labels (x, y, z) and title of the 3D ``ax`` that are drawn (partly) outside ``fig``.
    (Tick labels sit between the axes and these labels; mplot3d reports no usable extents for them.)"""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    box = fig.bbox
    out = []
    for t in (ax.xaxis.label, ax.yaxis.label, ax.zaxis.label, ax.title):
        b = t.get_window_extent(renderer)
        if b.x0 < box.x0 or b.y0 < box.y0 or b.x1 > box.x1 or b.y1 > box.y1:
            out.append(t.get_text())
    return out


def fit_labels(fig, ax, aspect) -> float:
    """Shrink the 3D box (``set_box_aspect(aspect, zoom=...)``, ZOOMS) until every axis label is inside
    the figure; returns the zoom used."""
    for zoom in ZOOMS:
        ax.set_box_aspect(aspect, zoom=float(zoom))
        if not outside_labels(fig, ax):
            return float(zoom)
    return float(ZOOMS[-1])


def figure_10_1(robot: str = "pincher", tip=None) -> Drawn:
    """Fig. 10.1: the Pincher at rest, with base frame S and tool frame T."""
    return _figure(robot, None, "rest: all joint angles 0", tip)


def figure_10_2(robot: str = "pincher", tip=None, q_deg=FIG_10_2_DEG) -> Drawn:
    """Fig. 10.2: the Pincher at q = (−45°, −45°, −45°, 0)."""
    return _figure(robot, np.radians(q_deg), "q = (" + ", ".join(f"{a:g}°" for a in q_deg) + ")", tip)
