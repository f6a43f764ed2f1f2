"""``urdfkin info``, ``fk`` and ``jacobian``: a chain's screw axes, its tip pose and its Jacobians at q."""

from __future__ import annotations

from urdfkin.cli import format as fmt
from urdfkin.cli.args import (
    EXIT_OK,
    JSON_HELP,
    UsageError,
    add_q,
    add_robot,
    joint_values,
    load_chain,
    print_json,
)


def register(sub) -> None:
    p = sub.add_parser("info", help="joints, limits, screw axes and home pose")
    add_robot(p)
    p.add_argument("--list-tips", action="store_true", help="list the candidate tip frames (leaves) and exit")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.set_defaults(handler=cmd_info)

    p = sub.add_parser("fk", help="forward kinematics: the tip pose at q")
    add_robot(p)
    add_q(p)
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.set_defaults(handler=cmd_fk)

    p = sub.add_parser("jacobian", help="manipulator Jacobian at q, rows (ω; v)")
    add_robot(p)
    add_q(p)
    p.add_argument("--frame", default="space", help="space (Pinocchio WORLD), body (LOCAL) or world_aligned (LOCAL_WORLD_ALIGNED)")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.set_defaults(handler=cmd_jacobian)


def cmd_info(args) -> int:
    if args.list_tips and args.tip:
        raise UsageError("--list-tips and --tip exclude each other")
    if args.list_tips:
        from urdfkin.model.loading import list_tips

        tips = list_tips(args.robot, base=args.base)
        print_json({"robot": args.robot, "tips": tips}) if args.json else print("\n".join(tips))
        return EXIT_OK
    from urdfkin.geometry import describe

    from urdfkin.ik.decompose import analytic_support

    chain = load_chain(args)
    family, analytic = describe(chain).family, analytic_support(chain)
    print_json(fmt.chain_info(chain, family, analytic)) if args.json else print(fmt.info_text(chain, family, analytic))
    return EXIT_OK


def cmd_fk(args) -> int:
    chain = load_chain(args)
    q = joint_values(chain, args.q, args.deg)
    T = chain.fk(q)
    out = {"pose": T.tolist()}
    planar = fmt.planar_pose(chain, q)
    if planar is not None:
        out["planar"] = planar.tolist()
    print_json(out) if args.json else print(fmt.fk_text(T, planar, args.deg))
    return EXIT_OK


def cmd_jacobian(args) -> int:
    from urdfkin.chain import JACOBIAN_FRAMES

    if args.frame not in JACOBIAN_FRAMES:
        raise UsageError(f"--frame must be one of {', '.join(JACOBIAN_FRAMES)}, got {args.frame!r}")
    chain = load_chain(args)
    q = joint_values(chain, args.q, args.deg)
    J = chain.jacobian(q, args.frame)
    out = {"frame": args.frame, "jacobian": J.tolist()}
    print_json(out) if args.json else print(fmt.jacobian_text(chain, J, args.frame))
    return EXIT_OK
