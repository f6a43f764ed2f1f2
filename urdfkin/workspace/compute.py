"""The work itself: a picklable :class:`MapSpec` (everything a process needs to compute chunks) and
:func:`compute_chunks`, which the single-process driver and every Dask task run alike."""

from __future__ import annotations

import json
import threading
from dataclasses import dataclass

import numpy as np

from urdfkin.workspace.grid import VoxelGrid
from urdfkin.workspace.measures import OrientationBins, TaskSpace, accumulate
from urdfkin.workspace.sampling import BLOCK_SAMPLES, ChunkPlan, chunk_configurations
from urdfkin.workspace.voxelmap import PruneFloor, SparseMap, VoxelMap

FORMAT_VERSION = 1
REACH_TIPS = "point and axis moved backward"
"""How the compiled positions-only path computes its tips (urdfkin.kernels.workspace_reach), recorded in
the parameters: maps made by an earlier formula (the forward product) differ in the rounding of their
tips, so their checkpoints are not resumed."""


@dataclass(frozen=True)
class MapSpec:
    """A map to compute: the chain, the chunk plan, the joint box [lo, hi] (n,), the grid, the
    orientation bins, the task space (None: positions and orientations only, no Jacobians) and
    whether the compiled kernels compute it (a map's bits depend on that choice, nothing else)."""

    chain: object
    plan: ChunkPlan
    lo: tuple
    hi: tuple
    grid: VoxelGrid
    bins: OrientationBins
    space: TaskSpace | None
    compiled: bool

    def skipped_tail(self) -> int:
        """Trailing factors the compiled path skips (:func:`urdfkin.workspace.tail.fixed_tail`): they move
        neither the tip point nor the approach axis, nor (with Jacobians: evaluated at θ = 0) the
        world-aligned Jacobian; 0 on the numpy reference."""
        from urdfkin.workspace.tail import fixed_tail

        return fixed_tail(self.chain, self.bins.axis) if self.compiled else 0

    def skipped_head(self) -> int:
        """Leading factors (0 or 1) the compiled path leaves at θ = 0 for the Jacobian measures
        (:func:`urdfkin.workspace.tail.free_head`; their voxels and bins come from the whole tip); 0
        without Jacobians or on the numpy reference."""
        from urdfkin.workspace.tail import free_head

        if not self.compiled or self.space is None:
            return 0
        return free_head(self.chain) if self.skipped_tail() < len(self.chain.coupling.variable_index) - 1 else 0

    def parameters(self) -> dict:
        """The JSON-ready parameters that decide every bit of the map (compared on --resume)."""
        c, s = self.chain, self.space
        return {
            "format": FORMAT_VERSION, "robot": c.name, "base": c.base, "tip": c.tip,
            "joint_names": list(c.joint_names), "screw_axes": np.asarray(c.screw_axes).tolist(),
            "home": np.asarray(c.home).tolist(), "coupling": [np.asarray(x).tolist() for x in vars(c.coupling).values()],
            "samples": int(self.plan.samples), "chunk_samples": int(self.plan.chunk_samples), "seed": int(self.plan.seed),
            "lower": list(self.lo), "upper": list(self.hi), "voxel": self.grid.voxel, "origin": list(self.grid.origin),
            "shape": list(self.grid.shape), "approach_axis": "xyz"[self.bins.axis], "bands": self.bins.bands,
            "sectors": self.bins.sectors, "manipulability": s is not None,
            "task": None if s is None else s.name, "length_scale": None if s is None else s.length,
            "rank": None if s is None else s.rank,
            "basis": None if s is None or s.basis is None else np.asarray(s.basis).tolist(),
            "compiled": bool(self.compiled), "skipped_tail_factors": self.skipped_tail(),
            "reach_tips": REACH_TIPS if self.compiled and s is None else None,
            "measures_head_at_zero": self.skipped_head() if s is not None else None,
        }

    def parameters_json(self) -> str:
        return json.dumps(self.parameters(), sort_keys=True)


def _kinematics(chain, Q, with_jacobian: bool, compiled: bool, work: dict):
    """Tip poses (k, 4, 4) and space Jacobians (k, 6, n) or None, by the backend the spec names
    (compiled: into buffers kept in ``work``, reused block after block)."""
    if not compiled:
        return chain.fk_reference(Q), (chain.jacobian_reference(Q, "space") if with_jacobian else None)
    k = len(Q)
    if work.get("rows", -1) < k:
        work.update(rows=k, T=np.empty((k, 4, 4)), J=np.empty((k, 6, chain.n)))
    T = chain.fk(Q, out=work["T"][:k], backend="compiled")  # every block size, small last blocks too
    return T, (chain.jacobian(Q, "space", out=work["J"][:k], backend="compiled") if with_jacobian else None)


