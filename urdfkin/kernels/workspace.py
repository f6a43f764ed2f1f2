"""Compiled reductions of :mod:`urdfkin.workspace`: voxel binning, orientation bins, manipulability and
inverse condition numbers of sampled configurations, accumulated into a voxel map.

Plain arrays in, plain arrays out; the numpy reference of every function is in
:mod:`urdfkin.workspace.measures` (tests/test_workspace_kernels.py checks that they agree).

Per sample i (tip pose T[i] (4, 4) in the base frame, space Jacobian J[i] (6, n), rows (ω; v)):

- voxel: ``flat = (ix · ny + iy) · nz + iz`` with ``ik = floor((p_k − origin_k) · inv_voxel)`` clamped
  into the grid (the grid bounds every reachable point; clamping only absorbs rounding);
- orientation bin of the approach direction a = T[i][:3, axis]: ``band · sectors + sector`` with
  ``band = floor((a_z + 1) · band_scale)`` (equal-area bands in z) and
  ``sector = floor((atan2(a_y, a_x) + π) · sector_scale)``;
- the task Jacobian J̃ (d × n): world-aligned rows (ω; (v − t × ω) / L) for TASK_POSE, (v − t × ω) / L
  for TASK_POSITION (t the tip position, L the length scale), optionally projected on an orthonormal
  ``basis`` (r × d) of the rows the arm can move in (planar arms: the plane);
- G = J̃ J̃ᵀ (d ≤ n) or J̃ᵀ J̃ (s = min(d, n)); manipulability w = ∏ of the ``rank`` largest singular
  values of J̃ times L^(translational rows): with rank = s, w = √det G · L^k by Cholesky;
- inverse condition number κ⁻¹ = σ_rank / σ_1 of J̃ (eigenvalues by cyclic Jacobi). It is needed only
  where it can beat the voxel's best so far, so each sample first gets an upper bound from two
  Rayleigh quotients (x_a after inverse iteration: R(x_a) ≥ λ_min; x_b after power iteration:
  R(x_b) ≤ λ_max; U = √(R(x_a) / R(x_b)) ≥ κ⁻¹); the Jacobi solve (in the parallel pass) runs only
  when U + PRUNE_MARGIN reaches the voxel's best from earlier blocks (or that best is below
  PRUNE_FLOOR). A skipped sample cannot beat that best, so the maxima are exact and the same whatever
  the order of the samples, the blocks or the chunks.

Accumulation (:func:`scatter`) is serial: counts add, maxima max, orientation bits OR — exact operations,
so maps merged in any order are bit-identical.
"""

from __future__ import annotations

import math

import numpy as np

from urdfkin.kernels.jit import AVAILABLE, njit, prange

__all__ = ["AVAILABLE", "sample_values", "scatter", "inverse_condition", "TASK_POSE", "TASK_POSITION"]

TASK_POSE, TASK_POSITION = 0, 1
GRAM_MAX = 6
"""Largest Gram matrix: min(task rows, n) ≤ 6."""
BLOCK = 256
"""Samples per parallel block (the block's small work arrays are allocated once)."""
POWER_STEPS, INVERSE_STEPS = 2, 2
"""Iterations behind the Rayleigh-quotient bound of κ⁻¹ (more: a tighter bound, fewer Jacobi solves)."""
JACOBI_SWEEPS = 40
JACOBI_TOL = 1e-30
"""Jacobi stops when Σ off-diagonal² ≤ JACOBI_TOL · Σ diagonal² (relative 1e-15 per entry)."""
PRUNE_MARGIN = 1e-9
"""Rounding allowance of the bound U against the Jacobi value (their errors are ~1e-13 for κ⁻¹ ≥ PRUNE_FLOOR)."""
PRUNE_FLOOR = 1e-3
"""Below this voxel best every sample is solved exactly (the bound's rounding is relative to κ⁻¹)."""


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
def _orientation(ax, ay, az, bands, sectors, band_scale, sector_scale) -> int:
    """Equal-area bin of the unit direction (ax, ay, az): band in z, sector in azimuth."""
    band = int(math.floor((az + 1.0) * band_scale))
    band = min(max(band, 0), bands - 1)
    sector = int(math.floor((math.atan2(ay, ax) + math.pi) * sector_scale))
    sector = min(max(sector, 0), sectors - 1)
    return band * sectors + sector


