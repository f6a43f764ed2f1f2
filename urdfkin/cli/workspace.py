"""``urdfkin workspace``: reachability, dexterity, manipulability and singularity maps (urdfkin.workspace)."""

from __future__ import annotations

import argparse
import sys

from urdfkin.cli.args import EXIT_OK, UsageError, add_robot, int_between, load_chain, seed
from urdfkin.workspace.dask_driver import MAX_LOCAL_WORKERS  # imports no dask

MAX_SAMPLES = 10 ** 13
"""--samples above this would run for days even on a cluster: a typo, most likely."""


def sample_count(text: str) -> int:
    """An argparse type: a positive whole number of samples, also written as 1e8."""
    try:
        value = float(text) if any(c in text.lower() for c in ".e") else int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if value != value or value in (float("inf"), float("-inf")) or int(value) != value:
        raise argparse.ArgumentTypeError(f"must be a whole number of samples, got {text}")
    value = int(value)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text}")
    if value > MAX_SAMPLES:
        raise argparse.ArgumentTypeError(f"must be at most {MAX_SAMPLES:.0e}, got {text}")
    return value


def positive_length(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (value > 0 and value != float("inf")):
        raise argparse.ArgumentTypeError(f"must be a positive length in meters, got {text}")
    return value




def register(sub) -> None:
    p = sub.add_parser("workspace", help="reachability, dexterity, manipulability and singularity maps from sampled "
                                         "configurations (optionally on Dask)")
    add_robot(p)
    p.add_argument("--samples", type=sample_count, required=True, help="configurations to sample (e.g. 1e8)")
    p.add_argument("--voxel", type=positive_length, required=True, help="voxel edge length (m)")
    p.add_argument("--out", required=True, help="output directory (workspace.npz, workspace.md, PNGs, workspace.html)")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--workers", type=int_between(1, MAX_LOCAL_WORKERS), help="run on a local Dask cluster of this many worker processes")
    group.add_argument("--scheduler", help="run on the Dask scheduler at this address (e.g. tcp://host:8786)")
    p.add_argument("--resume", action="store_true", help="continue from the completed chunks saved in --out")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--checkpoint-every", type=float, default=None, metavar="SECONDS",
                   help="save the completed chunks to --out at most this often (default 30; 0: after every chunk)")
    p.add_argument("--seed", type=seed, default=0, help="random seed (default 0)")
    p.add_argument("--approach", choices=["x", "y", "z"], default=None,
                   help="tool axis whose direction the orientation bins sort (default z; x for planar arms)")
    p.add_argument("--reach-only", action="store_true",
                   help="positions and orientations only: no Jacobians (no manipulability, inverse condition)")
    p.add_argument("--singularity-starts", type=int, default=None,
                   help="configurations the singularity search starts from (default 1000; 0: no search)")
    p.set_defaults(handler=cmd_workspace)


def cmd_workspace(args) -> int:
    from pathlib import Path

    from urdfkin.workspace.progress import ProgressBar
    from urdfkin.workspace.run import prepare, workspace_map
    from urdfkin.workspace.singularities import DEFAULT_STARTS

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {args.out}: exists and is not a directory")
    from urdfkin.workspace.run import CHECKPOINT_SECONDS

    every = CHECKPOINT_SECONDS if args.checkpoint_every is None else args.checkpoint_every
    if not every >= 0:
        raise UsageError(f"--checkpoint-every: must be a non-negative number of seconds, got {args.checkpoint_every}")
    starts = DEFAULT_STARTS if args.singularity_starts is None else args.singularity_starts
    if starts < 0:
        raise UsageError(f"--singularity-starts: must be non-negative, got {starts}")
    chain = load_chain(args)
    options = dict(seed=args.seed, approach=args.approach, manipulability=not args.reach_only)
    prepare(chain, args.samples, args.voxel, **options)  # every input checked before a cluster starts or a file is written
    progress = None if args.quiet else ProgressBar(sys.stderr)
    run = dict(out_dir=out, resume=args.resume, progress=progress, singularity_starts=starts,
               checkpoint_seconds=every, **options)
    if args.workers is not None or args.scheduler is not None:
        from urdfkin.workspace import dask_driver

        if args.workers is not None:
            context = dask_driver.local_client(args.workers)
            run["local_threads"] = dask_driver.default_local_threads(args.workers)
        else:
            context = dask_driver.remote_client(args.scheduler)
        with context as client:
            result = workspace_map(chain, args.samples, args.voxel, client=client, **run)
    else:
        result = workspace_map(chain, args.samples, args.voxel, **run)
    for path in result.files:
        print(path)
    return EXIT_OK
