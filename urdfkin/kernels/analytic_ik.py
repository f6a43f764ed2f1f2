"""Compiled (numba) analytic IK: the solve of :mod:`urdfkin.ik.analytic_solve` on plain arrays, every
stage of a target in one compiled call, batched (``prange`` over blocks of targets).

Per block of :data:`TARGETS_PER_BLOCK` targets: (A) every branch of each target
(:func:`urdfkin.kernels.analytic_branches.branches_block`, the Paden–Kahan subproblems), (B) the poses of
all the block's branches through the one compiled FK (:func:`urdfkin.kernels.fk.fk_block_into` on the chain
packed by :func:`urdfkin.kernels.packing.pack`, ``Chain.packed``: one FK block of K × 16 configurations),
(C) pose errors, duplicates, order and the chosen q (:func:`_select_block`). The numpy modules are the
reference (same branch order, tolerances, selection rule); the kernels' arguments are described in
:mod:`urdfkin.kernels.analytic_branches`. Other kernel modules are imported freely: numba's cache is keyed
on the whole folder (:mod:`urdfkin.kernels.cache`).

Entry points: :func:`solve_batch` (targets (N, 4, 4), the parallel driver from :data:`PARALLEL_MIN`
targets) and :func:`solve_one` (one target on the calling thread, its constants, q0, outputs and work
arrays packed once by :func:`pack_one`, so that numba's dispatch checks four arguments).
"""

from __future__ import annotations

import math

import numpy as np

from urdfkin.kernels.analytic_branches import NAN, _wrap, branches_block
from urdfkin.kernels.arctan import atan2
from urdfkin.kernels.fk import WORK_ROWS, fk_block_into
from urdfkin.kernels.jit import njit, prange, serial_and_parallel

TARGETS_PER_BLOCK = 16
"""Targets per work item: their branches (128 for K = 8) go through one FK block, and the work arrays are
allocated once per block."""
PARALLEL_MIN = 256
"""Batches smaller than this run on the calling thread (starting the thread pool costs ~10 µs)."""


# ------------------------------------------------------------------ stage C: errors, duplicates, order, q
@njit(cache=True)
def _errors(T, r, Td, t):
    """Position error [m] and rotation error [rad] (the angle of R(q)ᵀ R_d by atan2) of the pose T[r]
    against the target Td[t]."""
    dx, dy, dz = Td[t, 0, 3] - T[r, 0, 3], Td[t, 1, 3] - T[r, 1, 3], Td[t, 2, 3] - T[r, 2, 3]
    tr = 0.0
    for i in range(3):
        for j in range(3):
            tr += T[r, j, i] * Td[t, j, i]
    m01 = m10 = m02 = m20 = m12 = m21 = 0.0
    for j in range(3):  # M = R(q)ᵀ R_d
        m01 += T[r, j, 0] * Td[t, j, 1]
        m10 += T[r, j, 1] * Td[t, j, 0]
        m02 += T[r, j, 0] * Td[t, j, 2]
        m20 += T[r, j, 2] * Td[t, j, 0]
        m12 += T[r, j, 1] * Td[t, j, 2]
        m21 += T[r, j, 2] * Td[t, j, 1]
    s = 0.5 * math.sqrt((m21 - m12) ** 2 + (m02 - m20) ** 2 + (m10 - m01) ** 2)
    return math.sqrt(dx * dx + dy * dy + dz * dz), atan2(s, 0.5 * (tr - 1.0))


