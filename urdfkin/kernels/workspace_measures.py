"""Compiled Jacobian measures of :mod:`urdfkin.workspace`: manipulability and inverse condition
numbers of sampled configurations (their voxels by :mod:`urdfkin.kernels.workspace`).

Plain arrays in, plain arrays out; the numpy reference of every function is in
:mod:`urdfkin.workspace.measures` (tests/test_workspace_kernels.py checks that they agree).

Per sample i (tip pose T[i] (4, 4) in the base frame, space Jacobian J[i] (6, n), rows (ω; v)):

- the task Jacobian J̃ (d × n): world-aligned rows (ω; (v − t × ω) / L) for TASK_POSE, (v − t × ω) / L
  for TASK_POSITION (t the tip position, L the length scale), optionally projected on an orthonormal
  ``basis`` (r × d) of the rows the arm can move in (planar arms: the plane);
- G = J̃ J̃ᵀ (d ≤ n) or J̃ᵀ J̃ (s = min(d, n)); manipulability w = ∏ of the ``rank`` largest singular
  values of J̃ times L^(translational rows): with rank = s, w = √det G · L^k by Cholesky;
- inverse condition number κ⁻¹ = σ_rank / σ_1 of J̃ (eigenvalues of G by cyclic Jacobi). It is needed only
  where it can beat the voxel's best so far, so each sample first gets upper bounds U = √(l / h) ≥ κ⁻¹
  from an upper bound l ≥ λ_min and a lower bound h ≤ λ_max of G's eigenvalues, in two tiers: tier 1 for
  every sample from the Cholesky factor, l₁ = 1 / max_j (G⁻¹)_jj over the last INVERSE_DIAGONAL_ROWS j
  (every diagonal entry of G⁻¹ is at most 1/λ_min; (G⁻¹)_jj = ‖L⁻¹ e_j‖²) and h₁ = ‖G e_t‖² / G_tt (the
  Rayleigh quotient of G^½ e_t, t the largest diagonal entry); tier 2 for tier 1's survivors, two
  Rayleigh quotients (x_a = G⁻² e_j after INVERSE_STEPS inverse iterations from tier 1's j: R(x_a) ≥
  λ_min; x_b = G e_t after POWER_STEPS power iterations: R(x_b) ≤ λ_max). A sample goes on while U +
  PRUNE_MARGIN reaches the voxel's best from earlier blocks (or that best is below PRUNE_FLOOR), and the
  Jacobi solve runs on tier 2's survivors only. A skipped sample cannot beat that best, so the maxima
  are exact and the same whatever the order of the samples, the blocks or the chunks (and whatever the
  bounds: they only decide which samples are solved).

:func:`sample_values` computes the Jacobian measures in parallel, SOA samples at a time stored
structure-of-arrays (one row per matrix entry, one column per sample) so that the loops run across
samples and vectorise.
"""

from __future__ import annotations

import math

import numpy as np

from urdfkin.kernels.jit import FASTMATH, njit, prange
from urdfkin.kernels.workspace import _voxel
from urdfkin.kernels.workspace_jacobi import _eigenvalues, solve_lockstep

__all__ = ["sample_values", "TASK_POSE", "TASK_POSITION"]

