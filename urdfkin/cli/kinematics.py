"""``urdfkin info``, ``fk`` and ``jacobian``: a chain's screw axes, its tip pose and its Jacobians at q."""

from __future__ import annotations

from urdfkin.chain import JACOBIAN_FRAMES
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
    robot_ref,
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

    p = sub.add_parser("jacobian", help="manipulator Jacobian at q, rows (ω; v); --planar: the 3×n J(q) of §7")
    add_robot(p)
    add_q(p)
    p.add_argument("--frame", default=None, choices=JACOBIAN_FRAMES,
                   help="space (Pinocchio WORLD, the default), body (LOCAL) or world_aligned (LOCAL_WORLD_ALIGNED)")
    p.add_argument("--planar", action="store_true",
                   help="planar arms: the tutorial's 3×n J(q) of Eq. 7.1, rows (vx, vy, ωz) = ∂(x, y, θ)/∂q")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.set_defaults(handler=cmd_jacobian)


def cmd_info(args) -> int:
    if args.list_tips and args.tip:
        raise UsageError("--list-tips and --tip exclude each other")
    if args.list_tips:
        from urdfkin.model.loading import list_tips

        tips = list_tips(robot_ref(args), base=args.base)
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
    out["units"] = fmt.units(chain, planar="(x m, y m, θ rad)")
    print_json(out) if args.json else print(fmt.fk_text(T, planar, args.deg))
    return EXIT_OK


def cmd_jacobian(args) -> int:
    from urdfkin.errors import InvalidInputError
    from urdfkin.planar import PlanarView

    if args.planar and args.frame is not None:
        raise UsageError("--planar and --frame exclude each other (J(q) of §7 is in base axes at the tool)")
    frame = "planar" if args.planar else (args.frame or "space")
    chain = load_chain(args)
    q = joint_values(chain, args.q, args.deg)
    if frame == "planar":
        try:
            J = PlanarView(chain).jacobian(q)
        except InvalidInputError as err:
            raise UsageError(f"--planar: {err}") from None
        out = {"frame": frame, "rows": ["vx", "vy", "omega_z"], "jacobian": J.tolist()}
    else:
        J = chain.jacobian(q, frame)
        out = {"frame": frame, "rows": ["omega_x", "omega_y", "omega_z", "vx", "vy", "vz"], "jacobian": J.tolist()}
    out["units"] = fmt.units(chain, jacobian="column j: tip twist per unit q̇_j (ω in rad/s, v in m/s)")
    print_json(out) if args.json else print(fmt.jacobian_text(chain, J, frame))
    return EXIT_OK
