"""`workspace_map`: sample, accumulate (in this process or on Dask), checkpoint, find singularities,
write the outputs.

    from urdfkin.workspace import workspace_map
    result = workspace_map(chain, samples=10**8, voxel=0.02, out_dir="ur5-workspace")
    result.map.counts.reshape(result.map.grid.shape)     # [ix, iy, iz]

With ``client=`` (a ``dask.distributed.Client``) the chunks run as Dask tasks; the map is bit-identical to
the single-process one (same chunks, same seeds, exact merge). With ``out_dir`` and
``checkpoint_seconds`` the completed chunks are saved every so often (atomically) to
workspace.checkpoint.npz, and ``resume=True`` continues from there.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from urdfkin.errors import InvalidInputError
from urdfkin.workspace import outputs
from urdfkin.workspace.compute import MapSpec, compute_chunks
from urdfkin.workspace.grid import MAX_VOXELS, make_grid, sample_ranges
from urdfkin.workspace.measures import AXES, DEFAULT_BANDS, DEFAULT_SECTORS, OrientationBins, default_approach, task_space
from urdfkin.workspace.sampling import CHUNK_SAMPLES, ChunkPlan
from urdfkin.workspace.singularities import DEFAULT_STARTS, find_singularities
from urdfkin.workspace.voxelmap import VoxelMap

CHECKPOINT_SECONDS = 30.0
"""Save the completed chunks at most this often (at chunk boundaries); 0: after every chunk."""


@dataclass
class WorkspaceResult:
    """spec (:class:`MapSpec`), map (:class:`VoxelMap`), singularities (or None), files written,
    keys of workspace.npz, seconds of sampling in this run, samples computed in it, chunks taken
    from a checkpoint, Jacobi solves made."""

    spec: MapSpec
    map: VoxelMap
    singularities: object = None
    files: list = field(default_factory=list)
    keys: list = field(default_factory=list)
    seconds: float = 0.0
    computed_samples: int = 0
    resumed_chunks: int = 0
    solves: int = 0


def prepare(chain, samples: int, voxel: float, *, seed: int = 0, approach: str | None = None,
            bands: int = DEFAULT_BANDS, sectors: int = DEFAULT_SECTORS, manipulability: bool = True,
            chunk_samples: int = CHUNK_SAMPLES, compiled: bool | None = None,
            max_voxels: int = MAX_VOXELS) -> MapSpec:
    """Check the inputs and fix everything that decides the map (no file is touched).

    samples: N > 0 configurations; voxel: edge (m); approach: the tool axis ("x", "y", "z") whose
    direction is binned (default: z, or x for planar arms — :func:`~.measures.default_approach`); bands × sectors orientation bins; manipulability: also Jacobians
    (manipulability, inverse condition); compiled: the numba kernels (default: when numba is installed)."""
    if approach is None:
        approach = default_approach(chain)
    if approach not in AXES:
        raise InvalidInputError(f"approach: must be one of x, y, z, got {approach!r}")
    plan = ChunkPlan(samples, chunk_samples, seed)
    lo, hi = sample_ranges(chain)
    grid = make_grid(chain, voxel, lo, hi, max_voxels)
    bins = OrientationBins(AXES.index(approach), bands, sectors)
    if compiled is None:
        from urdfkin.kernels.jit import AVAILABLE as compiled
    space = task_space(chain) if manipulability else None
    return MapSpec(chain, plan, tuple(map(float, lo)), tuple(map(float, hi)), grid, bins, space, bool(compiled))


class _Run:
    """Bookkeeping of one run: the merged map, the chunks it holds, progress and checkpoints."""

    def __init__(self, spec, vmap, done, out_dir, progress, checkpoint_seconds):
        self.spec, self.map, self.done = spec, vmap, done
        self.out_dir, self.progress, self.every = out_dir, progress, checkpoint_seconds
        self.samples_done = sum(spec.plan.size(c) for c in np.flatnonzero(done))
        self.last_save = time.monotonic()

    def chunk_done(self, chunks, samples: int) -> None:
        self.done[chunks] = True
        self.samples_done += samples
        if self.out_dir is not None and time.monotonic() - self.last_save >= self.every and not self.done.all():
            self.save_checkpoint()
        if self.progress is not None:
            self.progress(self.samples_done, self.spec.plan.samples)

    def save_checkpoint(self) -> None:
        outputs.save_npz(self.out_dir / outputs.CHECKPOINT_NPZ, outputs.map_arrays(self.spec, self.map, self.done))
        self.last_save = time.monotonic()


def _check_out_dir(out_dir) -> Path | None:
    if out_dir is None:
        return None
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InvalidInputError(f"out: {out} exists and is not a directory")
    return out


def _start(spec, out, resume: bool):
    """The map and chunks done to start from: a checkpoint or a finished map when resuming, else empty."""
    if resume:
        if out is None:
            raise InvalidInputError("resume: needs an output directory holding the checkpoint")
        for name in (outputs.CHECKPOINT_NPZ, outputs.MAP_NPZ):
            found = outputs.load_partial(out / name, spec)
            if found is not None:
                return found
    return VoxelMap.empty(spec.grid, spec.bins), np.zeros(spec.plan.chunks, dtype=bool)


def workspace_map(chain, samples: int, voxel: float, *, out_dir=None, client=None, resume: bool = False,
                  progress=None, singularity_starts: int = DEFAULT_STARTS, checkpoint_seconds: float = CHECKPOINT_SECONDS,
                  local_threads: int | None = None, figures: bool = True, page: bool = True,
                  **options) -> WorkspaceResult:
    """Compute the workspace map of ``chain`` from ``samples`` configurations on voxels of ``voxel`` m.

    Args:
        chain: a :class:`~urdfkin.chain.Chain` (from :func:`urdfkin.load`: its page shows the URDF).
        out_dir: where workspace.npz, workspace.md, the PNG sections and workspace.html go (None: no files).
        client: a ``dask.distributed.Client`` to run the chunks on, or None (this process).
        resume: continue from the checkpoint (or finished map) in ``out_dir`` made with the same parameters.
        progress: called as progress(samples_done, samples_total) after every chunk (or task).
        singularity_starts: configurations the singularity search starts from (0: no search).
        checkpoint_seconds: save the completed chunks at most this often (0: after every chunk).
        local_threads: numba threads per Dask task (None: the workers' default).
        figures, page: also write the PNG sections and the Meshcat page.
        options: seed, approach, bands, sectors, manipulability, chunk_samples, compiled, max_voxels
            (see :func:`prepare`).

    Raises InvalidInputError (nothing written) for bad arguments, a grid above the voxel cap, or a
    checkpoint made with other parameters.
    """
    spec = prepare(chain, samples, voxel, **options)
    out = _check_out_dir(out_dir)
    if singularity_starts < 0:
        raise InvalidInputError(f"singularity_starts: must be non-negative, got {singularity_starts}")
    vmap, done = _start(spec, out, resume)
    resumed = int(done.sum())
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    run = _Run(spec, vmap, done, out, progress, checkpoint_seconds)
    remaining = [int(c) for c in np.flatnonzero(~done)]
    start_samples = run.samples_done
    t0 = time.perf_counter()
    if client is None:
        solves = compute_chunks(spec, remaining, vmap, after_chunk=run.chunk_done)
    else:
        from urdfkin.workspace.dask_driver import run_on_client

        def on_part(part):
            vmap.merge_sparse(part)
            run.chunk_done(part.chunks, sum(spec.plan.size(c) for c in part.chunks))

        floor = vmap.prune_floor if spec.space is not None else None
        solves = run_on_client(client, spec, remaining, on_part, local_threads, floor)
    seconds = time.perf_counter() - t0
    if progress is not None and not remaining:
        progress(run.samples_done, spec.plan.samples)
    singular = None
    if singularity_starts:
        space = spec.space if spec.space is not None else task_space(chain)
        singular = find_singularities(chain, space, spec.lo, spec.hi, starts=singularity_starts, seed=spec.plan.seed,
                                      vmap=vmap)
    result = WorkspaceResult(spec, vmap, singular, seconds=seconds, computed_samples=run.samples_done - start_samples,
                             resumed_chunks=resumed, solves=solves)
    if out is not None:
        write_outputs(result, out, figures=figures, page=page)
    return result


def write_outputs(result: WorkspaceResult, out: Path, figures: bool = True, page: bool = True) -> list[str]:
    """workspace.npz, the PNG sections, workspace.html and workspace.md into ``out``; then the
    checkpoint is removed. Sets and returns result.files."""
    from urdfkin.viz.html_export import write_atomic

    spec, vmap = result.spec, result.map
    arrays = outputs.map_arrays(spec, vmap, np.ones(spec.plan.chunks, bool), result.singularities)
    result.keys = sorted(arrays)
    files = [out / outputs.MAP_NPZ]
    outputs.save_npz(files[0], arrays)
    if figures:
        from urdfkin.workspace.figures import figure_png, planes_for

        title = f"{spec.chain.name} ({spec.chain.tip})"
        for plane in planes_for(spec.grid):
            path = out / outputs.FIGURE_PNG.format(plane=plane)
            write_atomic(path, [figure_png(vmap, plane, title)])
            files.append(path)
    if page:
        from urdfkin.workspace.page import write_page

        files.append(Path(write_page(spec.chain, vmap, out / outputs.PAGE_HTML).path))
    md = out / outputs.SUMMARY_MD
    result.files = [str(p) for p in files + [md]]
    write_atomic(md, [outputs.markdown(result)])
    (out / outputs.CHECKPOINT_NPZ).unlink(missing_ok=True)
    return result.files