TASK_POSE, TASK_POSITION = 0, 1
GRAM_MAX = 6
"""Largest Gram matrix: min(task rows, n) ≤ 6."""
SOA = 128
"""Samples per structure-of-arrays block of :func:`block_measures` (one FK block of the fused pipeline; the
work arrays stay in L2). Its loops make one pass over the block per matrix entry (32 samples, whose
arrays fit in L1, measured ~15 % slower: the passes' fixed cost); the fused pipeline solves κ⁻¹ from a
per-thread queue (QUEUE), :func:`sample_values` per block."""
POWER_STEPS, INVERSE_STEPS = 1, 2
"""Iterations behind tier 2's Rayleigh quotients (more: a tighter bound, fewer Jacobi solves). On UR5
maps a second power step changed the solves by < 1 %; inverse iteration started from tier 1's j (the
largest (G⁻¹)_jj) needs two steps to leave ~2 % of the samples for Jacobi (from G's smallest diagonal
entry two steps left 5 %)."""
INVERSE_DIAGONAL_ROWS = 3
"""Tier 1 takes max (G⁻¹)_jj over the last this many j only (any j gives a valid bound): their
substitutions are 10 of the 56 multiply-adds of all six; on UR5 pose maps (the translational rows last)
the largest entry is among them for 98 % of samples, and tier 1's survivors went from 10.94 to 10.98 %
(2·10⁵ samples against the map of 3·10⁷), while tier 1 took ~58 → ~15 ns a sample."""
PRUNE_MARGIN = 1e-9
"""Rounding allowance of the bound U against the Jacobi value (their errors are ~1e-13 for κ⁻¹ ≥ PRUNE_FLOOR)."""
PRUNE_FLOOR = 1e-3
"""Below this voxel best every sample is solved exactly (the bound's rounding is relative to κ⁻¹)."""


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _rayleigh_soa(G, s, x, m, out) -> None:
    """out[b] = x_bᵀ G_b x_b / x_bᵀ x_b for the m samples of a block (G (6, 6, SOA), x (6, SOA))."""
    for b in range(m):
        out[b] = 0.0
    for a in range(s):
        for c in range(s):
            for b in range(m):
                out[b] += x[a, b] * G[a, c, b] * x[c, b]
    for b in range(m):
        den = 0.0
        for a in range(s):
            den += x[a, b] * x[a, b]
        out[b] = out[b] / den if den > 0.0 else 0.0


