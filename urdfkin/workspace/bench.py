"""Workspace-map benchmark (``urdfkin bench workspace``): samples per second of
:func:`urdfkin.workspace.workspace_map`, single process and on a Dask LocalCluster, and peak memory.

The machine's speed drifts (by up to ~2× within minutes on a shared 2-core machine), so the two modes
are measured in PAIRS, interleaved as the analytic IK bench measures EAIK (:mod:`urdfkin.ik.bench_analytic`):
for each of fk-only and manipulability, ``repeats`` times one single-process run, then one run of the
same map on the cluster (started once, before the first pair, and kept warm). The cluster's share of the
single-process throughput is the median over the pairs of (single-process seconds / cluster seconds), each
pair having seen the same minute of the machine; the rows' seconds are the medians of each mode's runs.

Rows (same keys as :func:`urdfkin.bench.run_bench`'s, plus ``runs_s``, and on the cluster rows
``share_median`` and ``shares``):

- ``workspace fk-only`` / ``workspace manipulability``: positions and orientation bins only, or also
  Jacobians (manipulability, inverse condition number); mode ``single process`` or
  ``LocalCluster, W workers`` (its paired share in the mode text);
- median_s: median sampling time of the mode's runs of N (no output files, no singularity search),
  throughput_per_s = N / median_s; runs_s: each run's seconds, in order (run i of both modes is pair i);
- peak_memory_mb (single-process rows): tracemalloc peak above the starting level during one extra,
  untimed run of N (numpy arrays and numba's allocations: the map, one block's codes and measures, the
  kernels' per-thread work arrays), and on a ``single process (memory)`` row during one of MEMORY_SMALL_N,
  so that the two sizes can be compared. The timed runs are not traced: tracing slowed the cluster's
  runs (the driver's Dask messages) by up to ~18 % here, and the cluster rows have no peak.

Kernels are compiled (or loaded from numba's cache) by an untimed warm-up run first, in this process
and on every worker.
"""

from __future__ import annotations

import statistics
import time
import tracemalloc

DEFAULT_SAMPLES = 10 ** 8
DEFAULT_VOXEL = 0.02
"""m: 1.3 million voxels over a UR5's reach box."""
DEFAULT_WORKERS = 2
DEFAULT_REPEATS = 3
"""Pairs (single process, then cluster) per map kind: the whole bench took 8.5 minutes at 10⁸ UR5 samples
on 2 cores (2026-12-17 04:35 UTC; a pair with Jacobians ~2 minutes, one without ~12 s)."""
MEMORY_SMALL_N = 10 ** 6
WARMUP_SAMPLES = 1 << 17
MEASURES = (("fk-only", False), ("manipulability", True))
GOALS = {
    ("fk-only", "single"): ">= 1e7 samples/s (2 cores)",
    ("manipulability", "single"): ">= 2e6 samples/s (2 cores)",
    ("fk-only", "cluster"): ">= 80 % of single process",
    ("manipulability", "cluster"): ">= 80 % of single process",
}


def _sampling_seconds(chain, samples, voxel, manipulability, client=None, local_threads=None) -> float:
    """Seconds of sampling of one workspace_map run without outputs."""
    from urdfkin.workspace.run import workspace_map

    return workspace_map(chain, samples, voxel, manipulability=manipulability, singularity_starts=0,
                         client=client, local_threads=local_threads).seconds


def _peak_mb(chain, samples, voxel, manipulability) -> float:
    """tracemalloc peak (MB) above the starting level during one single-process run."""
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        start = tracemalloc.get_traced_memory()[0]
        _sampling_seconds(chain, samples, voxel, manipulability)
        return (tracemalloc.get_traced_memory()[1] - start) / 1e6
    finally:
        tracemalloc.stop()


