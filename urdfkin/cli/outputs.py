"""``urdfkin analyze`` (the report: Markdown, JSON, a Meshcat page), ``export-html`` and ``figures``."""

from __future__ import annotations

import os
import sys

from urdfkin import defaults
from urdfkin.cli.args import (
    DEG_HELP,
    EXIT_OK,
    UsageError,
    add_robot,
    joint_values,
    load_chain,
    positive_int,
    progress,
    robot_ref,
    seed,
)


def register(sub) -> None:
    p = sub.add_parser("analyze", help="write a report of a robot: Markdown, JSON and a Meshcat page (the main job)")
    add_robot(p, optional=True)
    p.add_argument("--out", default=defaults.ANALYSIS_OUT_DIR, help=f"output directory (default: ./{defaults.ANALYSIS_OUT_DIR}/)")
    p.add_argument("--samples", type=positive_int, default=defaults.ANALYSIS_SAMPLES,
                   help=f"configurations sampled for manipulability and workspace (default {defaults.ANALYSIS_SAMPLES})")
    p.add_argument("--seed", type=seed, default=0, help="random seed (default 0)")
    p.set_defaults(handler=cmd_analyze)

    p = sub.add_parser("export-html", help="write a self-contained Meshcat page of the robot (no server, no browser)")
    add_robot(p)
    p.add_argument("out", help="the .html file to write")
    p.add_argument("--q", nargs="+", default=None,
                   help="configuration shown, one value per joint variable: rad for revolute, m for prismatic "
                        "(default: q = 0, clipped into the joint limits where 0 is outside them)")
    p.add_argument("--deg", action="store_true", help=DEG_HELP)
    p.add_argument("--trajectory", help=".npy or .csv file, one configuration per row (rad / m; degrees with --deg), animated in the page")
    p.add_argument("--link-frames", action="store_true", help="also draw every link frame")
    p.add_argument("--interactive", action="store_true",
                   help="joint sliders, live tool pose, Jacobian and manipulability, computed in the page "
                        "(page.html#q=v1,v2,... opens at a configuration)")
    p.set_defaults(handler=cmd_export_html)

    p = sub.add_parser("figures", help="write the tutorial's figures as PNG files, computed with urdfkin")
    p.add_argument("out", help="output directory (created if missing)")
    p.add_argument("--only", nargs="+", metavar="FIGURE", help="figure numbers, e.g. 5.1 7.2 (default: all)")
    p.set_defaults(handler=cmd_figures)


def cmd_analyze(args) -> int:
    from urdfkin.report import analyze

    if os.path.exists(args.out) and not os.path.isdir(args.out):
        raise UsageError(f"--out {args.out}: exists and is not a directory")
    try:
        result = analyze(robot_ref(args), tip=args.tip, base=args.base, out_dir=args.out, samples=args.samples,
                         seed=args.seed, progress=progress)
    except OSError as exc:
        raise UsageError(f"--out {args.out}: cannot write the report: {exc.strerror or exc}") from None
    for warning in result.get("page", {}).get("warnings", []):
        print(f"urdfkin: warning: left out of the page: {warning}", file=sys.stderr)
    for path in result.get("files", []):
        print(path)
    return EXIT_OK


def cmd_export_html(args) -> int:
    from urdfkin.viz import export_html, load_trajectory

    if args.q is not None and args.trajectory is not None:
        raise UsageError("--q and --trajectory exclude each other (a page shows one configuration or one animation)")
    if args.interactive and args.trajectory is not None:
        raise UsageError("--interactive and --trajectory exclude each other (sliders or an animation)")
    q = trajectory = None
    robot = robot_ref(args)  # without q or a trajectory a robot with several leaves is drawn whole
    if args.q is not None or args.trajectory is not None:
        robot = chain = load_chain(args)
        if args.q is not None:
            q = joint_values(chain, args.q, args.deg)
        if args.trajectory is not None:
            trajectory = chain.check_q(load_trajectory(args.trajectory))
            if trajectory.ndim != 2:
                raise UsageError(f"--trajectory {args.trajectory}: expected one configuration per row")
            if args.deg:
                trajectory = chain.from_degrees(trajectory)
    result = export_html(robot, args.out, tip=args.tip, base=args.base, q=q, trajectory=trajectory,
                         package_dirs=tuple(args.package_dir), link_frames=args.link_frames,
                         interactive=args.interactive)
    for warning in result.warnings:
        print(f"urdfkin: warning: {warning}", file=sys.stderr)
    if result.caption:
        print(f"urdfkin: {result.caption}", file=sys.stderr)
    print(result.path)
    return EXIT_OK


def cmd_figures(args) -> int:
    from urdfkin.viz import write_figures

    for path in write_figures(args.out, args.only):
        print(path)
    return EXIT_OK
