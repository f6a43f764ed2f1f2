"""`VoxelMap`: the accumulated map, its associative merge, and its sparse form for Dask results.

Arrays are flat over the voxels (C order of [ix, iy, iz]):

- ``counts`` (V,) int64: samples whose tip fell in the voxel;
- ``best_w`` (V,) float64: the largest manipulability seen there (0 where nothing was seen);
- ``best_ic`` (V,) float64: the largest inverse condition number seen (0 where nothing was seen);
- ``bits`` (V, W) uint64: bit b set when some sample reached orientation bin b from the voxel;
- ``stats`` (7,): largest tip distance from the base origin, then min x, y, z and max x, y, z of the tips.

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


@dataclass
class SparseMap:
    """The occupied voxels of a map: flat indices (k,) int64 and their values; picklable, small."""

    index: np.ndarray
    counts: np.ndarray
    best_w: np.ndarray
    best_ic: np.ndarray
    bits: np.ndarray
    stats: np.ndarray
    chunks: list = field(default_factory=list)
    solves: int = 0


@dataclass
class VoxelMap:
    grid: VoxelGrid
    bins: OrientationBins
    counts: np.ndarray
    best_w: np.ndarray
    best_ic: np.ndarray
    bits: np.ndarray
    stats: np.ndarray

    @classmethod
    def empty(cls, grid: VoxelGrid, bins: OrientationBins) -> "VoxelMap":
        V = grid.size
        return cls(grid, bins, np.zeros(V, np.int64), np.zeros(V), np.zeros(V), np.zeros((V, bins.words), np.uint64),
                   empty_stats())

    def clear(self, index=None) -> None:
        """Zero the voxels ``index`` (all when None) and the stats."""
        sel = slice(None) if index is None else index
        for a in (self.counts, self.best_w, self.best_ic, self.bits):
            a[sel] = 0
        self.stats[:] = empty_stats()

    def merge(self, other: "VoxelMap") -> None:
        """self ← self merged with ``other`` (same grid and bins)."""
        self._check(other.grid, other.bins)
        self.counts += other.counts
        np.maximum(self.best_w, other.best_w, out=self.best_w)
        np.maximum(self.best_ic, other.best_ic, out=self.best_ic)
        np.bitwise_or(self.bits, other.bits, out=self.bits)
        merge_stats(self.stats, other.stats)

    def merge_sparse(self, part: SparseMap) -> None:
        """self ← self merged with a sparse part (its indices are distinct)."""
        i = part.index
        self.counts[i] += part.counts
        self.best_w[i] = np.maximum(self.best_w[i], part.best_w)
        self.best_ic[i] = np.maximum(self.best_ic[i], part.best_ic)
        self.bits[i] |= part.bits
        merge_stats(self.stats, part.stats)

    def to_sparse(self) -> SparseMap:
        i = np.flatnonzero(self.counts)
        return SparseMap(i, self.counts[i], self.best_w[i], self.best_ic[i], self.bits[i], self.stats.copy())

    def _check(self, grid, bins) -> None:
        if grid != self.grid or bins != self.bins:
            raise ValueError("maps on different grids or orientation bins cannot be merged")

    # ------------------------------------------------------------------ derived views, [ix, iy, iz] shaped
    def grid_array(self, flat: np.ndarray) -> np.ndarray:
        return flat.reshape(self.grid.shape)

    @property
    def reached_bins(self) -> np.ndarray:
        """Orientation bins reached from each voxel (V,) int64 (popcount of the bits)."""
        return _BYTE_POPCOUNT[self.bits.view(np.uint8)].reshape(len(self.counts), -1).sum(axis=1, dtype=np.int64)

    @property
    def dexterity(self) -> np.ndarray:
        """Fraction (V,) of the orientation bins reached from each voxel."""
        return self.reached_bins / self.bins.count

    @property
    def attainable_bins(self) -> int:
        """Orientation bins reached from any voxel."""
        union = np.bitwise_or.reduce(self.bits, axis=0) if len(self.bits) else np.zeros(self.bins.words, np.uint64)
        return int(_BYTE_POPCOUNT[union.view(np.uint8)].sum())

    def arrays(self) -> dict:
        """The map's arrays, grid shaped, as written to workspace.npz."""
        shape = self.grid.shape
        return {"counts": self.counts.reshape(shape), "manipulability": self.best_w.reshape(shape),
                "inverse_condition": self.best_ic.reshape(shape),
                "dexterity": self.dexterity.reshape(shape),
                "orientation_bits": self.bits.reshape(shape + (self.bins.words,)), "tip_stats": self.stats}

    @classmethod
    def from_arrays(cls, grid: VoxelGrid, bins: OrientationBins, data) -> "VoxelMap":
        """The map back from :meth:`arrays` (a dict or an opened npz), checked against grid and bins."""
        V = grid.size
        try:
            vmap = cls(grid, bins, np.array(data["counts"], np.int64).reshape(V),
                       np.array(data["manipulability"], float).reshape(V),
                       np.array(data["inverse_condition"], float).reshape(V),
                       np.array(data["orientation_bits"], np.uint64).reshape(V, bins.words),
                       np.array(data["tip_stats"], float).reshape(7))
        except (KeyError, ValueError) as exc:
            raise ValueError(f"not a workspace map of this grid: {exc}") from None
        return vmap
