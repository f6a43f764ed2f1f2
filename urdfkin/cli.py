"""The ``urdfkin`` command. ``main(argv)`` returns the exit code, so tests can call it directly.

Exit codes: 0 success, 1 a check or a solve that did not succeed (validate, ik), 2 bad input.
Every error is one ``urdfkin: error: …`` line on stderr (a traceback only with ``--debug``).
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from . import cli_format
from .errors import UrdfkinError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


class UsageError(Exception):
    """A command line that argparse (or a handler) rejects."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump: the error contract of the CLI
        raise UsageError(message)


def _add_robot(p, optional=False):
    if optional:
        p.add_argument("robot", nargs="?", default="pincher", help="tutorial arm, example-robot-data name or URDF path (default: pincher)")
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
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("info", help="joints, limits, screw axes and home pose")
    _add_robot(p)
    p.add_argument("--list-tips", action="store_true", help="list the candidate tip frames (leaves) and exit")
    p.add_argument("--json", action="store_true")

    p = sub.add_parser("fk", help="forward kinematics: the tip pose at q")
    _add_robot(p)
    _add_q(p)
    p.add_argument("--json", action="store_true")

    p = sub.add_parser("jacobian", help="manipulator Jacobian at q, rows (ω; v)")
    _add_robot(p)
    _add_q(p)
    p.add_argument("--frame", default="space", help="space (Pinocchio WORLD), body (LOCAL) or world_aligned (LOCAL_WORLD_ALIGNED)")
    p.add_argument("--json", action="store_true")

    p = sub.add_parser("validate", help="compare FK and Jacobians with Pinocchio and yourdfpy")
    _add_robot(p)
    p.add_argument("--samples", type=int, default=100)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--tol", type=float, default=1e-10)
    p.add_argument("--json", action="store_true")

    p = sub.add_parser("analyze", help="write a Markdown + JSON report of a robot (the main job)")
    _add_robot(p, optional=True)
    p.add_argument("--out", default="urdfkin-report", help="output directory (default: ./urdfkin-report/)")
    p.add_argument("--samples", type=int, default=1000, help="configurations sampled for manipulability and workspace")
    p.add_argument("--seed", type=int, default=0)

    p = sub.add_parser("ik", help="inverse kinematics")
    _add_robot(p)
    target = p.add_mutually_exclusive_group(required=True)
    target.add_argument("--pose", nargs=16, metavar="T", help="4×4 target pose, row-major")
    target.add_argument("--position", nargs=3, metavar=("X", "Y", "Z"))
    target.add_argument("--planar", nargs=3, metavar=("X", "Y", "THETA"))
    p.add_argument("--q0", nargs="+", help="initial guess")
    p.add_argument("--method", default=None, help="solver name (default: closed form where one exists, else lm)")
    p.add_argument("--all", action="store_true", help="all solutions (closed forms)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--deg", action="store_true", help="angles (q0, planar THETA, printed q) in degrees")
    p.add_argument("--json", action="store_true")

    p = sub.add_parser("bench", help="benchmarks against Pinocchio, measured side by side")
    p.add_argument("what", nargs="?", default="all", choices=["all", "fk", "jacobian", "ik"])
    p.add_argument("--robot", default="panda")
    p.add_argument("--json", action="store_true")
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
        revolute = np.array([t == "R" for t in chain.joint_types])
        q = np.where(revolute, np.radians(q), q)
    return q


def _load(args):
    from .loading import load

    return load(args.robot, tip=args.tip, base=args.base)


def _print_json(obj) -> None:
    print(json.dumps(obj, indent=2, allow_nan=False))


def cmd_info(args) -> int:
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


def cmd_analyze(args) -> int:
    from .report import analyze

    def progress(message: str) -> None:
        print(f"urdfkin: {message}", file=sys.stderr, flush=True)

    result = analyze(args.robot, tip=args.tip, base=args.base, out_dir=args.out, samples=args.samples, seed=args.seed, progress=progress)
    for path in result.get("files", []):
        print(path)
    return EXIT_OK


def cmd_ik(args) -> int:
    from .ik.cli_support import run_ik_command

    chain = _load(args)
    return run_ik_command(chain, args, numbers=_numbers, joint_values=_joint_values, print_json=_print_json)


def cmd_bench(args) -> int:
    from .bench import run_bench

    result = run_bench(args.what, robot=args.robot, progress=lambda m: print(f"urdfkin: {m}", file=sys.stderr, flush=True))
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
}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    debug = "--debug" in argv
    try:
        args = build_parser().parse_args(argv)
        return COMMANDS[args.command](args)
    except SystemExit as exc:  # --help
        return int(exc.code or 0)
    except (UsageError, UrdfkinError, ValueError, OSError) as exc:
        if debug:
            raise
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        print(f"urdfkin: error: {message}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("urdfkin: error: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