@njit(cache=True)
def _task_rows(T, J, task, inv_scale, out) -> int:
    """World-aligned task Jacobian rows of one sample into out (r, n); returns r."""
    n = J.shape[1]
    t0, t1, t2 = T[0, 3], T[1, 3], T[2, 3]
    r0 = 3 if task == TASK_POSE else 0
    for j in range(n):
        w0, w1, w2 = J[0, j], J[1, j], J[2, j]
        if task == TASK_POSE:
            out[0, j] = w0
            out[1, j] = w1
            out[2, j] = w2
        out[r0, j] = (J[3, j] - (t1 * w2 - t2 * w1)) * inv_scale
        out[r0 + 1, j] = (J[4, j] - (t2 * w0 - t0 * w2)) * inv_scale
        out[r0 + 2, j] = (J[5, j] - (t0 * w1 - t1 * w0)) * inv_scale
    return r0 + 3


@njit(cache=True)
def _gram(A, d, n, G) -> int:
    """G = A Aᵀ (d ≤ n) or Aᵀ A of A[:d, :n]; returns its size s = min(d, n)."""
    if d <= n:
        for a in range(d):
            for b in range(a, d):
                acc = 0.0
                for k in range(n):
                    acc += A[a, k] * A[b, k]
                G[a, b] = acc
                G[b, a] = acc
        return d
    for a in range(n):
        for b in range(a, n):
            acc = 0.0
            for k in range(d):
                acc += A[k, a] * A[k, b]
            G[a, b] = acc
            G[b, a] = acc
    return n


@njit(cache=True)
def _cholesky(G, s, L) -> bool:
    """Lower Cholesky factor of G[:s, :s] into L; False when a pivot is not positive."""
    for j in range(s):
        acc = G[j, j]
        for k in range(j):
            acc -= L[j, k] * L[j, k]
        if not acc > 0.0:
            return False
        L[j, j] = math.sqrt(acc)
        for i in range(j + 1, s):
            acc2 = G[i, j]
            for k in range(j):
                acc2 -= L[i, k] * L[j, k]
            L[i, j] = acc2 / L[j, j]
    return True


@njit(cache=True)
def _rayleigh(G, s, x) -> float:
    """xᵀ G x / xᵀ x."""
    num = 0.0
    den = 0.0
    for a in range(s):
        acc = 0.0
        for b in range(s):
            acc += G[a, b] * x[b]
        num += x[a] * acc
        den += x[a] * x[a]
    return num / den if den > 0.0 else 0.0


@njit(cache=True)
def _bound(G, s, L, x, y) -> float:
    """Upper bound √(R(x_a) / R(x_b)) of κ⁻¹ from inverse and power iteration (L: Cholesky of G).

    No normalisation between steps (the Rayleigh quotient does not see scale; with Cholesky's pivots
    above 1e-16 · λ_max nothing over- or underflows in these few steps)."""
    for a in range(s):
        y[a] = 1.0 / L[a, a]  # y holds the reciprocal pivots until the power iteration
    start = 0
    for a in range(1, s):  # inverse iteration from the unit vector of the smallest diagonal entry
        if G[a, a] < G[start, start]:
            start = a
    for a in range(s):
        x[a] = 1.0 if a == start else 0.0
    for _ in range(INVERSE_STEPS):  # x ← G⁻¹ x: L z = x (z into x, in place), then Lᵀ x = z
        for a in range(s):
            acc = x[a]
            for k in range(a):
                acc -= L[a, k] * x[k]
            x[a] = acc * y[a]
        for a in range(s - 1, -1, -1):
            acc = x[a]
            for k in range(a + 1, s):
                acc -= L[k, a] * x[k]
            x[a] = acc * y[a]
    low = _rayleigh(G, s, x)
    top = 0
    for a in range(1, s):  # power iteration from the column of the largest diagonal entry
        if G[a, a] > G[top, top]:
            top = a
    for a in range(s):
        y[a] = G[a, top]
    for step in range(POWER_STEPS):
        src, dst = (y, x) if step % 2 == 0 else (x, y)
        for a in range(s):
            acc = 0.0
            for b in range(s):
                acc += G[a, b] * src[b]
            dst[a] = acc
    high = _rayleigh(G, s, y if POWER_STEPS % 2 == 0 else x)
    if not high > 0.0:
        return 1.0
    return min(math.sqrt(max(low, 0.0) / high), 1.0)


