"""``urdfkin bench``: urdfkin and Pinocchio measured side by side in one run."""

from __future__ import annotations

from urdfkin.cli import format as fmt
from urdfkin.bench import BATCH_N, CHUNKED_PER_BATCH, IK_TARGETS
from urdfkin.cli.args import EXIT_OK, JSON_HELP, MAX_SAMPLES, int_between, print_json, progress
from urdfkin.cli.workspace import sample_count
from urdfkin.workspace.bench import DEFAULT_REPEATS

MAX_WORKSPACE_REPEATS = 100


def register(sub) -> None:
    p = sub.add_parser("bench", help="benchmarks against Pinocchio, measured side by side")
    p.add_argument("what", nargs="?", default="all", choices=["all", "fk", "jacobian", "ik", "workspace"],
                   help="what to measure: all (default), fk, jacobian, ik, or workspace (not part of all: "
                        "samples/s of urdfkin workspace, in this process and on a 2-worker LocalCluster)")
    p.add_argument("--robot", default="panda", help="robot to measure (default: panda)")
    p.add_argument("--tip", help="tip frame (default: the robot's first leaf)")
    p.add_argument("--size", type=int_between(1, MAX_SAMPLES), default=BATCH_N, metavar="N",
                   help=f"configurations per batch (default {BATCH_N:,}); the chunked FK row runs "
                        f"{CHUNKED_PER_BATCH}·N, the iterative IK rows at most {IK_TARGETS:,} targets, the "
                        f"analytic IK rows ten times as many")
    p.add_argument("--samples", type=sample_count, default=None,
                   help="samples per workspace run (default 1e8)")
    p.add_argument("--repeat", type=int_between(1, MAX_WORKSPACE_REPEATS), default=None, metavar="R",
                   help=f"workspace: pairs of runs (single process, then cluster) per map kind "
                        f"(default {DEFAULT_REPEATS}); the cluster's share is the median over the pairs")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.set_defaults(handler=cmd_bench)


def cmd_bench(args) -> int:
    from urdfkin.bench import run_bench

    result = run_bench(args.what, robot=args.robot, tip=args.tip, progress=progress, size=args.size,
                       samples=args.samples, repeats=args.repeat)
    print_json(result) if args.json else print(fmt.bench_text(result))
    return EXIT_OK
