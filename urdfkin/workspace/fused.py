"""The compiled path of a workspace map: each chunk through the fused kernels of
:mod:`urdfkin.kernels.workspace_fused` (sample → FK → codes → scatter), BLOCK_SAMPLES samples per call.

Memory: one int64 code (and, with Jacobians, w and κ⁻¹) per sample of a block — 8 or 24 bytes — plus
the map and, positions only, a compact accumulator of 16 bytes a voxel (FOLD_PER_VOXEL); no poses,
Jacobians or configurations of the block are kept.
"""

from __future__ import annotations

import numpy as np

from urdfkin.errors import InvalidInputError
from urdfkin.workspace.measures import scatter_parts
from urdfkin.workspace.sampling import BLOCK_SAMPLES, chunk_key
from urdfkin.workspace.tail import drawn_variables


FOLD_PER_VOXEL = 8
"""Positions-only maps of at most 64 orientation bins accumulate into a compact (V, 2) uint64 array
(count, bits: 16 bytes a voxel, half the map's cell) and fold it into the map once this many samples
per voxel have gone in (and at the end): a fold reads all V voxels, which then costs < 1 ns a sample."""
MIN_FOLD_PER_VOXEL = 1
"""Runs of fewer samples than this per voxel (``samples`` of :class:`FusedRunner`) count into the map
directly: the accumulator's one fold reads all V voxels, which costs more than its compact cells save
when the samples are few (10⁶ samples in 1.4 M voxels)."""
MAX_FOLD_SAMPLES = 1 << 24
"""Grids needing more samples than this between folds (FOLD_PER_VOXEL · V: above 2 M voxels) use the map
directly: the chunks reach the map (progress, checkpoints) at least every ~2 s at 10⁷ samples/s."""


class FusedRunner:
    """Accumulates chunks of ``spec`` (a :class:`~urdfkin.workspace.compute.MapSpec`) into ``vmap``,
    holding the kernels' constant arguments and the block's output buffers; ``samples``: how many the
    run will add, if known (below MIN_FOLD_PER_VOXEL a voxel, no compact accumulator)."""

    def __init__(self, spec, vmap, block: int = BLOCK_SAMPLES, samples: int | None = None):
        from urdfkin.kernels import fk as FK
        from urdfkin.kernels import workspace_fused as F
        from urdfkin.kernels import workspace_reach

        self.reach_codes = workspace_reach.reach_codes
        self.F, self.spec, self.vmap, self.block = F, spec, vmap, int(block)
        g, bins, space = spec.grid, spec.bins, spec.space
        self.coef = np.ascontiguousarray(spec.chain.packed)
        self.factors = len(self.coef) - 1 - spec.skipped_tail()
        self.head = spec.skipped_head()
        self.joints = drawn_variables(spec.chain, self.factors)
        self.lo = np.asarray(spec.lo, dtype=float)
        self.span = np.asarray(spec.hi, dtype=float) - self.lo
        self.bins_args = (np.asarray(g.origin, float), 1.0 / g.voxel, np.asarray(g.shape, np.int64), bins.axis,
                          bins.bands, bins.band_scale, np.ascontiguousarray(bins.sector_bounds))
        self.codes = np.empty(self.block, np.int64)
        self.stats = np.empty((-(-self.block // FK.BLOCK), F.STATS_COLUMNS))
        self.fk_block = FK.BLOCK
        self.bounds = self.splits = None
        self.acc, self.unfolded = None, 0
        if space is None:
            self.w = self.ic = np.empty(0)
            few = samples is not None and samples < MIN_FOLD_PER_VOXEL * g.size
            if bins.words == 1 and FOLD_PER_VOXEL * g.size <= MAX_FOLD_SAMPLES and not few:
                self.acc = np.zeros((g.size, 2), np.uint64)
        else:
            self.w, self.ic = np.empty(self.block), np.empty(self.block)
            basis = space.basis if space.basis is not None else np.empty((0, 0))
            self.space_args = (space.task, np.ascontiguousarray(basis, dtype=float), 1.0 / space.length,
                               space.w_factor, space.rank)

    def chunk(self, chunk: int) -> int:
        """Add chunk ``chunk``'s samples to the map; returns the κ⁻¹ values used (0 without Jacobians)."""
        F, spec, vmap = self.F, self.spec, self.vmap
        key = np.uint64(chunk_key(spec.plan.seed, chunk))
        size = spec.plan.size(chunk)
        parts = scatter_parts()
        if self.bounds is None or len(self.bounds) != parts + 1:
            self.bounds = F.part_bounds(spec.grid.size, parts)
            self.splits = np.empty((len(self.stats), parts + 1), np.int64)
        used = 0
        for first in range(0, size, self.block):
            k = min(self.block, size - first)
            nb = -(-k // self.fk_block)
            codes, stats, splits = self.codes[:k], self.stats[:nb], self.splits[:nb]
            if spec.space is None:
                bad = self.reach_codes(self.coef, self.factors, self.joints, key, first, self.lo, self.span,
                                    *self.bins_args, self.bounds, parts, codes, splits, stats)
                w = ic = self.w
            else:
                w, ic = self.w[:k], self.ic[:k]
                bad = F.measure_codes(self.coef, self.head, self.factors, key, first, self.lo, self.span,
                                      *self.bins_args, self.bounds, parts, *self.space_args, vmap.best_ic, codes, w, ic,
                                      splits, stats)
            if bad:
                raise InvalidInputError("q: a joint angle multiplier · q + offset is not finite")
            if self.acc is not None:
                F.scatter_compact(codes, splits, self.acc)
                self.unfolded += k
            else:
                used += int(F.scatter_codes(codes, w, ic, splits, vmap.counts, vmap.best_w, vmap.best_ic, vmap.bits))
            F.reduce_stats(stats, vmap.stats)
        return used

    def due(self) -> bool:
        """Whether enough samples wait in the compact accumulator to fold them (:meth:`fold`) now."""
        return self.acc is None or self.unfolded >= FOLD_PER_VOXEL * len(self.vmap.counts)

    def fold(self) -> None:
        """Complete the map: the compact accumulator's counts and bits into it (a no-op without one)."""
        if self.unfolded:
            self.F.fold_compact(self.acc, self.vmap.counts, self.vmap.bits)
            self.unfolded = 0