@njit(cache=True)
def _eigenvalues(G, s, A, out) -> None:
    """Eigenvalues of the symmetric G[:s, :s] into out[:s], descending (cyclic Jacobi on the copy A)."""
    for a in range(s):
        for b in range(s):
            A[a, b] = G[a, b]
    for _ in range(JACOBI_SWEEPS):
        off = 0.0
        diag = 0.0
        for p in range(s):
            diag += A[p, p] * A[p, p]
            for q in range(p + 1, s):
                off += A[p, q] * A[p, q]
        if off <= JACOBI_TOL * diag:
            break
        for p in range(s - 1):
            for q in range(p + 1, s):
                apq = A[p, q]
                if apq == 0.0:
                    continue
                theta = (A[q, q] - A[p, p]) / (2.0 * apq)
                t = 1.0 / (abs(theta) + math.sqrt(theta * theta + 1.0))
                if theta < 0.0:
                    t = -t
                c = 1.0 / math.sqrt(t * t + 1.0)
                sn = t * c
                for k in range(s):
                    akp = A[k, p]
                    akq = A[k, q]
                    A[k, p] = c * akp - sn * akq
                    A[k, q] = sn * akp + c * akq
                for k in range(s):
                    apk = A[p, k]
                    aqk = A[q, k]
                    A[p, k] = c * apk - sn * aqk
                    A[q, k] = sn * apk + c * aqk
    for a in range(s):
        out[a] = A[a, a]
    for a in range(1, s):  # insertion sort, descending
        v = out[a]
        b = a - 1
        while b >= 0 and out[b] < v:
            out[b + 1] = out[b]
            b -= 1
        out[b + 1] = v


@njit(cache=True)
def inverse_condition(G, s, rank, A, ev) -> float:
    """κ⁻¹ = √(λ_rank / λ_1) of the Gram matrix G[:s, :s] (0 at a singularity); A (6, 6), ev (6,) work."""
    _eigenvalues(G, s, A, ev)
    if not ev[0] > 0.0:
        return 0.0
    return math.sqrt(max(ev[rank - 1], 0.0) / ev[0])