@njit(cache=True)
def _select_block(Q, free, T, at, K, Td, Q0, st, cnt, skip, lower, upper, ptol, rtol, same, scale, sols, inside,
                  exact, order, q, info):
    """Stage C of targets i = st + t (t < cnt, not skip[t]) from their K branches, rows t K … of Q and free,
    their poses T[at[row]] (:func:`_select_one`): info[i] ← (count, position and rotation errors of q, any
    inside, singular). One call per block, like :func:`urdfkin.kernels.analytic_branches.branches_block`."""
    p2, f2 = ptol * ptol, 8.0 * math.sin(0.5 * min(rtol, math.pi)) ** 2
    for t in range(cnt):
        if skip[t]:
            continue
        i = st + t
        c, e1, e2, a, s = _select_one(Q, free, T, at, t * K, K, Td, Q0, i, lower, upper, p2, f2, same, scale, sols,
                                      inside, exact, order, q)
        info[i, 0], info[i, 1], info[i, 2], info[i, 3], info[i, 4] = c, e1, e2, a, s


@njit(cache=True, inline="always")
def _select_one(Q, free, T, at, o, K, Td, Q0, i, lower, upper, p2, f2, same, scale, sols, inside, exact, order, q):
    """Stage C of target i, T_d = Td[i] (4, 4), from its K branches: rows o … o + K − 1 of Q [rad] and free,
    the pose of row r in T[at[r]] (·, 4, 4) (rows without a root have none): solutions first (sols[i] (K, n),
    NaN-padded), inside[i] (K,), the chosen q[i] (n,), with q0 = Q0[i]; exact, order (K,) are work arrays;
    inlined at numba's level into :func:`_select_block`'s loop (the same flags: none), so that its arrays
    are not reference-counted per target. Returns (count, position error [m] and rotation error [rad] of q,
    any inside, singular).

    A row is exact when ‖Δp‖² ≤ p2 = ptol² and ‖R(q) − R_d‖²_F = 8 sin²(θ/2) ≤ f2 = 8 sin²(rtol/2) (no
    square root or arc tangent per row); the errors themselves are computed for q, and for every row when
    none is exact."""
    n = Q.shape[1]
    count = 0
    for r in range(K):
        exact[r] = False
        if Q[o + r, 0] != Q[o + r, 0]:
            continue
        tr = at[o + r]
        dx, dy, dz = Td[i, 0, 3] - T[tr, 0, 3], Td[i, 1, 3] - T[tr, 1, 3], Td[i, 2, 3] - T[tr, 2, 3]
        if dx * dx + dy * dy + dz * dz > p2:
            continue
        f = 0.0
        for a in range(3):
            for b in range(3):
                f += (T[tr, a, b] - Td[i, a, b]) ** 2
        exact[r] = f <= f2
    for r in range(K):  # solutions, without duplicates, in branch order
        if not exact[r]:
            continue
        dup = False
        for j in range(r):
            if exact[j]:
                dup = True
                for c in range(n):
                    if _angle_differs(Q[o + r, c] - Q[o + j, c], same):
                        dup = False
                        break
                if dup:
                    break
        if not dup:
            order[count] = r
            count += 1
    best, best_d, any_inside, singular = -1, math.inf, False, False
    for s_ in range(K):
        inside[i, s_] = False
        for c in range(n):
            sols[i, s_, c] = NAN
    for s_ in range(count):
        r = order[s_]
        ok = True
        d = 0.0
        for c in range(n):
            v = Q[o + r, c]
            sols[i, s_, c] = v
            ok = ok and lower[c] <= v <= upper[c]
            d += (v - Q0[i, c]) ** 2
        inside[i, s_] = ok
        singular = singular or free[o + r]
        if ok:
            any_inside = True
            if d < best_d:
                best, best_d = r, d
    if best < 0 and count > 0:
        best = order[0]
    if best < 0:  # least squares: the smallest √(pe² + (L re)²)
        ls = math.inf
        for r in range(K):
            if Q[o + r, 0] == Q[o + r, 0]:
                e1, e2 = _errors(T, at[o + r], Td, i)
                e = math.hypot(e1, scale * e2)
                if e < ls:
                    best, ls = r, e
    if best < 0:
        for c in range(n):
            q[i, c] = Q0[i, c]
        return count, NAN, NAN, any_inside, singular
    for c in range(n):
        q[i, c] = Q[o + best, c]
    e1, e2 = _errors(T, at[o + best], Td, i)
    return count, e1, e2, any_inside, singular


