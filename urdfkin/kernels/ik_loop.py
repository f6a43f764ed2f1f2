"""Compiled (numba) kernels of the iterative IK loop: residuals, steps, limits, restarts, one target at
a time, on the FK and Jacobian of :mod:`urdfkin.kernels.fk` (it has no exponential or FK of its own).

The readable numpy reference is :mod:`urdfkin.ik.iterative` (on ``Chain.fk_reference`` /
``jacobian_reference``); this loop takes the same steps with the same accept/reject rule and the same
restarts, in compiled code that releases the GIL, so threads share a batch (:func:`run_rows`). Tested
against the reference iterate by iterate and against Pinocchio (tests/test_kernels.py,
tests/test_ik_compiled.py).

Why it exists: numpy's per-call overhead on (N, 7, 4, 4) arrays of tiny matrices is far above the
few hundred nanoseconds a 7-joint FK and Jacobian cost compiled. numba is optional: without it
:data:`AVAILABLE` is False and :func:`urdfkin.ik.solve` uses the numpy path.

Conventions: twists (ω, v); Jacobian rows (ω; v); the loop works with the world-aligned Jacobian
(Pinocchio LOCAL_WORLD_ALIGNED) and the body one for pose targets.
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from urdfkin.constants import NEAR_PI, SERIES_ANGLE, SMALL_ANGLE
from urdfkin.kernels.fk import jacobian_pose_one
from urdfkin.kernels.jit import AVAILABLE, njit
from urdfkin.kernels.packing import FRAME_CODES


KIND_CODES = {"pose": 0, "position": 1, "planar": 2}
METHOD_CODES = {"lm": 0, "dls": 1, "regularised": 2, "transpose": 3}
RESIDUAL_SIZE = (6, 3, 3)  # by kind code

# Batches are cut into row ranges that THREADS threads work through (the kernels release the GIL):
# up to PIECES_PER_THREAD ranges per thread so uneven targets balance out, each of at least
# ROWS_PER_THREAD rows (handing a range to a thread costs ~0.05 ms).
THREADS = max(1, os.cpu_count() or 1)
ROWS_PER_THREAD = 16
PIECES_PER_THREAD = 4
_pool = {"executor": None, "workers": 0}


def run_rows(kernel, count: int, row_args, shared_args=(), threads: int | None = None):
    """kernel(*shared_args, *[a[lo:hi] for a in row_args]) over row ranges [lo, hi) of ``count`` rows,
    shared among ``threads`` threads (default THREADS). Every array in row_args has ``count`` rows;
    outputs are written in place, so the split never changes the result."""
    k = max(1, min(threads or THREADS, count // ROWS_PER_THREAD))
    if k == 1:
        kernel(*shared_args, *row_args)
        return
    if _pool["workers"] < k:
        if _pool["executor"] is not None:
            _pool["executor"].shutdown(wait=True)
        _pool["executor"] = ThreadPoolExecutor(max_workers=k, thread_name_prefix="urdfkin")
        _pool["workers"] = k
    pieces = max(k, min(k * PIECES_PER_THREAD, count // ROWS_PER_THREAD))
    bounds = np.linspace(0, count, pieces + 1).astype(int)
    futures = [
        _pool["executor"].submit(kernel, *shared_args, *[a[lo:hi] for a in row_args])
        for lo, hi in zip(bounds[:-1], bounds[1:])
    ]
    for f in futures:
        f.result()


# ---------------------------------------------------------------------------------------------- FK
WORLD_ALIGNED = FRAME_CODES["world_aligned"]


@njit(cache=True)
def _fk_jacobian(coef, q, T, Jw):
    """T (4, 4) ← T_base_tip(q), Jw (6, n) ← the world-aligned Jacobian at q (n,), by the one compiled
    FK. False if an angle is not finite. The frame as np.int64, not the literal constant: the frame
    change compiles once for every caller (see urdfkin.kernels.fk)."""
    return jacobian_pose_one(coef, q, np.int64(WORLD_ALIGNED), Jw, T) == 0


# ---------------------------------------------------------------------------------------------- IK
# The loop below is the compiled twin of urdfkin.ik.iterative (same steps, same accept/reject, same
# restarts drawn from the same counter-based random numbers), tested against it iterate by iterate.

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)


@njit(cache=True)
def _splitmix64(x):
    x = x + _GOLDEN
    x = (x ^ (x >> np.uint64(30))) * _MIX1
    x = (x ^ (x >> np.uint64(27))) * _MIX2
    return x ^ (x >> np.uint64(31))


@njit(cache=True)
def restart_uniform(seed, target, attempt, joint):
    """Uniform [0, 1) number for (seed, target index, attempt, joint): a hash, not a stream, so restarts
    do not depend on chunking or thread order. Twin of urdfkin.ik.iterative.restart_uniform."""
    h = _splitmix64(np.uint64(seed))
    h = _splitmix64(h ^ np.uint64(target))
    h = _splitmix64(h ^ np.uint64(attempt))
    h = _splitmix64(h ^ np.uint64(joint))
    return float(h >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@njit(cache=True)
def _wrap(a):
    """Angle a wrapped into [−π, π)."""
    return a - 2.0 * math.pi * math.floor((a + math.pi) / (2.0 * math.pi))


@njit(cache=True)
def _so3_log(R, w):
    """w (3,) ← log(R) exactly as urdfkin.lie.so3.log (axis from the symmetric part near π); returns θ."""
    c = min(max(0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0), -1.0), 1.0)
    sx, sy, sz = 0.5 * (R[2, 1] - R[1, 2]), 0.5 * (R[0, 2] - R[2, 0]), 0.5 * (R[1, 0] - R[0, 1])
    s = math.sqrt(sx * sx + sy * sy + sz * sz)
    th = math.atan2(s, c)
    f = 1.0 + th * th / 6.0 if th < SMALL_ANGLE else th / s
    w[0], w[1], w[2] = f * sx, f * sy, f * sz
    if th > math.pi - NEAR_PI:  # (R + Rᵀ)/2 − cI = (1 − c) a aᵀ: the column of the largest diagonal
        k = 0
        for d in range(1, 3):
            if R[d, d] > R[k, k]:
                k = d
        a0 = 0.5 * (R[0, k] + R[k, 0]) - (c if k == 0 else 0.0)
        a1 = 0.5 * (R[1, k] + R[k, 1]) - (c if k == 1 else 0.0)
        a2 = 0.5 * (R[2, k] + R[k, 2]) - (c if k == 2 else 0.0)
        na = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
        sign = 1.0 if a0 * sx + a1 * sy + a2 * sz >= 0.0 else -1.0
        w[0], w[1], w[2] = sign * th * a0 / na, sign * th * a1 / na, sign * th * a2 / na
    return th


# Below SERIES_ANGLE the SE(3) log's coefficient (1 − (θ/2) cot(θ/2)) / θ² is summed as its Taylor
# series (5 terms: error < 1e-17 there); above it the closed form loses at most ~1e-14 relative.
LOG_SERIES_ANGLE = SERIES_ANGLE


@njit(cache=True)
def _log_coefficient(th):
    """(1 − h cot h) / θ² with h = θ/2: the coefficient of ω×(ω×t) in the SE(3) log's V⁻¹ (θ ≥ 0)."""
    if th < LOG_SERIES_ANGLE:
        t2 = th * th
        return 1.0 / 12.0 + t2 * (1.0 / 720.0 + t2 * (1.0 / 30240.0 + t2 * (1.0 / 1209600.0 + t2 / 47900160.0)))
    h = 0.5 * th
    return (1.0 - h * math.cos(h) / math.sin(h)) / (th * th)


