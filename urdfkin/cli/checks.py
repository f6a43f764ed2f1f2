"""``urdfkin validate`` (against Pinocchio and yourdfpy) and ``urdfkin robots`` (the names urdfkin knows)."""

from __future__ import annotations

from urdfkin import defaults
from urdfkin.cli import format as fmt
from urdfkin.cli.args import (
    EXIT_FAILED,
    EXIT_OK,
    JSON_HELP,
    add_robot,
    positive_float,
    positive_int,
    print_json,
    robot_ref,
    seed,
)


def register(sub) -> None:
    p = sub.add_parser("validate", help="compare FK and Jacobians with Pinocchio and yourdfpy")
    add_robot(p)
    p.add_argument("--samples", type=positive_int, default=defaults.VALIDATION_SAMPLES,
                   help=f"random configurations within the limits (default {defaults.VALIDATION_SAMPLES})")
    p.add_argument("--seed", type=seed, default=0, help="random seed (default 0)")
    p.add_argument("--tol", type=positive_float, default=defaults.VALIDATION_TOL,
                   help=f"largest accepted error relative to the chain's length scale L, its reach at the "
                        f"sampled configurations: positions within tol·L meters, rotations within tol "
                        f"(default {defaults.VALIDATION_TOL:g})")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.set_defaults(handler=cmd_validate)

    p = sub.add_parser("robots", help="list the robot names urdfkin knows (tutorial arms, example-robot-data)")
    p.set_defaults(handler=cmd_robots)


def cmd_validate(args) -> int:
    from urdfkin.model.validation import validate

    report = validate(robot_ref(args), tip=args.tip, base=args.base, samples=args.samples, seed=args.seed, tol=args.tol)
    data = report.to_dict()
    data["units"] = fmt.units(fk_position_max_error="m", fk_rotation_max_error="rotation-matrix entries (unitless)",
                              jacobian_max_errors="Jacobian entries: m (v rows of revolute columns) or unitless")
    print_json(data) if args.json else print(fmt.validate_text(data))
    return EXIT_OK if data["passed"] else EXIT_FAILED


def cmd_robots(args) -> int:
    from urdfkin.model.robots import TUTORIAL_ARMS, example_robot_names

    print("tutorial arms: " + ", ".join(TUTORIAL_ARMS))
    print("example-robot-data: " + ", ".join(example_robot_names()))
    return EXIT_OK
