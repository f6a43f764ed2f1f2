"""`VoxelMap`: the accumulated map, its associative merge, and its sparse form for Dask results.

Arrays are flat over the voxels (C order of [ix, iy, iz]):

- ``counts`` (V,) int64: samples whose tip fell in the voxel;
- ``best_w`` (V,) float64: the largest manipulability seen there (0 where nothing was seen);
- ``best_ic`` (V,) float64: the largest inverse condition number seen (0 where nothing was seen);
- ``bits`` (V, W) uint64: bit b set when some sample reached orientation bin b from the voxel;
- ``stats`` (7,): largest tip distance from the base origin, then min x, y, z and max x, y, z of the tips.

The first four are views of one (V, 3 + W) uint64 array of cells, one row per voxel, so that a sample
updates one cache line (the map is far larger than the caches).

Merging adds counts, takes maxima (minima for the lower corner) and ORs bits: exact operations, so
the merged map does not depend on the order or grouping of the parts (associative and commutative).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from urdfkin.workspace.grid import VoxelGrid
from urdfkin.workspace.measures import OrientationBins

_BYTE_POPCOUNT = np.array([bin(i).count("1") for i in range(256)], dtype=np.uint8)


def empty_stats() -> np.ndarray:
    return np.array([0.0, np.inf, np.inf, np.inf, -np.inf, -np.inf, -np.inf])


def merge_stats(a: np.ndarray, b: np.ndarray) -> None:
    """a ← the merge of stats a and b (in place)."""
    a[0] = max(a[0], b[0])
    a[1:4] = np.minimum(a[1:4], b[1:4])
    a[4:7] = np.maximum(a[4:7], b[4:7])


CELL_COUNT, CELL_W, CELL_IC, CELL_BITS = 0, 1, 2, 3
"""Columns of a voxel's cell (one uint64 row, so that a sample touches one cache line): the count
(int64), best w and best κ⁻¹ (float64 bit patterns), then the orientation bit words."""


def _views(cells: np.ndarray):
    """(counts int64, best_w float64, best_ic float64, bits uint64 (·, W)) views of cells (·, 3 + W)."""
    return (cells[:, CELL_COUNT].view(np.int64), cells[:, CELL_W].view(np.float64),
            cells[:, CELL_IC].view(np.float64), cells[:, CELL_BITS:])


def _merge_cells(a: np.ndarray, b: np.ndarray) -> None:
    """Cells a ← a merged with b (same shape): counts add, maxima max, bits OR."""
    ca, wa, ia, ba = _views(a)
    cb, wb, ib, bb = _views(b)
    ca += cb
    np.maximum(wa, wb, out=wa)
    np.maximum(ia, ib, out=ia)
    np.bitwise_or(ba, bb, out=ba)


@dataclass
class SparseMap:
    """The occupied voxels of a map: flat indices (k,) int64 and their cells (k, 3 + W); picklable, small."""

    index: np.ndarray
    cells: np.ndarray
    stats: np.ndarray
    chunks: list = field(default_factory=list)
    solves: int = 0


@dataclass
class PruneFloor:
    """Lower bounds of a map's best κ⁻¹, sent to a Dask task so that it prunes the Jacobi solves that
    cannot raise the merged map (as the single process prunes against its own map): flat indices (k,)
    (int32 below 2³¹ voxels) of the voxels with a best κ⁻¹ > 0 and, for each, a value (k,) float32 no larger than it."""

    index: np.ndarray
    ic: np.ndarray


@dataclass
class VoxelMap:
    """grid, bins, cells (V, 3 + W) uint64 (see CELL_*; read through ``counts``, ``best_w``,
    ``best_ic`` and ``bits``), stats (7,)."""

    grid: VoxelGrid
    bins: OrientationBins
    cells: np.ndarray
    stats: np.ndarray

    @classmethod
    def empty(cls, grid: VoxelGrid, bins: OrientationBins) -> "VoxelMap":
        return cls(grid, bins, np.zeros((grid.size, CELL_BITS + bins.words), np.uint64), empty_stats())

    @property
    def counts(self) -> np.ndarray:
        return _views(self.cells)[0]

    @property
    def best_w(self) -> np.ndarray:
        return _views(self.cells)[1]

    @property
    def best_ic(self) -> np.ndarray:
        return _views(self.cells)[2]

    @property
    def bits(self) -> np.ndarray:
        return _views(self.cells)[3]

    def clear(self, index=None, keep_ic: bool = False) -> None:
        """Zero the voxels ``index`` (all when None; keep_ic: all but their best κ⁻¹) and the stats."""
        rows = slice(None) if index is None else index
        if keep_ic:
            self.cells[rows, :CELL_IC] = 0
            self.cells[rows, CELL_BITS:] = 0
        else:
            self.cells[rows] = 0
        self.stats[:] = empty_stats()

    def merge(self, other: "VoxelMap") -> None:
        """self ← self merged with ``other`` (same grid and bins)."""
        self._check(other.grid, other.bins)
        _merge_cells(self.cells, other.cells)
        merge_stats(self.stats, other.stats)

    def merge_sparse(self, part: SparseMap) -> None:
        """self ← self merged with a sparse part (its indices are distinct)."""
        rows = self.cells[part.index]
        _merge_cells(rows, part.cells)
        self.cells[part.index] = rows
        merge_stats(self.stats, part.stats)

    def prune_floor(self) -> PruneFloor:
        """The voxels' best κ⁻¹ > 0 as a :class:`PruneFloor` (float32 rounded down: 8 bytes per voxel)."""
        best = self.best_ic
        i = np.flatnonzero(best > 0.0)
        exact = best[i]
        low = exact.astype(np.float32)
        above = low.astype(np.float64) > exact
        low[above] = np.nextafter(low[above], np.float32(-np.inf))
        return PruneFloor(i.astype(np.int32 if len(best) < 2 ** 31 else np.int64), low)

    def raise_ic(self, floor: PruneFloor) -> None:
        """best κ⁻¹ ← max(best κ⁻¹, floor) on the floor's voxels."""
        best = self.best_ic
        best[floor.index] = np.maximum(best[floor.index], floor.ic.astype(np.float64))

    def to_sparse(self) -> SparseMap:
        i = np.flatnonzero(self.counts)
        return SparseMap(i, self.cells[i], self.stats.copy())

    def _check(self, grid, bins) -> None:
        if grid != self.grid or bins != self.bins:
            raise ValueError("maps on different grids or orientation bins cannot be merged")

    # ------------------------------------------------------------------ derived views
    @property
    def reached_bins(self) -> np.ndarray:
        """Orientation bins reached from each voxel (V,) int64 (popcount of the bits)."""
        bits = np.ascontiguousarray(self.bits)
        return _BYTE_POPCOUNT[bits.view(np.uint8)].reshape(len(bits), -1).sum(axis=1, dtype=np.int64)

    @property
    def dexterity(self) -> np.ndarray:
        """Fraction (V,) of the orientation bins reached from each voxel."""
        return self.reached_bins / self.bins.count

    @property
    def attainable_bins(self) -> int:
        """Orientation bins reached from any voxel."""
        union = np.bitwise_or.reduce(self.bits, axis=0) if len(self.cells) else np.zeros(self.bins.words, np.uint64)
        return int(_BYTE_POPCOUNT[np.ascontiguousarray(union).view(np.uint8)].sum())

    def arrays(self) -> dict:
        """The map's arrays, grid shaped, as written to workspace.npz."""
        shape = self.grid.shape
        return {"counts": self.counts.reshape(shape), "manipulability": self.best_w.reshape(shape),
                "inverse_condition": self.best_ic.reshape(shape),
                "dexterity": self.dexterity.reshape(shape),
                "orientation_bits": np.ascontiguousarray(self.bits).reshape(shape + (self.bins.words,)),
                "tip_stats": self.stats}

    @classmethod
    def from_arrays(cls, grid: VoxelGrid, bins: OrientationBins, data) -> "VoxelMap":
        """The map back from :meth:`arrays` (a dict or an opened npz), checked against grid and bins."""
        V = grid.size
        vmap = cls.empty(grid, bins)
        try:
            counts, best_w, best_ic, bits = _views(vmap.cells)
            counts[:] = np.asarray(data["counts"], np.int64).reshape(V)
            best_w[:] = np.asarray(data["manipulability"], float).reshape(V)
            best_ic[:] = np.asarray(data["inverse_condition"], float).reshape(V)
            bits[:] = np.asarray(data["orientation_bits"], np.uint64).reshape(V, bins.words)
            vmap.stats[:] = np.asarray(data["tip_stats"], float).reshape(7)
        except (KeyError, ValueError) as exc:
            raise ValueError(f"not a workspace map of this grid: {exc}") from None
        return vmap