@njit(cache=True)
def _residual(kind, T, Td, Jw, J, e, W):
    """Residual e and its Jacobian J (e(q + δq) ≈ e − J δq) at the pose T with world-aligned Jacobian Jw.

    kind 0 pose: e = log(T⁻¹ T_d) (6,), J = body Jacobian. kind 1 position: e = p_d − p (3,), J = linear
    rows of Jw. kind 2 planar: e = (x_d − x, y_d − y, wrap(θ_d − θ)), J = rows (v_x, v_y, ω_z) of Jw.
    Returns (position error [m], rotation error [rad]). W is a (3, 3) work array.
    """
    n = Jw.shape[1]
    dx, dy, dz = Td[0, 3] - T[0, 3], Td[1, 3] - T[1, 3], Td[2, 3] - T[2, 3]
    if kind == 1:
        e[0], e[1], e[2] = dx, dy, dz
        for j in range(n):
            J[0, j], J[1, j], J[2, j] = Jw[3, j], Jw[4, j], Jw[5, j]
        return math.sqrt(dx * dx + dy * dy + dz * dz), 0.0
    if kind == 2:
        dth = _wrap(math.atan2(Td[1, 0], Td[0, 0]) - math.atan2(T[1, 0], T[0, 0]))
        e[0], e[1], e[2] = dx, dy, dth
        for j in range(n):
            J[0, j], J[1, j], J[2, j] = Jw[3, j], Jw[4, j], Jw[2, j]
        return math.sqrt(dx * dx + dy * dy), abs(dth)
    for r in range(3):  # R_e = Rᵀ R_d, t_e = Rᵀ (t_d − t), J_body = blockdiag(Rᵀ, Rᵀ) J_world_aligned
        for c in range(3):
            W[r, c] = T[0, r] * Td[0, c] + T[1, r] * Td[1, c] + T[2, r] * Td[2, c]
        e[3 + r] = T[0, r] * dx + T[1, r] * dy + T[2, r] * dz
        for j in range(n):
            J[r, j] = T[0, r] * Jw[0, j] + T[1, r] * Jw[1, j] + T[2, r] * Jw[2, j]
            J[3 + r, j] = T[0, r] * Jw[3, j] + T[1, r] * Jw[4, j] + T[2, r] * Jw[5, j]
    th = _so3_log(W, e)
    coeff = _log_coefficient(th)
    wx, wy, wz, tx, ty, tz = e[0], e[1], e[2], e[3], e[4], e[5]
    cx, cy, cz = wy * tz - wz * ty, wz * tx - wx * tz, wx * ty - wy * tx  # ω × t_e
    ccx, ccy, ccz = wy * cz - wz * cy, wz * cx - wx * cz, wx * cy - wy * cx  # ω × (ω × t_e)
    e[3], e[4], e[5] = tx - 0.5 * cx + coeff * ccx, ty - 0.5 * cy + coeff * ccy, tz - 0.5 * cz + coeff * ccz
    return math.sqrt(dx * dx + dy * dy + dz * dz), th


