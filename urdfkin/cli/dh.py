"""``urdfkin dh``: the Denavit–Hartenberg table of a chain (standard or modified), with base and tool."""

from __future__ import annotations

import json

from urdfkin.cli.args import EXIT_OK, add_robot, load_chain, print_json

CONVENTION_CHOICES = ("standard", "modified")


def register(sub) -> None:
    p = sub.add_parser("dh", help="the Denavit-Hartenberg table of the chain, with its base and tool transforms")
    add_robot(p)
    p.add_argument("--convention", choices=CONVENTION_CHOICES, default="standard",
                   help="standard (distal, A_j = Rz Tz Tx Rx) or modified (proximal, Craig: Rx Tx Rz Tz); default standard")
    p.add_argument("--deg", action="store_true", help="angles θ and α in degrees (default radians)")
    form = p.add_mutually_exclusive_group()
    form.add_argument("--json", action="store_true", help="one JSON document: rows, base, tool, notes")
    form.add_argument("--csv", action="store_true",
                      help="CSV rows j,joint,type,variable,theta,d,a,alpha after '#' comment lines holding base and tool")
    p.set_defaults(handler=cmd_dh)


def cmd_dh(args) -> int:
    from urdfkin.dh_extract import to_dh

    table = to_dh(load_chain(args), convention=args.convention)
    if args.json:
        print_json(table.to_dict(degrees=args.deg))
    elif args.csv:
        unit = "deg" if args.deg else "rad"
        print(f"# {table.name}: {table.convention} DH convention, metres, angles in {unit}; "
              "T(q) = base * A_1(q_1) ... A_n(q_n) * tool")
        print(f"# base = {json.dumps(table.base.tolist())}")
        print(f"# tool = {json.dumps(table.tool.tolist())}")
        print(table.csv(degrees=args.deg), end="")
    else:
        print(table.markdown(degrees=args.deg))
    return EXIT_OK