@njit(cache=True, fastmath=FASTMATH)
def _translational_row(t0, t1, t2, w0, w1, w2, v0, v1, v2, inv_scale):
    """(v − t × ω) / L of one space Jacobian column (ω, v) at the tip position t (the one formula of both
    layouts below, compiled on its own: the same bits whichever calls it)."""
    return ((v0 - (t1 * w2 - t2 * w1)) * inv_scale, (v1 - (t2 * w0 - t0 * w2)) * inv_scale,
            (v2 - (t0 * w1 - t1 * w0)) * inv_scale)


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _task_rows(T, J, start, m, task, inv_scale, origin, inv_voxel, shape, flat, R) -> None:
    """flat[start + b] ← the voxel of sample start + b, R[row, joint, b] ← its world-aligned, scaled task
    rows (ω; (v − t × ω) / L) or (v − t × ω) / L, for b < m."""
    n = J.shape[2]
    r0 = 3 if task == TASK_POSE else 0
    for b in range(m):
        i = start + b
        t0, t1, t2 = T[i, 0, 3], T[i, 1, 3], T[i, 2, 3]
        flat[i] = _voxel(t0, t1, t2, origin, inv_voxel, shape)
        for j in range(n):
            w0, w1, w2 = J[i, 0, j], J[i, 1, j], J[i, 2, j]
            if task == TASK_POSE:
                R[0, j, b] = w0
                R[1, j, b] = w1
                R[2, j, b] = w2
            R[r0, j, b], R[r0 + 1, j, b], R[r0 + 2, j, b] = _translational_row(
                t0, t1, t2, w0, w1, w2, J[i, 3, j], J[i, 4, j], J[i, 5, j], inv_scale)


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _task_rows_soa(W, tip, Jb, X, start, m, task, inv_scale, origin, inv_voxel, shape, flat, R) -> None:
    """:func:`_task_rows` (same values) of the samples in columns start … start + m − 1 of fk's block
    arrays: Jb (6 n, ·) the space columns (row r·n + k), W rows tip … tip + 11 the tip poses' 3×4 rows
    (urdfkin.kernels.fk.space_columns_block / tip_rows_block), the voxels from the points in X's rows
    0..2 (the same tips, or those with a first factor put back); loops across the samples."""
    n = Jb.shape[0] // 6
    r0 = 3 if task == TASK_POSE else 0
    for b in range(m):
        flat[start + b] = _voxel(X[0, start + b], X[1, start + b], X[2, start + b], origin, inv_voxel, shape)
    for j in range(n):
        for b in range(m):
            i = start + b
            w0, w1, w2 = Jb[j, i], Jb[n + j, i], Jb[2 * n + j, i]
            if task == TASK_POSE:
                R[0, j, b] = w0
                R[1, j, b] = w1
                R[2, j, b] = w2
            R[r0, j, b], R[r0 + 1, j, b], R[r0 + 2, j, b] = _translational_row(
                W[tip + 3, i], W[tip + 7, i], W[tip + 11, i], w0, w1, w2, Jb[3 * n + j, i], Jb[4 * n + j, i],
                Jb[5 * n + j, i], inv_scale)


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _project(basis, R, r, n, m, P) -> None:
    """P[a, j, b] ← Σ_c basis[c, a] R[c, j, b] for the r task rows R: the rows on the basis (r, d)."""
    for a in range(basis.shape[1]):
        for j in range(n):
            for b in range(m):
                P[a, j, b] = 0.0
            for c in range(r):
                coef = basis[c, a]
                for b in range(m):
                    P[a, j, b] += coef * R[c, j, b]


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _gram(rows, d, n, m, G) -> None:
    """G[:s, :s, b] ← J̃ J̃ᵀ (d ≤ n) or J̃ᵀ J̃ of the d × n matrices rows[:d, :n, b], s = min(d, n)."""
    s = min(d, n)
    for a in range(s):
        for c in range(a, s):
            for b in range(m):
                G[a, c, b] = 0.0
            if d <= n:
                for j in range(n):
                    for b in range(m):
                        G[a, c, b] += rows[a, j, b] * rows[c, j, b]
            else:
                for k in range(d):
                    for b in range(m):
                        G[a, c, b] += rows[k, a, b] * rows[k, c, b]
            for b in range(m):
                G[c, a, b] = G[a, c, b]


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _eigen_measures(G, s, rank, m, w_factor, start, w, ic, A, ev) -> None:
    """w and κ⁻¹ of the m Gram matrices G[:s, :s, b] from their eigenvalues, sample by sample (a chain
    whose generic rank is below s)."""
    for b in range(m):
        for a in range(s):
            for c in range(s):
                A[a, c] = G[a, c, b]
        _eigenvalues(A, s, A, ev)
        prod = 1.0
        for a in range(rank):
            prod *= max(ev[a], 0.0)
        w[start + b] = math.sqrt(prod) * w_factor
        ic[start + b] = math.sqrt(max(ev[rank - 1], 0.0) / ev[0]) if ev[0] > 0.0 else 0.0


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _cholesky(G, s, m, L, inv, low, high, ok) -> None:
    """G[:s, :s, b] = L Lᵀ for b < m; inv[j, b] ← 1 / L[j, j, b]; ok[b] ← every pivot positive (else the
    pivot is taken as 1). low, high (≥ m,): work."""
    for b in range(m):
        ok[b] = True
    for jj in range(s):
        for b in range(m):
            low[b] = G[jj, jj, b]
        for kk in range(jj):
            for b in range(m):
                low[b] -= L[jj, kk, b] * L[jj, kk, b]
        for b in range(m):
            ok[b] = ok[b] and low[b] > 0.0
            L[jj, jj, b] = math.sqrt(low[b]) if low[b] > 0.0 else 1.0
            inv[jj, b] = 1.0 / L[jj, jj, b]
        for ii in range(jj + 1, s):
            for b in range(m):
                high[b] = G[ii, jj, b]
            for kk in range(jj):
                for b in range(m):
                    high[b] -= L[ii, kk, b] * L[jj, kk, b]
            for b in range(m):
                L[ii, jj, b] = high[b] * inv[jj, b]


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _determinant_measure(L, s, m, ok, w_factor, start, w, low) -> None:
    """w[start + b] ← √det G · w_factor = ∏ L_jj · w_factor (0 where the Cholesky failed); low: work."""
    for b in range(m):
        low[b] = 1.0
    for jj in range(s):
        for b in range(m):
            low[b] *= L[jj, jj, b]
    for b in range(m):
        w[start + b] = low[b] * w_factor if ok[b] else 0.0


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _inverse_diagonal(L, inv, s, m, z, acc, low, starts) -> None:
    """Tier 1's l₁ (see module): low[b] ← 1 / max_j (G_b⁻¹)_jj ≥ λ_min over the last
    INVERSE_DIAGONAL_ROWS j, starts[b] ← that j, from the Cholesky factor L (inv: 1 / its diagonal);
    (G⁻¹)_jj = ‖z‖², L z = e_j by forward substitution (z[j:] only: z's first j entries are 0).
    z (≥ s, ≥ m), acc (≥ m,): work."""
    first = max(s - INVERSE_DIAGONAL_ROWS, 0)
    for b in range(m):
        low[b] = 0.0  # the largest (G⁻¹)_jj so far
        starts[b] = first
    for j in range(first, s):
        for b in range(m):
            z[j, b] = inv[j, b]
            acc[b] = inv[j, b] * inv[j, b]
        for a in range(j + 1, s):
            for b in range(m):
                z[a, b] = 0.0
            for kk in range(j, a):
                for b in range(m):
                    z[a, b] -= L[a, kk, b] * z[kk, b]
            for b in range(m):
                z[a, b] *= inv[a, b]
                acc[b] += z[a, b] * z[a, b]
        for b in range(m):
            larger = acc[b] > low[b]
            starts[b] = j if larger else starts[b]
            low[b] = acc[b] if larger else low[b]
    for b in range(m):
        low[b] = 1.0 / low[b] if low[b] > 0.0 else 0.0


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _column_bound(G, s, m, acc, top, high) -> None:
    """Tier 1's h₁ (see module): high[b] ← ‖G_b e_t‖² / (G_b)_tt ≤ λ_max, t the (first) largest diagonal
    entry (0 where that entry is not positive); every column's norm, then selects: vectorised.
    acc, top (≥ m,): work."""
    for t in range(s):
        for b in range(m):
            acc[b] = 0.0
        for a in range(s):
            for b in range(m):
                acc[b] += G[a, t, b] * G[a, t, b]
        for b in range(m):
            d = G[t, t, b]
            larger = (t == 0) | (d > top[b])
            top[b] = d if larger else top[b]
            high[b] = acc[b] if larger else high[b]
    for b in range(m):
        high[b] = high[b] / top[b] if top[b] > 0.0 else 0.0


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _inverse_iteration(L, inv, s, m, x, starts) -> None:
    """x[:s, b] ← G_b⁻² e (INVERSE_STEPS solves L z = x, Lᵀ x = z, in place; no normalising needed), e
    the unit vector e_j of j = starts[b]."""
    for b in range(m):
        for a in range(s):
            x[a, b] = 1.0 if a == starts[b] else 0.0
    for _ in range(INVERSE_STEPS):
        for a in range(s):
            for kk in range(a):
                for b in range(m):
                    x[a, b] -= L[a, kk, b] * x[kk, b]
            for b in range(m):
                x[a, b] *= inv[a, b]
        for a in range(s - 1, -1, -1):
            for kk in range(a + 1, s):
                for b in range(m):
                    x[a, b] -= L[kk, a, b] * x[kk, b]
            for b in range(m):
                x[a, b] *= inv[a, b]


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _power_iteration(G, s, m, x, y) -> None:
    """y[:s, b] ← G_b^POWER_STEPS times G_b's column of its largest diagonal entry; x: work."""
    for b in range(m):
        top = 0
        for a in range(1, s):
            if G[a, a, b] > G[top, top, b]:
                top = a
        for a in range(s):
            y[a, b] = G[a, top, b]
    for _ in range(POWER_STEPS):
        for a in range(s):
            for b in range(m):
                x[a, b] = 0.0
            for c in range(s):
                for b in range(m):
                    x[a, b] += G[a, c, b] * y[c, b]
        for a in range(s):
            for b in range(m):
                y[a, b] = x[a, b]


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _gather(best_ic, flat, start, m, out) -> None:
    """out[b] ← best_ic[flat[start + b]], b < m: the voxels' bests in one loop of loads only (misses at
    random voxels of a map far larger than the caches overlap, ~10 in flight)."""
    for b in range(m):
        out[b] = best_ic[flat[start + b]]


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _to_solve(m, ok, low, high, bests, idx) -> int:
    """The samples whose κ⁻¹ can beat their voxel's best (see module): their b into idx, their number
    returned. low ≥ λ_min, high ≤ λ_max: the Rayleigh quotients; ok: the Cholesky succeeded (else the
    sample is numerically singular, κ⁻¹ ≲ 1e-8: w and κ⁻¹ count as 0, which never raises a best);
    bests: the voxels' best κ⁻¹ (:func:`_gather`). ok ← whether kept. Branch-free (every b is written to
    idx, the count advances only for the kept ones)."""
    for b in range(m):  # √(low / high) + PRUNE_MARGIN ≥ best, squared (no root, no division): vectorised
        best = bests[b]
        t = best - PRUNE_MARGIN
        ok[b] = ok[b] & ((best < PRUNE_FLOOR) | (t <= 0.0) | ~(high[b] > 0.0) | ~(low[b] < t * t * high[b]))
    need = 0
    for b in range(m):
        idx[need] = b
        need += 1 if ok[b] else 0
    return need


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _refine(G, s, m, bests, starts, L, inv, x, y, low, high, ok, keep) -> int:
    """Tier 2 (see module) of the m Gram matrices G[:s, :s, b] (tier 1's survivors; bests: their voxels'
    best κ⁻¹, starts: tier 1's j): the ones that can still beat their best into keep, their number
    returned (a matrix whose Cholesky fails here is kept: its bound is not known). L, inv, x, y, low,
    high, ok: work."""
    _cholesky(G, s, m, L, inv, low, high, ok)
    _inverse_iteration(L, inv, s, m, x, starts)
    _rayleigh_soa(G, s, x, m, low)  # ≥ λ_min
    _power_iteration(G, s, m, x, y)
    _rayleigh_soa(G, s, y, m, high)  # ≤ λ_max
    for b in range(m):
        high[b] = high[b] if ok[b] else 0.0  # bound 1: kept
        ok[b] = True
    return _to_solve(m, ok, low, high, bests, keep)


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _to_front(G, s, count, order) -> None:
    """G[:s, :s, j] ← G[:s, :s, order[j]] for j < count (order[j] ≥ j, increasing: in place)."""
    for a in range(s):
        for c in range(s):
            for j in range(count):
                G[a, c, j] = G[a, c, order[j]]


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _solve_selected(G, s, need, idx, start, ic, bests, starts, L, inv, x, y, low, high, ok, keep) -> None:
    """ic[start + idx[j]] ← κ⁻¹ of the Gram matrices idx[:need] that tier 2 keeps (:func:`_refine`,
    then :func:`solve_lockstep`); they are first moved to the front of G with their bests and starts
    (idx[j] ≥ j: in place), idx[j] becoming start + idx[j], and the kept ones again. The rest: work."""
    _to_front(G, s, need, idx)
    for j in range(need):
        bests[j] = bests[idx[j]]
        starts[j] = starts[idx[j]]
        idx[j] += start
    kept = _refine(G, s, need, bests, starts, L, inv, x, y, low, high, ok, keep)
    _to_front(G, s, kept, keep)
    for j in range(kept):
        idx[j] = idx[keep[j]]
    solve_lockstep(G, s, kept, idx, ic, ok, low, high, x)


