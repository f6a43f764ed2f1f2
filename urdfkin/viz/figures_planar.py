"""The tutorial's planar figures (§2-§9, App. B), each computed with urdfkin.

Every ``figure_*`` function takes the arm (a planar :class:`~urdfkin.chain.Chain`; default the
tutorial's) and returns a :class:`Drawn`: the matplotlib Figure and the numbers it draws (``data``),
so they can be checked.  Nothing is drawn by hand: poses from ``PlanarView``/``Chain.fk``, twists and
their exponentials from :mod:`urdfkin.lie.se2`, Jacobians from ``PlanarView.jacobian``, paths from
:mod:`urdfkin.control`, IK from :mod:`urdfkin.ik`.  Units: meters, radians (degrees in titles).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from urdfkin.lie import se2
from urdfkin.planar import PlanarView

from urdfkin.viz.plot2d import (
    FRAME_RATIO,
    LEGEND_HEIGHT_IN,
    arm_points,
    arrow,
    draw_arm,
    draw_frame,
    finish,
    finish_panels,
    fit_figure,
    joint_color,
    new_figure,
    reach,
)
from urdfkin.wording import counted

ACTUATED_DEG = 30.0
"""Fig. 2.1: each joint in turn turned by this much from rest."""
FIG_5_1_DEG = (-30.0, -45.0, -90.0)
FIG_6_ANGLES_DEG = (0.0, 45.0, 90.0)
"""Figs. 6.1 and 6.2: the twist exponentials exp(ξ̄ θ) drawn for these θ."""
FIG_6_2_THETA3_DEG = 45.0
FIG_7_1_START_DEG, FIG_7_1_GOAL_DEG = (-30.0, -45.0, -90.0), (60.0, 30.0, -30.0)
FIG_7_2_DEG = {"left": (-90.0, 90.0, 0.0), "right": (-90.0, 90.0, -90.0)}
FIG_7_2_ARROW_SCALE = 0.3
FIG_7_2_WIDTHS = (5.0, 3.4, 2.0)
"""Fig. 7.2: line widths of the Jacobian's column arrows, longest first: a shorter arrow along a longer
one (columns 2 and 3 at q_left) is drawn thinner and on top, so both stay visible."""
FIG_7_3_START_DEG = (10.0, -60.0, -60.0)
FIG_7_3_WAYPOINTS = ((4.0, 4.0, 0.0), (-2.0, 6.0, np.pi / 2), (2.0, 7.0, np.pi / 4))
"""Fig. 7.3: three planar tool poses (x, y, θ) [m, rad] visited by straight Cartesian segments."""
FIG_8_1_TARGET = (5.0, 5.0, 0.0)
FIG_9_1_DEG = 15.0
FIG_9_2_TARGET = (2.0, 3.0, 0.0)
"""Fig. 9.2: the redundant arm's tool position target [m] for the transpose-Jacobian method."""
FIG_9_2_STEP = 0.01
"""Fig. 9.2: the fixed step α = λ⁻² of Eq. 8.10 (λ = 10): the slow convergence the tutorial describes."""
FIG_9_2_SNAPSHOTS = 8
FIG_B_1_TWIST = (1.0, 0.0, 0.5)
"""App. B, Fig. B.1: the constant 2D twist (v_x, v_y, ω) integrated; R = ‖v‖/ω = 2 m."""
FIG_B_1_DURATION = 1.5 * np.pi / 0.5  # three quarters of a turn
FIG_B_1_FRAMES = 7


@dataclass
class Drawn:
    """A figure and the computed values it shows."""

    fig: object
    data: dict = field(default_factory=dict)


def _default(chain, name: str):
    if chain is not None:
        return chain
    from urdfkin.model.loading import load

    return load(name)


def _all_points(*arrays) -> np.ndarray:
    return np.vstack([np.asarray(a, float).reshape(-1, 2) for a in arrays])


