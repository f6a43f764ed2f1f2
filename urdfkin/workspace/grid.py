"""The voxel grid of a workspace map: a box that provably holds every tip position, cut into cubes.

The box is the intersection of two bounds on the tip position p(q) over the sampled joint ranges,
both computed from the screw axes alone (no sampling, so the grid is the same for every run):

- **interval forward kinematics**: T = exp(ξ̄₁θ₁)⋯exp(ξ̄ₘθₘ)·M evaluated with intervals θᵢ ∈ [aᵢ, bᵢ]
  (exp of a unit twist: R = I + sinθ [ω]× + (1 − cosθ)[ω]×², t = −(sinθ [ω]× + (1 − cosθ)[ω]×²)(ω × v)
  + ω(ω·v)θ; prismatic: R = I, t = vθ), rotation entries clipped to [−1, 1]; tight along axes that
  no joint rotates (z for planar arms);
- **a reach ball** about a point o₁ on the first axis: rotation about axis i keeps distances to its
  points, so ‖p − oᵢ‖ ≤ rᵢ = rᵢ₊₁ + dist(oᵢ₊₁, axis i) (+ |θ|max for prismatic and helical travel),
  with o_{m+1} the tip at rest and oᵢ the foot of oᵢ₊₁ on axis i.

Voxel centres sit at integer multiples of the edge (a planar arm's plane z = 0 runs through the centre
of a layer, not along a boundary). Voxel [ix, iy, iz] spans origin + edge · [ix, ix + 1) × … in the
base frame, meters.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from urdfkin.chain import UNBOUNDED_SAMPLE_RANGE, ZERO_ROTATION
from urdfkin.errors import InvalidInputError
from urdfkin.lie import so3

MAX_VOXELS = 8_000_000
"""Largest grid: a map takes 32 bytes per voxel (count, two maxima, 64 orientation bits), 256 MB here,
and every Dask worker holds one more."""
BOUND_PAD = 1e-9
"""Relative padding of the box against rounding in the interval arithmetic (times the box size)."""


@dataclass(frozen=True)
class VoxelGrid:
    """origin (3,): corner of voxel [0, 0, 0] in the base frame (m); voxel: edge length (m);
    shape (3,) voxels along x, y, z."""

    origin: tuple
    voxel: float
    shape: tuple

    @property
    def size(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))

    def centres(self, flat) -> np.ndarray:
        """Centres (k, 3) of the voxels with flat indices ``flat`` (C order of [ix, iy, iz])."""
        ijk = np.stack(np.unravel_index(np.asarray(flat, dtype=np.int64), self.shape), axis=-1)
        return np.asarray(self.origin) + (ijk + 0.5) * self.voxel

    def axis_centres(self, k: int) -> np.ndarray:
        """Centres of the voxel layers along axis k (0 x, 1 y, 2 z)."""
        return self.origin[k] + (np.arange(self.shape[k]) + 0.5) * self.voxel


def sample_ranges(chain) -> tuple[np.ndarray, np.ndarray]:
    """The joint box sampled, (n,) each: the limits, ±UNBOUNDED_SAMPLE_RANGE where unbounded
    (as :meth:`Chain.sample`)."""
    lo = np.where(np.isfinite(chain.lower), chain.lower, -UNBOUNDED_SAMPLE_RANGE)
    hi = np.where(np.isfinite(chain.upper), chain.upper, UNBOUNDED_SAMPLE_RANGE)
    return lo.astype(float), hi.astype(float)


def _factor_ranges(chain, lo, hi) -> tuple[np.ndarray, np.ndarray]:
    """Interval [a, b] (m,) of each factor's angle θ = multiplier · q + offset."""
    c = chain.coupling
    ends = np.stack([lo[c.variable_index], hi[c.variable_index]]) * c.multiplier + c.offset
    return ends.min(axis=0), ends.max(axis=0)


def _sin_cos_ranges(a: float, b: float) -> tuple[tuple, tuple]:
    """(min, max) of sin and of cos over [a, b]."""
    if b - a >= 2 * np.pi:
        return (-1.0, 1.0), (-1.0, 1.0)
    s = [np.sin(a), np.sin(b)]
    c = [np.cos(a), np.cos(b)]
    for k in range(int(np.floor(a / (np.pi / 2))), int(np.ceil(b / (np.pi / 2))) + 1):
        x = k * np.pi / 2  # the extrema of sin and cos sit at multiples of π/2
        if a <= x <= b:
            s.append(np.sin(x))
            c.append(np.cos(x))
    return (min(s), max(s)), (min(c), max(c))