QUEUE = 1024
"""Gram matrices a fused-pipeline thread collects (tier 1's survivors, :func:`enqueue`) before tier 2
and one lockstep Jacobi solve of its survivors (:func:`flush`): ~1/5 of the queue, so that the solve's
per-pass cost is spread over ~100–200 matrices (1 thread: ~3.3 µs a matrix over 8, ~1.6 µs over 64
or more)."""


@njit(cache=True)
def queue_work():
    """The work arrays of :func:`enqueue` / :func:`flush`: QG (GRAM_MAX, GRAM_MAX, QUEUE), dest (QUEUE,)
    int64, the voxels' bests (QUEUE,) and tier 1's starts (QUEUE,) int64, and the solve's active
    (QUEUE,) bool, off, diag (QUEUE,), R (3, QUEUE)."""
    return (np.zeros((GRAM_MAX, GRAM_MAX, QUEUE)), np.empty(QUEUE, np.int64), np.empty(QUEUE),
            np.empty(QUEUE, np.int64), np.empty(QUEUE, np.bool_), np.empty(QUEUE), np.empty(QUEUE),
            np.empty((3, QUEUE)))


@njit(cache=True)
def enqueue(work, s, need, s0, queue, qn) -> int:
    """Append the Gram matrices that a :func:`block_measures` call (solve=False, on samples s0 …; its
    work arrays ``work``) left to solve to the queue (from :func:`queue_work`) holding qn, each with its
    sample s0 + idx[j] as destination, its voxel's best and tier 1's start; returns the new count."""
    _, _, G, _, _, _, _, _, _, _, _, _, idx, bests, starts, _ = work  # measure_work's order
    QG, dest, qbest, qstart = queue[0], queue[1], queue[2], queue[3]
    for a in range(s):
        for c in range(s):
            for j in range(need):
                QG[a, c, qn + j] = G[a, c, idx[j]]
    for j in range(need):
        dest[qn + j] = s0 + idx[j]
        qbest[qn + j] = bests[idx[j]]
        qstart[qn + j] = starts[idx[j]]
    return qn + need