def figure_2_1(chain=None, angle_deg: float = ACTUATED_DEG) -> Drawn:
    """Fig. 2.1: the arm at rest with base, tool and link frames, then θ3, θ2, θ1 actuated in turn."""
    chain = _default(chain, "planar_3r")
    joints = list(reversed(range(min(chain.n, 3))))
    fig = new_figure(3.0 * (len(joints) + 1), 5.0)
    rest_q = np.zeros(chain.n)
    ax = fig.add_subplot(1, len(joints) + 1, 1)
    rest = draw_arm(ax, chain, rest_q, link_frames=True)
    configs, panels = {}, [(ax, rest)]
    for col, j in enumerate(joints):
        q = np.zeros(chain.n)
        q[j] = np.radians(angle_deg)
        ax = fig.add_subplot(1, len(joints) + 1, col + 2)
        draw_arm(ax, chain, rest_q, color="0.8", frames=False)
        panels.append((ax, draw_arm(ax, chain, q, color=joint_color(j))))
        configs[f"theta{j + 1}"] = q
    everything = _all_points(*(p for _, p in panels))
    titles = ["rest: frames S, T, links 1…n"] + [f"$\\theta_{j + 1}$ = {angle_deg:g}°" for j in joints]
    finish_panels(fig, [ax for ax, _ in panels], titles, everything)
    return Drawn(fig, {"rest": rest, "configurations": configs})


def figure_5_1(chain=None, q_deg=FIG_5_1_DEG) -> Drawn:
    """Fig. 5.1: all three joints actuated, q = (−30°, −45°, −90°)."""
    chain = _default(chain, "planar_3r")
    q = np.radians(q_deg)
    pose = PlanarView(chain).pose(q)
    fig = new_figure(6, 5)
    ax = fig.add_subplot()
    pts = draw_arm(ax, chain, q, link_frames=True)
    finish(ax, "q = (" + ", ".join(f"{a:g}°" for a in q_deg) + ")\n"
           f"tool at ({pose[0]:.3f}, {pose[1]:.3f}) m, θ = {np.degrees(pose[2]):.1f}°", pts)
    fit_figure(fig, [ax])
    return Drawn(fig, {"q": q, "tool_pose": pose, "points": pts})


def twist_moved_points(chain, theta) -> tuple[np.ndarray, np.ndarray]:
    """The arm's rest polyline (base, joints, tool) moved point by point by products of twist
    exponentials (Eq. 6.3): a point on link i moves by exp(ξ̄1 θ1)…exp(ξ̄i θi). Returns (points
    (n + 2, 2), tool pose (3, 3))."""
    view = PlanarView(chain)
    xis = view.unit_twists()
    E = [np.eye(3)]
    for xi, t in zip(xis, theta):
        E.append(E[-1] @ se2.exp(xi * t))
    rest = arm_points(chain, np.zeros(chain.n))
    mats = [E[0], E[0]] + E[1:chain.n] + [E[chain.n]]
    moved = np.array([(M @ np.append(p, 1.0))[:2] for M, p in zip(mats, rest)])
    return moved, E[chain.n] @ view.transform(np.zeros(chain.n))


def _twist_panels(chain, joint: int, fixed: dict, title: str, angles_deg=FIG_6_ANGLES_DEG) -> Drawn:
    """Panels of the last two links moved by the twist exponential of ``joint`` for θ in
    FIG_6_ANGLES_DEG (other joints at ``fixed`` values, radians), the rest pose in grey."""
    fig = new_figure(3.4 * len(angles_deg), 4)
    first = chain.n - 1  # polyline index of the joint where the last two links start
    rest = arm_points(chain, np.zeros(chain.n))[first:]
    moved, axes, titles, shown = {}, [], [], [rest]
    for k, deg in enumerate(angles_deg):
        theta = np.zeros(chain.n)
        for j, value in fixed.items():
            theta[j] = value
        theta[joint] = np.radians(deg)
        pts, tool = twist_moved_points(chain, theta)
        ax = fig.add_subplot(1, len(angles_deg), k + 1)
        draw_arm(ax, chain, None, points=rest, color="0.8")
        draw_arm(ax, chain, None, points=pts[first:], color=joint_color(joint))
        draw_frame(ax, tool, FRAME_RATIO * reach(chain), "T")
        axes.append(ax)
        titles.append(f"{title} $\\theta_{joint + 1}$ = {deg:g}°")
        shown.append(pts[first:])
        moved[deg] = {"theta": theta, "points": pts, "tool": tool}
    finish_panels(fig, axes, titles, _all_points(*shown))
    return Drawn(fig, {"twists": PlanarView(chain).unit_twists(), "moved": moved})


