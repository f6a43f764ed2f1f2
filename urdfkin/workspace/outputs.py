"""The files of a workspace map, each written atomically (temporary file, fsync, rename).

``workspace.npz`` (numpy only: ``np.load(path)``, no pickles). Map arrays are indexed [ix, iy, iz];
voxel [ix, iy, iz] spans ``origin + voxel · ([ix, ix+1) × [iy, iy+1) × [iz, iz+1))`` in the base frame:

===================== ================================================================================
counts                int64 samples whose tip fell in the voxel
origin, voxel, shape  corner of voxel [0, 0, 0] (3,) m, edge length m, grid shape (3,)
manipulability        best Yoshikawa manipulability seen in the voxel (0 where counts = 0); see task
inverse_condition     best σ_rank/σ_1 of the dimensionless task Jacobian (0 where counts = 0)
dexterity             fraction of the orientation bins reached from the voxel
orientation_bits      (ix, iy, iz, W) uint64: bit b of word b // 64 set when bin b was reached
orientation_bins      number of bins; orientation_bands, orientation_sectors, approach_axis ("x"/"y"/"z")
task, length_scale,   the task Jacobian ("pose": rows ω and v/L; "position": v/L), L (m), generic rank
rank                  (manipulability and inverse_condition are absent for ``--reach-only`` maps)
tip_stats             [max |p|, min x, y, z, max x, y, z] of all tip positions (m)
samples, seed,        the run: N, seed, samples per chunk, and the chunks merged (all True when complete)
chunk_samples,
chunks_done
joint_lower/upper     the joint box sampled (n,); joint_names (n,); robot, base, tip
singular_*            singular configurations found (see :mod:`urdfkin.workspace.singularities`)
parameters            JSON of everything that decides the map's bits (compared by ``--resume``)
===================== ================================================================================

``workspace.checkpoint.npz`` holds the same map arrays while a run is under way (completed chunks
only); ``--resume`` continues from it, and it is removed once the outputs are written.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from urdfkin.errors import InvalidInputError

MAP_NPZ, CHECKPOINT_NPZ, SUMMARY_MD, PAGE_HTML = "workspace.npz", "workspace.checkpoint.npz", "workspace.md", "workspace.html"
FIGURE_PNG = "workspace_{plane}.png"


def save_npz(path, arrays: dict) -> None:
    """np.savez of ``arrays`` to ``path``, atomically."""
    from urdfkin.viz.html_export import atomic_file

    with atomic_file(path) as f:
        np.savez(f, **arrays)


def map_arrays(spec, vmap, done: np.ndarray, singular=None) -> dict:
    """Everything workspace.npz holds (see the module docstring); the checkpoint holds the same."""
    chain, bins, space, grid = spec.chain, spec.bins, spec.space, spec.grid
    arrays = vmap.arrays()
    if space is None:
        del arrays["manipulability"], arrays["inverse_condition"]
    arrays.update(
        origin=np.array(grid.origin), voxel=np.float64(grid.voxel), shape=np.array(grid.shape, np.int64),
        orientation_bins=np.int64(bins.count), orientation_bands=np.int64(bins.bands),
        orientation_sectors=np.int64(bins.sectors), approach_axis=np.str_("xyz"[bins.axis]),
        samples=np.int64(spec.plan.samples), seed=np.int64(spec.plan.seed),
        chunk_samples=np.int64(spec.plan.chunk_samples), chunks_done=np.asarray(done, bool),
        joint_lower=np.array(spec.lo), joint_upper=np.array(spec.hi), joint_names=np.array(chain.joint_names, str),
        robot=np.str_(chain.name), base=np.str_(chain.base), tip=np.str_(chain.tip),
        parameters=np.str_(spec.parameters_json()))
    if space is not None:
        arrays.update(task=np.str_(space.name), length_scale=np.float64(space.length), rank=np.int64(space.rank))
    if singular is not None:
        arrays.update(singular.arrays())
    return arrays


def load_partial(path, spec) -> tuple[object, np.ndarray] | None:
    """(VoxelMap, chunks_done) from a checkpoint or map file made with the same parameters as ``spec``;
    None when ``path`` does not exist; InvalidInputError when it was made with other parameters."""
    from urdfkin.workspace.voxelmap import VoxelMap

    path = Path(path)
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            theirs = json.loads(str(data["parameters"]))
            ours = json.loads(spec.parameters_json())
            diff = sorted(k for k in set(ours) | set(theirs) if theirs.get(k) != ours.get(k))  # absent: None
            if diff:
                raise InvalidInputError(f"--resume: {path} was made with other parameters ({', '.join(diff)}); "
                                        "run without --resume to start over")
            arrays = dict(data)
    except (OSError, ValueError, KeyError) as exc:
        if isinstance(exc, InvalidInputError):
            raise
        raise InvalidInputError(f"--resume: {path} is not a readable workspace map ({exc})") from None
    if spec.space is None:
        zeros = np.zeros(spec.grid.shape)
        arrays.setdefault("manipulability", zeros)
        arrays.setdefault("inverse_condition", zeros)
    vmap = VoxelMap.from_arrays(spec.grid, spec.bins, arrays)
    done = np.asarray(arrays["chunks_done"], bool)
    if done.shape != (spec.plan.chunks,):
        raise InvalidInputError(f"--resume: {path} records {done.size} chunks, expected {spec.plan.chunks}")
    return vmap, done


def _f(x, digits: int = 4) -> str:
    return f"{float(x):.{digits}g}"


def markdown(result) -> str:
    """workspace.md: the run, reach, volume, dexterity, manipulability and singularities."""
    spec, vmap, sing = result.spec, result.map, result.singularities
    chain, grid, bins, space = spec.chain, spec.grid, spec.bins, spec.space
    reached = vmap.counts > 0
    nreached = int(reached.sum())
    st = vmap.stats
    flat_axis = [k for k in range(3) if grid.shape[k] == 1]
    if flat_axis:
        measure = f"{nreached * grid.voxel ** 2:.4g} m² (area of the one voxel layer: the arm moves in a plane)"
    else:
        measure = f"{nreached * grid.voxel ** 3:.4g} m³"
    attainable = vmap.attainable_bins
    full = reached & (vmap.reached_bins >= attainable) if attainable else reached & False
    lines = [f"# Workspace of {chain.name}: {chain.base} → {chain.tip}", "",
             f"{spec.plan.samples:,} configurations drawn uniformly in the joint box (seed {spec.plan.seed}, "
             f"{spec.plan.chunks} chunks of {spec.plan.chunk_samples:,}), voxel {grid.voxel:g} m, grid "
             f"{' × '.join(map(str, grid.shape))} from origin ({', '.join(_f(x) for x in grid.origin)}) m, "
             f"{'compiled kernels' if spec.compiled else 'numpy reference'}; {result.seconds:.3g} s "
             f"({spec.plan.samples / max(result.seconds, 1e-9):.3g} samples/s).", "",
             "## Summary", "", "| quantity | value |", "| --- | --- |",
             f"| reach (largest tip distance from the base origin) | {_f(st[0])} m |",
             f"| tip positions | x ∈ [{_f(st[1])}, {_f(st[4])}], y ∈ [{_f(st[2])}, {_f(st[5])}], "
             f"z ∈ [{_f(st[3])}, {_f(st[6])}] m |",
             f"| reached voxels | {nreached:,} of {grid.size:,} |",
             f"| reached volume (reached voxels × voxel size) | {measure} |",
             f"| orientation bins | {bins.count} ({bins.bands} equal-area bands × {bins.sectors} sectors of the tool "
             f"{'xyz'[bins.axis]} axis); reached from some voxel: {attainable} |",
             f"| fully dexterous voxels (every bin reached anywhere is reached there) | "
             f"{int(full.sum()):,} ({100 * full.sum() / max(nreached, 1):.3g} % of reached voxels) |",
             f"| dexterity (fraction of the {bins.count} bins), mean over reached voxels | "
             f"{_f(vmap.dexterity[reached].mean() if nreached else 0)} |"]
    if space is not None:
        unit = "m³" if space.task == 0 else f"m^{space.rank}"
        w, ic = vmap.best_w[reached], vmap.best_ic[reached]
        lines += [f"| best manipulability per voxel: median / max | {_f(np.median(w) if nreached else 0)} / "
                  f"{_f(w.max() if nreached else 0)} {unit} |",
                  f"| best inverse condition number per voxel: median / max | {_f(np.median(ic) if nreached else 0)} / "
                  f"{_f(ic.max() if nreached else 0)} |",
                  "", f"Task Jacobian: **{space.name}** (world-aligned rows "
                  f"{'(ω; v/L)' if space.task == 0 else 'v/L'}, L = {_f(space.length)} m"
                  f"{', projected on the plane the arm moves in' if space.basis is not None else ''}), generic rank "
                  f"{space.rank}. Manipulability: product of the {space.rank} largest singular values in the "
                  "unscaled units (Yoshikawa's √det(J Jᵀ)); inverse condition number: σ_min/σ_max of the "
                  "scaled Jacobian."]
    if sing is not None:
        lines += ["", "## Singularities", "",
                  f"{len(sing.q)} singular configurations (σ_rank/σ_1 < 1e-8) reached from {sing.starts} seeded "
                  "starts by Newton steps on the smallest singular value; *defined by*: the joints whose values make "
                  "the singularity (normal of the singular set); *null motion*: joints moving without moving the tip "
                  "(example); *boundary*: tip on the edge of the reached positions.", "",
                  "| kind | defined by | found | on the boundary | null motion (example) | example q |",
                  "| --- | --- | ---: | ---: | --- | --- |"]
        for row in sing.families():
            q = ", ".join(f"{x:.3f}" for x in row["example"])
            lines.append(f"| {row['kind']} | {row['defined_by'] or '—'} | {row['count']} | {row['boundary']} | "
                         f"{row['null_joints']} | ({q}) |")
    lines += ["", "## Files", ""] + [f"- [{Path(p).name}]({Path(p).name})" for p in result.files if not str(p).endswith(".md")]
    lines += ["", f"Keys of {MAP_NPZ}: " + ", ".join(f"`{k}`" for k in result.keys) + "."]
    return "\n".join(lines) + "\n"
