"""urdfkin.kernels.workspace against its numpy reference (urdfkin.workspace.measures), and the grid's bounds."""

import numpy as np
import pytest

import urdfkin
from urdfkin.chain import Chain
from urdfkin.workspace import grid, measures
from urdfkin.workspace.run import prepare
from urdfkin.workspace.sampling import ChunkPlan, chunk_configurations
from urdfkin.workspace.voxelmap import VoxelMap

from test_workspace_maps import planar_2r

ROBOTS = [("ur5", "tool0"), ("planar_3r", None), ("pincher", None)]


def _maps(chain, samples=30000, voxel_fraction=0.06):
    """The same tip poses and Jacobians accumulated by the compiled kernels and by the numpy reference."""
    lo, hi = grid.reach_box(chain)
    spec = prepare(chain, samples, voxel_fraction * float(np.max(hi - lo)), chunk_samples=10000, seed=3)
    compiled, reference = VoxelMap.empty(spec.grid, spec.bins), VoxelMap.empty(spec.grid, spec.bins)
    for chunk in range(spec.plan.chunks):
        for Q in chunk_configurations(spec.plan, chunk, spec.lo, spec.hi, block=4096):
            T, J = chain.fk(Q), chain.jacobian(Q, "space")
            measures.accumulate(compiled, T, J, spec.space, compiled=True)
            measures.accumulate(reference, T, J, spec.space, compiled=False)
    return spec, compiled, reference


def collinear_2r() -> Chain:
    """Two joints about the same axis (z through the origin), tool 1 m out: rank 1 below the Gram size 2."""
    M = np.eye(4)
    M[0, 3] = 1.0
    return Chain([[0, 0, 1, 0, 0, 0]] * 2, M, lower=[-np.pi] * 2, upper=[np.pi] * 2, name="collinear")


@pytest.mark.parametrize("robot,tip", ROBOTS + [(collinear_2r, None)])
def test_compiled_map_agrees_with_the_numpy_reference(robot, tip):
    chain = robot() if callable(robot) else urdfkin.load(robot, tip=tip)
    spec, compiled, reference = _maps(chain)
    assert compiled.counts.sum() == reference.counts.sum() == spec.plan.samples
    np.testing.assert_array_equal(compiled.counts, reference.counts)  # voxels: the same floor((p − o) / edge)
    np.testing.assert_array_equal(compiled.bits, reference.bits)  # orientation bins: the same pseudo-angles
    reached = compiled.counts > 0
    # Cholesky / Jacobi against singular values: rounding only (relative to the largest value: near a
    # singularity the Gram matrix's eigenvalues lose digits)
    top = reference.best_w.max()
    np.testing.assert_allclose(compiled.best_w[reached], reference.best_w[reached], rtol=1e-9, atol=1e-10 * top)
    np.testing.assert_allclose(compiled.best_ic[reached], reference.best_ic[reached], rtol=1e-8, atol=1e-12)
    np.testing.assert_array_equal(compiled.stats, reference.stats)
    assert np.all(compiled.best_ic <= 1.0) and np.any(compiled.best_ic > 0.05)


def test_a_chain_of_lower_rank_is_measured_on_its_rank():
    """Collinear joints: rank 1, w = σ_1 = |d p / d(θ1 + θ2)| · √2 = √2 m, κ⁻¹ = 1 (one singular value)."""
    space = measures.task_space(collinear_2r())
    assert (space.name, space.size, space.rank) == ("position", 2, 1)
    _, compiled, _ = _maps(collinear_2r(), samples=5000)
    reached = compiled.counts > 0
    np.testing.assert_allclose(compiled.best_w[reached], np.sqrt(2), rtol=1e-12)
    np.testing.assert_allclose(compiled.best_ic[reached], 1.0, rtol=1e-12)