def figure_6_1(chain=None, angles_deg=FIG_6_ANGLES_DEG) -> Drawn:
    """Fig. 6.1: the twist of joint 3, exp(ξ̄3 θ3), acting on link 3 (and the tool frame)."""
    chain = _default(chain, "planar_3r")
    return _twist_panels(chain, chain.n - 1, {}, "$\\exp(\\bar{\\xi}_3\\theta_3)$:", angles_deg)


def figure_6_2(chain=None, angles_deg=FIG_6_ANGLES_DEG, theta3_deg: float = FIG_6_2_THETA3_DEG) -> Drawn:
    """Fig. 6.2: the twist of joint 2 acting on links 2 and 3, after exp(ξ̄3 θ3) with θ3 = 45°."""
    chain = _default(chain, "planar_3r")
    return _twist_panels(chain, chain.n - 2, {chain.n - 1: np.radians(theta3_deg)},
                         f"$\\theta_3$ = {theta3_deg:g}°,", angles_deg)


def _path_panel(ax, chain, traj, color, label):
    tool = traj.poses[:, :2, 3]
    ax.plot(tool[:, 0], tool[:, 1], ".", color=color, ms=3, label=label)
    return tool


def figure_7_1(chain=None, start_deg=FIG_7_1_START_DEG, goal_deg=FIG_7_1_GOAL_DEG) -> Drawn:
    """Fig. 7.1: joint-space control q_{t+1} = q_t + K_p (q_d − q_t): straight in q, curved for the tool."""
    from urdfkin import control

    chain = _default(chain, "planar_3r")
    q0, qd = np.radians(start_deg), np.radians(goal_deg)
    traj = control.joint_control(chain, q0, qd)
    fig = new_figure(6, 5.5)
    ax = fig.add_subplot()
    a = draw_arm(ax, chain, q0, color="0.7", frames=False)
    b = draw_arm(ax, chain, traj.q[-1], frames=False)
    tool = _path_panel(ax, chain, traj, "tab:red", "tool path (joint-space control)")
    ax.plot(*np.c_[tool[0], tool[-1]], "--", color="0.3", lw=1, label="straight line")
    ax.legend(loc="lower left", fontsize=8)
    finish(ax, f"joint-space control, $K_p$ = {control.JOINT_GAIN:g}", _all_points(a, b, tool))
    fit_figure(fig, [ax])
    return Drawn(fig, {"q": traj.q, "tool": tool, "converged": traj.converged})


def figure_7_2(chain=None, configs_deg=FIG_7_2_DEG) -> Drawn:
    """Fig. 7.2: the Jacobian's columns as tool velocities (red θ1, green θ2, blue θ3) at two configurations."""
    chain = _default(chain, "planar_3r")
    view = PlanarView(chain)
    fig = new_figure(9, 5)
    columns, axes, titles, shown = {}, [], [], []
    for k, (side, deg) in enumerate(configs_deg.items()):
        q = np.radians(deg)
        J = view.jacobian(q)
        tool = view.transform(q)[:2, 2]
        ax = fig.add_subplot(1, len(configs_deg), k + 1)
        shown.append(draw_arm(ax, chain, q, frames=False))
        v = J[:2].T * FIG_7_2_ARROW_SCALE  # (n, 2): column j as a tool velocity per unit θ̇_j
        for rank, j in enumerate(np.argsort(-np.linalg.norm(v, axis=1), kind="stable")):
            lw = FIG_7_2_WIDTHS[min(rank, len(FIG_7_2_WIDTHS) - 1)]
            arrow(ax, tool, tool + v[j], joint_color(j), lw=lw, zorder=4 + rank)
        axes.append(ax)
        titles.append(f"$q_{{\\mathrm{{{side}}}}}$ = (" + ", ".join(f"{a:g}°" for a in deg) + ")")
        columns[side] = J
    for j in range(chain.n):  # the legend, in column order
        axes[0].plot([], [], "-", color=joint_color(j), lw=3,
                     label=f"column {j + 1}: $\\partial(x, y)/\\partial\\theta_{j + 1}$")
    fig.legend(loc="outside lower center", ncols=min(chain.n, 3), fontsize=9,
               title=f"Jacobian columns as tool velocities (arrows ×{FIG_7_2_ARROW_SCALE:g})", title_fontsize=9)
    finish_panels(fig, axes, titles, _all_points(*shown))
    fig.set_size_inches(fig.get_figwidth(), fig.get_figheight() + LEGEND_HEIGHT_IN)
    return Drawn(fig, {"jacobians": columns})


