"""What each sample contributes to a workspace map, and the numpy reference of
:mod:`urdfkin.kernels.workspace` and :mod:`urdfkin.kernels.workspace_measures` (same formulas; the compiled
kernels are the fast path).

Per sample (tip pose T (4, 4), space Jacobian J (6, n)):

- its voxel (see :mod:`urdfkin.workspace.grid`) and its **orientation bin**: the approach direction
  a = T[:3, axis] (a tool axis, z by default) falls in one of ``bands × sectors`` equal-area cells of
  the unit sphere (bands of equal width in a_z, sectors of equal azimuth, found by a pseudo-angle
  rather than atan2); an odd number of bands puts the equator (a planar arm's tool axes) in the middle
  of a band;
- its **task Jacobian** J̃: the world-aligned Jacobian (tip-origin velocity v − t × ω, angular velocity
  ω, base axes), rows (ω; v/L) for arms that reach full rank 6 (``task="pose"``), else the velocity rows
  v/L (``task="position"``), projected on the directions the arm can move in at all (the plane of a
  planar arm); L is the length scale (the largest tip distance from the base origin in a pilot sample);
- **manipulability** w (Yoshikawa): the product of the ``rank`` largest singular values of J̃ (rank: the
  chain's generic rank, found on the pilot), in the units of the unscaled Jacobian — √det(J Jᵀ) of the
  world-aligned (6, n) Jacobian for pose arms (m³), √det of the position Gram matrix for the others
  (m^rank);
- **inverse condition number** κ⁻¹ = σ_rank / σ_1 of J̃ (dimensionless, in [0, 1], 0 at a singularity).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from urdfkin.errors import InvalidInputError
from urdfkin.workspace.sampling import chunk_generator

TASK_NAMES = ("pose", "position")  # codes 0, 1 as urdfkin.kernels.workspace_measures.TASK_POSE / TASK_POSITION
AXES = "xyz"
DEFAULT_BANDS, DEFAULT_SECTORS = 5, 12
"""60 orientation bins of 0.21 sr (about 26° across): one 64-bit word per voxel."""
MAX_ORIENTATION_BINS = 512
PILOT_SAMPLES = 512
"""Configurations that decide the task space, its rank and the length scale (seeded, fixed)."""
PILOT_SEED = 20240601
RANK_RTOL = 1e-9
"""A singular value below this times the largest does not count towards a Jacobian's rank."""