def test_manipulability_matches_yoshikawa_of_the_world_aligned_jacobian():
    """Pose arms: w = √det(J Jᵀ) of the (6, n) world-aligned Jacobian, computed here directly."""
    chain = urdfkin.load("ur5", tip="tool0")
    space = measures.task_space(chain)
    assert (space.name, space.rank, space.basis) == ("pose", 6, None)
    Q = chain.sample(200, np.random.default_rng(0))
    w, ic = measures.manipulability_and_inverse_condition(chain.fk(Q), chain.jacobian(Q, "space"), space)
    J = chain.jacobian(Q, "world_aligned")
    yoshikawa = np.sqrt(np.linalg.det(J @ np.swapaxes(J, 1, 2)))
    np.testing.assert_allclose(w, yoshikawa, rtol=1e-9, atol=1e-10 * yoshikawa.max())
    scaled = np.concatenate([J[:, :3], J[:, 3:] / space.length], axis=1)
    s = np.linalg.svd(scaled, compute_uv=False)
    np.testing.assert_allclose(ic, s[:, -1] / s[:, 0], rtol=1e-12)


def test_planar_arm_is_measured_in_its_plane():
    """planar_2r: position task projected on the xy plane; w = |det J_xy| = l1 l2 |sin θ2| (l1 = l2 = 1)."""
    chain = urdfkin.load("planar_2r")
    space = measures.task_space(chain)
    assert space.name == "position" and space.rank == 2
    np.testing.assert_array_equal(space.basis, np.eye(3)[:, :2])
    Q = chain.sample(100, np.random.default_rng(1))
    w, ic = measures.manipulability_and_inverse_condition(chain.fk(Q), chain.jacobian(Q, "space"), space)
    np.testing.assert_allclose(w, np.abs(np.sin(Q[:, 1])), atol=1e-12)


def test_orientation_bins_are_equal_azimuth_sectors():
    """The pseudo-angle bins equal atan2's sectors (away from their boundaries)."""
    bins = measures.OrientationBins(axis=2, bands=5, sectors=12)
    rng = np.random.default_rng(2)
    a = rng.normal(size=(200000, 3))
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    phi = np.arctan2(a[:, 1], a[:, 0])
    sector = np.floor((phi + np.pi) / (2 * np.pi) * 12)
    band = np.floor((a[:, 2] + 1) / 2 * 5)
    away = np.abs((phi + np.pi) / (2 * np.pi) * 12 - np.round((phi + np.pi) / (2 * np.pi) * 12)) > 1e-9
    got = measures.orientation_bin(a, bins)
    np.testing.assert_array_equal(got[away], (band * 12 + sector)[away])
    counts = np.bincount(got, minlength=60)  # equal areas: uniform directions fill the bins evenly
    assert counts.min() > 0.9 * counts.mean() and counts.max() < 1.1 * counts.mean()  # ±5.8 σ


@pytest.mark.parametrize("robot,tip,tight", [(r, t, True) for r, t in ROBOTS] + [("scara", None, False),
                                                                               ("panda", "panda_hand_tcp", False)])
def test_reach_box_holds_every_tip_position(robot, tip, tight):
    chain = urdfkin.load(robot, tip=tip)
    lo, hi = grid.reach_box(chain)
    P = chain.fk(chain.sample(20000, np.random.default_rng(4)))[:, :3, 3]
    assert np.all(P >= lo) and np.all(P <= hi)
    if tight:  # joints without narrow limits: the samples come within 15 % of the box on every side
        side = float(np.max(hi - lo))
        assert np.all(P.min(axis=0) - lo <= 0.15 * side) and np.all(hi - P.max(axis=0) <= 0.15 * side)


def test_reach_box_of_a_planar_arm_is_flat_and_exact():
    """A 2R arm of links 1 and 0.6 about z: |x|, |y| ≤ 1.6, z = 0 exactly."""
    chain = planar_2r(1.0, 0.6)
    lo, hi = grid.reach_box(chain)
    np.testing.assert_allclose(lo, [-1.6, -1.6, 0.0], atol=1e-8)
    np.testing.assert_allclose(hi, [1.6, 1.6, 0.0], atol=1e-8)
    g = grid.make_grid(chain, 0.1)
    assert g.shape[2] == 1 and g.origin[2] == -0.05  # z = 0 is the centre of the one layer