def figure_7_3(chain=None, start_deg=FIG_7_3_START_DEG, waypoints=FIG_7_3_WAYPOINTS) -> Drawn:
    """Fig. 7.3: Cartesian control along straight segments through three waypoints (x, y, θ)."""
    from urdfkin import control

    chain = _default(chain, "planar_3r")
    q0 = np.radians(start_deg)
    waypoints = np.asarray(waypoints, float)
    traj = control.cartesian_path(chain, q0, waypoints, kind="planar")
    steps = control.STEPS_PER_SEGMENT
    fig = new_figure(6, 6)
    ax = fig.add_subplot()
    arms = [draw_arm(ax, chain, traj.q[k * steps], color="0.75" if k else "0.55", frames=False)
            for k in range(len(waypoints) + 1)]
    tool = _path_panel(ax, chain, traj, "tab:blue", "tool path (Cartesian control)")
    wps = waypoints[:, :2]
    ax.plot(wps[:, 0], wps[:, 1], "s", color="black", ms=6, label="waypoints")
    ax.legend(loc="upper left", fontsize=8)
    finish(ax, "Cartesian control: straight segments", _all_points(*arms, tool))
    fit_figure(fig, [ax])
    return Drawn(fig, {"q": traj.q, "tool": tool, "waypoints": waypoints,
                       "start": traj.poses[0, :2, 3], "steps_per_segment": steps})


def figure_8_1(chain=None, target=FIG_8_1_TARGET) -> Drawn:
    """Fig. 8.1: the two closed-form IK solutions for the tool pose (5, 5, 0)."""
    from urdfkin import ik

    chain = _default(chain, "planar_3r")
    target = np.asarray(target, float)
    result = ik.solve(chain, target, kind="planar", method="closed_form")
    sols = np.asarray(result.solutions).reshape(-1, chain.n)
    fig = new_figure(9, 5)
    pts_all, axes = [], []
    for k, q in enumerate(sols):
        ax = fig.add_subplot(1, len(sols), k + 1)
        pts = draw_arm(ax, chain, q)
        ax.plot(*target[:2], "x", color="black", ms=10)
        pts_all.append(pts)
        axes.append(ax)
    finish_panels(fig, axes, ["q = (" + ", ".join(f"{a:.1f}°" for a in np.degrees(q)) + ")" for q in sols],
                  _all_points(*pts_all, target[:2]))
    return Drawn(fig, {"solutions": sols, "target": target})


def figure_9_1(chain=None, joint_deg: float = FIG_9_1_DEG) -> Drawn:
    """Fig. 9.1: a highly redundant planar arm (every joint at 15°)."""
    chain = _default(chain, "planar_redundant")
    q = np.full(chain.n, np.radians(joint_deg))
    fig = new_figure(6, 5)
    ax = fig.add_subplot()
    pts = draw_arm(ax, chain, q)
    finish(ax, f"{chain.n} revolute joints, each at {joint_deg:g}°", pts)
    fit_figure(fig, [ax])
    return Drawn(fig, {"q": q, "points": pts})


