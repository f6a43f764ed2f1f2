"""Running a map on Dask's distributed scheduler (the optional extra ``urdfkin[dask]``).

Chunks are grouped into tasks (a few per worker, at most MAX_CHUNKS_PER_TASK chunks each); each task
returns the sparse map of its chunks (:func:`urdfkin.workspace.compute.compute_sparse`), and the driver
merges the parts as they complete — in any order, since merging is exact. Each task is sent the merged
map's best κ⁻¹ so far (a :class:`~urdfkin.workspace.voxelmap.PruneFloor`) to prune its Jacobi solves
against, as the single process prunes against its own map, and a worker keeps the best κ⁻¹ of its
earlier tasks of the same run (a token per call); the result depends on neither. At most
IN_FLIGHT_PER_WORKER tasks per worker are queued at once, so results never pile up in memory.

Only this module imports dask, and only when called: the single-process path needs none of it.
"""

from __future__ import annotations

import contextlib
import os
import uuid

from urdfkin.errors import InvalidInputError, UrdfkinError

MAX_CHUNKS_PER_TASK = 4
"""Chunks per task at most, maps with Jacobians (~1–1.5 s a chunk on one thread): each task prunes its
κ⁻¹ solves against the driver's merged map as of its submission, so smaller tasks see the other workers'
results sooner (UR5, 10⁸ samples, 2 workers: 4.5 M Jacobi solves with 4 chunks a task, 4.7 M with 8)
and the last round leaves a worker idle for less time; a task's result costs ~0.2 s (floor, transfer, merge)."""
MAX_REACH_CHUNKS_PER_TASK = 16
"""Chunks per task at most, positions-only maps: a chunk is ~10× faster, and each task's result costs a
fold, a sparse copy, a transfer and a merge (~0.1 s here) that 8 chunks a task made ~10 % of the work."""
TASKS_PER_WORKER = 3
"""Aim for this many tasks per worker (load balance; each task's result costs a transfer and a merge)
before capping the task size."""
IN_FLIGHT_PER_WORKER = 2
LOCAL_CLUSTER_CONFIG = {
    "distributed.worker.daemon": False,
    "logging.distributed": "error",
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.deploy.cluster-repr-interval": "10s",
}
"""Dask settings of the LocalCluster that --workers starts. Workers that may start processes (numba's
threads need none; a daemon could not), errors-only logs, and no dashboard bookkeeping: with Dask's
defaults the statistical profiler (every 10 ms, in each worker), the event-loop health ticks (20 ms),
the system monitors (500 ms), memory monitors (100 ms) and the cluster's repr (500 ms) took 17 % of a
core while the cluster was idle (7.5 % in the driver, 4.8 % in each worker; 2 workers, 2026-12-17), 2 %
with these; those are a 2-core machine's cycles the tasks do not get."""
CONNECT_TIMEOUT_S = 10
"""How long --scheduler waits for a scheduler to answer."""
MAX_LOCAL_WORKERS = 256
WARM_UP_SAMPLES = 1 << 14
"""Samples of the map each worker computes in :func:`warm_up`."""


class DaskUnavailableError(UrdfkinError):
    """dask[distributed] is not installed."""


def _distributed():
    try:
        import distributed
    except ImportError:
        raise DaskUnavailableError("Dask is not installed: pip install 'urdfkin[dask]' "
                                   "(or dask[distributed]) for --workers / --scheduler") from None
    return distributed


@contextlib.contextmanager
def local_client(workers: int):
    """A Client of a new LocalCluster of ``workers`` processes (one thread each), closed on exit."""
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= MAX_LOCAL_WORKERS:
        raise InvalidInputError(f"workers: expected an integer from 1 to {MAX_LOCAL_WORKERS}, got {workers!r}")
    distributed = _distributed()
    import dask

    with dask.config.set(LOCAL_CLUSTER_CONFIG):
        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=40)
    try:
        with distributed.Client(cluster) as client:
            yield client
    finally:
        cluster.close()


