"""The ``urdfkin`` command. ``main(argv)`` returns the exit code, so tests can call it directly.

Exit codes: 0 success, 1 a check or a solve that did not succeed (validate, ik), 2 bad input.
Every error is one ``urdfkin: error: …`` line on stderr (a traceback only with ``--debug``).
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from . import __version__, cli_format, defaults
from .errors import UrdfkinError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE, what a shell tool killed by `| head` returns


class UsageError(Exception):
    """A command line that argparse (or a handler) rejects."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump: the error contract of the CLI
        raise UsageError(message)


JSON_HELP = "print one JSON document instead of text"


MAX_SAMPLES = 10_000_000  # ~2 GB of Jacobians for a 7-joint arm: beyond it, use the Python API in chunks


def _int_between(minimum: int, maximum: int | None = None):
    """An argparse type: an integer in [minimum, maximum] (no upper bound when maximum is None)."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}, got {value}")
        if maximum is not None and value > maximum:
            raise argparse.ArgumentTypeError(f"must be at most {maximum}, got {value}")
        return value

    return parse


_positive_int = _int_between(1, MAX_SAMPLES)
_seed = _int_between(0)


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (np.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text}")
    return value


def _add_robot(p, optional=False):
    if optional:
        p.add_argument("robot", nargs="?", default=defaults.ANALYSIS_ROBOT,
                       help=f"tutorial arm, example-robot-data name or URDF path (default: {defaults.ANALYSIS_ROBOT})")
    else:
        p.add_argument("robot", help="tutorial arm name (pincher, planar_3r, …), example-robot-data name (ur5, panda, …) or a URDF path")
    p.add_argument("--tip", help="tip frame (default: the robot's only leaf, or 'tool' for the tutorial arms)")
    p.add_argument("--base", help="base link (default: the URDF root link)")


def _add_q(p):
    p.add_argument("q", nargs="*", help="joint values, one per joint variable (radians/meters)")
    p.add_argument("--deg", action="store_true", help="revolute joint values are in degrees")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="urdfkin", description="Screw axes, POE kinematics, Jacobians and IK of robot arms in URDF.")
    parser.add_argument("--debug", action="store_true", help="show tracebacks")
    parser.add_argument("--version", action="version", version=f"urdfkin {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("info", help="joints, limits, screw axes and home pose")
    _add_robot(p)
    p.add_argument("--list-tips", action="store_true", help="list the candidate tip frames (leaves) and exit")
    p.add_argument("--json", action="store_true", help=JSON_HELP)

    p = sub.add_parser("fk", help="forward kinematics: the tip pose at q")
    _add_robot(p)
    _add_q(p)
    p.add_argument("--json", action="store_true", help=JSON_HELP)

    p = sub.add_parser("jacobian", help="manipulator Jacobian at q, rows (ω; v)")
    _add_robot(p)
    _add_q(p)
    p.add_argument("--frame", default="space", help="space (Pinocchio WORLD), body (LOCAL) or world_aligned (LOCAL_WORLD_ALIGNED)")
    p.add_argument("--json", action="store_true", help=JSON_HELP)

    p = sub.add_parser("validate", help="compare FK and Jacobians with Pinocchio and yourdfpy")
    _add_robot(p)
    p.add_argument("--samples", type=_positive_int, default=defaults.VALIDATION_SAMPLES,
                   help=f"random configurations within the limits (default {defaults.VALIDATION_SAMPLES})")
    p.add_argument("--seed", type=_seed, default=0, help="random seed (default 0)")
    p.add_argument("--tol", type=_positive_float, default=defaults.VALIDATION_TOL,
                   help=f"largest accepted absolute error (default {defaults.VALIDATION_TOL:g})")
    p.add_argument("--json", action="store_true", help=JSON_HELP)

    p = sub.add_parser("analyze", help="write a report of a robot: Markdown, JSON and a Meshcat page (the main job)")
    _add_robot(p, optional=True)
    p.add_argument("--out", default=defaults.ANALYSIS_OUT_DIR, help=f"output directory (default: ./{defaults.ANALYSIS_OUT_DIR}/)")
    p.add_argument("--samples", type=_positive_int, default=defaults.ANALYSIS_SAMPLES,
                   help=f"configurations sampled for manipulability and workspace (default {defaults.ANALYSIS_SAMPLES})")
    p.add_argument("--seed", type=_seed, default=0, help="random seed (default 0)")

    p = sub.add_parser("ik", help="inverse kinematics")
    _add_robot(p)
    target = p.add_mutually_exclusive_group(required=True)
    target.add_argument("--pose", nargs=16, metavar="T", help="4×4 target pose, row-major")
    target.add_argument("--position", nargs=3, metavar=("X", "Y", "Z"))
    target.add_argument("--planar", nargs=3, metavar=("X", "Y", "THETA"))
    p.add_argument("--q0", nargs="+", help="initial guess")
    p.add_argument("--method", default=None, help="solver name (default: closed form where one exists, else lm)")
    p.add_argument("--all", action="store_true", help="all solutions (closed forms)")
    p.add_argument("--seed", type=_seed, default=0, help="seed of the random restarts (default 0)")
    p.add_argument("--deg", action="store_true", help="angles (q0, planar THETA, printed q) in degrees")
    p.add_argument("--json", action="store_true", help=JSON_HELP)

    sub.add_parser("robots", help="list the robot names urdfkin knows (tutorial arms, example-robot-data)")

    p = sub.add_parser("export-html", help="write a self-contained Meshcat page of the robot (no server, no browser)")
    _add_robot(p)
    p.add_argument("out", help="the .html file to write")
    p.add_argument("--q", nargs="+", default=None, help="configuration shown (default: rest)")
    p.add_argument("--deg", action="store_true", help="revolute joint values are in degrees")
    p.add_argument("--trajectory", help=".npy or .csv file, one configuration per row, animated in the page")
    p.add_argument("--package-dir", action="append", default=[], help="extra root for package:// and relative mesh paths (repeatable)")
    p.add_argument("--link-frames", action="store_true", help="also draw every link frame")

    p = sub.add_parser("figures", help="write the tutorial's figures as PNG files, computed with urdfkin")
    p.add_argument("out", help="output directory")
    p.add_argument("--only", nargs="+", help="figure numbers, e.g. 5.1 7.2 (default: all)")

    p = sub.add_parser("bench", help="benchmarks against Pinocchio, measured side by side")
    p.add_argument("what", nargs="?", default="all", choices=["all", "fk", "jacobian", "ik"])
    p.add_argument("--robot", default="panda", help="robot to measure (default: panda)")
    p.add_argument("--tip", help="tip frame (default: the robot's first leaf)")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    return parser


def _numbers(values, what: str) -> np.ndarray:
    try:
        return np.array([float(v) for v in values], dtype=float)
    except ValueError:
        bad = next(v for v in values if not _is_number(v))
        raise UsageError(f"{what}: {bad!r} is not a number") from None


def _is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def _joint_values(chain, values, deg: bool) -> np.ndarray:
    q = _numbers(values, "q")
    if q.shape != (chain.n,):
        raise UsageError(
            f"{chain.name} has {chain.n} joint variables ({', '.join(chain.joint_names)}), got {q.size} value(s)"
        )
    if not np.all(np.isfinite(q)):
        raise UsageError("q: joint values must be finite")
    if deg:
        q = chain.from_degrees(q)
    _note_outside_limits(chain, q)
    return q


def _note_outside_limits(chain, q) -> None:
    """FK and Jacobians are defined outside the limits too; say so on stderr, do not refuse."""
    outside = [
        f"{name} = {value:g} not in [{lo:g}, {hi:g}]"
        for name, value, lo, hi in zip(chain.joint_names, q, chain.lower, chain.upper)
        if value < lo or value > hi
    ]
    if outside:
        print("urdfkin: note: outside the joint limits: " + "; ".join(outside), file=sys.stderr)


def _load(args):
    from .loading import load

    return load(args.robot, tip=args.tip, base=args.base)


def _print_json(obj) -> None:
    print(json.dumps(obj, indent=2, allow_nan=False))


def cmd_info(args) -> int:
    if args.list_tips and args.tip:
        raise UsageError("--list-tips and --tip exclude each other")
    if args.list_tips:
        from .loading import list_tips

        tips = list_tips(args.robot, base=args.base)
        _print_json({"robot": args.robot, "tips": tips}) if args.json else print("\n".join(tips))
        return EXIT_OK
    chain = _load(args)
    info = cli_format.chain_info(chain)
    _print_json(info) if args.json else print(cli_format.info_text(chain))
    return EXIT_OK


def cmd_fk(args) -> int:
    chain = _load(args)
    q = _joint_values(chain, args.q, args.deg)
    T = chain.fk(q)
    out = {"pose": T.tolist()}
    planar = cli_format.planar_pose(chain, q)
    if planar is not None:
        out["planar"] = planar.tolist()
    _print_json(out) if args.json else print(cli_format.fk_text(T, planar, args.deg))
    return EXIT_OK


def cmd_jacobian(args) -> int:
    from .chain import JACOBIAN_FRAMES

    if args.frame not in JACOBIAN_FRAMES:
        raise UsageError(f"--frame must be one of {', '.join(JACOBIAN_FRAMES)}, got {args.frame!r}")
    chain = _load(args)
    q = _joint_values(chain, args.q, args.deg)
    J = chain.jacobian(q, args.frame)
    out = {"frame": args.frame, "jacobian": J.tolist()}
    _print_json(out) if args.json else print(cli_format.jacobian_text(chain, J, args.frame))
    return EXIT_OK


def cmd_validate(args) -> int:
    from .validation import validate

    if args.samples < 1:
        raise UsageError("--samples must be at least 1")
    report = validate(args.robot, tip=args.tip, base=args.base, samples=args.samples, seed=args.seed, tol=args.tol)
    data = report.to_dict()
    _print_json(data) if args.json else print(cli_format.validate_text(data))
    return EXIT_OK if data["passed"] else EXIT_FAILED


def cmd_export_html(args) -> int:
    from .viz import export_html, load_trajectory

    if args.q is not None and args.trajectory is not None:
        raise UsageError("--q and --trajectory exclude each other (a page shows one configuration or one animation)")
    q = trajectory = None
    if args.q is not None or args.trajectory is not None:
        chain = _load(args)
        if args.q is not None:
            q = _joint_values(chain, args.q, args.deg)
        if args.trajectory is not None:
            trajectory = chain.check_q(load_trajectory(args.trajectory))
            if trajectory.ndim != 2:
                raise UsageError(f"--trajectory {args.trajectory}: expected one configuration per row")
            if args.deg:
                trajectory = chain.from_degrees(trajectory)
    result = export_html(args.robot, args.out, tip=args.tip, base=args.base, q=q, trajectory=trajectory,
                         package_dirs=tuple(args.package_dir), link_frames=args.link_frames)
    for warning in result.warnings:
        print(f"urdfkin: warning: {warning}", file=sys.stderr)
    print(result.path)
    return EXIT_OK


def cmd_figures(args) -> int:
    from .viz import write_figures

    for path in write_figures(args.out, args.only):
        print(path)
    return EXIT_OK


def cmd_robots(args) -> int:
    from .robots import TUTORIAL_ARMS, example_robot_names

    print("tutorial arms: " + ", ".join(TUTORIAL_ARMS))
    print("example-robot-data: " + ", ".join(example_robot_names()))
    return EXIT_OK


def cmd_analyze(args) -> int:
    import os

    from .report import analyze

    if os.path.exists(args.out) and not os.path.isdir(args.out):
        raise UsageError(f"--out {args.out}: exists and is not a directory")

    def progress(message: str) -> None:
        print(f"urdfkin: {message}", file=sys.stderr, flush=True)

    try:
        result = analyze(args.robot, tip=args.tip, base=args.base, out_dir=args.out, samples=args.samples, seed=args.seed, progress=progress)
    except OSError as exc:
        raise UsageError(f"--out {args.out}: cannot write the report: {exc.strerror or exc}") from None
    for warning in result.get("page", {}).get("warnings", []):
        print(f"urdfkin: warning: left out of the page: {warning}", file=sys.stderr)
    for path in result.get("files", []):
        print(path)
    return EXIT_OK


def cmd_ik(args) -> int:
    from .ik.cli_support import run_ik_command

    chain = _load(args)
    return run_ik_command(chain, args, numbers=_numbers, joint_values=_joint_values, print_json=_print_json)


def cmd_bench(args) -> int:
    from .bench import run_bench

    result = run_bench(args.what, robot=args.robot, tip=args.tip, progress=lambda m: print(f"urdfkin: {m}", file=sys.stderr, flush=True))
    _print_json(result) if args.json else print(cli_format.bench_text(result))
    return EXIT_OK


COMMANDS = {
    "info": cmd_info,
    "fk": cmd_fk,
    "jacobian": cmd_jacobian,
    "validate": cmd_validate,
    "analyze": cmd_analyze,
    "ik": cmd_ik,
    "bench": cmd_bench,
    "robots": cmd_robots,
    "export-html": cmd_export_html,
    "figures": cmd_figures,
}


def _parse(argv) -> argparse.Namespace:
    """Parse ``argv``; joint values may stand anywhere after the command (``fk ur5 --tip tool0 0 0 …``),
    and negative values in exponent form (``-1e-3``) need no ``--``."""
    args, extra = build_parser().parse_known_args(argv)
    if extra:
        values = [x for x in extra if x != "--"]
        if hasattr(args, "q") and all(_is_number(x) for x in values):
            args.q = list(args.q) + values
        else:
            raise UsageError(f"unrecognized arguments: {' '.join(extra)}")
    return args


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    debug = "--debug" in argv
    if debug:  # accepted anywhere on the line, not only before the command
        argv = ["--debug"] + [a for a in argv if a != "--debug"]
    try:
        args = _parse(argv)
        return COMMANDS[args.command](args)
    except SystemExit as exc:  # --help
        return int(exc.code or 0)
    except BrokenPipeError:  # the reader (e.g. `| head`) stopped reading: not an error of ours
        _silence_stdout()
        return EXIT_BROKEN_PIPE
    except (UsageError, UrdfkinError, ValueError, OSError) as exc:
        if debug and not isinstance(exc, UsageError):
            raise
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        print(f"urdfkin: error: {message}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except MemoryError:
        if debug:
            raise
        print("urdfkin: error: out of memory (ask for fewer samples or configurations)", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("urdfkin: error: interrupted", file=sys.stderr)
        return 130


def _silence_stdout() -> None:
    """Point stdout at /dev/null so the interpreter's final flush does not fail again."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


if __name__ == "__main__":
    sys.exit(main())