def _reference_chunk(spec: MapSpec, chunk: int, vmap: VoxelMap, work: dict) -> int:
    """One chunk block by block through poses (k, 4, 4) and Jacobians (k, 6, n): the numpy reference."""
    solves = 0
    for Q in chunk_configurations(spec.plan, chunk, spec.lo, spec.hi, BLOCK_SAMPLES, spec.compiled):
        T, J = _kinematics(spec.chain, Q, spec.space is not None, spec.compiled, work)
        solves += accumulate(vmap, T, J, spec.space, spec.compiled, work)
    return solves


def compute_chunks(spec: MapSpec, chunks, vmap: VoxelMap, after_chunk=None) -> int:
    """Accumulate the samples of ``chunks`` (chunk indices) into ``vmap``; returns Jacobi solves made.

    Compiled: the fused pipeline (:mod:`urdfkin.workspace.fused`); else the numpy reference.
    after_chunk(chunks, samples) is called with the chunks (a list) and their samples whenever they are
    complete in ``vmap``, and only then: after each chunk, or, on the compiled positions-only path,
    which folds its chunks into the map a few at a time (FusedRunner.due), after each fold."""
    work: dict = {}
    solves = 0
    runner = None
    chunks, waiting = list(chunks), []
    if spec.compiled:
        from urdfkin.workspace.fused import FusedRunner

        runner = FusedRunner(spec, vmap, samples=sum(spec.plan.size(c) for c in chunks))
    for i, chunk in enumerate(chunks):
        solves += runner.chunk(chunk) if runner is not None else _reference_chunk(spec, chunk, vmap, work)
        waiting.append(chunk)
        if runner is None or runner.due() or i == len(chunks) - 1:
            if runner is not None:
                runner.fold()
            if after_chunk is not None:
                after_chunk(list(waiting), sum(spec.plan.size(c) for c in waiting))
            waiting.clear()
    return solves


_scratch = threading.local()
_kernel_lock = threading.Lock()
"""One task at a time per process runs the compiled kernels: numba's parallel loops already use every
core, and its default threading layer does not take launches from two threads at once."""


def _scratch_map(spec: MapSpec, run) -> VoxelMap:
    """This thread's scratch map for ``spec`` (one at a time per thread: the previous task's, cleared,
    when on the same grid and bins), holding the best κ⁻¹ of its earlier tasks of ``run`` (see
    :func:`compute_sparse`) and none of any other run."""
    vmap = getattr(_scratch, "map", None)
    if vmap is None or vmap.grid != spec.grid or vmap.bins != spec.bins:
        _scratch.map = None  # drop the other grid's map before making this one
        vmap = _scratch.map = VoxelMap.empty(spec.grid, spec.bins)
    elif getattr(_scratch, "run", None) not in (None, run):
        vmap.best_ic[:] = 0.0  # another run's κ⁻¹
    _scratch.run = run
    return vmap


def drop_scratch() -> None:
    """Free this thread's scratch map (and the κ⁻¹ it holds)."""
    _scratch.map = _scratch.run = None


def compute_sparse(spec: MapSpec, chunks, threads: int | None = None, floor: PruneFloor | None = None,
                   run: str | None = None) -> SparseMap:
    """One Dask task: the chunks' map in sparse form (occupied voxels only), from a per-thread scratch map.

    floor: lower bounds of the merged map's best κ⁻¹ (:meth:`VoxelMap.prune_floor` of the driver's map),
    to prune against. The part's best κ⁻¹ is then max(floor, the chunks' own), which merges into a map
    holding at least the floor exactly as the chunks' own would: the merged map is the same bits.

    run: a token naming the run (one map: :func:`~urdfkin.workspace.dask_driver.run_on_client` makes one
    per call), or None. With a token the scratch map keeps its best κ⁻¹ for the thread's next task of
    the same run, which prunes against them as against a floor — they are κ⁻¹ of this map's own samples
    (of parts returned, or returned again if lost), so the merged map is the same bits — without waiting
    for the driver's merged map to bring them back (a LocalCluster of 2 workers, 10⁸ UR5 samples, tasks
    of 8 chunks: 4.7 M Jacobi solves instead of 7.3 M; the single process makes 3.0 M). A checkpoint
    may then hold, where its chunks reached, the κ⁻¹ of a chunk not yet merged; resuming computes that
    chunk again and a maximum is idempotent, so the finished map is the same bits. Counts,
    manipulability, bits and stats are cleared after every task; with run None the κ⁻¹ too."""
    if threads is not None and spec.compiled:
        import numba

        numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
    vmap = _scratch_map(spec, run)
    try:
        if floor is not None:
            vmap.raise_ic(floor)
        with _kernel_lock:
            solves = compute_chunks(spec, chunks, vmap)
        part = vmap.to_sparse()
        vmap.clear(part.index, keep_ic=run is not None)
        if floor is not None and run is None:
            vmap.clear(floor.index)  # voxels the chunks did not reach hold the floor
    except BaseException:
        vmap.clear()
        _scratch.run = None
        raise
    part.chunks = list(chunks)
    part.solves = solves
    return part