@njit(cache=True)
def _angle_differs(d, same):
    """|wrap(d)| > same, for |d| < 3 rad (where wrap(d) = d exactly) without wrap's division and floor."""
    if abs(d) < 3.0:
        return abs(d) > same
    return abs(_wrap(d)) > same


# ------------------------------------------------------------------ stages A–C for a block of targets
@njit(cache=True)
def _block_work(K, n, k, m):
    """The work arrays of :func:`_solve_block_into` for one block of TARGETS_PER_BLOCK targets (K branches
    each, n joints, k solved, m factors): G, qf, th, Q, free, skip, Qfk, T, exact, order, at, W, L0."""
    R = TARGETS_PER_BLOCK * K
    return (np.empty((4, 4)), np.empty(k), np.empty((3, K, k)), np.empty((R, n)), np.empty(R, dtype=np.bool_),
            np.empty(TARGETS_PER_BLOCK, dtype=np.bool_), np.empty((R, n)), np.empty((R, 4, 4)),
            np.empty(K, dtype=np.bool_), np.empty(K, dtype=np.int64), np.empty(R, dtype=np.int64),
            np.empty((WORK_ROWS, R)), np.empty((0, m, 4, 4)))


@njit(cache=True)
def _solve_block_into(family, case, reverse, geo, Minv, solved, fixed_index, fixed_value, lower, upper, coef, Td,
                      Q0, st, cnt, ptol, rtol, same, scale, sols, inside, q, info, G, qf, th, Q, free, skip, Qfk, T,
                      exact, order, at, W, L0):
    """Targets st … st + cnt − 1 of Td (N, 4, 4) [base frame, m] with q0 Q0 (N, n): sols (N, K, n) [rad],
    inside (N, K), q (N, n) and info (N, 5) = (count, position error [m] and rotation error [rad] of q,
    any inside, singular). A target with a non-finite entry gets info[i, 0] = −1 and nothing else (the
    caller raises). Returns 1 if the FK refused a joint value (cannot happen for finite inputs), else 0.

    Work arrays: G (4, 4), qf (k,), th (3, K, k); the block's branches Q (R, n), free (R,), Qfk (R, n) and
    poses T (R, 4, 4) for R ≥ cnt K rows, at (≥ R,) int64; skip (≥ cnt,); exact, order (K,); the FK's
    work W (≥ WORK_ROWS, ≥ R) and L0 (0, m, 4, 4) (no link poses). Only the branches with a root go
    through the FK (T[at[r]]: the pose of branch row r)."""
    K, n = sols.shape[1], sols.shape[2]
    R = cnt * K
    branches_block(family, case, reverse, geo, Minv, solved, fixed_index, fixed_value, lower, upper, Td, Q0, st, cnt,
                   G, qf, th, Q, free, skip)
    for t in range(cnt):
        if skip[t]:
            info[st + t, 0] = -1.0
    m = np.int64(0)  # not a literal 0: numba would also compile fk_block_into for cnt = Literal[int](0)
    for r in range(R):  # the rows with a root, packed (a NaN in them → 0: the FK refuses NaN)
        at[r] = m
        if Q[r, 0] == Q[r, 0]:
            for c in range(n):
                v = Q[r, c]
                Qfk[m, c] = v if v == v else 0.0
            m += 1
    bad = fk_block_into(coef, Qfk, np.int64(0), m, T, L0, W)  # the chain's one FK (int64 0: see solve_one)
    _select_block(Q, free, T, at, K, Td, Q0, st, cnt, skip, lower, upper, ptol, rtol, same, scale, sols, inside,
                  exact, order, q, info)
    return bad


