"""The compiled forward kinematics: tip poses, link poses and the space / body / world-aligned
Jacobians of a chain packed by :func:`urdfkin.kernels.packing.pack`, for a batch or one configuration.

This is the only compiled implementation of them: :class:`urdfkin.chain.Chain` (backend "compiled"),
the IK loop (:mod:`urdfkin.kernels.ik_loop`) and every later feature call these functions; the numpy
reference is ``Chain.fk_reference`` / ``link_poses_reference`` / ``jacobian_reference``, computed by the
same formulas (Eq. 6.4 / 10.3, App. C) and tested against these kernels and Pinocchio.

- Each factor multiplies the running product P by exp(ξ^θ) = I + α ξ^ + β (ξ^)² + γ K with α = sin θ,
  β = 1 − cos θ (the versine, from its own polynomial: no cancellation near 0) and γ = θ − sin θ (its
  series near 0), so the exponential is accurate to round-off for every θ: no series threshold of the
  Lie groups' kind is crossed.
- Configurations go through in blocks of :data:`BLOCK`, stored structure-of-arrays (one row of the
  work array per entry of P, one column per configuration), so every inner loop runs across the block
  and the compiler vectorises it. One configuration is a block of one. Sine and versine come from
  fdlibm's polynomials (``k_sin.c``, ``k_cos.c``, Cody–Waite reduction of ``e_rem_pio2.c``), which
  vectorise and stay within an ulp of ``math.sin``; |θ| > :data:`FAST_SINCOS_LIMIT` uses ``math.sin``.
- Space column j is Ad_{P_{j-1}} ξ̄_j (App. C), summed into variable index_j with weight multiplier_j
  (the chain rule of mimic couplings); body and world-aligned columns follow from the tip pose.
- Drivers: :func:`fk_batch` / :func:`jacobian_batch` (serial) and their ``_parallel`` twins, one body
  compiled twice (:func:`urdfkin.kernels.jit.serial_and_parallel`); the parallel ones spread blocks over
  numba's threads and pay off from :data:`PARALLEL_MIN` configurations.

Kernels return the number of blocks holding a non-finite angle (0 = all finite); the caller then raises
with the reference path's message.
"""

from __future__ import annotations

import math

import numpy as np

from urdfkin.kernels.jit import FASTMATH, njit, prange, serial_and_parallel
from urdfkin.kernels.packing import (
    COL_HAT,
    COL_HAT2,
    COL_INDEX,
    COL_KIND,
    COL_LINK,
    COL_MULT,
    COL_OFFSET,
    COL_PITCH,
    COL_TWIST,
    FRAME_CODES,
    KIND_HELICAL,
    KIND_PRISMATIC,
)

BLOCK = 128
"""Configurations per block: the work array (15 rows) stays in L1 and loops are long enough to vectorise."""

PARALLEL_MIN = 16 * BLOCK
"""Batches smaller than this run on the calling thread (starting the thread pool costs ~10 µs)."""

FAST_SINCOS_LIMIT = 1.0e5
"""|θ| (rad) up to which the polynomial sine is used; the 3-part π/2 reduction is exact to |θ| ≈ 1.6e6."""

SERIES_THETA_MINUS_SIN = 0.5
"""Below this |θ| [rad], θ − sin θ is summed as its series (to θ¹⁹: error < 1e-18 relative); above it
the difference loses at most ~2 digits of its ≥ 0.02 value."""

# Rows of the block work array: P (3×4 row-major), θ, α, β, then (Jacobians) the tip's R (3×3) and t.
ROW_THETA, ROW_ALPHA, ROW_BETA = 12, 13, 14
ROW_TIP = 15
WORK_ROWS = 15
JACOBIAN_WORK_ROWS = 27

# fdlibm: π/2 = PIO2_1 + PIO2_2 + PIO2_3 (33 + 33 + 53 bits), and the minimax polynomials on [−π/4, π/4].
TWO_OVER_PI = 6.36619772367581382433e-01
PIO2_1 = 1.57079632673412561417e00
PIO2_2 = 6.07710050630396597660e-11
PIO2_3 = 2.02226624871116645580e-21
S1, S2, S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
S4, S5, S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
C1, C2, C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
C4, C5, C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11