@contextlib.contextmanager
def remote_client(address: str, timeout: float | None = None):
    """A Client connected to the scheduler at ``address``; InvalidInputError if none answers in
    ``timeout`` s (default CONNECT_TIMEOUT_S)."""
    distributed = _distributed()
    try:
        client = distributed.Client(address, timeout=CONNECT_TIMEOUT_S if timeout is None else timeout)
    except (OSError, TimeoutError, ValueError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InvalidInputError(f"scheduler {address}: cannot connect ({reason})") from None
    try:
        yield client
    finally:
        client.close()


def worker_threads(client) -> dict:
    """Worker address → threads it runs tasks on."""
    return {addr: info.get("nthreads", 1) for addr, info in client.scheduler_info()["workers"].items()}


def task_groups(chunks: list, slots: int, most: int = MAX_CHUNKS_PER_TASK) -> list[list]:
    """``chunks`` cut into tasks for ``slots`` worker threads: about TASKS_PER_WORKER per slot, at most
    ``most`` chunks each, the number of tasks a multiple of ``slots`` (while there are
    chunks enough) and sizes within one chunk of each other, largest first — so that the slots finish
    together (the last round is not left to one worker)."""
    if not chunks:
        return []
    per_task = max(1, min(most, -(-len(chunks) // (TASKS_PER_WORKER * slots))))
    tasks = -(-len(chunks) // per_task)
    tasks = min(len(chunks), -(-tasks // slots) * slots)
    size, extra = divmod(len(chunks), tasks)
    groups, at = [], 0
    for t in range(tasks):
        k = size + (t < extra)
        groups.append(chunks[at:at + k])
        at += k
    return groups


def warm_up(client, spec, local_threads: int | None = None) -> None:
    """Load (or compile) the kernels of ``spec`` on every worker of ``client``: one small map each, so
    that a timed run measures sampling, not compilation."""
    import dataclasses

    from urdfkin.workspace.sampling import ChunkPlan

    small = dataclasses.replace(spec, plan=ChunkPlan(WARM_UP_SAMPLES, WARM_UP_SAMPLES, spec.plan.seed))
    client.run(_warm_worker, small, local_threads)


def _warm_worker(spec, threads) -> bool:
    """On a worker: compute one small map (kernels loaded), then drop this thread's scratch map."""
    from urdfkin.workspace import compute

    compute.compute_sparse(spec, [0], threads)
    compute.drop_scratch()
    return True


def run_on_client(client, spec, chunks, on_part, local_threads: int | None = None, floor=None) -> int:
    """Compute ``chunks`` (chunk indices) on ``client``; on_part(SparseMap) for each finished task.

    local_threads: numba threads per task (None: the workers' default). floor: None, or called at each
    submission for the :class:`~urdfkin.workspace.voxelmap.PruneFloor` the task prunes its κ⁻¹ solves
    against (the merged map so far; without it every task would start from an empty map and solve
    what the single process prunes). Returns the Jacobi solves."""
    distributed = _distributed()
    from urdfkin.workspace.compute import compute_sparse

    slots = max(1, sum(worker_threads(client).values()))
    most = MAX_CHUNKS_PER_TASK if spec.space is not None else MAX_REACH_CHUNKS_PER_TASK
    groups = task_groups(list(chunks), slots, most)
    spec_future = client.scatter(spec, broadcast=True, hash=False)
    run = uuid.uuid4().hex  # the workers keep their κ⁻¹ from task to task of this run only
    pending = iter(groups)
    window = distributed.as_completed()
    live = set()

    def submit_next() -> bool:
        group = next(pending, None)
        if group is None:
            return False
        bounds = floor() if floor is not None else None
        if bounds is not None and len(bounds.index):
            bounds = client.scatter(bounds, hash=False)
        else:
            bounds = None
        future = client.submit(compute_sparse, spec_future, group, local_threads, bounds, run, pure=False)
        live.add(future)
        window.add(future)
        return True

    for _ in range(IN_FLIGHT_PER_WORKER * slots):
        if not submit_next():
            break
    solves = 0
    try:
        for future in window:
            part = future.result()
            live.discard(future)
            future.release()
            solves += part.solves
            on_part(part)
            submit_next()
    finally:
        for future in live:
            future.cancel()
    return solves


def default_local_threads(workers: int) -> int:
    """numba threads per local worker: the machine's cores shared out."""
    return max(1, (os.cpu_count() or 1) // workers)