@njit(cache=True)
def relocate(queue, q0, qn, where) -> None:
    """Destinations q0 … qn − 1 of the queue ← where[destination] (the samples' places in the output)."""
    dest = queue[1]
    for j in range(q0, qn):
        dest[j] = where[dest[j]]


@njit(cache=True)
def flush(queue, work, s, qn, ic) -> None:
    """ic[dest[j]] ← κ⁻¹ of those of the qn queued Gram matrices that can beat their voxel's best, by one
    :func:`solve_lockstep` of them moved to the queue's front: the ones whose best is below PRUNE_FLOOR
    as they are, the others if tier 2 keeps them (:func:`_refine`, SOA at a time in work from
    :func:`measure_work`); the others' ic stay as they are (−1)."""
    QG, dest, qbest, qstart, active, off, diag, R = queue
    _, _, G, L, inv, x, y, low, high, ok, _, _, tdest, bests, starts, keep = work
    kept = np.int64(0)  # the front: kept ≤ every queue place still to be read (np.int64, not a
    # literal 0: _refine's and solve_lockstep's kernels compile once, see urdfkin.kernels.fk)
    for c0 in range(0, qn, SOA):
        m = min(SOA, qn - c0)
        u = np.int64(0)
        for j in range(m):
            q = c0 + j
            if qbest[q] < PRUNE_FLOOR:  # solved whatever its bound
                for a in range(s):
                    for c in range(s):
                        QG[a, c, kept] = QG[a, c, q]
                dest[kept] = dest[q]
                kept += 1
            else:  # to tier 2
                for a in range(s):
                    for c in range(s):
                        G[a, c, u] = QG[a, c, q]
                bests[u], starts[u], tdest[u] = qbest[q], qstart[q], dest[q]
                u += 1
        more = _refine(G, s, u, bests, starts, L, inv, x, y, low, high, ok, keep) if u > 0 else 0
        for a in range(s):
            for c in range(s):
                for j in range(more):
                    QG[a, c, kept + j] = G[a, c, keep[j]]
        for j in range(more):
            dest[kept + j] = tdest[keep[j]]
        kept += more
    if kept > 0:
        solve_lockstep(QG, s, kept, dest, ic, active, off, diag, R)


