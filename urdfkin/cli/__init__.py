"""The ``urdfkin`` command. ``main(argv)`` returns the exit code, so tests can call it directly.

Exit codes: 0 success, 1 a check or a solve that did not succeed (validate, ik), 2 bad input.
Every error is one ``urdfkin: error: …`` line on stderr (a traceback only with ``--debug``).
"""

from __future__ import annotations

import argparse
import sys

from urdfkin import __version__
from urdfkin.cli import bench, checks, dh, ik, kinematics, outputs
from urdfkin.cli.args import EXIT_BAD_INPUT, EXIT_BROKEN_PIPE, Parser, UsageError, is_number
from urdfkin.errors import UrdfkinError

# One module per group of commands; each registers its sub-commands with a ``handler``.
COMMAND_MODULES = (kinematics, dh, checks, ik, outputs, bench)


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="urdfkin", description="Screw axes, POE kinematics, Jacobians and IK of robot arms in URDF.")
    parser.add_argument("--debug", action="store_true", help="show tracebacks")
    parser.add_argument("--version", action="version", version=f"urdfkin {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for module in COMMAND_MODULES:
        module.register(sub)
    return parser


def _parse(argv) -> argparse.Namespace:
    """Parse ``argv``; joint values may stand anywhere after the command (``fk ur5 --tip tool0 0 0 …``),
    and negative values in exponent form (``-1e-3``) need no ``--``."""
    args, extra = build_parser().parse_known_args(argv)
    if extra:
        values = [x for x in extra if x != "--"]
        if hasattr(args, "q") and all(is_number(x) for x in values):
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
        return args.handler(args)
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