@njit(cache=True, fastmath=FASTMATH)
def theta_minus_sin(x, s):
    """θ − sin θ for θ = x with s = sin x: the series near 0 (no cancellation), else the difference."""
    if abs(x) >= SERIES_THETA_MINUS_SIN:
        return x - s
    z = x * x
    return x * z * (1.0 / 6.0 - z * (1.0 / 120.0 - z * (1.0 / 5040.0 - z * (1.0 / 362880.0 - z * (
        1.0 / 39916800.0 - z * (1.0 / 6227020800.0 - z * (1.0 / 1307674368000.0 - z / 355687428096000.0)))))))


# ---------------------------------------------------------------------------------------------- blocks
# The block functions index the 2-D work arrays element by element (W[r, b]), never by row views
# (W[r]): a view costs a reference-count update, and on a block of one configuration (fk_one,
# jacobian_one, the IK loop) those updates were most of the time.
@njit(cache=True, fastmath=FASTMATH, inline="always")
def _init_block(W, cnt):
    """P ← I for the cnt configurations of the block."""
    for r in range(12):
        one = 1.0 if r == 0 or r == 5 or r == 10 else 0.0
        for b in range(cnt):
            W[r, b] = one


@njit(cache=True, fastmath=FASTMATH)
def _sin_versine(x):
    """(sin x, 1 − cos x) by fdlibm's reduction and polynomials, for |x| ≤ FAST_SINCOS_LIMIT (branch-free,
    so loops over it vectorise). The versine near 0 comes from its own series (no cancellation)."""
    j = math.floor(x * TWO_OVER_PI + 0.5)  # x = j π/2 + y, |y| ≤ π/4
    y = ((x - j * PIO2_1) - j * PIO2_2) - j * PIO2_3
    z = y * y
    sy = y + y * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))))
    vy = 0.5 * z - z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))))  # 1 − cos y
    quad = j - 4.0 * math.floor(j * 0.25)  # quadrant 0..3
    odd = quad == 1.0 or quad == 3.0
    s = (1.0 - vy) if odd else sy
    c = sy if odd else (1.0 - vy)
    s = -s if quad >= 2.0 else s
    c = -c if (quad == 1.0 or quad == 2.0) else c
    return s, (vy if quad == 0.0 else 1.0 - c)


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _load_angles(coef, i, Q, st, cnt, W):
    """θ, α, β of factor i for configurations st … st + cnt − 1 of Q (N, n) into W's rows.

    α = sinθ, β = 1 − cosθ (revolute, helical) or α = θ, β = 0 (prismatic). Returns False if some θ is
    not finite."""
    k = int(coef[i, COL_INDEX])
    mu, off = coef[i, COL_MULT], coef[i, COL_OFFSET]
    prismatic = coef[i, COL_KIND] == KIND_PRISMATIC
    big = False
    for b in range(cnt):
        x = mu * Q[st + b, k] + off
        W[ROW_THETA, b] = x
        big |= not (abs(x) <= FAST_SINCOS_LIMIT)  # also true for NaN and ±inf
    if prismatic:
        for b in range(cnt):
            W[ROW_ALPHA, b] = W[ROW_THETA, b]
            W[ROW_BETA, b] = 0.0
    else:
        for b in range(cnt):
            W[ROW_ALPHA, b], W[ROW_BETA, b] = _sin_versine(W[ROW_THETA, b])
    if big:
        for b in range(cnt):
            x = W[ROW_THETA, b]
            if not math.isfinite(x):
                return False
            if abs(x) > FAST_SINCOS_LIMIT and not prismatic:
                W[ROW_ALPHA, b] = math.sin(x)
                W[ROW_BETA, b] = 1.0 - math.cos(x)
    return True


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _multiply_factor(coef, i, W, cnt):
    """P ← P · exp(ξ^_i θ_i) = P + P[:, :3] D with D = α ξ^ + β (ξ^)² + γ K (rows 0..2), per configuration."""
    h, h2, kp = COL_HAT, COL_HAT2, COL_PITCH
    a00, a01, a02, a03 = coef[i, h + 0], coef[i, h + 1], coef[i, h + 2], coef[i, h + 3]
    a10, a11, a12, a13 = coef[i, h + 4], coef[i, h + 5], coef[i, h + 6], coef[i, h + 7]
    a20, a21, a22, a23 = coef[i, h + 8], coef[i, h + 9], coef[i, h + 10], coef[i, h + 11]
    b00, b01, b02, b03 = coef[i, h2 + 0], coef[i, h2 + 1], coef[i, h2 + 2], coef[i, h2 + 3]
    b10, b11, b12, b13 = coef[i, h2 + 4], coef[i, h2 + 5], coef[i, h2 + 6], coef[i, h2 + 7]
    b20, b21, b22, b23 = coef[i, h2 + 8], coef[i, h2 + 9], coef[i, h2 + 10], coef[i, h2 + 11]
    if coef[i, COL_KIND] == KIND_HELICAL:  # the pitch term γ K only moves the translation: t += γ R_P K (R_P before the update)
        k0, k1, k2 = coef[i, kp], coef[i, kp + 1], coef[i, kp + 2]
        for b in range(cnt):
            g = theta_minus_sin(W[ROW_THETA, b], W[ROW_ALPHA, b])
            for r in range(3):
                W[4 * r + 3, b] += g * (W[4 * r, b] * k0 + W[4 * r + 1, b] * k1 + W[4 * r + 2, b] * k2)
    for b in range(cnt):
        a, v = W[ROW_ALPHA, b], W[ROW_BETA, b]
        d00, d01, d02 = a * a00 + v * b00, a * a01 + v * b01, a * a02 + v * b02
        d10, d11, d12 = a * a10 + v * b10, a * a11 + v * b11, a * a12 + v * b12
        d20, d21, d22 = a * a20 + v * b20, a * a21 + v * b21, a * a22 + v * b22
        d03, d13, d23 = a * a03 + v * b03, a * a13 + v * b13, a * a23 + v * b23
        for r in range(3):
            x0, x1, x2 = W[4 * r, b], W[4 * r + 1, b], W[4 * r + 2, b]
            W[4 * r, b] = x0 + x0 * d00 + x1 * d10 + x2 * d20
            W[4 * r + 1, b] = x1 + x0 * d01 + x1 * d11 + x2 * d21
            W[4 * r + 2, b] = x2 + x0 * d02 + x1 * d12 + x2 * d22
            W[4 * r + 3, b] = W[4 * r + 3, b] + x0 * d03 + x1 * d13 + x2 * d23


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _store_pose(W, coef, row, col, out, st, cnt):
    """out[st + b] (4, 4) ← P_b · M for the block, M = the 3×4 rows stored at coef[row, col:col + 12]."""
    m00, m01, m02, m03 = coef[row, col + 0], coef[row, col + 1], coef[row, col + 2], coef[row, col + 3]
    m10, m11, m12, m13 = coef[row, col + 4], coef[row, col + 5], coef[row, col + 6], coef[row, col + 7]
    m20, m21, m22, m23 = coef[row, col + 8], coef[row, col + 9], coef[row, col + 10], coef[row, col + 11]
    for b in range(cnt):
        o = st + b
        for r in range(3):
            x0, x1, x2, x3 = W[4 * r, b], W[4 * r + 1, b], W[4 * r + 2, b], W[4 * r + 3, b]
            out[o, r, 0] = x0 * m00 + x1 * m10 + x2 * m20
            out[o, r, 1] = x0 * m01 + x1 * m11 + x2 * m21
            out[o, r, 2] = x0 * m02 + x1 * m12 + x2 * m22
            out[o, r, 3] = x0 * m03 + x1 * m13 + x2 * m23 + x3
        out[o, 3, 0] = 0.0
        out[o, 3, 1] = 0.0
        out[o, 3, 2] = 0.0
        out[o, 3, 3] = 1.0


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _add_space_column(coef, i, W, Jb, cnt):
    """Jb[:, k] += g · Ad_P ξ_i = g (R ω, t × Rω + R v) with P = (R, t) the product before factor i,
    k = variable of factor i, g its multiplier (chain rule of the coupling). Jb is (6 n, block), row r·n + k."""
    n = Jb.shape[0] // 6
    k = int(coef[i, COL_INDEX])
    g = coef[i, COL_MULT]
    tw = COL_TWIST
    w0, w1, w2 = coef[i, tw], coef[i, tw + 1], coef[i, tw + 2]
    v0, v1, v2 = coef[i, tw + 3], coef[i, tw + 4], coef[i, tw + 5]
    for b in range(cnt):
        r00, r01, r02, tx = W[0, b], W[1, b], W[2, b], W[3, b]
        r10, r11, r12, ty = W[4, b], W[5, b], W[6, b], W[7, b]
        r20, r21, r22, tz = W[8, b], W[9, b], W[10, b], W[11, b]
        ax = r00 * w0 + r01 * w1 + r02 * w2
        ay = r10 * w0 + r11 * w1 + r12 * w2
        az = r20 * w0 + r21 * w1 + r22 * w2
        Jb[k, b] += g * ax
        Jb[n + k, b] += g * ay
        Jb[2 * n + k, b] += g * az
        Jb[3 * n + k, b] += g * (ty * az - tz * ay + r00 * v0 + r01 * v1 + r02 * v2)
        Jb[4 * n + k, b] += g * (tz * ax - tx * az + r10 * v0 + r11 * v1 + r12 * v2)
        Jb[5 * n + k, b] += g * (tx * ay - ty * ax + r20 * v0 + r21 * v1 + r22 * v2)


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _store_jacobian(W, coef, Jb, frame, out, st, cnt):
    """out[st + b] (6, n) ← the Jacobian in ``frame`` from the block's space columns Jb and products P_b;
    the frame change of _space_to_frame, done across the block (W needs JACOBIAN_WORK_ROWS rows)."""
    n = Jb.shape[0] // 6
    m = coef.shape[0] - 1
    if frame != 0:
        h = COL_HAT
        for e in range(12):  # tip T = P · M: R (rows ROW_TIP..+8, row-major), t (ROW_TIP + 9..11)
            r, col = e // 4, e % 4
            dst = ROW_TIP + 3 * r + col if col < 3 else ROW_TIP + 9 + r
            m0, m1, m2 = coef[m, h + col], coef[m, h + 4 + col], coef[m, h + 8 + col]
            add = 1.0 if col == 3 else 0.0
            for b in range(cnt):
                W[dst, b] = W[4 * r, b] * m0 + W[4 * r + 1, b] * m1 + W[4 * r + 2, b] * m2 + add * W[4 * r + 3, b]
        R, t = ROW_TIP, ROW_TIP + 9
        for j in range(n):
            if frame == 2:  # (ω, v − t × ω)
                for b in range(cnt):
                    wx, wy, wz = Jb[j, b], Jb[n + j, b], Jb[2 * n + j, b]
                    t0, t1, t2 = W[t, b], W[t + 1, b], W[t + 2, b]
                    Jb[3 * n + j, b] -= t1 * wz - t2 * wy
                    Jb[4 * n + j, b] -= t2 * wx - t0 * wz
                    Jb[5 * n + j, b] -= t0 * wy - t1 * wx
            else:  # (Rᵀ ω, Rᵀ (v − t × ω))
                for b in range(cnt):
                    wx, wy, wz = Jb[j, b], Jb[n + j, b], Jb[2 * n + j, b]
                    t0, t1, t2 = W[t, b], W[t + 1, b], W[t + 2, b]
                    ux = Jb[3 * n + j, b] - (t1 * wz - t2 * wy)
                    uy = Jb[4 * n + j, b] - (t2 * wx - t0 * wz)
                    uz = Jb[5 * n + j, b] - (t0 * wy - t1 * wx)
                    r00, r01, r02 = W[R, b], W[R + 1, b], W[R + 2, b]
                    r10, r11, r12 = W[R + 3, b], W[R + 4, b], W[R + 5, b]
                    r20, r21, r22 = W[R + 6, b], W[R + 7, b], W[R + 8, b]
                    Jb[j, b] = r00 * wx + r10 * wy + r20 * wz
                    Jb[n + j, b] = r01 * wx + r11 * wy + r21 * wz
                    Jb[2 * n + j, b] = r02 * wx + r12 * wy + r22 * wz
                    Jb[3 * n + j, b] = r00 * ux + r10 * uy + r20 * uz
                    Jb[4 * n + j, b] = r01 * ux + r11 * uy + r21 * uz
                    Jb[5 * n + j, b] = r02 * ux + r12 * uy + r22 * uz
    for b in range(cnt):
        for r in range(6):
            for j in range(n):
                out[st + b, r, j] = Jb[r * n + j, b]