def _scale(lo_hi: tuple, const: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Interval [lo, hi] times a constant array: elementwise (min, max)."""
    a, b = lo_hi[0] * const, lo_hi[1] * const
    return np.minimum(a, b), np.maximum(a, b)


def _matmul(A, B) -> tuple[np.ndarray, np.ndarray]:
    """Interval matrix product of (lo, hi) pairs A (p, q) and B (q, r)."""
    products = [A[i][:, :, None] * B[j][None, :, :] for i in (0, 1) for j in (0, 1)]
    return np.min(products, axis=0).sum(axis=1), np.max(products, axis=0).sum(axis=1)


def interval_box(chain, lo, hi) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper (3,) bounds of the tip position over the joint box [lo, hi] by interval FK."""
    a, b = _factor_ranges(chain, lo, hi)
    R = (np.eye(3), np.eye(3))
    t = (np.zeros(3), np.zeros(3))
    for xi, ai, bi in zip(chain.screw_axes, a, b):
        w, v = xi[:3], xi[3:]
        if np.linalg.norm(w) < ZERO_ROTATION:
            Re = (np.eye(3), np.eye(3))
            te = _scale((ai, bi), v)
        else:
            W = so3.hat(w)
            W2 = W @ W
            sin, cos = _sin_cos_ranges(ai, bi)
            versine = (1.0 - cos[1], 1.0 - cos[0])
            s_lo, s_hi = _scale(sin, W)
            c_lo, c_hi = _scale(versine, W2)
            Re = (np.clip(np.eye(3) + s_lo + c_lo, -1, 1), np.clip(np.eye(3) + s_hi + c_hi, -1, 1))
            u = np.cross(w, v)
            parts = [_scale(sin, -W @ u), _scale(versine, -W2 @ u), _scale((ai, bi), w * float(w @ v))]
            te = (sum(p[0] for p in parts), sum(p[1] for p in parts))
        Rt = _matmul(R, (te[0][:, None], te[1][:, None]))
        t = (t[0] + Rt[0][:, 0], t[1] + Rt[1][:, 0])
        R = _matmul(R, Re)
        R = (np.clip(R[0], -1, 1), np.clip(R[1], -1, 1))
    p = chain.home[:3, 3]
    Rp = _matmul(R, (p[:, None], p[:, None]))
    return t[0] + Rp[0][:, 0], t[1] + Rp[1][:, 0]


def reach_ball(chain, lo, hi) -> tuple[np.ndarray, float]:
    """Centre (3,) on the first joint's axis and radius (m) of a ball holding every tip position."""
    a, b = _factor_ranges(chain, lo, hi)
    travel = np.maximum(np.abs(a), np.abs(b))
    x = chain.home[:3, 3].astype(float)
    r = 0.0
    for xi, reach in zip(chain.screw_axes[::-1], travel[::-1]):
        w, v = xi[:3], xi[3:]
        if np.linalg.norm(w) < ZERO_ROTATION:
            r += reach
            continue
        p0 = np.cross(w, v)  # the axis point nearest the origin (‖ω‖ = 1)
        foot = p0 + w * float(w @ (x - p0))
        r += float(np.linalg.norm(x - foot)) + abs(float(w @ v)) * reach  # helical travel, 0 at pitch 0
        x = foot
    return x, r


def reach_box(chain, lo=None, hi=None) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper (3,) corners of a box holding every tip position over the sampled joint box."""
    if lo is None or hi is None:
        lo, hi = sample_ranges(chain)
    ilo, ihi = interval_box(chain, lo, hi)
    centre, radius = reach_ball(chain, lo, hi)
    box_lo, box_hi = np.maximum(ilo, centre - radius), np.minimum(ihi, centre + radius)
    pad = BOUND_PAD * max(float(np.max(box_hi - box_lo)), 1.0)
    return box_lo - pad, box_hi + pad


def voxel_across(chain, count: int) -> float:
    """The voxel edge (m) that puts ``count`` voxels across the widest side of :func:`reach_box`."""
    lo, hi = reach_box(chain)
    return max(float(np.max(hi - lo)), 1e-9) / count


def make_grid(chain, voxel: float, lo=None, hi=None, max_voxels: int = MAX_VOXELS) -> VoxelGrid:
    """The grid of edge ``voxel`` (m) over :func:`reach_box`; InvalidInputError above ``max_voxels``."""
    try:
        voxel = float(voxel)
    except (TypeError, ValueError):
        raise InvalidInputError(f"voxel: expected a length in meters, got {voxel!r}") from None
    if not (np.isfinite(voxel) and voxel > 0):
        raise InvalidInputError(f"voxel: must be a positive length in meters, got {voxel!r}")
    box_lo, box_hi = reach_box(chain, lo, hi)
    first = np.floor(box_lo / voxel + 0.5)  # index of the centre nearest the lower corner
    last = np.floor(box_hi / voxel + 0.5)
    counts = (last - first + 1).astype(float)
    total = float(np.prod(counts))
    if total > max_voxels:
        extent = " × ".join(f"{e:.3g}" for e in box_hi - box_lo)
        raise InvalidInputError(
            f"voxel: {voxel:g} m cuts the reachable box ({extent} m) into {total:.3g} voxels, more than "
            f"the cap of {max_voxels:,} (MAX_VOXELS); use a larger voxel")
    origin = (first - 0.5) * voxel
    return VoxelGrid(tuple(float(x) for x in origin), voxel, tuple(int(c) for c in counts))