@njit(cache=True, parallel=True)
def sample_values(T, J, origin, inv_voxel, shape, axis, bands, sectors, band_scale, sector_scale, task,
                  basis, inv_scale, w_factor, rank, best_ic, flat, orient, w, ic):
    """Per-sample values of one block, in parallel.

    T (k, 4, 4) tip poses; J (k, 6, n) space Jacobians, or (0, 6, n) for positions and orientations only;
    origin (3,), inv_voxel = 1 / edge, shape (3,) int64; axis 0/1/2: the tool axis giving the approach
    direction; basis (r, d) orthonormal columns, or (0, 0) for no projection; inv_scale = 1 / L;
    w_factor: L^k, the units of w back from the scaled rows (w = √det G · w_factor); best_ic (V,): the
    map's best κ⁻¹ so far (read only). Outputs (k,): flat voxel index, orientation bin, manipulability w
    and κ⁻¹, or −1 where the bound shows it cannot beat best_ic.
    """
    k = T.shape[0]
    with_jacobian = J.shape[0] > 0
    n = J.shape[2]
    project = basis.shape[0] > 0
    nblocks = (k + BLOCK - 1) // BLOCK
    for blk in prange(nblocks):
        rows = np.empty((6, max(n, 1)))
        proj = np.empty((6, max(n, 1)))
        G = np.empty((GRAM_MAX, GRAM_MAX))
        L = np.zeros((GRAM_MAX, GRAM_MAX))
        A = np.empty((GRAM_MAX, GRAM_MAX))
        x = np.empty(GRAM_MAX)
        y = np.empty(GRAM_MAX)
        for i in range(blk * BLOCK, min(k, (blk + 1) * BLOCK)):
            Ti = T[i]
            flat[i] = _voxel(Ti[0, 3], Ti[1, 3], Ti[2, 3], origin, inv_voxel, shape)
            orient[i] = _orientation(Ti[0, axis], Ti[1, axis], Ti[2, axis], bands, sectors, band_scale,
                                     sector_scale)
            if not with_jacobian:
                continue
            r = _task_rows(Ti, J[i], task, inv_scale, rows)
            d = r
            A_task = rows
            if project:
                d = basis.shape[1]
                for a in range(d):
                    for j in range(n):
                        acc = 0.0
                        for b in range(r):
                            acc += basis[b, a] * rows[b, j]
                        proj[a, j] = acc
                A_task = proj
            s = _gram(A_task, d, n, G)
            if rank == s:
                if not _cholesky(G, s, L):
                    w[i] = 0.0  # numerically singular (κ⁻¹ ≲ 1e-8): w and κ⁻¹ count as 0,
                    ic[i] = -1.0  # which never raises a best
                    continue
                det_root = 1.0
                for a in range(s):
                    det_root *= L[a, a]
                w[i] = det_root * w_factor
                best = best_ic[flat[i]]
                if best < PRUNE_FLOOR or _bound(G, s, L, x, y) + PRUNE_MARGIN >= best:
                    ic[i] = inverse_condition(G, s, rank, A, x)
                else:
                    ic[i] = -1.0
            else:  # a chain whose generic rank is below s: eigenvalues for both measures
                _eigenvalues(G, s, A, x)
                prod = 1.0
                for a in range(rank):
                    prod *= max(x[a], 0.0)
                w[i] = math.sqrt(prod) * w_factor
                ic[i] = math.sqrt(max(x[rank - 1], 0.0) / x[0]) if x[0] > 0.0 else 0.0


@njit(cache=True)
def scatter(T, flat, orient, w, ic, with_jacobian, counts, best_w, best_ic, bits, stats) -> int:
    """Accumulate one block into the map (serial; exact operations). Returns the κ⁻¹ values used
    (samples not skipped by the bound).

    counts (V,) int64, best_w (V,), best_ic (V,) float64, bits (V, W) uint64; stats (7,):
    [max |p|, min x, min y, min z, max x, max y, max z] of the tip positions."""
    solved = 0
    one = np.uint64(1)
    for i in range(flat.shape[0]):
        v = flat[i]
        counts[v] += 1
        b = orient[i]
        bits[v, b >> 6] |= one << np.uint64(b & 63)
        p0, p1, p2 = T[i, 0, 3], T[i, 1, 3], T[i, 2, 3]
        stats[0] = max(stats[0], math.sqrt(p0 * p0 + p1 * p1 + p2 * p2))
        stats[1] = min(stats[1], p0)
        stats[2] = min(stats[2], p1)
        stats[3] = min(stats[3], p2)
        stats[4] = max(stats[4], p0)
        stats[5] = max(stats[5], p1)
        stats[6] = max(stats[6], p2)
        if not with_jacobian:
            continue
        if w[i] > best_w[v]:
            best_w[v] = w[i]
        if ic[i] >= 0.0:
            solved += 1
            if ic[i] > best_ic[v]:
                best_ic[v] = ic[i]
    return solved