def test_counter_generator_compiled_equals_numpy_and_does_not_depend_on_blocks():
    """The chunk's stream: the same bits compiled (any block size) and in numpy; uniform in the box."""
    plan = ChunkPlan(300_000, 200_000, seed=11)
    lo, hi = np.array([-np.pi, 0.0, -2.0]), np.array([np.pi, 0.5, 2.0])
    compiled = np.concatenate([q.copy() for q in chunk_configurations(plan, 1, lo, hi, block=7777, compiled=True)])
    reference = np.concatenate(list(chunk_configurations(plan, 1, lo, hi, block=100_000, compiled=False)))
    np.testing.assert_array_equal(compiled, reference)
    assert compiled.shape == (100_000, 3) and np.all(compiled >= lo) and np.all(compiled < hi)
    u = (compiled - lo) / (hi - lo)
    np.testing.assert_allclose(u.mean(axis=0), 0.5, atol=0.005)  # ±5.5 σ
    np.testing.assert_allclose(u.var(axis=0), 1 / 12, atol=0.002)
    assert abs(np.corrcoef(u[:-1, 0], u[1:, 0])[0, 1]) < 0.02 and abs(np.corrcoef(u[:, 0], u[:, 1])[0, 1]) < 0.02
    other = np.concatenate(list(chunk_configurations(plan, 0, lo, hi)))[:1000]  # chunks differ
    assert not np.any(np.all(other == compiled[:1000], axis=1))


