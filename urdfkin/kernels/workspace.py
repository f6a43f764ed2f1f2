"""Compiled reductions of :mod:`urdfkin.workspace`: voxel binning and orientation bins of sampled
configurations, accumulated into a voxel map (the Jacobian measures — manipulability and inverse
condition number — are :mod:`urdfkin.kernels.workspace_measures`).

Plain arrays in, plain arrays out; the numpy reference of every function is in
:mod:`urdfkin.workspace.measures` (tests/test_workspace_kernels.py checks that they agree).

Per sample i (tip pose T[i] (4, 4) in the base frame):

- voxel: ``flat = (ix · ny + iy) · nz + iz`` with ``ik = floor((p_k − origin_k) · inv_voxel)`` clamped
  into the grid (the grid bounds every reachable point; clamping only absorbs rounding);
- orientation bin of the approach direction a = T[i][:3, axis]: ``band · sectors + sector`` with
  ``band = floor((a_z + 1) · band_scale)`` (equal-area bands in z) and sector the azimuth's share of
  the circle, found without atan2: the pseudo-angle ψ(a_x, a_y) (:func:`pseudo_angle`, increasing
  with atan2 from −2 at −π to 2 at π) is compared with the pseudo-angles ``bounds`` of the sector
  boundaries −π + 2πk/sectors (so the sectors are those of equal azimuth).

:func:`scatter` accumulates (counts add, maxima max, orientation bits OR —
exact operations, so maps merged in any order are bit-identical), in parallel over disjoint sets of
voxels (equal ranges of the flat index).
"""

from __future__ import annotations

import math

import numpy as np

from urdfkin.kernels.jit import AVAILABLE, njit, prange

__all__ = ["AVAILABLE", "scatter", "pseudo_angle", "add_sample"]


@njit(cache=True)
def _voxel(p0, p1, p2, origin, inv_voxel, shape) -> int:
    """Flat index of the voxel holding point (p0, p1, p2); clamped into the grid."""
    ix = int(math.floor((p0 - origin[0]) * inv_voxel))
    iy = int(math.floor((p1 - origin[1]) * inv_voxel))
    iz = int(math.floor((p2 - origin[2]) * inv_voxel))
    ix = min(max(ix, 0), shape[0] - 1)
    iy = min(max(iy, 0), shape[1] - 1)
    iz = min(max(iz, 0), shape[2] - 1)
    return (ix * shape[1] + iy) * shape[2] + iz


@njit(cache=True)
def pseudo_angle(x, y) -> float:
    """A number in [−2, 2] increasing with atan2(y, x) (−2 at −π, 0 at 0, 2 at π); one division."""
    d = y / (abs(x) + abs(y)) if (x != 0.0 or y != 0.0) else 0.0
    if x >= 0.0:
        return d
    return 2.0 - d if y >= 0.0 else -2.0 - d


@njit(cache=True)
def _orientation(ax, ay, az, bands, band_scale, bounds) -> int:
    """Equal-area bin of the unit direction (ax, ay, az): band in z, sector in azimuth (see module)."""
    band = int(math.floor((az + 1.0) * band_scale))
    band = min(max(band, 0), bands - 1)
    psi = pseudo_angle(ax, ay)
    last = bounds.shape[0]  # sectors − 1
    sector = int((psi + 2.0) * ((last + 1) * 0.25))  # the guess is within a sector or two of the answer
    sector = min(max(sector, 0), last)
    while sector < last and psi >= bounds[sector]:
        sector += 1
    while sector > 0 and psi < bounds[sector - 1]:
        sector -= 1
    return band * (last + 1) + sector


@njit(cache=True, inline="always")
def add_sample(v, b, i, w, ic, with_jacobian, counts, best_w, best_ic, bits) -> int:
    """Voxel v of the map ← sample i, in orientation bin b: counts[v] += 1, bits[v] |= the bin's bit and,
    with Jacobians, best_w[v] / best_ic[v] = max with w[i] / ic[i] (ic < 0: pruned, not used). Exact
    operations only (inlined at numba's level: no rounding to depend on the caller's flags). Returns 1
    when the sample's κ⁻¹ was used, else 0."""
    counts[v] += 1
    bits[v, b >> 6] |= np.uint64(1) << np.uint64(b & 63)
    if not with_jacobian:
        return 0
    if w[i] > best_w[v]:
        best_w[v] = w[i]
    if ic[i] < 0.0:
        return 0
    if ic[i] > best_ic[v]:
        best_ic[v] = ic[i]
    return 1


@njit(cache=True, parallel=True)
def scatter(T, flat, origin, inv_voxel, shape, axis, bands, band_scale, bounds, w, ic, parts,
            counts, best_w, best_ic, bits, stats) -> int:
    """Accumulate one block into the map; returns the κ⁻¹ values used (samples not skipped by the bound).

    flat (k,) from :func:`sample_values`, or (0,) to compute the voxels here (maps without Jacobians,
    then w and ic are (0,) too); the approach axis (0/1/2), bands, band_scale and the sectors' bounds
    (sectors − 1,) as in the module docstring; parts: disjoint ranges of voxels worked on in parallel.
    counts (V,) int64, best_w (V,), best_ic (V,) float64, bits (V, W) uint64; stats (7,):
    [max |p|, min x, y, z, max x, y, z] of the tip positions.
    """
    k = T.shape[0]
    V = counts.shape[0]
    have_flat = flat.shape[0] > 0
    with_jacobian = w.shape[0] > 0
    partial = np.empty((parts, 8))  # one 64-byte row per part
    solved = np.zeros((parts, 8), dtype=np.int64)
    for part in prange(parts):
        first = part * V // parts
        last = (part + 1) * V // parts
        reach, x0, y0, z0, x1, y1, z1 = 0.0, np.inf, np.inf, np.inf, -np.inf, -np.inf, -np.inf
        used = 0
        for i in range(k):
            p0, p1, p2 = T[i, 0, 3], T[i, 1, 3], T[i, 2, 3]
            v = flat[i] if have_flat else _voxel(p0, p1, p2, origin, inv_voxel, shape)
            if v < first or v >= last:
                continue
            b = _orientation(T[i, 0, axis], T[i, 1, axis], T[i, 2, axis], bands, band_scale, bounds)
            used += add_sample(v, b, i, w, ic, with_jacobian, counts, best_w, best_ic, bits)
            reach = max(reach, p0 * p0 + p1 * p1 + p2 * p2)
            x0, y0, z0 = min(x0, p0), min(y0, p1), min(z0, p2)
            x1, y1, z1 = max(x1, p0), max(y1, p1), max(z1, p2)
        partial[part, 0] = math.sqrt(reach)
        partial[part, 1], partial[part, 2], partial[part, 3] = x0, y0, z0
        partial[part, 4], partial[part, 5], partial[part, 6] = x1, y1, z1
        solved[part, 0] = used
    for part in range(parts):
        stats[0] = max(stats[0], partial[part, 0])
        for c in range(1, 4):
            stats[c] = min(stats[c], partial[part, c])
        for c in range(4, 7):
            stats[c] = max(stats[c], partial[part, c])
    return solved[:, 0].sum()
