"""Workspace maps: the planar arms' reachable and dexterous sets by their geometry, exact merges,
restart safety (interrupted and killed runs resumed) and Dask runs equal to single-process ones."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import urdfkin
from urdfkin.chain import Chain
from urdfkin.cli import main
from urdfkin.workspace import outputs, workspace_map
from urdfkin.workspace import compute
from urdfkin.workspace.compute import compute_chunks, compute_sparse
from urdfkin.workspace.run import prepare
from urdfkin.workspace.voxelmap import VoxelMap

MAP_KEYS = ("counts", "manipulability", "inverse_condition", "orientation_bits", "tip_stats", "origin", "voxel")


def planar_2r(l1: float, l2: float) -> Chain:
    """Planar 2R about base z: joint 2 at (l1, 0, 0), tool at (l1 + l2, 0, 0) at rest (v = p × ω)."""
    M = np.eye(4)
    M[0, 3] = l1 + l2
    return Chain([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -l1, 0]], M, lower=[-np.pi] * 2, upper=[np.pi] * 2, name="2r")


def assert_same_map(a: dict, b: dict) -> None:
    for key in MAP_KEYS:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


def npz(path) -> dict:
    with np.load(path, allow_pickle=False) as data:
        return dict(data)


def test_planar_2r_reaches_exactly_its_annulus():
    """|l1 − l2| ≤ r ≤ l1 + l2: every occupied voxel's centre within one voxel of the annulus, and at 10⁶
    samples at least 99 % of the voxels whose centre lies in it occupied."""
    l1, l2, voxel = 1.0, 0.6, 0.05
    result = workspace_map(planar_2r(l1, l2), 10 ** 6, voxel, manipulability=False, singularity_starts=0)
    g, counts = result.map.grid, result.map.counts
    assert g.shape[2] == 1
    r = np.linalg.norm(g.centres(np.arange(g.size))[:, :2], axis=1)
    occupied = counts > 0
    assert np.all(r[occupied] >= abs(l1 - l2) - voxel) and np.all(r[occupied] <= l1 + l2 + voxel)
    inside = (r >= abs(l1 - l2)) & (r <= l1 + l2)
    assert inside.sum() > 2000 and occupied[inside].mean() >= 0.99
    assert counts.sum() == 10 ** 6


def _sector_missing(r_min: float, spread: float, l12: float, l3: float, sector: float) -> bool:
    """Whether a voxel at distance ≥ r_min, seen under the angle ``spread`` from the base, lacks a whole
    sector of tool directions: at distance r the direction u is reachable iff |p − l3 u| ≤ l1 + l2, i.e.
    cos(angle(u, p)) ≥ (r² + l3² − l12²) / (2 r l3), a half-width that shrinks as r grows."""
    c = (r_min ** 2 + l3 ** 2 - l12 ** 2) / (2 * r_min * l3)
    half = np.arccos(np.clip(c, -1, 1))
    return 2 * np.pi - 2 * half - spread >= 2 * sector


def test_planar_3r_is_fully_dexterous_exactly_in_its_inner_disc():
    """planar_3r (links 3.5, 3.5, 2.5, from its screw axes): every tool direction is reachable at the
    points whose wrist circle |p − l3 u| = l3 fits in the 2R annulus [|l1 − l2|, l1 + l2] = [0, 7], i.e. for
    r ≤ l1 + l2 − l3 = 4.5 (tutorial §5 geometry). Voxels inside that disc reach every attainable bin;
    voxels far enough outside miss a whole sector."""
    chain = urdfkin.load("planar_3r")
    axis_points = np.cross(chain.screw_axes[:, :3], chain.screw_axes[:, 3:])[:, :2]  # (0,0), (0,3.5), (0,7)
    l1, l2 = np.linalg.norm(np.diff(axis_points, axis=0), axis=1)
    l3 = float(np.linalg.norm(chain.home[:2, 3] - axis_points[2]))
    assert (l1, l2, l3) == pytest.approx((3.5, 3.5, 2.5))
    inner = l1 + l2 - l3
    voxel = 0.5
    result = workspace_map(chain, 400_000, voxel, manipulability=False, singularity_starts=0, seed=1)
    vmap = result.map
    assert vmap.bins.axis == 0  # the tool x axis (along link 3): a planar arm's z axis never turns
    attainable = vmap.attainable_bins
    assert attainable == vmap.bins.sectors  # the equator band's sectors, no other
    g = vmap.grid
    flat = np.flatnonzero(vmap.counts)
    centre = np.linalg.norm(g.centres(flat)[:, :2], axis=1)
    half_diag = voxel * np.sqrt(2) / 2
    full = vmap.reached_bins[flat] == attainable
    within = centre + half_diag <= inner
    assert within.sum() > 150 and np.all(full[within]), "a voxel inside the dexterous disc misses a direction"
    r_min = np.maximum(centre - half_diag, 1e-9)
    spread = 2 * np.arcsin(np.minimum(half_diag / np.maximum(centre, 1e-9), 1))
    sector = 2 * np.pi / vmap.bins.sectors
    outside = np.array([_sector_missing(r, s, l1 + l2, l3, sector) for r, s in zip(r_min, spread)])
    assert outside.sum() > 100 and not np.any(full[outside]), "a voxel outside the disc reaches every direction"


def test_merging_chunks_in_any_grouping_and_order_is_exact():
    """Counts add, maxima max, bits OR: the map of chunks merged in shuffled groups (as Dask tasks
    return them) equals the one accumulated chunk after chunk, bit for bit (UR5, with κ⁻¹ pruning)."""
    chain = urdfkin.load("ur5", tip="tool0")
    spec = prepare(chain, 60_000, 0.1, chunk_samples=6000, seed=7)
    sequential = VoxelMap.empty(spec.grid, spec.bins)
    compute_chunks(spec, range(spec.plan.chunks), sequential)
    merged = VoxelMap.empty(spec.grid, spec.bins)
    order = np.random.default_rng(0).permutation(spec.plan.chunks)
    for group in (order[:1], order[1:4], order[4:]):
        merged.merge_sparse(compute_sparse(spec, [int(c) for c in group]))
    np.testing.assert_array_equal(merged.cells, sequential.cells)
    np.testing.assert_array_equal(merged.stats, sequential.stats)
    assert np.count_nonzero(sequential.best_ic) > 100


TASK_GROUPS = [[0, 1], [2, 3, 4], [5, 6], [7, 8, 9]]


@pytest.fixture(scope="module")
def ur5_tasks():
    """(spec of 10 UR5 chunks, its map accumulated chunk after chunk)."""
    spec = prepare(urdfkin.load("ur5", tip="tool0"), 60_000, 0.1, chunk_samples=6000, seed=7)
    sequential = VoxelMap.empty(spec.grid, spec.bins)
    compute_chunks(spec, range(spec.plan.chunks), sequential)
    return spec, sequential


def _run_tasks(spec, floor=False, run=None):
    """TASK_GROUPS as Dask tasks on this thread (each sent the merged map's κ⁻¹ floor when ``floor``):
    (merged map, Jacobi solves)."""
    merged, solves = VoxelMap.empty(spec.grid, spec.bins), 0
    for group in TASK_GROUPS:
        bounds = merged.prune_floor() if floor else None
        if floor:
            assert np.all(bounds.ic.astype(float) <= merged.best_ic[bounds.index])
        part = compute_sparse(spec, group, floor=bounds, run=run)
        if run is None:
            assert not np.any(compute._scratch.map.cells), "the floor is left in the task's scratch map"
        merged.merge_sparse(part)
        solves += part.solves
    return merged, solves


def test_tasks_pruning_against_the_merged_map_give_its_bits_with_fewer_solves(ur5_tasks):
    """A Dask task given the merged map's κ⁻¹ floor (as run_on_client sends it) prunes more Jacobi
    solves than one starting from an empty map, and the merged map is the same bits as the map
    accumulated chunk after chunk (UR5)."""
    spec, sequential = ur5_tasks
    with_floor, solves_with_floor = _run_tasks(spec, floor=True)
    plain, solves_plain = _run_tasks(spec)
    np.testing.assert_array_equal(with_floor.cells, sequential.cells)
    np.testing.assert_array_equal(plain.cells, sequential.cells)
    assert solves_with_floor < 0.8 * solves_plain


def test_a_workers_tasks_of_one_run_prune_against_its_own_earlier_kappa_and_give_the_same_bits(ur5_tasks):
    """Tasks of one run (run token) on one thread keep their best κ⁻¹ in the scratch map: later tasks
    make fewer Jacobi solves than from an empty map, the merged map is the sequential one bit for bit,
    and a task of another run (or of none) starts from no κ⁻¹ (UR5)."""
    spec, sequential = ur5_tasks
    _, solves_fresh = _run_tasks(spec)
    kept, solves_kept = _run_tasks(spec, run="run-a")
    scratch = compute._scratch.map
    assert np.any(scratch.best_ic) and not np.any(scratch.counts) and not np.any(scratch.bits)
    np.testing.assert_array_equal(kept.cells, sequential.cells)
    np.testing.assert_array_equal(kept.stats, sequential.stats)
    assert solves_kept < 0.8 * solves_fresh
    other = compute_sparse(spec, TASK_GROUPS[-1], run="run-b")
    assert other.solves == compute_sparse(spec, TASK_GROUPS[-1]).solves  # no κ⁻¹ of run-a


def test_an_interrupted_run_resumes_to_the_uninterrupted_map(tmp_path):
    """Stopped after 3 of 8 chunks (checkpoint after every chunk), then resumed: the same files' maps."""
    chain = urdfkin.load("pincher")
    kwargs = dict(chunk_samples=5000, seed=2, singularity_starts=50, figures=False, page=False)
    whole = workspace_map(chain, 40_000, 0.02, out_dir=tmp_path / "whole", **kwargs)

    def stop_after_three(done, total):
        if done >= 15_000:
            raise KeyboardInterrupt

    part = tmp_path / "part"
    with pytest.raises(KeyboardInterrupt):
        workspace_map(chain, 40_000, 0.02, out_dir=part, progress=stop_after_three, checkpoint_seconds=0, **kwargs)
    assert sorted(p.name for p in part.iterdir()) == [outputs.CHECKPOINT_NPZ]  # nothing half written
    assert npz(part / outputs.CHECKPOINT_NPZ)["chunks_done"].sum() == 3
    resumed = workspace_map(chain, 40_000, 0.02, out_dir=part, resume=True, **kwargs)
    assert resumed.resumed_chunks == 3 and resumed.computed_samples == 25_000
    assert not (part / outputs.CHECKPOINT_NPZ).exists()
    assert_same_map(npz(part / outputs.MAP_NPZ), npz(tmp_path / "whole" / outputs.MAP_NPZ))
    np.testing.assert_array_equal(npz(part / outputs.MAP_NPZ)["singular_q"], whole.singularities.q)


# Chunks of the killed run: enough that it cannot end in the 0.1 s between its first checkpoint and the
# kill (200 chunks, ~0.3 s on a fast machine, once wrote the whole map before the kill and failed the test).
_KILLED_CHUNKS = 2000
_KILLED_RUN = f"""
import sys
import urdfkin
from urdfkin.workspace import workspace_map
workspace_map(urdfkin.load("planar_2r"), {_KILLED_CHUNKS} * 4096, 0.05, out_dir=sys.argv[1], chunk_samples=4096,
              checkpoint_seconds=0, singularity_starts=0, manipulability=False)
"""


def test_a_killed_run_resumes_to_the_uninterrupted_map(tmp_path):
    """SIGKILL in the middle (a real process, no clean-up): the checkpoint on disk is whole, and resuming
    from it gives the uninterrupted map."""
    out = tmp_path / "killed"
    env = dict(os.environ, PYTHONPATH=str(Path(urdfkin.__file__).parents[1]))
    proc = subprocess.Popen([sys.executable, "-c", _KILLED_RUN, str(out)], env=env)
    checkpoint = out / outputs.CHECKPOINT_NPZ
    try:
        deadline = time.monotonic() + 120
        while not checkpoint.exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        time.sleep(0.1)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the run ended before it could be killed"
    assert not (out / outputs.MAP_NPZ).exists()
    done = npz(checkpoint)["chunks_done"]
    assert 0 < done.sum() < done.size
    kwargs = dict(chunk_samples=4096, singularity_starts=0, manipulability=False, figures=False, page=False)
    resumed = workspace_map(urdfkin.load("planar_2r"), _KILLED_CHUNKS * 4096, 0.05, out_dir=out, resume=True, **kwargs)
    assert resumed.resumed_chunks == done.sum()
    whole = workspace_map(urdfkin.load("planar_2r"), _KILLED_CHUNKS * 4096, 0.05, **kwargs)
    np.testing.assert_array_equal(resumed.map.cells, whole.map.cells)
    written = npz(out / outputs.MAP_NPZ)
    for key, value in whole.map.arrays().items():
        if key in written:  # positions and orientations only: no manipulability arrays in the file
            np.testing.assert_array_equal(written[key], value, err_msg=key)
    assert "manipulability" not in written


def test_workers_2_on_a_local_cluster_equals_the_single_process_map(tmp_path, capsys):
    """`urdfkin workspace --workers 2` (a real LocalCluster of two processes) writes the same map as
    the same command in this process, bit for bit."""
    args = ["workspace", "planar_3r", "--samples", "2500000", "--voxel", "0.5", "--quiet", "--singularity-starts", "20"]
    assert main(args + ["--out", str(tmp_path / "single")]) == 0
    assert main(args + ["--out", str(tmp_path / "dask"), "--workers", "2"]) == 0
    single, dask = npz(tmp_path / "single" / outputs.MAP_NPZ), npz(tmp_path / "dask" / outputs.MAP_NPZ)
    assert single["chunks_done"].size == 3  # 2.5e6 samples: three chunks of 2^20
    assert_same_map(single, dask)
    np.testing.assert_array_equal(single["dexterity"], dask["dexterity"])
    capsys.readouterr()


def test_an_existing_scheduler_gives_the_single_process_map():
    """client= of a running scheduler (here an in-process one) gives the single-process map."""
    import distributed
    chain = urdfkin.load("pincher")
    kwargs = dict(chunk_samples=4000, seed=5, singularity_starts=0)
    single = workspace_map(chain, 20_000, 0.02, **kwargs)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = workspace_map(chain, 20_000, 0.02, client=client, **kwargs)
    np.testing.assert_array_equal(remote.map.cells, single.map.cells)
    np.testing.assert_array_equal(remote.map.stats, single.map.stats)


def test_dask_tasks_share_the_chunks_out_evenly():
    """Tasks cover every chunk once, in order; sizes within one chunk of each other, largest first;
    their number a multiple of the worker threads while there are chunks enough."""
    from urdfkin.workspace.dask_driver import MAX_CHUNKS_PER_TASK, MAX_REACH_CHUNKS_PER_TASK, task_groups

    for most in (MAX_CHUNKS_PER_TASK, MAX_REACH_CHUNKS_PER_TASK):
        for chunks, slots in ((10, 2), (96, 2), (3, 2), (1, 4), (2500, 8), (7, 3)):
            groups = task_groups(list(range(chunks)), slots, most)
            assert [c for g in groups for c in g] == list(range(chunks))
            sizes = [len(g) for g in groups]
            assert max(sizes) - min(sizes) <= 1 and sizes == sorted(sizes, reverse=True) and max(sizes) <= most
            assert len(groups) % slots == 0 or len(groups) == chunks
    assert [len(g) for g in task_groups(list(range(96)), 2, 16)] == [16] * 6  # 10⁸ samples, positions only
    assert task_groups([], 2) == []