@njit(cache=True, fastmath=FASTMATH)
def _fk_block(coef, Q, st, cnt, T, L):
    """Block of configurations st … st + cnt − 1: T[st + b] ← T_base_tip (if T has rows), and
    L[st + b, i] ← link pose i (if L has rows). Returns 1 if an angle is not finite, else 0."""
    m = coef.shape[0] - 1
    W = np.empty((WORK_ROWS, cnt))
    _init_block(W, cnt)
    links = L.shape[0] > 0
    for i in range(m):
        if not _load_angles(coef, i, Q, st, cnt, W):
            return 1
        _multiply_factor(coef, i, W, cnt)
        if links:
            _store_pose(W, coef, i, COL_LINK, L[:, i], st, cnt)
    if T.shape[0] > 0:
        _store_pose(W, coef, m, COL_HAT, T, st, cnt)
    return 0


@njit(cache=True, fastmath=FASTMATH)
def jacobian_block_into(coef, Q, st, cnt, frame, J, T, W, Jb):
    """Block st … st + cnt − 1: J[st + b] (6, n) ← Jacobian in ``frame`` (FRAME_CODES); T[st + b] ← the tip
    pose if T has rows. W (JACOBIAN_WORK_ROWS, ≥ cnt) and Jb (6 n, ≥ cnt) are work arrays (Jb is zeroed
    here). Returns 1 if an angle is not finite, else 0."""
    m = coef.shape[0] - 1
    for r in range(Jb.shape[0]):
        for b in range(cnt):
            Jb[r, b] = 0.0
    _init_block(W, cnt)
    for i in range(m):
        if not _load_angles(coef, i, Q, st, cnt, W):
            return 1
        _add_space_column(coef, i, W, Jb, cnt)
        _multiply_factor(coef, i, W, cnt)
    _store_jacobian(W, coef, Jb, frame, J, st, cnt)
    if T.shape[0] > 0:
        _store_pose(W, coef, m, COL_HAT, T, st, cnt)
    return 0


