"""Workspace-map benchmark (``urdfkin bench workspace``): samples per second of
:func:`urdfkin.workspace.workspace_map`, single process and on a Dask LocalCluster, and peak memory.

Rows (same keys as :func:`urdfkin.bench.run_bench`'s):

- ``workspace fk-only`` / ``workspace manipulability``: positions and orientation bins only, or also
  Jacobians (manipulability, inverse condition number); mode ``single process`` or
  ``LocalCluster, W workers`` (its share of the single-process rate in the mode text);
- median_s: sampling time of one run of N (no output files, no singularity search), throughput_per_s = N / median_s;
- peak_memory_mb: tracemalloc peak above the starting level during that run (numpy arrays and numba's
  allocations: the map, one block's codes and measures, the kernels' per-thread work arrays; the Dask
  rows: this process only), with an
  extra untimed single-process row at MEMORY_SMALL_N so that the two sizes can be compared.

Kernels are compiled (or loaded from numba's cache) by an untimed warm-up run first, in this process
and on every worker.
"""

from __future__ import annotations

import time
import tracemalloc

DEFAULT_SAMPLES = 10 ** 8
DEFAULT_VOXEL = 0.02
"""m: 1.3 million voxels over a UR5's reach box."""
DEFAULT_WORKERS = 2
MEMORY_SMALL_N = 10 ** 6
WARMUP_SAMPLES = 1 << 17
GOALS = {
    ("fk-only", "single"): ">= 1e7 samples/s (2 cores)",
    ("manipulability", "single"): ">= 2e6 samples/s (2 cores)",
    ("fk-only", "cluster"): ">= 80 % of single process",
    ("manipulability", "cluster"): ">= 80 % of single process",
}


def _timed(chain, samples, voxel, manipulability, client=None, local_threads=None):
    """(seconds of sampling, tracemalloc peak MB) of one workspace_map run without outputs."""
    from urdfkin.workspace.run import workspace_map

    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        start = tracemalloc.get_traced_memory()[0]
        result = workspace_map(chain, samples, voxel, manipulability=manipulability, singularity_starts=0,
                               client=client, local_threads=local_threads)
        peak = (tracemalloc.get_traced_memory()[1] - start) / 1e6
    finally:
        tracemalloc.stop()
    return result.seconds, peak


def _row(what, mode, N, seconds, peak, goal, note=""):
    return {"what": f"workspace {what}", "mode": mode, "N": N, "median_s": float(f"{seconds:.4g}"),
            "throughput_per_s": float(f"{N / seconds:.3g}") if seconds else None, "pinocchio_median_s": None,
            "pinocchio_throughput_per_s": None, "ratio": None,
            "peak_memory_mb": float(f"{peak:.3g}") if peak is not None else None, "goal": goal, "max_diff": None,
            "note": note}


def bench_workspace(chain, samples: int = DEFAULT_SAMPLES, voxel: float = DEFAULT_VOXEL,
                    workers: int = DEFAULT_WORKERS, progress=None) -> list[dict]:
    """Rows of the workspace benchmark on ``chain`` (see the module docstring)."""
    from urdfkin.workspace.dask_driver import default_local_threads, local_client, warm_up
    from urdfkin.workspace.run import workspace_map

    say = progress or (lambda message: None)
    rows = []
    single = {}
    for what, manipulability in (("fk-only", False), ("manipulability", True)):
        say(f"workspace {what}: warm-up, then {samples:.3g} samples in this process")
        workspace_map(chain, WARMUP_SAMPLES, voxel, manipulability=manipulability, singularity_starts=0)
        seconds, peak = _timed(chain, samples, voxel, manipulability)
        single[what] = samples / seconds
        rows.append(_row(what, "single process", samples, seconds, peak, GOALS[(what, "single")]))
        _, small_peak = _timed(chain, MEMORY_SMALL_N, voxel, manipulability)
        rows.append(_row(what, "single process (memory)", MEMORY_SMALL_N, _, small_peak, "peak memory flat in N"))
    say(f"starting a LocalCluster of {workers} workers")
    t = time.perf_counter()
    with local_client(workers) as client:
        threads = default_local_threads(workers)
        start_s = time.perf_counter() - t
        for what, manipulability in (("fk-only", False), ("manipulability", True)):
            say(f"workspace {what} on the cluster: warm-up, then {samples:.3g} samples")
            warm = workspace_map(chain, WARMUP_SAMPLES, voxel, manipulability=manipulability, singularity_starts=0,
                                 client=client, local_threads=threads)
            warm_up(client, warm.spec, threads)  # every worker, not only the one the warm-up map ran on
            seconds, peak = _timed(chain, samples, voxel, manipulability, client, threads)
            share = samples / seconds / single[what]
            rows.append(_row(what, f"LocalCluster, {workers} workers ({100 * share:.0f} % of single process)",
                             samples, seconds, peak, GOALS[(what, "cluster")],
                             note=f"cluster start {start_s:.1f} s (not counted); {threads} numba threads per worker"))
    return rows
