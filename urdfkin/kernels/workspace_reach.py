"""The positions-only workspace pipeline: sample → tip point and approach axis → voxel and bin codes.

A positions-only map reads, of each tip pose T = e^{ξ_1 θ_1} ⋯ e^{ξ_f θ_f} M, only the tip point
p = T·[m; 1] and the approach direction a = T·[c; 0] (m: M's translation, c: M's column ``axis``). So
:func:`reach_codes` does not multiply 3×4 products forward (60 operations a factor, 12 values a
sample) but moves the point and the direction backward, factor f first: with ξ^·[x; 1] = [ω × x + v; 0]
and (ξ^)²·[x; 1] = [ω × (ω × x + v); 0] (tutorial App. B; ‖ω‖ = 1 or ω = 0),

    e^{ξ^θ}·[x; 1] = x + α (ω × x + v) + β ω × (ω × x + v) + γ ω(ω·v),
    e^{ξ^θ}·[d; 0] = d + α ω × d + β ω × (ω × d)

with α, β, γ as :mod:`urdfkin.kernels.fk` (``_load_angles``: α = sin θ, β = 1 − cos θ, γ = θ − sin θ;
α = θ, β = 0 prismatic): ~40 operations a factor on 6 values, no product with M at the end. The tips agree
with ``fk_batch``'s to rounding (~1e-16 m); a sample's voxel or orientation bin can differ only where its
tip lies within that of a voxel face or bin boundary (tests/test_workspace_kernels.py checks that), and
the map is again the same whatever the threads, blocks or chunk grouping (each sample's code depends on
that sample alone). Codes, grouping and statistics: :mod:`urdfkin.kernels.workspace_fused`.
"""

from __future__ import annotations

import numpy as np

from urdfkin.kernels.counter_rng import uniform_rows_of
from urdfkin.kernels.fk import BLOCK, ROW_ALPHA, ROW_BETA, ROW_THETA, WORK_ROWS, _load_angles, theta_minus_sin
from urdfkin.kernels.jit import FASTMATH, njit, prange
from urdfkin.kernels.packing import COL_HAT, COL_KIND, COL_PITCH, COL_TWIST, KIND_HELICAL
from urdfkin.kernels.workspace_fused import _block_codes, _empty_stats

__all__ = ["reach_codes"]


@njit(cache=True, fastmath=FASTMATH)
def _moved(w0, w1, w2, v0, v1, v2, k0, k1, k2, x0, x1, x2, d0, d1, d2, a, b, g):
    """(e^{ξ^θ}·[x; 1], e^{ξ^θ}·[d; 0]) as a 6-tuple for ξ = (ω, v), K's column k = ω(ω·v), point x and
    direction d (3 each), (α, β, γ) = (a, b, g) (module docstring)."""
    c0, c1, c2 = w1 * x2 - w2 * x1 + v0, w2 * x0 - w0 * x2 + v1, w0 * x1 - w1 * x0 + v2  # ω × x + v
    e0, e1, e2 = w1 * c2 - w2 * c1, w2 * c0 - w0 * c2, w0 * c1 - w1 * c0  # ω × (ω × x + v)
    f0, f1, f2 = w1 * d2 - w2 * d1, w2 * d0 - w0 * d2, w0 * d1 - w1 * d0  # ω × d
    h0, h1, h2 = w1 * f2 - w2 * f1, w2 * f0 - w0 * f2, w0 * f1 - w1 * f0  # ω × (ω × d)
    return (x0 + a * c0 + b * e0 + g * k0, x1 + a * c1 + b * e1 + g * k1, x2 + a * c2 + b * e2 + g * k2,
            d0 + a * f0 + b * h0, d1 + a * f1 + b * h1, d2 + a * f2 + b * h2)


@njit(cache=True, fastmath=FASTMATH)
def _move_block(coef, i, W, X, cnt):
    """X rows 0..2 (tip points) and 3..5 (directions) ← factor i's exponential applied to them, for the
    cnt configurations of the block, with θ, α, β in W's rows (``_load_angles``)."""
    t = COL_TWIST
    w0, w1, w2, v0, v1, v2 = coef[i, t], coef[i, t + 1], coef[i, t + 2], coef[i, t + 3], coef[i, t + 4], coef[i, t + 5]
    k0, k1, k2 = coef[i, COL_PITCH], coef[i, COL_PITCH + 1], coef[i, COL_PITCH + 2]
    if coef[i, COL_KIND] == KIND_HELICAL:
        for b in range(cnt):
            a = W[ROW_ALPHA, b]
            X[0, b], X[1, b], X[2, b], X[3, b], X[4, b], X[5, b] = _moved(
                w0, w1, w2, v0, v1, v2, k0, k1, k2, X[0, b], X[1, b], X[2, b], X[3, b], X[4, b], X[5, b], a,
                W[ROW_BETA, b], theta_minus_sin(W[ROW_THETA, b], a))
    else:  # revolute, prismatic: γ = 0 (a loop without the series' branch, which vectorises)
        for b in range(cnt):
            X[0, b], X[1, b], X[2, b], X[3, b], X[4, b], X[5, b] = _moved(
                w0, w1, w2, v0, v1, v2, k0, k1, k2, X[0, b], X[1, b], X[2, b], X[3, b], X[4, b], X[5, b],
                W[ROW_ALPHA, b], W[ROW_BETA, b], 0.0)