def figure_9_2(chain=None, target=FIG_9_2_TARGET, step: float = FIG_9_2_STEP) -> Drawn:
    """Fig. 9.2: iterative IK with the transpose-Jacobian method (Eq. 8.10) on the redundant arm:
    the arm every few iterations and the tool's path (left), the error per iteration (right)."""
    from urdfkin import ik

    chain = _default(chain, "planar_redundant")
    target = np.asarray(target, float)
    result = ik.solve(chain, target, kind="position", method="transpose", q0=np.zeros(chain.n),
                      step_size=step, max_restarts=0, record_path=True, backend="numpy")
    path = np.asarray(result.path)
    tool = chain.fk(path)[:, :2, 3]
    fig = new_figure(10, 4.8)
    ax = fig.add_subplot(1, 2, 1)
    picks = np.unique(np.geomspace(1, len(path), FIG_9_2_SNAPSHOTS).astype(int) - 1)
    arms = [draw_arm(ax, chain, path[k], color=str(0.85 - 0.6 * i / max(len(picks) - 1, 1)), frames=False)
            for i, k in enumerate(picks)]
    ax.plot(tool[:, 0], tool[:, 1], "-", color="tab:red", lw=1, label="tool path")
    ax.plot(*target[:2], "x", color="black", ms=10, label="target")
    ax.legend(loc="upper left", fontsize=8)
    finish(ax, f"transpose Jacobian, α = {step:g}: {counted(result.iterations, 'iteration')}",
           _all_points(*arms, tool))
    err = fig.add_subplot(1, 2, 2)
    history = np.asarray(result.history, float)
    history = history[np.isfinite(history)]
    err.semilogy(np.arange(len(history)), history, color="tab:red")
    err.set_xlabel("iteration")
    err.set_ylabel("$\\|p_d - p(q)\\|$ [m]")
    err.grid(True, which="both", lw=0.4, alpha=0.5)
    err.set_title("error (log scale)", fontsize=10)
    return Drawn(fig, {"path": path, "tool": tool, "history": history, "success": bool(result.success),
                       "target": target})


def figure_b_1(twist=FIG_B_1_TWIST, duration: float = FIG_B_1_DURATION) -> Drawn:
    """Fig. B.1: integrating the constant twist (v_x, v_y, ω) = (1, 0, 0.5) traces a circular arc of
    radius ‖v‖/ω about the rotation point v⊥/ω (Eq. B.1, B.2)."""
    xi = np.asarray(twist, float)
    t = np.linspace(0.0, duration, 200)
    poses = se2.exp(xi[None, :] * t[:, None])
    centre = se2.rotation_point(xi)
    radius = float(np.linalg.norm(xi[:2]) / xi[2])
    fig = new_figure(5.5, 5.5)
    ax = fig.add_subplot()
    ax.plot(poses[:, 0, 2], poses[:, 1, 2], "-", color="tab:blue", lw=1.5, label="$T(t) = \\exp(\\hat{\\xi}\\,t)$")
    for k in np.linspace(0, len(t) - 1, FIG_B_1_FRAMES).astype(int):
        draw_frame(ax, poses[k], 0.35 * radius, "e" if k == 0 else None)
    ax.plot(*centre, "+", color="black", ms=10)
    ax.plot([centre[0], poses[-1, 0, 2]], [centre[1], poses[-1, 1, 2]], ":", color="0.4")
    ax.annotate(f"$R = \\|v\\|/\\omega$ = {radius:g} m", xy=centre, xytext=(8, 8), textcoords="offset points",
                fontsize=9)
    ax.legend(loc="lower right", fontsize=8)
    finish(ax, "constant twist $(v_x, v_y, \\omega)$ = (" + ", ".join(f"{x:g}" for x in xi) + ")",
           np.vstack([poses[:, :2, 2], centre[None, :]]))
    fit_figure(fig, [ax])
    return Drawn(fig, {"t": t, "poses": poses, "centre": centre, "radius": radius})