def _row(what, mode, N, runs, peak, goal, note="", **extra):
    seconds = statistics.median(runs) if runs else None
    row = {"what": f"workspace {what}", "mode": mode, "N": N,
           "median_s": float(f"{seconds:.4g}") if seconds else None,
           "throughput_per_s": float(f"{N / seconds:.3g}") if seconds else None, "pinocchio_median_s": None,
           "pinocchio_throughput_per_s": None, "ratio": None,
           "peak_memory_mb": float(f"{peak:.3g}") if peak is not None else None, "goal": goal, "max_diff": None,
           "note": note, "runs_s": [float(f"{s:.4g}") for s in runs]}
    row.update(extra)
    return row


def paired_share(single_s, cluster_s) -> tuple[float, list[float]]:
    """(median, per pair) of the cluster's throughput over the single process's: single_s[i] / cluster_s[i]."""
    shares = [s / c for s, c in zip(single_s, cluster_s)]
    return statistics.median(shares), shares


def bench_workspace(chain, samples: int = DEFAULT_SAMPLES, voxel: float = DEFAULT_VOXEL,
                    workers: int = DEFAULT_WORKERS, repeats: int = DEFAULT_REPEATS, progress=None,
                    measures=MEASURES) -> list[dict]:
    """Rows of the workspace benchmark on ``chain`` (see the module docstring); measures: (name,
    manipulability) pairs, by default both kinds of map."""
    from urdfkin.errors import InvalidInputError
    from urdfkin.workspace.dask_driver import default_local_threads, local_client, warm_up
    from urdfkin.workspace.run import workspace_map

    if isinstance(repeats, bool) or not isinstance(repeats, int) or repeats < 1:
        raise InvalidInputError(f"repeats: expected a positive integer, got {repeats!r}")
    say = progress or (lambda message: None)
    rows = []
    say(f"starting a LocalCluster of {workers} workers")
    t = time.perf_counter()
    with local_client(workers) as client:
        threads = default_local_threads(workers)
        start_s = time.perf_counter() - t
        for what, manipulability in measures:
            say(f"workspace {what}: warm-up in this process and on every worker")
            workspace_map(chain, WARMUP_SAMPLES, voxel, manipulability=manipulability, singularity_starts=0)
            warm = workspace_map(chain, WARMUP_SAMPLES, voxel, manipulability=manipulability, singularity_starts=0,
                                 client=client, local_threads=threads)
            warm_up(client, warm.spec, threads)  # every worker, not only the one the warm-up map ran on
            single_s, cluster_s = [], []
            for i in range(repeats):  # interleaved, so that both modes of a pair see the same machine
                say(f"workspace {what}, pair {i + 1} of {repeats}: {samples:.3g} samples in this process, "
                    f"then on the cluster")
                single_s.append(_sampling_seconds(chain, samples, voxel, manipulability))
                cluster_s.append(_sampling_seconds(chain, samples, voxel, manipulability, client, threads))
            share, shares = paired_share(single_s, cluster_s)
            say(f"workspace {what}: peak memory, one untimed run of {samples:.3g} and one of {MEMORY_SMALL_N:.3g}")
            peak = _peak_mb(chain, samples, voxel, manipulability)
            small_peak = _peak_mb(chain, MEMORY_SMALL_N, voxel, manipulability)
            pairs = f"median of {repeats} pair{'s' * (repeats > 1)}"
            rows.append(_row(what, "single process", samples, single_s, peak, GOALS[(what, "single")],
                             note=f"{pairs}, each a single-process run then a cluster run"))
            rows.append(_row(what, "single process (memory)", MEMORY_SMALL_N, [], small_peak,
                             "peak memory flat in N", note="one untimed run"))
            rows.append(_row(what, f"LocalCluster, {workers} workers ({100 * share:.0f} % of single process, {pairs})",
                             samples, cluster_s, None, GOALS[(what, "cluster")],
                             note=f"cluster start {start_s:.1f} s (not counted); {threads} numba threads per worker",
                             share_median=round(share, 4), shares=[round(s, 4) for s in shares]))
    return rows