@dataclass(frozen=True)
class OrientationBins:
    """Equal-area bins of the approach direction (tool axis ``axis``: 0 x, 1 y, 2 z)."""

    axis: int = 2
    bands: int = DEFAULT_BANDS
    sectors: int = DEFAULT_SECTORS

    def __post_init__(self):
        if self.axis not in (0, 1, 2):
            raise InvalidInputError(f"approach axis: must be x, y or z, got {self.axis!r}")
        if not (1 <= self.bands and 1 <= self.sectors and self.count <= MAX_ORIENTATION_BINS):
            raise InvalidInputError(f"orientation bins: bands and sectors must be positive with at most "
                                    f"{MAX_ORIENTATION_BINS} bins, got {self.bands} × {self.sectors}")

    @property
    def count(self) -> int:
        return self.bands * self.sectors

    @property
    def words(self) -> int:
        """uint64 words per voxel for the reached-bin bits."""
        return -(-self.count // 64)

    @property
    def band_scale(self) -> float:
        return 0.5 * self.bands

    @property
    def sector_bounds(self) -> np.ndarray:
        """Pseudo-angles (sectors − 1,) of the sector boundaries −π + 2πk/sectors, k = 1 … sectors − 1."""
        phi = -np.pi + 2 * np.pi * np.arange(1, self.sectors) / self.sectors
        return pseudo_angle(np.cos(phi), np.sin(phi))


def pseudo_angle(x, y) -> np.ndarray:
    """Numpy reference of :func:`urdfkin.kernels.workspace.pseudo_angle`: increasing with atan2(y, x),
    −2 at −π, 0 at 0, 2 at π."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    den = np.abs(x) + np.abs(y)
    d = np.divide(y, den, out=np.zeros_like(den), where=den != 0)
    return np.where(x >= 0, d, np.where(y >= 0, 2.0 - d, -2.0 - d))


@dataclass(frozen=True)
class TaskSpace:
    """How manipulability is measured for a chain (see the module docstring).

    task: 0 pose / 1 position; basis: (r, d) orthonormal columns or None (all r rows); length: L (m);
    rank: generic rank of J̃; size: s = min(d, n), the Gram matrix size; w_factor: L^k converting
    √det of the scaled Gram matrix back to the Jacobian's units."""

    task: int
    basis: np.ndarray | None
    length: float
    rank: int
    size: int
    w_factor: float

    @property
    def name(self) -> str:
        return TASK_NAMES[self.task]


def _world_aligned(T, J) -> np.ndarray:
    """World-aligned Jacobians (k, 6, n) from space Jacobians J (k, 6, n) and tip poses T (k, 4, 4)."""
    t = T[:, :3, 3]
    w = J[:, :3, :]
    v = J[:, 3:, :] - np.cross(t[:, :, None], w, axis=1)
    return np.concatenate([w, v], axis=1)


def _rows(T, J, task: int, length: float) -> np.ndarray:
    """Scaled task rows (k, r, n): (ω; v/L) for pose, v/L for position."""
    Jw = _world_aligned(T, J)
    if task == 0:
        return np.concatenate([Jw[:, :3], Jw[:, 3:] / length], axis=1)
    return Jw[:, 3:] / length


def _numerical_rank(A) -> np.ndarray:
    s = np.linalg.svd(A, compute_uv=False)
    return np.sum(s > RANK_RTOL * s[..., :1], axis=-1)


def _pilot(chain, jacobians: bool = True):
    """Tip poses (and space Jacobians) of PILOT_SAMPLES seeded configurations in the sampled box."""
    from urdfkin.workspace.grid import sample_ranges

    lo, hi = sample_ranges(chain)
    Q = lo + (hi - lo) * chunk_generator(PILOT_SEED, 0).random((PILOT_SAMPLES, chain.n))
    return chain.fk_reference(Q), (chain.jacobian_reference(Q, "space") if jacobians else None)


def default_approach(chain) -> str:
    """The tool axis whose direction orientation bins sort by default: z, unless the tool z axis never
    turns (a planar arm: its z axis is the plane's normal), then x."""
    T, _ = _pilot(chain, jacobians=False)
    z = T[:, :3, 2]
    return "x" if np.max(np.abs(z - z[0])) < 1e-9 else "z"


def task_space(chain) -> TaskSpace:
    """Decide the task space of ``chain`` on PILOT_SAMPLES seeded configurations (numpy reference)."""
    T, J = _pilot(chain)
    length = float(np.max(np.linalg.norm(T[:, :3, 3], axis=1)))
    if not length > 0:
        length = 1.0
    task = 0 if int(np.max(_numerical_rank(_world_aligned(T, J)))) == 6 else 1
    rows = _rows(T, J, task, length)
    r = rows.shape[1]
    S = np.einsum("kan,kbn->ab", rows, rows) / len(rows)  # second moment of the rows' directions
    scale = max(float(np.max(np.diag(S))), 1e-300)
    dead = np.diag(S) <= 1e-20 * scale
    if not dead.any():
        basis = None
    elif np.all(np.abs(S[dead][:, ~dead]) <= 1e-20 * scale):  # coordinate directions never used: drop them
        basis = np.eye(r)[:, ~dead]
    else:
        vals, vecs = np.linalg.eigh(S)
        keep = vals > 1e-14 * vals[-1]
        basis = vecs[:, keep][:, ::-1].copy()
    projected = rows if basis is None else np.einsum("rd,krn->kdn", basis, rows)
    d = projected.shape[1]
    size = min(d, chain.n)
    rank = int(np.max(_numerical_rank(projected)))
    if rank == 0:
        raise InvalidInputError(f"{chain.name}: the tip does not move (every Jacobian is zero)")
    w_factor = length ** 3 if task == 0 else length ** rank
    return TaskSpace(task, basis, length, rank, size, float(w_factor))


# ---------------------------------------------------------------------------------------- numpy reference
def voxel_index(p, grid) -> np.ndarray:
    """Flat voxel indices (k,) int64 of points p (k, 3): floor((p − origin) / edge), clamped."""
    ijk = np.floor((np.asarray(p) - np.asarray(grid.origin)) * (1.0 / grid.voxel)).astype(np.int64)
    ijk = np.clip(ijk, 0, np.asarray(grid.shape) - 1)
    return (ijk[:, 0] * grid.shape[1] + ijk[:, 1]) * grid.shape[2] + ijk[:, 2]


def orientation_bin(a, bins: OrientationBins) -> np.ndarray:
    """Orientation bins (k,) int64 of unit directions a (k, 3): z band, then the azimuth sector."""
    band = np.clip(np.floor((a[:, 2] + 1.0) * bins.band_scale).astype(np.int64), 0, bins.bands - 1)
    sector = np.searchsorted(bins.sector_bounds, pseudo_angle(a[:, 0], a[:, 1]), side="right")
    return band * bins.sectors + sector


def task_jacobian(T, J, space: TaskSpace) -> np.ndarray:
    """J̃ (k, d, n) of tip poses T (k, 4, 4) and space Jacobians J (k, 6, n)."""
    rows = _rows(T, J, space.task, space.length)
    return rows if space.basis is None else np.einsum("rd,krn->kdn", space.basis, rows)


def manipulability_and_inverse_condition(T, J, space: TaskSpace) -> tuple[np.ndarray, np.ndarray]:
    """w (k,) and κ⁻¹ (k,) by singular values (the reference of the kernels' Cholesky and Jacobi)."""
    s = np.linalg.svd(task_jacobian(T, J, space), compute_uv=False)[:, :space.rank]
    w = np.prod(s, axis=1) * space.w_factor
    ic = np.where(s[:, 0] > 0, s[:, -1] / np.where(s[:, 0] > 0, s[:, 0], 1.0), 0.0)
    return w, ic


def accumulate_reference(vmap, T, J, space: TaskSpace | None) -> None:
    """Add one block (T (k, 4, 4), J (k, 6, n) or None) to ``vmap`` with numpy (np.add.at etc.)."""
    flat = voxel_index(T[:, :3, 3], vmap.grid)
    b = orientation_bin(T[:, :3, vmap.bins.axis], vmap.bins)
    np.add.at(vmap.counts, flat, 1)
    np.bitwise_or.at(vmap.bits, (flat, b >> 6), np.left_shift(np.uint64(1), (b & 63).astype(np.uint64)))
    p = T[:, :3, 3]
    st = vmap.stats
    st[0] = max(st[0], float(np.max(np.linalg.norm(p, axis=1))))
    st[1:4] = np.minimum(st[1:4], p.min(axis=0))
    st[4:7] = np.maximum(st[4:7], p.max(axis=0))
    if J is not None:
        w, ic = manipulability_and_inverse_condition(T, J, space)
        np.maximum.at(vmap.best_w, flat, w)
        np.maximum.at(vmap.best_ic, flat, ic)


def accumulate(vmap, T, J, space: TaskSpace | None, compiled: bool, work: dict | None = None) -> int:
    """Add one block to ``vmap``: compiled kernels, or the numpy reference. Returns the κ⁻¹ solves made
    (compiled; the numpy reference computes every sample's)."""
    if not compiled:
        accumulate_reference(vmap, T, J, space)
        return 0
    from urdfkin.kernels import workspace as K
    from urdfkin.kernels import workspace_measures as KM

    g, bins = vmap.grid, vmap.bins
    k = T.shape[0]
    work = {} if work is None else work
    if work.get("k", -1) < k:
        work.update(k=k, flat=np.empty(k, np.int64), w=np.empty(k), ic=np.empty(k))
    T = np.ascontiguousarray(T)
    origin, inv_voxel, shape = np.asarray(g.origin, float), 1.0 / g.voxel, np.asarray(g.shape, np.int64)
    if J is not None:
        flat, w, ic = (work[x][:k] for x in ("flat", "w", "ic"))
        basis = space.basis if space.basis is not None else np.empty((0, 0))
        KM.sample_values(T, np.ascontiguousarray(J), origin, inv_voxel, shape, space.task, np.ascontiguousarray(basis),
                        1.0 / space.length, space.w_factor, space.rank, vmap.best_ic, flat, w, ic)
    else:
        flat, w, ic = np.empty(0, np.int64), np.empty(0), np.empty(0)
    return int(K.scatter(T, flat, origin, inv_voxel, shape, bins.axis, bins.bands, bins.band_scale, bins.sector_bounds,
                         w, ic, scatter_parts(), vmap.counts, vmap.best_w, vmap.best_ic, vmap.bits, vmap.stats))


def scatter_parts() -> int:
    """Disjoint voxel sets the compiled scatter works on in parallel: numba's thread count."""
    import numba

    return max(1, int(numba.get_num_threads()))
