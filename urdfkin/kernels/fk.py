"""The compiled forward kinematics: tip poses, link poses and the space / body / world-aligned
Jacobians of a chain packed by :func:`urdfkin.kernels.packing.pack`, for a batch or one configuration.

This is the only compiled implementation of them: :class:`urdfkin.chain.Chain` (backend "compiled"),
the IK loop (:mod:`urdfkin.kernels.ik_loop`) and every later feature call these functions; the numpy
reference is ``Chain.fk_reference`` / ``link_poses_reference`` / ``jacobian_reference``, computed by the
same formulas (Eq. 6.4 / 10.3, App. C) and tested against these kernels and Pinocchio.

- Each factor multiplies the running product P by exp(ξ^θ) (the first one is P, without a product with I) = I + α ξ^ + β (ξ^)² + γ K with α = sin θ,
  β = 1 − cos θ (the versine, from its own polynomial: no cancellation near 0) and γ = θ − sin θ (its
  series near 0), so the exponential is accurate to round-off for every θ: no series threshold of the
  Lie groups' kind is crossed.
- Every formula (the factor product, the pose rows, the space column, the frame change) is one scalar
  function on tuples. A batch goes through in blocks of :data:`BLOCK`, stored structure-of-arrays (one
  row of the work array per entry of P, one column per configuration), applying those functions inside
  loops across the block, which the compiler vectorises; one configuration (:func:`fk_one`,
  :func:`jacobian_one`, the IK loop) applies them with P held in registers. Sine and versine come from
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

# Rows of the block work array: P (3×4 row-major), θ, α, β, then (Jacobians) the tip pose's 3×4 rows.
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


# ---------------------------------------------------------------------------------------------- formulas
# Each formula is written once, on scalars: P (the product's 3×4 rows) is a 12-tuple, a Jacobian column a
# 6-tuple, a factor's constants a tuple read from the packed chain before any loop (inside a loop the
# compiler could not keep them in registers: it cannot tell the packed array from the work array). The
# block path applies the formulas per configuration inside loops over the block (the compiler inlines
# them, so those loops vectorise); one configuration keeps P in registers and needs no work arrays.
# Functions that compute are compiled on their own, with FASTMATH, so their bits do not depend on the
# flags of whoever calls them (inlined at numba's level, a formula would take its caller's flags and
# round differently); only array accessors (loads and stores, no arithmetic) and the one-configuration
# steps of this file are inlined at numba's level (inline="always"), because an array passed in a call
# costs a reference-count update, too dear inside a loop over a block.
IDENTITY_ROWS = (1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0)


@njit(cache=True, fastmath=FASTMATH)
def _sin_versine(x):
    """(sin x, 1 − cos x) by fdlibm's reduction and polynomials, for |x| ≤ FAST_SINCOS_LIMIT (branch-free,
    so loops over it vectorise). The versine near 0 comes from its own series (no cancellation)."""
    j = np.floor(x * TWO_OVER_PI + 0.5)  # x = j π/2 + y, |y| ≤ π/4 (np.floor: a float, not an int to convert back)
    y = ((x - j * PIO2_1) - j * PIO2_2) - j * PIO2_3
    z = y * y
    sy = y + y * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))))
    vy = 0.5 * z - z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))))  # 1 − cos y
    quad = j - 4.0 * np.floor(j * 0.25)  # quadrant 0..3
    odd = quad == 1.0 or quad == 3.0
    s = (1.0 - vy) if odd else sy
    c = sy if odd else (1.0 - vy)
    s = -s if quad >= 2.0 else s
    c = -c if (quad == 1.0 or quad == 2.0) else c
    return s, (vy if quad == 0.0 else 1.0 - c)


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _rows(coef, row, col):
    """The 12 values coef[row, col:col + 12] (3×4 rows, row-major) as a tuple."""
    return (coef[row, col], coef[row, col + 1], coef[row, col + 2], coef[row, col + 3],
            coef[row, col + 4], coef[row, col + 5], coef[row, col + 6], coef[row, col + 7],
            coef[row, col + 8], coef[row, col + 9], coef[row, col + 10], coef[row, col + 11])


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _twist(coef, i):
    """ξ_i = (ω, v) of factor i as a 6-tuple."""
    t = COL_TWIST
    return coef[i, t], coef[i, t + 1], coef[i, t + 2], coef[i, t + 3], coef[i, t + 4], coef[i, t + 5]


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _pitch(coef, i):
    """ω (ω·v) of factor i (the translation column of K) as a 3-tuple."""
    return coef[i, COL_PITCH], coef[i, COL_PITCH + 1], coef[i, COL_PITCH + 2]


@njit(cache=True, fastmath=FASTMATH)
def _exp_minus_identity(A, B, K, a, v, g):
    """D = exp(ξ^ θ) − I = α ξ^ + β (ξ^)² + γ K (3×4 rows, 12-tuple), for A = ξ^ and B = (ξ^)² rows
    (12-tuples), K the pitch column (3-tuple) and (α, β, γ) = (a, v, g)."""
    return (a * A[0] + v * B[0], a * A[1] + v * B[1], a * A[2] + v * B[2], a * A[3] + v * B[3] + g * K[0],
            a * A[4] + v * B[4], a * A[5] + v * B[5], a * A[6] + v * B[6], a * A[7] + v * B[7] + g * K[1],
            a * A[8] + v * B[8], a * A[9] + v * B[9], a * A[10] + v * B[10], a * A[11] + v * B[11] + g * K[2])


@njit(cache=True, fastmath=FASTMATH)
def _times_exp(A, B, K, P, a, v, g):
    """P · exp(ξ^ θ) = P + P[:, :3] D, D = :func:`_exp_minus_identity`, for P the 3×4 rows (12-tuple);
    returns the new 12-tuple."""
    d00, d01, d02, d03, d10, d11, d12, d13, d20, d21, d22, d23 = _exp_minus_identity(A, B, K, a, v, g)
    p00, p01, p02, p03, p10, p11, p12, p13, p20, p21, p22, p23 = P
    return (
        p00 + p00 * d00 + p01 * d10 + p02 * d20,
        p01 + p00 * d01 + p01 * d11 + p02 * d21,
        p02 + p00 * d02 + p01 * d12 + p02 * d22,
        p03 + p00 * d03 + p01 * d13 + p02 * d23,
        p10 + p10 * d00 + p11 * d10 + p12 * d20,
        p11 + p10 * d01 + p11 * d11 + p12 * d21,
        p12 + p10 * d02 + p11 * d12 + p12 * d22,
        p13 + p10 * d03 + p11 * d13 + p12 * d23,
        p20 + p20 * d00 + p21 * d10 + p22 * d20,
        p21 + p20 * d01 + p21 * d11 + p22 * d21,
        p22 + p20 * d02 + p21 * d12 + p22 * d22,
        p23 + p20 * d03 + p21 * d13 + p22 * d23,
    )


@njit(cache=True, fastmath=FASTMATH)
def _exp_rows(A, B, K, a, v, g):
    """exp(ξ^ θ) = I + D as 3×4 rows: :func:`_times_exp` of P = I without its products with 0 and 1
    (the same bits: 1 · d and d + 0 · x are exact)."""
    d00, d01, d02, d03, d10, d11, d12, d13, d20, d21, d22, d23 = _exp_minus_identity(A, B, K, a, v, g)
    return 1.0 + d00, d01, d02, d03, d10, 1.0 + d11, d12, d13, d20, d21, 1.0 + d22, d23


@njit(cache=True, fastmath=FASTMATH)
def _times_rows(P, M):
    """P · M as 3×4 rows (12-tuple), for P and M 3×4 rows of rigid transforms (12-tuples)."""
    p00, p01, p02, p03, p10, p11, p12, p13, p20, p21, p22, p23 = P
    m00, m01, m02, m03, m10, m11, m12, m13, m20, m21, m22, m23 = M
    return (
        p00 * m00 + p01 * m10 + p02 * m20, p00 * m01 + p01 * m11 + p02 * m21,
        p00 * m02 + p01 * m12 + p02 * m22, p00 * m03 + p01 * m13 + p02 * m23 + p03,
        p10 * m00 + p11 * m10 + p12 * m20, p10 * m01 + p11 * m11 + p12 * m21,
        p10 * m02 + p11 * m12 + p12 * m22, p10 * m03 + p11 * m13 + p12 * m23 + p13,
        p20 * m00 + p21 * m10 + p22 * m20, p20 * m01 + p21 * m11 + p22 * m21,
        p20 * m02 + p21 * m12 + p22 * m22, p20 * m03 + p21 * m13 + p22 * m23 + p23,
    )


@njit(cache=True, fastmath=FASTMATH)
def _space_column(xi, P):
    """Ad_P ξ = (R ω, t × Rω + R v) (App. C) for the twist ξ = (ω, v) (6-tuple) and P = (R, t) the
    product before its factor (12-tuple)."""
    w0, w1, w2, v0, v1, v2 = xi
    r00, r01, r02, tx, r10, r11, r12, ty, r20, r21, r22, tz = P
    ax = r00 * w0 + r01 * w1 + r02 * w2
    ay = r10 * w0 + r11 * w1 + r12 * w2
    az = r20 * w0 + r21 * w1 + r22 * w2
    return (ax, ay, az,
            ty * az - tz * ay + r00 * v0 + r01 * v1 + r02 * v2,
            tz * ax - tx * az + r10 * v0 + r11 * v1 + r12 * v2,
            tx * ay - ty * ax + r20 * v0 + r21 * v1 + r22 * v2)


@njit(cache=True, fastmath=FASTMATH)
def _column_in_frame(frame, wx, wy, wz, vx, vy, vz, tip):
    """A space Jacobian column (ω, v) in ``frame`` (FRAME_CODES) for the tip pose ``tip`` (12-tuple):
    world-aligned (ω, v − t × ω), body (Rᵀ ω, Rᵀ (v − t × ω)); space unchanged."""
    if frame == 0:
        return wx, wy, wz, vx, vy, vz
    r00, r01, r02, t0, r10, r11, r12, t1, r20, r21, r22, t2 = tip
    ux = vx - (t1 * wz - t2 * wy)
    uy = vy - (t2 * wx - t0 * wz)
    uz = vz - (t0 * wy - t1 * wx)
    if frame == 2:
        return wx, wy, wz, ux, uy, uz
    return (r00 * wx + r10 * wy + r20 * wz, r01 * wx + r11 * wy + r21 * wz, r02 * wx + r12 * wy + r22 * wz,
            r00 * ux + r10 * uy + r20 * uz, r01 * ux + r11 * uy + r21 * uz, r02 * ux + r12 * uy + r22 * uz)


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _store_rows(out, o, P):
    """out[o] (4, 4) ← the 3×4 rows P (12-tuple) and the row (0, 0, 0, 1)."""
    for r in range(3):
        out[o, r, 0] = P[4 * r]
        out[o, r, 1] = P[4 * r + 1]
        out[o, r, 2] = P[4 * r + 2]
        out[o, r, 3] = P[4 * r + 3]
    out[o, 3, 0] = 0.0
    out[o, 3, 1] = 0.0
    out[o, 3, 2] = 0.0
    out[o, 3, 3] = 1.0


# ---------------------------------------------------------------------------------------------- blocks
# One compilation per kernel: numba compiles a function once per argument types, and a constant argument
# in compiled code (f(x, 0)), or a variable that starts as one, is typed Literal[int](0), a type of its
# own. Calls between kernels therefore pass an index variable or np.int64(0) (typed int64, not literal)
# where the callee would otherwise compile a second time for a literal 0.
# The block work array W holds P's 12 entries in rows 0..11 (the tip pose's in ROW_TIP..ROW_TIP + 11 for
# Jacobians), one column per configuration; the helpers index it element by element (W[r, b]): a row
# view would cost a reference-count update each.
@njit(cache=True, fastmath=FASTMATH, inline="always")
def _rows_at(W, base, b):
    """Rows base … base + 11 of column b of W (12-tuple)."""
    return (W[base, b], W[base + 1, b], W[base + 2, b], W[base + 3, b], W[base + 4, b], W[base + 5, b],
            W[base + 6, b], W[base + 7, b], W[base + 8, b], W[base + 9, b], W[base + 10, b], W[base + 11, b])


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _set_rows(W, base, b, P):
    """Rows base … base + 11 of column b of W ← P (12-tuple)."""
    W[base, b], W[base + 1, b], W[base + 2, b], W[base + 3, b] = P[0], P[1], P[2], P[3]
    W[base + 4, b], W[base + 5, b], W[base + 6, b], W[base + 7, b] = P[4], P[5], P[6], P[7]
    W[base + 8, b], W[base + 9, b], W[base + 10, b], W[base + 11, b] = P[8], P[9], P[10], P[11]


@njit(cache=True, fastmath=FASTMATH)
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


@njit(cache=True, fastmath=FASTMATH)
def _multiply_factor(coef, i, W, cnt):
    """P ← P · exp(ξ^_i θ_i) for every configuration of the block (:func:`_times_exp`)."""
    A, B, K = _rows(coef, i, COL_HAT), _rows(coef, i, COL_HAT2), _pitch(coef, i)
    if coef[i, COL_KIND] == KIND_HELICAL:
        for b in range(cnt):
            a = W[ROW_ALPHA, b]
            g = theta_minus_sin(W[ROW_THETA, b], a)
            _set_rows(W, 0, b, _times_exp(A, B, K, _rows_at(W, 0, b), a, W[ROW_BETA, b], g))
    else:
        for b in range(cnt):
            _set_rows(W, 0, b, _times_exp(A, B, K, _rows_at(W, 0, b), W[ROW_ALPHA, b], W[ROW_BETA, b], 0.0))


@njit(cache=True, fastmath=FASTMATH)
def _first_factor(coef, i, W, cnt):
    """P ← exp(ξ^_i θ_i) for every configuration of the block (θ_i's rows loaded): the product P = I ·
    exp(ξ^_i θ_i) of :func:`_multiply_factor`, the same bits, without its products with I
    (:func:`_exp_rows`)."""
    A, B, K = _rows(coef, i, COL_HAT), _rows(coef, i, COL_HAT2), _pitch(coef, i)
    if coef[i, COL_KIND] == KIND_HELICAL:
        for b in range(cnt):
            a = W[ROW_ALPHA, b]
            _set_rows(W, 0, b, _exp_rows(A, B, K, a, W[ROW_BETA, b], theta_minus_sin(W[ROW_THETA, b], a)))
    else:
        for b in range(cnt):
            _set_rows(W, 0, b, _exp_rows(A, B, K, W[ROW_ALPHA, b], W[ROW_BETA, b], 0.0))


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _store_pose(W, M, out, st, cnt):
    """out[st + b] (4, 4) ← P_b · M for the block, M the 3×4 rows of a rigid transform (12-tuple). A store
    loop (the product is :func:`_times_rows`, compiled on its own), inlined: not compiled again for each
    layout of ``out`` (link poses L[:, i] are strided, tip poses T contiguous)."""
    for b in range(cnt):
        _store_rows(out, st + b, _times_rows(_rows_at(W, 0, b), M))


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _accumulate_column(Jb, n, k, b, g, c):
    """Jb[r·n + k, b] += g · c[r], r < 6 (c a Jacobian column, 6-tuple)."""
    Jb[k, b] += g * c[0]
    Jb[n + k, b] += g * c[1]
    Jb[2 * n + k, b] += g * c[2]
    Jb[3 * n + k, b] += g * c[3]
    Jb[4 * n + k, b] += g * c[4]
    Jb[5 * n + k, b] += g * c[5]


@njit(cache=True, fastmath=FASTMATH)
def _add_space_column(coef, i, W, Jb, cnt):
    """Jb[:, k] += g · Ad_P ξ_i (:func:`_space_column`) for P the product before factor i, k = variable
    of factor i, g its multiplier (chain rule of the coupling). Jb is (6 n, block), row r·n + k."""
    n = Jb.shape[0] // 6
    k = int(coef[i, COL_INDEX])
    g = coef[i, COL_MULT]
    xi = _twist(coef, i)
    for b in range(cnt):
        _accumulate_column(Jb, n, k, b, g, _space_column(xi, _rows_at(W, 0, b)))


@njit(cache=True, fastmath=FASTMATH)
def _add_first_column(coef, i, Jb, cnt):
    """Jb[:, k] += g · ξ_i: :func:`_add_space_column` of factor i where the product before it is I (Ad_I
    ξ = ξ, the same bits)."""
    n = Jb.shape[0] // 6
    k = int(coef[i, COL_INDEX])
    g = coef[i, COL_MULT]
    c = _twist(coef, i)
    for b in range(cnt):
        _accumulate_column(Jb, n, k, b, g, c)


@njit(cache=True, fastmath=FASTMATH)
def _store_jacobian(W, coef, Jb, frame, out, st, cnt):
    """out[st + b] (6, n) ← the Jacobian in ``frame`` from the block's space columns Jb and products P_b
    (:func:`_column_in_frame` with the tip pose P_b · M; W needs JACOBIAN_WORK_ROWS rows)."""
    n = Jb.shape[0] // 6
    if frame != 0:
        tip_rows_block(coef, W, cnt)
        for j in range(n):
            for b in range(cnt):
                c = _column_in_frame(frame, Jb[j, b], Jb[n + j, b], Jb[2 * n + j, b],
                                     Jb[3 * n + j, b], Jb[4 * n + j, b], Jb[5 * n + j, b], _rows_at(W, ROW_TIP, b))
                Jb[j, b], Jb[n + j, b], Jb[2 * n + j, b] = c[0], c[1], c[2]
                Jb[3 * n + j, b], Jb[4 * n + j, b], Jb[5 * n + j, b] = c[3], c[4], c[5]
    for b in range(cnt):
        for r in range(6):
            for j in range(n):
                out[st + b, r, j] = Jb[r * n + j, b]


@njit(cache=True, fastmath=FASTMATH)
def _fk_block(coef, Q, st, cnt, T, L):
    """Block of configurations st … st + cnt − 1: T[st + b] ← T_base_tip (if T has rows), and
    L[st + b, i] ← link pose i (if L has rows). Returns 1 if an angle is not finite, else 0."""
    return fk_block_into(coef, Q, st, cnt, T, L, np.empty((WORK_ROWS, cnt)))


@njit(cache=True, fastmath=FASTMATH)
def fk_block_into(coef, Q, st, cnt, T, L, W):
    """:func:`_fk_block` with the work array W (≥ WORK_ROWS, ≥ cnt) given (callers that run many small
    blocks, such as the analytic IK's check of a target's branches, allocate it once)."""
    m = coef.shape[0] - 1
    if m == 0:  # no factor: P = I (otherwise the first factor sets P)
        for b in range(cnt):
            _set_rows(W, 0, b, IDENTITY_ROWS)
    links = L.shape[0] > 0
    for i in range(m):
        if not _load_angles(coef, i, Q, st, cnt, W):
            return 1
        if i == 0:
            _first_factor(coef, i, W, cnt)  # i, not 0: one compilation (see above)
        else:
            _multiply_factor(coef, i, W, cnt)
        if links:
            _store_pose(W, _rows(coef, i, COL_LINK), L[:, i], st, cnt)
    if T.shape[0] > 0:
        _store_pose(W, _rows(coef, m, COL_HAT), T, st, cnt)
    return 0


@njit(cache=True, fastmath=FASTMATH)
def space_columns_block(coef, Q, st, cnt, W, Jb, first, factors):
    """Block st … st + cnt − 1 of Q (N, n), structure of arrays: Jb (6 n, ≥ cnt) ← the space Jacobian
    columns (row r·n + k: entry r of column k; zeroed here), W's rows 0..11 ← the products P of factors
    ``first`` … ``factors`` − 1 (all: 0 and coef.shape[0] − 1; the tip pose is P · M), the others left at
    θ = 0: the columns of the factors before ``first`` are their twists (the product before them is I),
    those of the factors from ``factors`` on Ad_P ξ_i of that P (urdfkin.workspace.tail says where either
    changes no measure of a workspace map). W (≥ WORK_ROWS, ≥ cnt). Returns 1 if an angle is not finite,
    else 0."""
    m = coef.shape[0] - 1
    for r in range(Jb.shape[0]):
        for b in range(cnt):
            Jb[r, b] = 0.0
    if m == 0:
        for b in range(cnt):
            _set_rows(W, 0, b, IDENTITY_ROWS)
        return 0
    for i in range(first):
        _add_first_column(coef, i, Jb, cnt)
    if not _load_angles(coef, first, Q, st, cnt, W):
        return 1
    _add_first_column(coef, first, Jb, cnt)
    _first_factor(coef, first, W, cnt)
    for i in range(first + 1, factors):
        if not _load_angles(coef, i, Q, st, cnt, W):
            return 1
        _add_space_column(coef, i, W, Jb, cnt)
        _multiply_factor(coef, i, W, cnt)
    for i in range(factors, m):
        _add_space_column(coef, i, W, Jb, cnt)
    return 0


@njit(cache=True, fastmath=FASTMATH)
def head_tips_block(coef, Q, st, cnt, W, axis, X):
    """X rows 0..2 ← exp(ξ^_0 θ_0) · p, rows 3..5 ← its rotation times a, for the tip point p and axis
    column ``axis`` a of the block's tip poses in W (rows ROW_TIP …, from :func:`tip_rows_block` after
    :func:`space_columns_block` with first = 1): the tips with factor 0 put back. Overwrites W's angle
    rows. Returns 1 if an angle is not finite, else 0."""
    if not _load_angles(coef, np.int64(0), Q, st, cnt, W):  # factor 0, not a literal (see above)
        return 1
    A, B, K = _rows(coef, 0, COL_HAT), _rows(coef, 0, COL_HAT2), _pitch(coef, 0)
    helical = coef[0, COL_KIND] == KIND_HELICAL
    for b in range(cnt):
        a = W[ROW_ALPHA, b]
        E = _exp_rows(A, B, K, a, W[ROW_BETA, b], theta_minus_sin(W[ROW_THETA, b], a) if helical else 0.0)
        p = _transform_point(E, W[ROW_TIP + 3, b], W[ROW_TIP + 7, b], W[ROW_TIP + 11, b], 1.0)
        d = _transform_point(E, W[ROW_TIP + axis, b], W[ROW_TIP + 4 + axis, b], W[ROW_TIP + 8 + axis, b], 0.0)
        X[0, b], X[1, b], X[2, b], X[3, b], X[4, b], X[5, b] = p[0], p[1], p[2], d[0], d[1], d[2]
    return 0


@njit(cache=True, fastmath=FASTMATH)
def _transform_point(E, x, y, z, h):
    """E · [x, y, z, h] for E the 3×4 rows of a rigid transform (12-tuple): a point (h = 1) or a
    direction (h = 0)."""
    return (E[0] * x + E[1] * y + E[2] * z + E[3] * h, E[4] * x + E[5] * y + E[6] * z + E[7] * h,
            E[8] * x + E[9] * y + E[10] * z + E[11] * h)


@njit(cache=True, fastmath=FASTMATH)
def tip_rows_block(coef, W, cnt):
    """W's rows ROW_TIP … ROW_TIP + 11 ← the tip poses P · M (3×4 rows) of the block's products (rows
    0..11, from :func:`space_columns_block`); the values :func:`_store_pose` stores."""
    M = _rows(coef, coef.shape[0] - 1, COL_HAT)
    for b in range(cnt):
        _set_rows(W, ROW_TIP, b, _times_rows(_rows_at(W, 0, b), M))


@njit(cache=True, fastmath=FASTMATH)
def jacobian_block_into(coef, Q, st, cnt, frame, J, T, W, Jb):
    """Block st … st + cnt − 1: J[st + b] (6, n) ← Jacobian in ``frame`` (FRAME_CODES); T[st + b] ← the tip
    pose if T has rows. W (JACOBIAN_WORK_ROWS, ≥ cnt) and Jb (6 n, ≥ cnt) are work arrays (Jb is zeroed
    here). Returns 1 if an angle is not finite, else 0."""
    if space_columns_block(coef, Q, st, cnt, W, Jb, np.int64(0), coef.shape[0] - 1) != 0:  # not literal
        return 1
    _store_jacobian(W, coef, Jb, frame, J, st, cnt)
    if T.shape[0] > 0:
        _store_pose(W, _rows(coef, coef.shape[0] - 1, COL_HAT), T, st, cnt)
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
# The same formulas with P in registers: no work arrays, no loops over a block.
@njit(cache=True, fastmath=FASTMATH, inline="always")
def _factor_one(coef, i, q, P):
    """(P · exp(ξ^_i θ_i), θ_i finite) for one configuration q (n,) and the product P (12-tuple)."""
    x = coef[i, COL_MULT] * q[int(coef[i, COL_INDEX])] + coef[i, COL_OFFSET]
    kind = coef[i, COL_KIND]
    if kind == KIND_PRISMATIC:
        a, v = x, 0.0
    elif abs(x) <= FAST_SINCOS_LIMIT:
        a, v = _sin_versine(x)
    else:
        a, v = math.sin(x), 1.0 - math.cos(x)
    g = theta_minus_sin(x, a) if kind == KIND_HELICAL else 0.0
    return _times_exp(_rows(coef, i, COL_HAT), _rows(coef, i, COL_HAT2), _pitch(coef, i), P, a, v, g), math.isfinite(x)


@njit(cache=True, fastmath=FASTMATH)
def fk_one(coef, q, T):
    """T (4, 4) ← T_base_tip(q) for one configuration q (n,). Returns 1 if an angle is not finite, else 0."""
    m = coef.shape[0] - 1
    P = IDENTITY_ROWS
    for i in range(m):
        P, finite = _factor_one(coef, i, q, P)
        if not finite:
            return 1
    _store_rows(T[None, :, :], 0, _times_rows(P, _rows(coef, m, COL_HAT)))
    return 0


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _jacobian_one(coef, q, frame, J):
    """J (6, n) ← the Jacobian in ``frame`` at one configuration q (n,). Returns (1 if an angle is not
    finite else 0, the tip pose's 3×4 rows as a 12-tuple)."""
    m = coef.shape[0] - 1
    n = J.shape[1]
    for r in range(6):
        for j in range(n):
            J[r, j] = 0.0
    P = IDENTITY_ROWS
    for i in range(m):
        c = _space_column(_twist(coef, i), P)
        k, g = int(coef[i, COL_INDEX]), coef[i, COL_MULT]
        for r in range(6):
            J[r, k] += g * c[r]
        P, finite = _factor_one(coef, i, q, P)
        if not finite:
            return 1, P
    tip = _times_rows(P, _rows(coef, m, COL_HAT))
    for j in range(n):
        c = _column_in_frame(frame, J[0, j], J[1, j], J[2, j], J[3, j], J[4, j], J[5, j], tip)
        for r in range(6):
            J[r, j] = c[r]
    return 0, tip


@njit(cache=True, fastmath=FASTMATH)
def jacobian_one(coef, q, frame, J):
    """J (6, n) ← the Jacobian in ``frame`` (FRAME_CODES) at one configuration q (n,). Returns 1 if an
    angle is not finite, else 0."""
    return _jacobian_one(coef, q, frame, J)[0]


@njit(cache=True, fastmath=FASTMATH)
def jacobian_pose_one(coef, q, frame, J, T):
    """:func:`jacobian_one`, and T (4, 4) ← the tip pose T_base_tip(q) (the IK loop needs both)."""
    bad, tip = _jacobian_one(coef, q, frame, J)
    _store_rows(T[None, :, :], 0, tip)
    return bad