@njit(cache=True)
def gram_size(task, basis, n) -> int:
    """s = min(d, n), the Gram matrix size: d = the basis's columns, else 6 (pose) or 3 (position) rows."""
    return min(basis.shape[1] if basis.shape[0] > 0 else (6 if task == TASK_POSE else 3), n)


@njit(cache=True)
def _measures_of_rows(n, start, m, task, basis, w_factor, rank, best_ic, flat, w, ic, R, P, G, L, inv, x, y, low,
                      high, ok, A, ev, idx, bests, starts, keep, solve) -> int:
    """The manipulability and κ⁻¹ of samples start … start + m − 1 from their task rows R and voxels flat
    (structure of arrays, see module); returns the κ⁻¹ left to solve (solve=False: idx[:need] in G, ic
    still −1), else 0."""
    r = 6 if task == TASK_POSE else 3
    _gather(best_ic, flat, start, m, bests)  # first: the misses complete while the rows are worked on
    d = r
    rows = R
    if basis.shape[0] > 0:  # project on the directions the arm moves in
        d = basis.shape[1]
        _project(basis, R, r, n, m, P)
        rows = P
    s = gram_size(task, basis, n)
    _gram(rows, d, n, m, G)
    if rank < s:
        _eigen_measures(G, s, rank, m, w_factor, start, w, ic, A, ev)
        return 0
    _cholesky(G, s, m, L, inv, low, high, ok)
    _determinant_measure(L, s, m, ok, w_factor, start, w, low)
    _inverse_diagonal(L, inv, s, m, x, high, low, starts)  # tier 1: l₁ ≥ λ_min
    _column_bound(G, s, m, y[0], y[1], high)  # h₁ ≤ λ_max
    for b in range(m):
        ic[start + b] = -1.0
    need = _to_solve(m, ok, low, high, bests, idx)
    if not solve:
        return need
    if need > 0:
        _solve_selected(G, s, need, idx, start, ic, bests, starts, L, inv, x, y, low, high, ok, keep)
    return 0