def _solve_driver(family, case, reverse, geo, Minv, solved, fixed_index, fixed_value, lower, upper, coef, Td, Q0,
                  ptol, rtol, same, scale, sols, inside, q, info, threads):
    """:func:`_solve_block_into` over all N targets of Td, block by block, the blocks shared out in
    ``threads`` equal runs, each with its work arrays (made once per run, not per block). Returns the
    blocks the FK refused."""
    N = Td.shape[0]
    K, n = sols.shape[1], sols.shape[2]
    nblocks = (N + TARGETS_PER_BLOCK - 1) // TARGETS_PER_BLOCK
    threads = max(1, min(threads, nblocks))
    bad = np.zeros(threads, np.int64)
    for t in prange(threads):
        G, qf, th, Q, free, skip, Qfk, T, exact, order, at, W, L0 = _block_work(K, n, solved.shape[0],
                                                                               coef.shape[0] - 1)
        for b in range(t * nblocks // threads, (t + 1) * nblocks // threads):
            st = b * TARGETS_PER_BLOCK
            bad[t] += _solve_block_into(family, case, reverse, geo, Minv, solved, fixed_index, fixed_value, lower,
                                        upper, coef, Td, Q0, st, min(TARGETS_PER_BLOCK, N - st), ptol, rtol, same,
                                        scale, sols, inside, q, info, G, qf, th, Q, free, skip, Qfk, T, exact, order,
                                        at, W, L0)
    return bad.sum()


_solve_serial, _solve_parallel = serial_and_parallel(_solve_driver)


def solve_batch(args, coef, Td, Q0, ptol, rtol, same, scale, sols, inside, q, info) -> int:
    """Stages A–C for targets Td (N, 4, 4) and q0 Q0 (N, n) into sols (N, K, n), inside (N, K), q (N, n),
    info (N, 5) (see :func:`_solve_block_into`); ``args`` is the tuple (family, case, reverse, geo, Minv, solved,
    fixed_index, fixed_value, lower, upper), coef the packed chain (``Chain.packed``). Returns the number
    of blocks whose FK refused a joint value (0)."""
    if len(Td) >= PARALLEL_MIN:
        import numba

        return _solve_parallel(*args, coef, Td, Q0, ptol, rtol, same, scale, sols, inside, q, info,
                               numba.get_num_threads())
    return _solve_serial(*args, coef, Td, Q0, ptol, rtol, same, scale, sols, inside, q, info, 1)


# ------------------------------------------------------------------ one target, four arguments
# numba's dispatch costs ~0.45 µs per array argument and an allocation ~0.15 µs: the one-target path takes
# its constants, q0, outputs and work arrays as views of three arrays made once (:func:`pack_one`). Views
# of one shape sit side by side in data and come from one reshape (numba's reshape runs a ~150-instruction
# helper): T, G, Minv as (K + 2, 4, 4); sols, Q, Qfk as (3, K, n); q0, q as (2, 1, n).
HEAD = 9  # codes: family, case, reverse, k, f, n, K, rows and columns of coef; then solved (k), fixed_index (f), order and at work (K each)
CONSTANTS = 4  # data: ptol, rtol, same, scale; then geo, fixed_value, lower, upper, coef, the grouped views, info, work


def one_layout(k: int, f: int, n: int, K: int, coef_size: int) -> dict:
    """Offsets in ``data`` of :func:`pack_one`: name → (start, stop), in the order :func:`solve_one` reads."""
    sizes = [("consts", CONSTANTS), ("geo", (k + 2) * 6), ("fixed_value", f), ("lower", n), ("upper", n),
             ("coef", coef_size), ("T", K * 16), ("G", 16), ("Minv", 16), ("sols", K * n), ("Q", K * n),
             ("Qfk", K * n), ("q0", n), ("q", n), ("info", 5), ("qf", k), ("th", 3 * K * k), ("W", WORK_ROWS * K)]
    out, o = {}, 0
    for name, size in sizes:
        out[name] = (o, o + size)
        o += size
    return out


def pack_one(args, coef, K, ptol, rtol, same, scale, q0):
    """(codes int64, data float64, flags bool) for :func:`solve_one`: ``args`` of :func:`solve_batch`, the
    packed chain coef (m + 1, NCOEF), K branches per target, the selection constants and the default q0
    (n,); data also holds
    the outputs (``one_layout``: sols (K, n), q (n,), info (5,)), flags inside (K,) and bool work."""
    family, case, reverse, geo, Minv, solved, fixed_index, fixed_value, lower, upper = args
    k, f, n = len(solved), len(fixed_index), len(lower)
    coef = np.ascontiguousarray(coef, dtype=np.float64)
    codes = np.array([family, case, int(reverse), k, f, n, K, coef.shape[0], coef.shape[1], *solved, *fixed_index,
                      *([0] * (2 * K))], dtype=np.int64)
    lay = one_layout(k, f, n, K, coef.size)
    data = np.zeros(lay["W"][1])
    for name, value in (("consts", [ptol, rtol, same, scale]), ("geo", geo), ("Minv", Minv),
                        ("fixed_value", fixed_value), ("lower", lower), ("upper", upper), ("coef", coef), ("q0", q0)):
        a, b = lay[name]
        data[a:b] = np.asarray(value, dtype=np.float64).ravel()
    return codes, data, np.zeros(3 * K + 1, dtype=np.bool_)


@njit(cache=True)
def solve_one(codes, data, flags, Td):
    """Stages A–C for one target Td (4, 4) [base frame, m] on the calling thread, everything else in the
    arrays of :func:`pack_one` (q0 read from data, sols / q / info written there, inside in flags[:K]).
    Returns the number of solutions, −1 for a non-finite Td, −2 if the FK refused a joint value."""
    family, case, reverse, k, f, n, K = codes[0], codes[1], codes[2] != 0, codes[3], codes[4], codes[5], codes[6]
    rows, cols = codes[7], codes[8]
    solved, fixed_index = codes[HEAD:HEAD + k], codes[HEAD + k:HEAD + k + f]
    order = codes[HEAD + k + f:HEAD + k + f + K]
    at = codes[HEAD + k + f + K:HEAD + k + f + 2 * K]
    o = CONSTANTS
    geo = data[o:o + (k + 2) * 6].reshape((k + 2, 2, 3))
    o += (k + 2) * 6
    fixed_value = data[o:o + f]
    o += f
    lower, upper = data[o:o + n], data[o + n:o + 2 * n]
    o += 2 * n
    coef = data[o:o + rows * cols].reshape((rows, cols))
    o += rows * cols
    mats = data[o:o + (K + 2) * 16].reshape((K + 2, 4, 4))
    o += (K + 2) * 16
    rows3 = data[o:o + 3 * K * n].reshape((3, K, n))
    o += 3 * K * n
    vec2 = data[o:o + 2 * n].reshape((2, 1, n))
    o += 2 * n
    info = data[o:o + 5].reshape((1, 5))
    o += 5
    qf = data[o:o + k]
    o += k
    th = data[o:o + 3 * K * k].reshape((3, K, k))
    o += 3 * K * k
    W = data[o:o + WORK_ROWS * K].reshape((WORK_ROWS, K))
    # st = 0, cnt = 1 as int64, not literals: numba would compile _solve_block_into (and everything it calls)
    # once more for Literal[int](0) and Literal[int](1) besides the batch drivers' int64 arguments.
    bad = _solve_block_into(family, case, reverse, geo, mats[K + 1], solved, fixed_index, fixed_value, lower, upper,
                            coef, Td.reshape((1, 4, 4)), vec2[0], np.int64(0), np.int64(1), data[0], data[1], data[2],
                            data[3], rows3[0:1], flags[:K].reshape((1, K)), vec2[1], info, mats[K], qf, th, rows3[1],
                            flags[K:2 * K], flags[3 * K:3 * K + 1], rows3[2], mats[:K], flags[2 * K:3 * K], order, at, W,
                            data[:0].reshape((0, rows - 1, 4, 4)))
    if bad:
        return -2
    return int(info[0, 0])