@njit(cache=True)
def _cholesky_solve(A, b, x):
    """Solve A x = b for symmetric positive definite A (n, n) (lower triangle read, overwritten by L)."""
    n = A.shape[0]
    for j in range(n):
        s = A[j, j]
        for k in range(j):
            s -= A[j, k] * A[j, k]
        if s <= 0.0:
            return False
        A[j, j] = math.sqrt(s)
        for i in range(j + 1, n):
            t = A[i, j]
            for k in range(j):
                t -= A[i, k] * A[j, k]
            A[i, j] = t / A[j, j]
    for i in range(n):
        t = b[i]
        for k in range(i):
            t -= A[i, k] * x[k]
        x[i] = t / A[i, i]
    for i in range(n - 1, -1, -1):
        t = x[i]
        for k in range(i + 1, n):
            t -= A[k, i] * x[k]
        x[i] = t / A[i, i]
    return True


@njit(cache=True)
def _step(method, J, e, k, lam, beta, step_size, q, qref, free, A, b, g, dq):
    """dq ← the method's step from J (k, n) and e (k,), using only the columns where ``free``.

    lm / dls: (JᵀJ + λ²I) dq = Jᵀe; regularised: (JᵀJ + β²I) dq = Jᵀe − β² free·(q − q_ref) (§9; a
    joint frozen at a limit gets no pull toward q_ref, so dq = 0 for it);
    transpose: dq = α Jᵀe with α = step_size, or if step_size ≤ 0 the line-optimal α = eᵀJJᵀe / ‖JJᵀe‖².
    """
    n = J.shape[1]
    for a in range(n):
        s = 0.0
        if free[a]:
            for r in range(k):
                s += J[r, a] * e[r]
        g[a] = s
    if method == 3:
        alpha = step_size
        if alpha <= 0.0:
            num, den = 0.0, 0.0
            for r in range(k):
                jg = 0.0
                for a in range(n):
                    jg += J[r, a] * g[a]
                num += e[r] * jg
                den += jg * jg
            alpha = num / den if den > 0.0 else 0.0
        for a in range(n):
            dq[a] = alpha * g[a]
        return
    mu = beta * beta if method == 2 else lam * lam
    for a in range(n):
        b[a] = g[a] - (mu * (q[a] - qref[a]) if method == 2 and free[a] else 0.0)  # frozen joints stay put
        for c in range(a + 1):
            s = 0.0
            if free[a] and free[c]:
                for r in range(k):
                    s += J[r, a] * J[r, c]
            A[a, c] = s + (mu if a == c else 0.0)
    if not _cholesky_solve(A, b, dq):
        dq[:] = 0.0