@njit(cache=True)
def measure_work(n):
    """The work arrays of :func:`block_measures` for chains of n joints (allocate once, reuse per call)."""
    return (np.empty((6, n, SOA)), np.empty((6, n, SOA)), np.empty((GRAM_MAX, GRAM_MAX, SOA)),
            np.zeros((GRAM_MAX, GRAM_MAX, SOA)), np.empty((GRAM_MAX, SOA)), np.empty((GRAM_MAX, SOA)),
            np.empty((GRAM_MAX, SOA)), np.empty(SOA), np.empty(SOA), np.empty(SOA, dtype=np.bool_),
            np.empty((GRAM_MAX, GRAM_MAX)), np.empty(GRAM_MAX), np.empty(SOA, np.int64), np.empty(SOA),
            np.empty(SOA, np.int64), np.empty(SOA, np.int64))


@njit(cache=True)
def block_measures(T, J, start, m, task, basis, inv_scale, w_factor, rank, best_ic, origin, inv_voxel, shape,
                   flat, w, ic, work, solve=True) -> int:
    """Voxel, w and κ⁻¹ (or −1) of samples start … start + m − 1 (m ≤ SOA) of T (k, 4, 4), J (k, 6, n) into
    flat, w, ic (k,), as :func:`sample_values` (its arguments); work: from :func:`measure_work`.
    solve=False: the κ⁻¹ that need the exact solve are left at −1 and their number returned (their
    Gram matrices in work, for :func:`enqueue`)."""
    R, P, G, L, inv, x, y, low, high, ok, A, ev, idx, bests, starts, keep = work
    _task_rows(T, J, start, m, task, inv_scale, origin, inv_voxel, shape, flat, R)
    return _measures_of_rows(J.shape[2], start, m, task, basis, w_factor, rank, best_ic, flat, w, ic, R, P, G, L, inv,
                             x, y, low, high, ok, A, ev, idx, bests, starts, keep, solve)


@njit(cache=True)
def block_measures_soa(W, tip, Jb, X, start, m, task, basis, inv_scale, w_factor, rank, best_ic, origin, inv_voxel,
                       shape, flat, w, ic, work, solve=True) -> int:
    """:func:`block_measures` (the same values) of the samples in columns start … start + m − 1 of fk's
    block arrays (see :func:`_task_rows_soa`), without poses and Jacobians stored per sample."""
    R, P, G, L, inv, x, y, low, high, ok, A, ev, idx, bests, starts, keep = work
    _task_rows_soa(W, tip, Jb, X, start, m, task, inv_scale, origin, inv_voxel, shape, flat, R)
    return _measures_of_rows(Jb.shape[0] // 6, start, m, task, basis, w_factor, rank, best_ic, flat, w, ic, R, P, G,
                             L, inv, x, y, low, high, ok, A, ev, idx, bests, starts, keep, solve)


@njit(cache=True, parallel=True)
def sample_values(T, J, origin, inv_voxel, shape, task, basis, inv_scale, w_factor, rank, best_ic, flat, w, ic):
    """Voxel, manipulability and inverse condition of every sample of a block, in parallel.

    T (k, 4, 4) tip poses, J (k, 6, n) space Jacobians; origin (3,), inv_voxel = 1 / edge, shape (3,)
    int64; basis (r, d) orthonormal columns, or (0, 0) for no projection; inv_scale = 1 / L; w_factor:
    L^k, the units of w back from the scaled rows (w = √det G · w_factor); best_ic (V,): the map's best
    κ⁻¹ so far (read only). Outputs (k,): flat voxel index, w, and κ⁻¹ or −1 where the bound shows it
    cannot beat best_ic.
    """
    k = T.shape[0]
    n = J.shape[2]
    nblocks = (k + SOA - 1) // SOA
    for blk in prange(nblocks):
        start = blk * SOA
        block_measures(T, J, start, min(SOA, k - start), task, basis, inv_scale, w_factor, rank, best_ic, origin,
                       inv_voxel, shape, flat, w, ic, measure_work(n))
