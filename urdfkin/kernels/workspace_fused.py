"""The fused per-block pipeline of a workspace map: sample → FK (→ Jacobian measures) → voxel and
orientation bin, without materialising poses or Jacobians for the whole block.

``reach_codes`` (positions only: :mod:`urdfkin.kernels.workspace_reach`) / :func:`measure_codes` run over
the ``k`` consecutive samples ``first … first + k − 1`` of a chunk's counter stream
(:mod:`urdfkin.kernels.counter_rng`), BLOCK (the FK block of :mod:`urdfkin.kernels.fk`) samples at a
time per thread. Each FK block draws its configurations into a small (BLOCK, n) buffer, runs the block
functions of :mod:`urdfkin.kernels.fk` (the one compiled FK: ``_load_angles`` and the tip point and
axis moved backward, or ``space_columns_block`` / ``tip_rows_block``) and reduces the block at once,
while it is in L1, to one int64 **code** per sample,

    code = (flat voxel index << BIN_BITS) | orientation bin      (bins < 2**BIN_BITS = 512),

plus (measure_codes) its manipulability w and κ⁻¹ (or −1: pruned) from
:func:`urdfkin.kernels.workspace_measures.block_measures_soa` (straight from fk's block arrays), and the block's
tip statistics. The κ⁻¹ that pass the first tier of the bound are queued per thread (their Gram
matrices and places in the output) and, up to QUEUE at a time, go through its second tier and the
exact Jacobi solve in lockstep, not one SOA block's ~10–40 at a time. :func:`scatter_codes` then adds the codes to the map, in parallel over disjoint voxel ranges (exact operations: counts add,
maxima max, bits OR), so the map is the same whatever the threads, blocks or chunk grouping.

Every sample's code, w and κ⁻¹ depend on that sample alone (its configuration and, for pruning, the
map's best κ⁻¹ before the call, which only decides whether an exact value or −1 is written): the same
bits as the unfused path (counter_rng.uniform_box → fk_batch / jacobian_batch → workspace.sample_values
and workspace.scatter) with Jacobians, and positions only the same voxels and bins but for samples
within rounding of a boundary, which tests/test_workspace_kernels.py checks.
"""

from __future__ import annotations

import math

import numpy as np

from urdfkin.kernels.counter_rng import uniform_rows
from urdfkin.kernels.fk import BLOCK, JACOBIAN_WORK_ROWS, ROW_TIP, head_tips_block, space_columns_block, tip_rows_block
from urdfkin.kernels.jit import FASTMATH, njit, prange
from urdfkin.kernels.workspace import add_sample
from urdfkin.kernels.workspace_measures import QUEUE, SOA, block_measures_soa, enqueue, flush, gram_size, \
    measure_work, queue_work, relocate

__all__ = ["BIN_BITS", "STATS_COLUMNS", "part_bounds", "measure_codes", "scatter_codes", "scatter_compact",
           "fold_compact", "reduce_stats"]

BIN_BITS = 9
"""Bits of the orientation bin in a code (MAX_ORIENTATION_BINS = 512 of urdfkin.workspace.measures)."""
BIN_MASK = (1 << BIN_BITS) - 1
STATS_COLUMNS = 7
"""Per FK block: [max |p|², min x, y, z, max x, y, z] of its tip positions."""