@njit(cache=True)
def _attempt(coef, lo, hi, cont, kind, Td, q, qref, method, prm, max_iter, stall_window,
             hist, wk):
    """One attempt from q (n,) (projected in place first; holds the final q on return).

    prm = (tol_p, tol_r, λ0, λ_up, λ_down, λ_min, λ_max, β, step_size, stall_ratio, limit_eps).
    hist[i] ← ‖e‖ after i iterations. Returns (iterations, position error, rotation error, E, converged).
    """
    tol_p, tol_r, lam, lam_up, lam_down, lam_min, lam_max, beta, step_size, stall_ratio, eps = prm
    T, Jw, W, J, Jn, e, en, A, b, g, dq, qn, free = wk
    n, k = q.shape[0], RESIDUAL_SIZE[kind]
    for j in range(n):
        q[j] = _wrap(q[j]) if cont[j] else min(max(q[j], lo[j]), hi[j])
    if not _fk_jacobian(coef, q, T, Jw):
        return 0, np.inf, np.inf, np.inf, False
    pe, re = _residual(kind, T, Td, Jw, J, e, W)
    err = 0.0
    for r in range(k):
        err += 0.5 * e[r] * e[r]
    hist[0] = math.sqrt(2.0 * err)
    err_window = err
    q_caller = q
    it = 0
    while not (pe <= tol_p and re <= tol_r) and it < max_iter:
        it += 1
        free[:] = True
        _step(method, J, e, k, lam, beta, step_size, q, qref, free, A, b, g, dq)
        blocked = False  # a joint at a limit whose step points outward drops out, and the step is redone
        for j in range(n):
            if not cont[j] and ((q[j] <= lo[j] + eps and dq[j] < 0.0) or (q[j] >= hi[j] - eps and dq[j] > 0.0)):
                free[j] = False
                blocked = True
        if blocked:
            _step(method, J, e, k, lam, beta, step_size, q, qref, free, A, b, g, dq)
        for j in range(n):
            x = q[j] + dq[j]
            qn[j] = _wrap(x) if cont[j] else min(max(x, lo[j]), hi[j])
        if not _fk_jacobian(coef, qn, T, Jw):
            break
        pen, ren = _residual(kind, T, Td, Jw, Jn, en, W)
        err_new = 0.0
        for r in range(k):
            err_new += 0.5 * en[r] * en[r]
        accept = True
        if method == 0:  # Levenberg–Marquardt: keep a step only if it lowers the error (errata §8.4)
            if err_new < err:
                lam = max(lam * lam_down, lam_min)
            else:
                accept = False
                lam = lam * lam_up
        if accept:
            q, qn = qn, q
            J, Jn = Jn, J
            e, en = en, e
            err, pe, re = err_new, pen, ren
        hist[it] = math.sqrt(2.0 * err)
        if method == 0 and lam > lam_max:
            break
        if stall_window > 0 and it % stall_window == 0:
            if err > stall_ratio * err_window:
                break
            err_window = err
    q_caller[:] = q  # after the buffer swaps q may be the work buffer
    return it, pe, re, err, pe <= tol_p and re <= tol_r


@njit(cache=True)
def _ik_one(bi, coef, lo, hi, cont, sample_lo, sample_hi, kind, method, prm, max_iter,
            stall_window, max_attempts, seed, Td, Q0, Qref, index, q_out, pe_out, re_out, iters_out,
            attempts_out, hist_out):
    """Solve target bi: attempt 0 from Q0[bi], attempt a ≥ 1 from a uniform sample in [sample_lo,
    sample_hi] drawn by restart_uniform(seed, index[bi], a, j) (index: the targets' global numbers);
    keep the first converged attempt, else the one with the lowest error. Writes row bi of *_out."""
    n = Q0.shape[1]
    wk = (np.empty((4, 4)), np.empty((6, n)), np.empty((3, 3)), np.empty((6, n)), np.empty((6, n)), np.empty(6),
          np.empty(6), np.empty((n, n)), np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n, dtype=np.bool_))
    q = np.empty(n)
    hist = np.empty(max_iter + 1)
    best = np.inf
    total = 0
    attempts = 0
    for a in range(max_attempts):
        attempts = a + 1
        for j in range(n):
            if a == 0:
                q[j] = Q0[bi, j]
            else:
                q[j] = sample_lo[j] + restart_uniform(seed, index[bi], a, j) * (sample_hi[j] - sample_lo[j])
        it, pe, re, err, ok = _attempt(coef, lo, hi, cont, kind, Td[bi], q, Qref[bi],
                                       method, prm, max_iter, stall_window, hist, wk)
        total += it
        if a == 0 or ok or err < best:  # the first attempt is always kept (its err may be inf or NaN)
            best = err
            q_out[bi, :] = q
            pe_out[bi], re_out[bi] = pe, re
            hist_out[bi, : it + 1] = hist[: it + 1]
            hist_out[bi, it + 1 :] = np.nan
        if ok:
            break
    iters_out[bi] = total
    attempts_out[bi] = attempts


@njit(cache=True, nogil=True)
def _ik_batch(coef, lo, hi, cont, sample_lo, sample_hi, kind, method, prm, max_iter,
              stall_window, max_attempts, seed, Td, Q0, Qref, index, q_out, pe_out, re_out, iters_out,
              attempts_out, hist_out):
    """:func:`_ik_one` for every row of Td, Q0, Qref, index and the outputs; releases the GIL so that
    threads can share a batch (run_rows). The arguments before Td are shared by all rows."""
    for bi in range(Q0.shape[0]):
        _ik_one(bi, coef, lo, hi, cont, sample_lo, sample_hi, kind, method, prm, max_iter,
                stall_window, max_attempts, seed, Td, Q0, Qref, index, q_out, pe_out, re_out, iters_out,
                attempts_out, hist_out)