def test_fused_pipeline_equals_the_unfused_kernels_bit_for_bit(monkeypatch):
    """compute_chunks (sample → FK → codes in one kernel, no poses kept) gives the map of the unfused
    path (counter_rng.uniform_box → Chain.fk / Chain.jacobian → workspace.sample_values and scatter). With
    Jacobians the fused path measures at q1 = 0 and q6 = 0 (UR5's first joint turns the whole arm, its
    last one about tool0's z through its origin: neither changes the singular values, test below) and
    takes voxels and bins from the whole tip: bit for bit the unfused measures at those configurations
    scattered at the tips with q1 as drawn (only a sample at a boundary could change voxel or bin, and
    at this size none does). Positions only, its tips (moved backward: kernels.workspace_reach) round
    differently, likewise. Against the full chain (every joint as drawn): the same voxels and bins, and
    measures equal to rounding."""
    from urdfkin.kernels import workspace as K
    from urdfkin.kernels import workspace_measures as KM
    from urdfkin.workspace import fused as fused_module
    from urdfkin.workspace.compute import compute_chunks
    from urdfkin.workspace.sampling import BLOCK_SAMPLES

    chain = urdfkin.load("ur5", tip="tool0")
    for manipulability in (False, True):
        spec = prepare(chain, 150_000, 0.05, manipulability=manipulability, chunk_samples=70_000, seed=3)
        fused = VoxelMap.empty(spec.grid, spec.bins)
        fused_solves = compute_chunks(spec, range(spec.plan.chunks), fused)
        kept = chain.n - spec.skipped_tail()
        assert kept == 5 and spec.skipped_head() == (1 if manipulability else 0)
        head = Chain(chain.screw_axes[:kept], chain.home, lower=chain.lower[:kept], upper=chain.upper[:kept])
        unfused, full = VoxelMap.empty(spec.grid, spec.bins), VoxelMap.empty(spec.grid, spec.bins)
        g, bins = spec.grid, spec.bins
        for chunk in range(spec.plan.chunks):
            for Q in chunk_configurations(spec.plan, chunk, spec.lo, spec.hi, BLOCK_SAMPLES, compiled=True):
                T = head.fk(Q[:, :kept], backend="compiled")
                if manipulability:  # every κ⁻¹ solved (no best to prune against): the same maxima
                    Q0 = Q.copy()
                    Q0[:, 0] = Q0[:, kept:] = 0.0
                    T0, J0 = chain.fk(Q0, backend="compiled"), chain.jacobian(Q0, "space", backend="compiled")
                    k = len(Q)
                    flat, w, ic = np.empty(k, np.int64), np.empty(k), np.empty(k)
                    KM.sample_values(T0, J0, np.asarray(g.origin), 1.0 / g.voxel, np.asarray(g.shape), 0,
                                     np.empty((0, 0)), 1.0 / spec.space.length, spec.space.w_factor, 6,
                                     VoxelMap.empty(g, bins).best_ic, flat, w, ic)  # zeros, strided as a map's
                    assert ic.min() >= 0.0
                    flat = measures.voxel_index(T[:, :3, 3], g)
                    K.scatter(T, flat, np.asarray(g.origin), 1.0 / g.voxel, np.asarray(g.shape), bins.axis, bins.bands,
                              bins.band_scale, bins.sector_bounds, w, ic, 1, unfused.counts, unfused.best_w,
                              unfused.best_ic, unfused.bits, unfused.stats)
                else:
                    measures.accumulate(unfused, T, None, spec.space, True)
                J_full = chain.jacobian(Q, "space", backend="compiled") if manipulability else None
                measures.accumulate(full, chain.fk(Q, backend="compiled"), J_full, spec.space, True)
        np.testing.assert_array_equal(fused.cells, unfused.cells)
        np.testing.assert_allclose(fused.stats, unfused.stats, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(fused.counts, full.counts)
        np.testing.assert_array_equal(fused.bits, full.bits)
        reached = full.counts > 0  # rounding only (near a singularity relative to the largest value)
        top = full.best_w.max()
        np.testing.assert_allclose(fused.best_w[reached], full.best_w[reached], rtol=1e-9, atol=1e-10 * top)
        np.testing.assert_allclose(fused.best_ic[reached], full.best_ic[reached], rtol=1e-8, atol=1e-12)
        np.testing.assert_allclose(fused.stats, full.stats, rtol=0, atol=1e-12)
        assert fused.counts.sum() == spec.plan.samples
        assert (fused_solves > 1000) == manipulability
        if not manipulability:  # the compact accumulator folded after every chunk, not only at the end
            np.testing.assert_array_equal(fused.cells, full.cells)
            monkeypatch.setattr(fused_module, "FOLD_PER_VOXEL", 0)
            folded, reported = VoxelMap.empty(spec.grid, spec.bins), []
            compute_chunks(spec, range(spec.plan.chunks), folded, after_chunk=lambda c, k: reported.append((c, k)))
            np.testing.assert_array_equal(folded.cells, unfused.cells)
            assert reported == [([0], 70_000), ([1], 70_000), ([2], 10_000)]


def test_measures_do_not_depend_on_the_first_joint_nor_on_a_last_joint_about_the_tip():
    """Pinocchio's world-aligned Jacobian (LOCAL_WORLD_ALIGNED) at random q: turning joint 1 rotates it
    rigidly, J(q) = diag(R1, R1) J(q with q1 = 0) (R1: the rotation about joint 1's axis by q1), so the
    task Jacobian's singular values (w, κ⁻¹) are those at q1 = 0; UR5's last joint (about tool0's z
    through its origin) does not change it at all. The map's task rows scale v by one length L."""
    import pinocchio as pin

    from test_ik_robots import robot
    from urdfkin.lie import so3

    for name in ("ur5", "panda"):
        r = robot(name)
        space = measures.task_space(r.chain)
        for q in r.chain.sample(20, np.random.default_rng(8)):
            q0 = q.copy()
            q0[0] = 0.0
            J, J0 = r.pin_jacobian(q, pin.LOCAL_WORLD_ALIGNED), r.pin_jacobian(q0, pin.LOCAL_WORLD_ALIGNED)
            R1 = so3.exp(r.chain.screw_axes[0, :3] * q[0])
            np.testing.assert_allclose(J[:3], R1 @ J0[:3], atol=1e-12)
            np.testing.assert_allclose(J[3:], R1 @ J0[3:], atol=1e-12)
            scale = np.r_[np.ones(3), np.full(3, 1.0 / space.length)][:, None]
            s, s0 = np.linalg.svd(scale * J, compute_uv=False), np.linalg.svd(scale * J0, compute_uv=False)
            np.testing.assert_allclose(s, s0, rtol=1e-10, atol=1e-12)
            if name == "ur5":
                q6 = q.copy()
                q6[5] = 0.0
                np.testing.assert_allclose(r.pin_jacobian(q6, pin.LOCAL_WORLD_ALIGNED), J, atol=1e-12)


BOUNDARY = 1e-12
"""m (and unit-vector components): tips this close to a voxel face or bin boundary may fall on either
side of it by rounding (~1e-16 here)."""


@pytest.mark.parametrize("robot,tip", [("ur5", "tool0"), ("panda", "panda_hand"), ("pincher", None)])
def test_positions_only_codes_are_those_of_the_fk_kernel_up_to_boundary_samples(robot, tip):
    """reach_codes (tip point and approach axis moved backward through the factors) gives each sample the
    voxel and orientation bin of Chain.fk's tip pose (full chain, the unfused counter_rng.uniform_box
    configurations), except possibly samples within BOUNDARY of a voxel face or bin boundary, which must
    be rare."""
    from urdfkin.kernels import counter_rng
    from urdfkin.kernels.fk import BLOCK
    from urdfkin.kernels.workspace_fused import BIN_BITS, STATS_COLUMNS, part_bounds
    from urdfkin.kernels.workspace_reach import reach_codes
    from urdfkin.workspace.sampling import chunk_key
    from urdfkin.workspace.tail import drawn_variables

    chain = urdfkin.load(robot, tip=tip)
    k = 200_000
    box_lo, box_hi = grid.reach_box(chain)
    spec = prepare(chain, k, 0.01 * float(np.max(box_hi - box_lo)), manipulability=False, chunk_samples=k, seed=5)
    g, bins = spec.grid, spec.bins
    coef = np.ascontiguousarray(chain.packed)
    factors = chain.screw_axes.shape[0] - spec.skipped_tail()
    lo = np.asarray(spec.lo, float)
    span = np.asarray(spec.hi, float) - lo
    key = np.uint64(chunk_key(5, 0))
    codes, nb = np.empty(k, np.int64), -(-k // BLOCK)
    splits, stats = np.empty((nb, 2), np.int64), np.empty((nb, STATS_COLUMNS))
    bad = reach_codes(coef, factors, drawn_variables(chain, factors), key, 0, lo, span, np.asarray(g.origin, float),
                      1.0 / g.voxel, np.asarray(g.shape, np.int64), bins.axis, bins.bands, bins.band_scale,
                      np.ascontiguousarray(bins.sector_bounds), part_bounds(g.size, 1), 2, codes, splits, stats)
    assert bad == 0  # one part: the codes stay in sample order
    Q = np.empty((k, len(lo)))
    counter_rng.uniform_box(key, 0, lo, span, Q)
    T = chain.fk(Q, backend="compiled")
    p, a = T[:, :3, 3], T[:, :3, bins.axis]
    voxel_moved = (codes >> BIN_BITS) != measures.voxel_index(p, g)
    bin_moved = (codes & ((1 << BIN_BITS) - 1)) != measures.orientation_bin(a, bins)
    # distance to the nearest voxel face (m), band edge (in a_z) and sector edge (in pseudo-angle)
    u = (p - np.asarray(g.origin)) / g.voxel
    face = np.min(np.abs(u - np.round(u)), axis=1) * g.voxel
    z = (a[:, 2] + 1.0) * bins.band_scale
    band_edge = np.abs(z - np.round(z)) / bins.band_scale
    psi = measures.pseudo_angle(a[:, 0], a[:, 1])
    sector_edge = np.min(np.abs(psi[:, None] - np.asarray(bins.sector_bounds)[None, :]), axis=1, initial=np.inf)
    assert np.all(face[voxel_moved] < BOUNDARY)
    assert np.all(np.minimum(band_edge, sector_edge)[bin_moved] < BOUNDARY)
    assert np.count_nonzero(voxel_moved | bin_moved) <= 2  # of 200,000 (rounding ~1e-16 m: ~1e-9 expected)
    np.testing.assert_allclose(np.sqrt(stats[:, 0].max()), np.linalg.norm(p, axis=1).max(), rtol=1e-13)
    np.testing.assert_allclose(stats[:, 1:4].min(axis=0), p.min(axis=0), rtol=0, atol=1e-12)
    np.testing.assert_allclose(stats[:, 4:].max(axis=0), p.max(axis=0), rtol=0, atol=1e-12)


def test_only_trailing_joints_fixing_tip_and_approach_are_skipped():
    """UR5's last joint turns about tool0's z through its origin: skipped for the z approach, not for x
    (it turns x), with Jacobians too; planar 3R's last joint carries its tool 1 m out: kept; a
    second joint about the same axis as the last is skipped too, one moved 1e-6 m off it is not."""
    from urdfkin.workspace.tail import fixed_tail

    ur5 = urdfkin.load("ur5", tip="tool0")
    assert prepare(ur5, 10, 0.05, manipulability=False).skipped_tail() == 1
    assert prepare(ur5, 10, 0.05, manipulability=True).skipped_tail() == 1
    assert prepare(ur5, 10, 0.05, manipulability=False, approach="x").skipped_tail() == 0
    planar = urdfkin.load("planar_3r")
    assert prepare(planar, 10, 0.05, manipulability=False).skipped_tail() == 0
    M = np.eye(4)
    M[:3, 3] = [1.0, 0.0, 0.5]
    axis = [0.0, 0.0, 1.0, 0.0, -1.0, 0.0]  # z through (1, 0, ·): v = −ω × (1, 0, 0)
    off = [0.0, 0.0, 1.0, 0.0, -1.0 - 1e-6, 0.0]
    base = [0.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    assert fixed_tail(Chain([base, axis, axis], M), 2) == 2
    assert fixed_tail(Chain([base, off, axis], M), 2) == 1
    assert fixed_tail(Chain([base, axis, off], M), 2) == 0


def test_lockstep_jacobi_gives_each_matrix_its_own_eigenvalues():
    """The Jacobi solve across matrices: each matrix's eigenvalues as _eigenvalues finds them alone
    (bit for bit, so a sample's κ⁻¹ does not depend on the samples solved with it) and as numpy's eigvalsh."""
    from urdfkin.kernels import workspace_jacobi as K

    rng = np.random.default_rng(5)
    B = rng.normal(size=(40, 6, 6))
    B[3, :, 5] = B[3, :, 4]  # a singular one
    G = B @ np.swapaxes(B, 1, 2)
    G[7] = np.diag([3.0, 2.0, 1.0, 1.0, 0.5, 0.25])  # already diagonal: no rotation at all
    soa = np.ascontiguousarray(np.moveaxis(G, 0, -1))
    active, off, diag = np.empty(40, np.bool_), np.empty(40), np.empty(40)
    K._eigenvalues_soa(soa, 6, 40, active, off, diag, np.empty((3, 40)))
    together = np.sort(np.diagonal(soa, axis1=0, axis2=1), axis=1)[:, ::-1]
    alone = np.empty((40, 6))
    for b in range(40):
        K._eigenvalues(G[b].copy(), 6, np.empty((6, 6)), alone[b])
    np.testing.assert_array_equal(together, alone)
    reference = np.linalg.eigvalsh(G)[:, ::-1]
    np.testing.assert_allclose(together, reference, rtol=1e-12, atol=1e-12 * np.abs(reference).max())


def _gram_soa(rng, count):
    """count Gram matrices B Bᵀ (6 × 6) with singular values from 1 down to 1e-1 … 1e-7 (near-singular
    ones too), as (count, 6, 6) and in the kernels' (6, 6, count) layout, and their eigenvalues (numpy)."""
    U = np.linalg.qr(rng.normal(size=(count, 6, 6)))[0]
    V = np.linalg.qr(rng.normal(size=(count, 6, 6)))[0]
    sv = 10.0 ** -rng.uniform(0.0, np.repeat([1.0, 3.0, 7.0], count // 3 + 1)[:count, None], size=(count, 6))
    sv[:, 0] = 1.0
    B = U @ (sv[:, :, None] * V)
    G = B @ np.swapaxes(B, 1, 2)
    return G, np.ascontiguousarray(np.moveaxis(G, 0, -1)), np.linalg.eigvalsh(G)


def test_both_tiers_of_the_inverse_condition_bound_are_never_below_the_exact_value():
    """Tier 1 (l₁ = 1 / max (G⁻¹)_jj over the last INVERSE_DIAGONAL_ROWS j, h₁ = ‖G e_t‖² / G_tt) and tier 2 (Rayleigh quotients) against numpy:
    l ≥ λ_min, h ≤ λ_max, so a sample is pruned only where its κ⁻¹ is below its voxel's best; and the
    bounds are tight enough to prune most samples whose best is 1.5 × their κ⁻¹."""
    from urdfkin.kernels import workspace_measures as K

    m = K.SOA
    G, soa, ev = _gram_soa(np.random.default_rng(11), m)
    exact = np.sqrt(ev[:, 0] / ev[:, -1])
    L, inv, z = np.zeros((6, 6, m)), np.empty((6, m)), np.empty((6, m))
    low, high, acc, top = np.empty(m), np.empty(m), np.empty(m), np.empty(m)
    ok, starts, keep = np.empty(m, np.bool_), np.empty(m, np.int64), np.empty(m, np.int64)
    K._cholesky(soa, 6, m, L, inv, low, high, ok)
    assert ok.all()
    K._inverse_diagonal(L, inv, 6, m, z, acc, low, starts)
    K._column_bound(soa, 6, m, acc, top, high)
    inverse_diagonal = np.diagonal(np.linalg.inv(G), axis1=1, axis2=2)
    fair = ev[:, 0] > 1e-8 * ev[:, -1]  # where numpy's inverse has ≥ 6 digits
    assert 20 < fair.sum() < m
    last = 6 - K.INVERSE_DIAGONAL_ROWS
    assert last > 0  # a bound from some of the entries, not all
    np.testing.assert_allclose(low[fair], 1.0 / inverse_diagonal[fair, last:].max(axis=1), rtol=1e-6)
    np.testing.assert_array_equal(starts[fair], last + inverse_diagonal[fair, last:].argmax(axis=1))
    t = np.diagonal(G, axis1=1, axis2=2).argmax(axis=1)
    column = G[np.arange(m), :, t]
    np.testing.assert_allclose(high, (column ** 2).sum(axis=1) / G[np.arange(m), t, t], rtol=1e-12)
    rounding = 1e-15 * ev[:, -1]  # eigvalsh's own error
    assert np.all(low >= ev[:, 0] - rounding) and np.all(high <= ev[:, -1] * (1 + 1e-12))
    for factor, pruned_at_least in ((1.0, 0), (1.5, m // 2)):
        bests = np.minimum(exact * factor, 1.0)
        tier1 = np.ones(m, np.bool_) if factor == 1.0 else ok.copy()
        need = K._to_solve(m, tier1, low.copy(), high.copy(), bests, keep)
        first = keep[:need].copy()
        ok2 = np.empty(m, np.bool_)
        kept = K._refine(soa[:, :, first].copy(), 6, need, bests[first].copy(), starts[first].copy(), L.copy(),
                         inv.copy(), z.copy(), np.empty((6, m)), np.empty(m), np.empty(m), ok2, keep)
        survivors = first[keep[:kept]]
        must = np.flatnonzero((bests < K.PRUNE_FLOOR) | (exact + K.PRUNE_MARGIN >= bests))
        assert set(must) <= set(survivors)
        assert m - len(survivors) >= pruned_at_least