def part_bounds(voxels: int, parts: int) -> np.ndarray:
    """Code boundaries (parts + 1,) int64 of ``parts`` equal ranges of the ``voxels`` flat indices."""
    return np.array([(p * voxels // parts) << BIN_BITS for p in range(parts + 1)], dtype=np.int64)


@njit(cache=True, error_model="numpy")
def _block_codes(X, cnt, origin, inv_voxel, shape, bands, band_scale, bounds, codes, st):
    """codes[b] ← (voxel << BIN_BITS) | orientation bin of the tips X (6, ≥ cnt) (positions; approach
    directions), the formulas of urdfkin.kernels.workspace._voxel / _orientation in loops across the
    block; st (STATS_COLUMNS,) ← the block's tip statistics."""
    p0, p1, p2, a0, a1, a2 = X[0], X[1], X[2], X[3], X[4], X[5]
    o0, o1, o2 = origin[0], origin[1], origin[2]
    n0, n1, n2 = shape[0] - 1, shape[1] - 1, shape[2] - 1
    s1, s2 = shape[1], shape[2]
    last = bounds.shape[0]  # sectors − 1
    for b in range(cnt):  # voxel and band: branch-free, vectorised
        ix = min(max(int(math.floor((p0[b] - o0) * inv_voxel)), 0), n0)
        iy = min(max(int(math.floor((p1[b] - o1) * inv_voxel)), 0), n1)
        iz = min(max(int(math.floor((p2[b] - o2) * inv_voxel)), 0), n2)
        band = min(max(int(math.floor((a2[b] + 1.0) * band_scale)), 0), bands - 1)
        x, y = a0[b], a1[b]
        den = abs(x) + abs(y)
        d = y / den if den != 0.0 else 0.0
        X[6, b] = d if x >= 0.0 else (2.0 - d if y >= 0.0 else -2.0 - d)
        codes[b] = (((ix * s1 + iy) * s2 + iz) << BIN_BITS) | (band * (last + 1))
    for s in range(last):  # the sector: the boundaries at or below ψ (increasing), counted across the block
        edge = bounds[s]
        for b in range(cnt):
            codes[b] += np.int64(X[6, b] >= edge)
    r, x0, y0, z0, x1, y1, z1 = st[0], st[1], st[2], st[3], st[4], st[5], st[6]
    for b in range(cnt):
        r = max(r, p0[b] * p0[b] + p1[b] * p1[b] + p2[b] * p2[b])
        x0, y0, z0 = min(x0, p0[b]), min(y0, p1[b]), min(z0, p2[b])
        x1, y1, z1 = max(x1, p0[b]), max(y1, p1[b]), max(z1, p2[b])
    st[0], st[1], st[2], st[3], st[4], st[5], st[6] = r, x0, y0, z0, x1, y1, z1


@njit(cache=True)
def _empty_stats(st):
    st[0] = 0.0
    for c in range(1, 4):
        st[c] = np.inf
        st[c + 3] = -np.inf


@njit(cache=True)
def reduce_stats(blocks, stats):
    """stats (7,) ← merged with the per-block rows (nblocks, STATS_COLUMNS) (max |p| from max |p|²)."""
    for r in range(blocks.shape[0]):
        stats[0] = max(stats[0], math.sqrt(blocks[r, 0]))
        for c in range(1, 4):
            stats[c] = min(stats[c], blocks[r, c])
            stats[c + 3] = max(stats[c + 3], blocks[r, c + 3])


@njit(cache=True, inline="always")
def _part(c, part_bounds):
    """The part of code c: the inner boundaries part_bounds[1 … parts − 1] at or below it (branch-free)."""
    p = 0
    for q in range(1, part_bounds.shape[0] - 1):
        p += np.int64(c >= part_bounds[q])
    return p


@njit(cache=True)
def _place(local, wl, icl, cnt, part_bounds, st0, codes, w, ic, where, split, at):
    """Block-local codes (and w, κ⁻¹ if w has rows) → codes[st0 …] grouped by part (part p: codes in
    [part_bounds[p], part_bounds[p + 1])), split (parts + 1,) ← the absolute starts of the groups;
    where[b] ← the place of sample b (if w has rows); at (≥ parts,) int64: work."""
    parts = part_bounds.shape[0] - 1
    with_jacobian = w.shape[0] > 0
    for p in range(parts + 1):
        split[p] = 0
    for b in range(cnt):
        split[_part(local[b], part_bounds) + 1] += 1
    split[0] = st0
    for p in range(parts):
        split[p + 1] += split[p]
    for p in range(parts):
        at[p] = split[p]
    for b in range(cnt):
        c = local[b]
        p = _part(c, part_bounds)
        i = at[p]
        at[p] = i + 1
        codes[i] = c
        if with_jacobian:
            w[i] = wl[b]
            ic[i] = icl[b]
            where[b] = i


@njit(cache=True, parallel=True)
def measure_codes(coef, head, factors, key, first, lo, span, origin, inv_voxel, shape, axis, bands, band_scale,
                  bounds, part_bounds, threads, task, basis, inv_scale, w_factor, rank, best_ic, codes, w, ic, splits,
                  block_stats) -> int:
    """:func:`reach_codes` with the Jacobian measures: also w and ic (k,), placed as the codes, of each sample, as
    urdfkin.kernels.workspace_measures.sample_values computes them from its tip pose and space Jacobian with the
    factors before ``head`` (0 or 1) and from ``factors`` on at θ = 0, its voxel and bin from its tip with them
    as drawn (urdfkin.kernels.fk.space_columns_block, head_tips_block) (task, basis (r, d) or (0, 0), inv_scale,
    w_factor, rank: the task space; best_ic (V,): the map's best κ⁻¹ so far, read only, for pruning: ic = −1
    where the sample cannot beat it). Returns the FK blocks holding a non-finite angle."""
    k = codes.shape[0]
    n = lo.shape[0]
    nblocks = (k + BLOCK - 1) // BLOCK
    threads = max(1, min(threads, nblocks))
    bad = np.zeros(threads, np.int64)
    for t in prange(threads):  # work arrays once per thread (no allocation per block)
        QT = np.empty((n, BLOCK))
        W = np.empty((JACOBIAN_WORK_ROWS, BLOCK))
        Jb = np.empty((6 * n, BLOCK))
        X = np.empty((7, BLOCK))
        local = np.empty(BLOCK, np.int64)
        flat = np.empty(BLOCK, np.int64)
        wl = np.empty(BLOCK)
        icl = np.empty(BLOCK)
        at = np.empty(part_bounds.shape[0], np.int64)
        work = measure_work(n)
        where = np.empty(BLOCK, np.int64)
        queue = queue_work()
        qn = np.int64(0)  # not a literal 0: flush, enqueue and relocate compile once (see urdfkin.kernels.fk)
        row0 = np.int64(0)  # the block's first row in QT.T, likewise
        s = gram_size(task, basis, n)
        for blk in range(t * nblocks // threads, (t + 1) * nblocks // threads):
            st0 = blk * BLOCK
            cnt = min(BLOCK, k - st0)
            if qn > QUEUE - BLOCK:  # room for this block's κ⁻¹ to solve
                flush(queue, work, s, qn, ic)
                qn = 0
            uniform_rows(key, first + st0, lo, span, QT, cnt)
            st = block_stats[blk]
            _empty_stats(st)
            if space_columns_block(coef, QT.T, row0, cnt, W, Jb, head, factors) != 0:
                bad[t] += 1
                splits[blk, :] = st0
                continue
            tip_rows_block(coef, W, cnt)
            if head == 0:
                for r in range(3):
                    for b in range(cnt):
                        X[r, b] = W[ROW_TIP + 4 * r + 3, b]
                        X[3 + r, b] = W[ROW_TIP + 4 * r + axis, b]
            elif head_tips_block(coef, QT.T, row0, cnt, W, axis, X) != 0:
                bad[t] += 1
                splits[blk, :] = st0
                continue
            q0 = qn
            for s0 in range(0, cnt, SOA):  # the κ⁻¹ left to solve go to the queue (with their b here)
                need = block_measures_soa(W, ROW_TIP, Jb, X, s0, min(SOA, cnt - s0), task, basis, inv_scale,
                                          w_factor, rank, best_ic, origin, inv_voxel, shape, flat, wl, icl, work,
                                          False)
                qn = enqueue(work, s, need, s0, queue, qn)
            _block_codes(X, cnt, origin, inv_voxel, shape, bands, band_scale, bounds, local, st)
            _place(local, wl, icl, cnt, part_bounds, st0, codes, w, ic, where, splits[blk], at)
            relocate(queue, q0, qn, where)
        flush(queue, work, s, qn, ic)
    return bad.sum()


@njit(cache=True, parallel=True)
def scatter_codes(codes, w, ic, splits, counts, best_w, best_ic, bits) -> int:
    """Accumulate the codes (k,) (and w, ic (k,), or (0,) for a map without Jacobians) grouped by part as
    splits (nblocks, parts + 1) says (see :func:`reach_codes`): counts (V,) int64 += 1, bits (V, words)
    uint64 |= the bin's bit, best_w / best_ic (V,) = max (ic < 0: pruned, not used); each part's voxels
    by one thread. Returns the κ⁻¹ values used."""
    nblocks = splits.shape[0]
    parts = splits.shape[1] - 1
    with_jacobian = w.shape[0] > 0
    solved = np.zeros((parts, 8), dtype=np.int64)  # one 64-byte row per part
    for part in prange(parts):
        used = 0
        for blk in range(nblocks):
            for i in range(splits[blk, part], splits[blk, part + 1]):
                c = codes[i]
                used += add_sample(c >> BIN_BITS, c & BIN_MASK, i, w, ic, with_jacobian, counts, best_w, best_ic,
                                   bits)
        solved[part, 0] = used
    return solved[:, 0].sum()


@njit(cache=True, parallel=True)
def scatter_compact(codes, splits, acc) -> None:
    """:func:`scatter_codes` for a map without Jacobians and at most 64 orientation bins, into the
    compact accumulator acc (V, 2) uint64 — per voxel the count and the bin bits, 16 bytes instead of
    the map's cell, so that the voxels a run touches stay in cache —, folded into the map later by
    :func:`fold_compact` (exact integer operations: the same map)."""
    nblocks = splits.shape[0]
    parts = splits.shape[1] - 1
    for part in prange(parts):
        for blk in range(nblocks):
            for i in range(splits[blk, part], splits[blk, part + 1]):
                c = codes[i]
                v = c >> BIN_BITS
                acc[v, 0] += np.uint64(1)
                acc[v, 1] |= np.uint64(1) << np.uint64(c & BIN_MASK)


@njit(cache=True, parallel=True)
def fold_compact(acc, counts, bits) -> None:
    """counts (V,) int64 += acc[:, 0], bits[:, 0] |= acc[:, 1], then acc (V, 2) uint64 ← 0."""
    for v in prange(acc.shape[0]):
        if acc[v, 0] != 0:
            counts[v] += np.int64(acc[v, 0])
            bits[v, 0] |= acc[v, 1]
            acc[v, 0] = 0
            acc[v, 1] = 0
