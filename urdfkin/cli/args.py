"""What every ``urdfkin`` command shares: the parser class and usage error, exit codes, option types,
and turning argv strings into checked arrays (the library then computes; it never calls back here)."""

from __future__ import annotations

import argparse
import json
import re
import sys

import numpy as np

from urdfkin import defaults
from urdfkin.wording import counted

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE, what a shell tool killed by `| head` returns

JSON_HELP = "print one JSON document instead of text, in SI units (m, rad: its \"units\" key says so)"
DEG_HELP = "revolute joint values are typed and printed in degrees (prismatic ones in m; JSON stays in rad)"

MAX_SAMPLES = 10_000_000  # ~2 GB of Jacobians for a 7-joint arm: beyond it, use the Python API in chunks


class UsageError(Exception):
    """A command line that argparse (or a handler) rejects."""


# argparse takes "-1e-3" for an option (its own pattern knows only -1 and -0.5), so "--pose ... -1e-3 ..."
# ended the option's values early; numbers as numpy prints them (-1.2e-16) must pass as values.
NEGATIVE_NUMBER = re.compile(r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")


class Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER  # argparse's own attribute (3.8-3.13)

    def error(self, message):  # one line, no usage dump: the error contract of the CLI
        raise UsageError(message)


def int_between(minimum: int, maximum: int | None = None):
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


positive_int = int_between(1, MAX_SAMPLES)
seed = int_between(0)


def positive_float(text: str) -> float:
    """An argparse type: a positive finite number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (np.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text}")
    return value


def add_robot(p, optional=False):
    """The robot argument with --tip, --base, --package-dir and --xacro-arg."""
    if optional:
        p.add_argument("robot", nargs="?", default=defaults.ANALYSIS_ROBOT,
                       help=f"tutorial arm, example-robot-data name, URDF or .xacro path (default: {defaults.ANALYSIS_ROBOT})")
    else:
        p.add_argument("robot", help="tutorial arm name (pincher, planar_3r, …), example-robot-data name (ur5, panda, …), "
                                     "a URDF path or a .xacro path")
    p.add_argument("--tip", help="tip frame (default: the robot's only leaf, or 'tool' for the tutorial arms)")
    p.add_argument("--base", help="base link (default: the URDF root link)")
    p.add_argument("--package-dir", action="append", default=[], metavar="DIR",
                   help="folder holding ROS packages: where package:// and relative mesh paths, and a .xacro's "
                        "includes and $(find pkg), may be read besides the file's folder (repeatable)")
    p.add_argument("--xacro-arg", action="append", default=[], metavar="NAME:=VALUE",
                   help="value of a <xacro:arg> of a .xacro robot (repeatable)")


def xacro_args(values) -> dict[str, str]:
    """``["name:=value", ...]`` from --xacro-arg → {name: value}; UsageError for anything else."""
    out = {}
    for text in values:
        name, sep, value = text.partition(":=")
        if not sep or not name.strip():
            raise UsageError(f"--xacro-arg: expected NAME:=VALUE, got {text!r}")
        out[name.strip()] = value
    return out


def robot_ref(args):
    """What the library is given for args.robot: the name or path as typed, or for a ``.xacro`` file
    its RobotSource with --package-dir and --xacro-arg (expanded when the robot is read)."""
    given = xacro_args(getattr(args, "xacro_arg", None) or [])
    if str(args.robot).lower().endswith(".xacro"):
        from urdfkin.model.robots import resolve_robot

        return resolve_robot(args.robot, package_dirs=tuple(getattr(args, "package_dir", None) or ()),
                             xacro_args=given)
    if given:
        raise UsageError("--xacro-arg applies only to a .xacro robot")
    return args.robot


def add_q(p):
    """Joint values as positional arguments, with --deg."""
    p.add_argument("q", nargs="*", help="joint values, one per joint variable: rad for revolute, m for prismatic joints")
    p.add_argument("--deg", action="store_true", help=DEG_HELP)


def numbers(values, what: str) -> np.ndarray:
    """Command-line strings → a float array; a UsageError naming ``what`` and the bad string otherwise."""
    try:
        return np.array([float(v) for v in values], dtype=float)
    except ValueError:
        bad = next(v for v in values if not is_number(v))
        raise UsageError(f"{what}: {bad!r} is not a number") from None


def finite_numbers(values, what: str, count: int | None = None) -> np.ndarray:
    """:func:`numbers`, also checked finite and (when ``count`` is given) of that length."""
    a = numbers(values, what)
    if count is not None and a.size != count:
        raise UsageError(f"{what}: expected {counted(count, 'number')}, got {a.size}")
    if not np.all(np.isfinite(a)):
        raise UsageError(f"{what}: values must be finite")
    return a


def is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def joint_values(chain, values, deg: bool, what: str = "q") -> np.ndarray:
    """One configuration (n,) in radians/meters from command-line strings (degrees with ``deg``);
    a note on stderr when it lies outside the limits (FK is defined there too)."""
    q = numbers(values, what)
    if q.shape != (chain.n,):
        raise UsageError(
            f"{what}: {chain.name} has {counted(chain.n, 'joint variable')} ({', '.join(chain.joint_names)}), got {q.size} value(s)"
        )
    if not np.all(np.isfinite(q)):
        raise UsageError(f"{what}: joint values must be finite")
    if deg:
        q = chain.from_degrees(q)
    note_outside_limits(chain, q)
    return q


def note_outside_limits(chain, q) -> None:
    """FK and Jacobians are defined outside the limits too; say so on stderr, do not refuse."""
    outside = [
        f"{name} = {value:g} not in [{lo:g}, {hi:g}] {'m' if kind == 'P' else 'rad'}"
        for name, kind, value, lo, hi in zip(chain.joint_names, chain.joint_types, q, chain.lower, chain.upper)
        if value < lo or value > hi
    ]
    if outside:
        print("urdfkin: note: outside the joint limits: " + "; ".join(outside), file=sys.stderr)


def load_chain(args):
    """The chain named by args.robot / --tip / --base. One-off commands compute with the numpy backend
    (no numba import, no compile wait)."""
    from urdfkin.model.loading import load

    return load(robot_ref(args), tip=args.tip, base=args.base)


def print_json(obj) -> None:
    print(json.dumps(obj, indent=2, allow_nan=False))


def progress(message: str) -> None:
    """Progress lines on stderr."""
    print(f"urdfkin: {message}", file=sys.stderr, flush=True)