@njit(cache=True)
def _group(local, cnt, part_bounds, st0, codes, split, out):
    """codes[st0 … st0 + cnt − 1] ← the block's codes local (cnt,) grouped by part (part p: codes in
    [part_bounds[p], part_bounds[p + 1]), in sample order within a part), split (parts + 1,) ← the
    absolute starts of the groups. Branch-free: one pass a part writes every code at the cursor and
    advances it over the part's own (out (≥ cnt + 1,) int64: work, the one slot past the end takes the
    last pass's other codes)."""
    i = 0
    for p in range(part_bounds.shape[0] - 1):
        lo, hi = part_bounds[p], part_bounds[p + 1]
        split[p] = st0 + i
        for b in range(cnt):
            c = local[b]
            out[i] = c
            i += np.int64(c >= lo) & np.int64(c < hi)
    split[part_bounds.shape[0] - 1] = st0 + i
    for b in range(cnt):
        codes[st0 + b] = out[b]


@njit(cache=True, parallel=True)
def reach_codes(coef, factors, joints, key, first, lo, span, origin, inv_voxel, shape, axis, bands, band_scale, bounds,
                part_bounds, threads, codes, splits, block_stats) -> int:
    """The codes (k,) int64 of samples first … first + k − 1 of the stream ``key`` (uint64) in the joint
    box [lo, lo + span] (n,), FK block by FK block, by the first ``factors`` factors of the chain and its
    home pose (the others move neither tip nor approach axis: urdfkin.workspace.tail), drawing only the
    variables ``joints`` (int64) they read; each block's codes grouped by the voxel parts of
    part_bounds (parts + 1,) (code boundaries, increasing, first 0): splits (nblocks, parts + 1) ← where
    each block's groups start in ``codes`` (row blk: splits[blk, p] … splits[blk, p + 1] − 1 for part p);
    block_stats (nblocks, STATS_COLUMNS) ← each block's tip statistics. nblocks = ceil(k / BLOCK); the
    blocks are shared out in ``threads`` equal runs (numba's thread count), each with its work arrays.
    origin (3,) m, inv_voxel 1/m, shape (3,) int64: the grid; axis, bands, band_scale, bounds: the
    orientation bins (see urdfkin.kernels.workspace). Returns the FK blocks holding a non-finite angle."""
    k = codes.shape[0]
    n = lo.shape[0]
    m = coef.shape[0] - 1
    h = COL_HAT  # the home pose's 3×4 rows: tip point (column 3) and approach axis (column ``axis``)
    home = (coef[m, h + 3], coef[m, h + 7], coef[m, h + 11], coef[m, h + axis], coef[m, h + 4 + axis],
            coef[m, h + 8 + axis])
    nblocks = (k + BLOCK - 1) // BLOCK
    threads = max(1, min(threads, nblocks))
    bad = np.zeros(threads, np.int64)
    for t in prange(threads):  # work arrays once per thread (no allocation per block)
        QT = np.empty((n, BLOCK))
        W = np.empty((WORK_ROWS, BLOCK))
        X = np.empty((7, BLOCK))
        local = np.empty(BLOCK, np.int64)
        out = np.empty(BLOCK + 1, np.int64)
        for blk in range(t * nblocks // threads, (t + 1) * nblocks // threads):
            st0 = blk * BLOCK
            cnt = min(BLOCK, k - st0)
            uniform_rows_of(key, first + st0, lo, span, joints, QT, cnt)
            Q = QT.T  # (BLOCK, n) rows read across the block by _load_angles
            row0 = np.int64(0)  # Q's first row; not a literal 0: _load_angles compiles once (see urdfkin.kernels.fk)
            for r in range(6):
                for b in range(cnt):
                    X[r, b] = home[r]
            finite = True
            for i in range(factors - 1, -1, -1):
                if not _load_angles(coef, i, Q, row0, cnt, W):
                    finite = False
                    break
                _move_block(coef, i, W, X, cnt)
            st = block_stats[blk]
            _empty_stats(st)
            if not finite:
                bad[t] += 1
                splits[blk, :] = st0
                continue
            _block_codes(X, cnt, origin, inv_voxel, shape, bands, band_scale, bounds, local, st)
            _group(local, cnt, part_bounds, st0, codes, splits[blk], out)
    return bad.sum()