@njit(cache=True, fastmath=FASTMATH)
def _jacobian_block(coef, Q, st, cnt, frame, J, T):
    """:func:`jacobian_block_into` with its own work arrays (one allocation: W's rows, then Jb's)."""
    n = J.shape[2]
    work = np.empty((JACOBIAN_WORK_ROWS + 6 * n, cnt))
    return jacobian_block_into(coef, Q, st, cnt, frame, J, T, work[:JACOBIAN_WORK_ROWS], work[JACOBIAN_WORK_ROWS:])


# ---------------------------------------------------------------------------------------------- drivers
def _fk_driver(coef, Q, T, L):
    """Poses of all configurations Q (N, n): T (N, 4, 4) tip (or (0, 4, 4) to skip), L (N, m, 4, 4)
    links (or (0, m, 4, 4)). Returns the number of blocks with a non-finite angle."""
    N = Q.shape[0]
    bad = 0
    for blk in prange((N + BLOCK - 1) // BLOCK):
        st = blk * BLOCK
        bad += _fk_block(coef, Q, st, min(BLOCK, N - st), T, L)
    return bad


def _jacobian_driver(coef, Q, frame, J, T):
    """Jacobians J (N, 6, n) in ``frame`` (FRAME_CODES) of all Q (N, n); T (N, 4, 4) tip poses too, or
    (0, 4, 4) to skip. Returns the number of blocks with a non-finite angle."""
    N = Q.shape[0]
    bad = 0
    for blk in prange((N + BLOCK - 1) // BLOCK):
        st = blk * BLOCK
        bad += _jacobian_block(coef, Q, st, min(BLOCK, N - st), frame, J, T)
    return bad


fk_batch, fk_batch_parallel = serial_and_parallel(_fk_driver)
jacobian_batch, jacobian_batch_parallel = serial_and_parallel(_jacobian_driver)


# ---------------------------------------------------------------------------------------------- one configuration
@njit(cache=True)
def fk_one(coef, q, T):
    """T (4, 4) ← T_base_tip(q) for one configuration q (n,): the block path on a block of one, without
    the caller reshaping anything. Returns 1 if an angle is not finite, else 0."""
    m = coef.shape[0] - 1
    return _fk_block(coef, q[None, :], 0, 1, T[None, :, :], np.empty((0, m, 4, 4)))


@njit(cache=True)
def jacobian_one(coef, q, frame, J):
    """J (6, n) ← the Jacobian in ``frame`` (FRAME_CODES) at one configuration q (n,), as :func:`fk_one`."""
    n = q.shape[0]
    return _jacobian_block(coef, q[None, :], 0, 1, frame, J[None, :, :], np.empty((0, 4, 4)))
