"""Compiled (numba) kernels behind :meth:`Chain.fk`, :meth:`Chain.link_poses` and :meth:`Chain.jacobian`.

The readable numpy reference is in :mod:`urdfkin.chain` (``fk_reference``, ``jacobian_reference``);
these kernels compute the same quantities by the same formulas (Eq. 6.4 / 10.3, App. C), arranged for
speed, and are tested against the reference and against Pinocchio (tests/test_fast_paths.py):

- The exponential of a unit twist ξ = (ω, v) (tutorial App. B, Eq. B.3 with Rodrigues' formula) is a
  polynomial in ξ^, because with ‖ω‖ = 1, (ξ^)³ = −ξ^ + K where K = [[0, ω(ω·v)], [0, 0]]:
      revolute (‖ω‖ = 1):  exp(ξ^ θ) = I + sinθ ξ^ + (1 − cosθ) (ξ^)² + (θ − sinθ) K   (K = 0 at pitch 0)
      prismatic (ω = 0):   exp(ξ^ θ) = I + θ ξ^
  so a factor costs one sine and one versine (1 − cos) and the constant matrices ξ^, (ξ^)², K are packed
  once per chain by :func:`pack`.
- Configurations go through in blocks of :data:`BLOCK`, stored structure-of-arrays (one row of the
  work array per entry of the running product P, one column per configuration), so every inner loop
  runs across the block and the compiler vectorises it. Sine and versine come from fdlibm's
  polynomials (``k_sin.c``, ``k_cos.c``, Cody–Waite reduction of ``e_rem_pio2.c``), which vectorise
  and stay within an ulp of ``math.sin``; |θ| > :data:`FAST_SINCOS_LIMIT` uses ``math.sin``/``math.cos``.
- Blocks run in parallel (``prange``) for batches of at least :data:`PARALLEL_MIN` configurations.

Conventions as everywhere: twists (ω, v); Jacobian rows (ω; v); frame codes :data:`FRAME_CODES`
(space = Pinocchio WORLD, body = LOCAL, world_aligned = LOCAL_WORLD_ALIGNED).

Kernels return the number of blocks holding a non-finite angle (0 = all finite); the caller then
raises through :meth:`Chain.check_q`, so errors read as on the reference path. Compiled code is cached
(``cache=True``) in ``urdfkin/__pycache__``: only the first use on a machine compiles. This file imports
no other compiled module, because numba's cache does not notice edits in functions of other files.
"""

from __future__ import annotations

import math

import numpy as np

try:
    from numba import njit, prange

    AVAILABLE = True
except ImportError:  # numba is optional: Chain then uses its numpy reference path
    AVAILABLE = False
    prange = range

    def njit(*args, **kwargs):
        """Stand-in decorator so this module imports without numba (the kernels then run as Python)."""
        if args and callable(args[0]):
            return args[0]
        return lambda f: f


FRAME_CODES = {"space": 0, "body": 1, "world_aligned": 2}  # order of urdfkin.chain.JACOBIAN_FRAMES

BLOCK = 128
"""Configurations per block: the work array (15 rows) stays in L1 and loops are long enough to vectorise."""

PARALLEL_MIN = 16 * BLOCK
"""Batches smaller than this run on the calling thread (starting the thread pool costs ~10 µs)."""

FAST_SINCOS_LIMIT = 1.0e5
"""|θ| (rad) up to which the polynomial sine is used; the 3-part π/2 reduction is exact to |θ| ≈ 1.6e6."""

# exp(ξ^θ) = I + α ξ^ + β (ξ^)² + γ K, by joint kind
KIND_PRISMATIC, KIND_REVOLUTE, KIND_HELICAL = 0, 1, 2
ZERO_ROTATION = 1e-9  # ‖ω‖ below this: prismatic (as urdfkin.chain.ZERO_ROTATION)
ZERO_PITCH = 1e-12  # |ω·v| below this: no K term

# Columns of the packed coefficient array, one row per factor (and row m for the home pose).
COL_INDEX, COL_MULT, COL_OFFSET, COL_KIND = 0, 1, 2, 3
COL_HAT = 4  # ξ^ rows 0..2, row-major 3×4 (12 values); row m: home M rows 0..2
COL_HAT2 = 16  # (ξ^)² rows 0..2 (12 values)
COL_PITCH = 28  # ω (ω·v) (3 values): the translation column of K
COL_TWIST = 31  # ξ = (ω, v) (6 values)
COL_LINK = 37  # link home pose rows 0..2 (12 values)
NCOEF = 49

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

FASTMATH = {"contract"}  # allow fused multiply-add; no reassociation


def pack(chain) -> np.ndarray:
    """The chain's constants for the kernels, (m + 1, NCOEF) float64 (column layout: the COL_* names)."""
    S = np.asarray(chain.screw_axes, dtype=float)
    c = chain.coupling
    m = S.shape[0]
    coef = np.zeros((m + 1, NCOEF))
    for i in range(m):
        w, v = S[i, :3], S[i, 3:]
        hat = np.zeros((4, 4))
        hat[:3, :3] = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]]
        hat[:3, 3] = v
        pitch = float(w @ v)
        if np.linalg.norm(w) < ZERO_ROTATION:
            kind = KIND_PRISMATIC
        else:
            kind = KIND_HELICAL if abs(pitch) > ZERO_PITCH else KIND_REVOLUTE
        coef[i, COL_INDEX] = c.variable_index[i]
        coef[i, COL_MULT] = c.multiplier[i]
        coef[i, COL_OFFSET] = c.offset[i]
        coef[i, COL_KIND] = kind
        coef[i, COL_HAT:COL_HAT + 12] = hat[:3].ravel()
        coef[i, COL_HAT2:COL_HAT2 + 12] = (hat @ hat)[:3].ravel() if kind != KIND_PRISMATIC else 0.0
        coef[i, COL_PITCH:COL_PITCH + 3] = w * pitch if kind == KIND_HELICAL else 0.0
        coef[i, COL_TWIST:COL_TWIST + 6] = S[i]
        coef[i, COL_LINK:COL_LINK + 12] = np.asarray(chain.link_homes[i], dtype=float)[:3].ravel()
    coef[m, COL_HAT:COL_HAT + 12] = np.asarray(chain.home, dtype=float)[:3].ravel()
    return coef


# ---------------------------------------------------------------------------------------------- blocks
@njit(cache=True, fastmath=FASTMATH)
def _init_block(W, cnt):
    """P ← I for the cnt configurations of the block."""
    for r in range(12):
        one = 1.0 if r == 0 or r == 5 or r == 10 else 0.0
        row = W[r]
        for b in range(cnt):
            row[b] = one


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


@njit(cache=True, fastmath=FASTMATH)
def _load_angles(coef, i, Q, st, cnt, W):
    """θ, α, β of factor i for configurations st … st + cnt − 1 of Q (N, n) into W's rows.

    α = sinθ, β = 1 − cosθ (revolute, helical) or α = θ, β = 0 (prismatic). Returns False if some θ is
    not finite."""
    k = int(coef[i, COL_INDEX])
    mu, off = coef[i, COL_MULT], coef[i, COL_OFFSET]
    X, A, V = W[ROW_THETA], W[ROW_ALPHA], W[ROW_BETA]
    big = False
    for b in range(cnt):
        x = mu * Q[st + b, k] + off
        X[b] = x
        big |= not (abs(x) <= FAST_SINCOS_LIMIT)  # also true for NaN and ±inf
    if coef[i, COL_KIND] == KIND_PRISMATIC:
        for b in range(cnt):
            A[b] = X[b]
            V[b] = 0.0
    else:
        for b in range(cnt):
            A[b], V[b] = _sin_versine(X[b])
    if big:
        for b in range(cnt):
            x = X[b]
            if not math.isfinite(x):
                return False
            if abs(x) > FAST_SINCOS_LIMIT and coef[i, COL_KIND] != KIND_PRISMATIC:
                A[b] = math.sin(x)
                V[b] = 1.0 - math.cos(x)
    return True


@njit(cache=True, fastmath=FASTMATH)
def _multiply_factor(coef, i, W, cnt):
    """P ← P · exp(ξ^_i θ_i) = P + P[:, :3] D with D = α ξ^ + β (ξ^)² + γ K (rows 0..2), per configuration."""
    c = coef[i]
    a00, a01, a02, a03 = c[COL_HAT + 0], c[COL_HAT + 1], c[COL_HAT + 2], c[COL_HAT + 3]
    a10, a11, a12, a13 = c[COL_HAT + 4], c[COL_HAT + 5], c[COL_HAT + 6], c[COL_HAT + 7]
    a20, a21, a22, a23 = c[COL_HAT + 8], c[COL_HAT + 9], c[COL_HAT + 10], c[COL_HAT + 11]
    b00, b01, b02, b03 = c[COL_HAT2 + 0], c[COL_HAT2 + 1], c[COL_HAT2 + 2], c[COL_HAT2 + 3]
    b10, b11, b12, b13 = c[COL_HAT2 + 4], c[COL_HAT2 + 5], c[COL_HAT2 + 6], c[COL_HAT2 + 7]
    b20, b21, b22, b23 = c[COL_HAT2 + 8], c[COL_HAT2 + 9], c[COL_HAT2 + 10], c[COL_HAT2 + 11]
    k0, k1, k2 = c[COL_PITCH], c[COL_PITCH + 1], c[COL_PITCH + 2]
    p00, p01, p02, p03 = W[0], W[1], W[2], W[3]
    p10, p11, p12, p13 = W[4], W[5], W[6], W[7]
    p20, p21, p22, p23 = W[8], W[9], W[10], W[11]
    X, A, V = W[ROW_THETA], W[ROW_ALPHA], W[ROW_BETA]
    if c[COL_KIND] == KIND_HELICAL:  # the pitch term γ K only moves the translation: t += γ R_P K (R_P before the update)
        for b in range(cnt):
            g = X[b] - A[b]
            p03[b] += g * (p00[b] * k0 + p01[b] * k1 + p02[b] * k2)
            p13[b] += g * (p10[b] * k0 + p11[b] * k1 + p12[b] * k2)
            p23[b] += g * (p20[b] * k0 + p21[b] * k1 + p22[b] * k2)
    for b in range(cnt):
        a, v = A[b], V[b]
        d00, d01, d02 = a * a00 + v * b00, a * a01 + v * b01, a * a02 + v * b02
        d10, d11, d12 = a * a10 + v * b10, a * a11 + v * b11, a * a12 + v * b12
        d20, d21, d22 = a * a20 + v * b20, a * a21 + v * b21, a * a22 + v * b22
        d03, d13, d23 = a * a03 + v * b03, a * a13 + v * b13, a * a23 + v * b23
        x0, x1, x2 = p00[b], p01[b], p02[b]
        p00[b] = x0 + x0 * d00 + x1 * d10 + x2 * d20
        p01[b] = x1 + x0 * d01 + x1 * d11 + x2 * d21
        p02[b] = x2 + x0 * d02 + x1 * d12 + x2 * d22
        p03[b] = p03[b] + x0 * d03 + x1 * d13 + x2 * d23
        x0, x1, x2 = p10[b], p11[b], p12[b]
        p10[b] = x0 + x0 * d00 + x1 * d10 + x2 * d20
        p11[b] = x1 + x0 * d01 + x1 * d11 + x2 * d21
        p12[b] = x2 + x0 * d02 + x1 * d12 + x2 * d22
        p13[b] = p13[b] + x0 * d03 + x1 * d13 + x2 * d23
        x0, x1, x2 = p20[b], p21[b], p22[b]
        p20[b] = x0 + x0 * d00 + x1 * d10 + x2 * d20
        p21[b] = x1 + x0 * d01 + x1 * d11 + x2 * d21
        p22[b] = x2 + x0 * d02 + x1 * d12 + x2 * d22
        p23[b] = p23[b] + x0 * d03 + x1 * d13 + x2 * d23


@njit(cache=True, fastmath=FASTMATH)
def _store_pose(W, c, col, out, cnt):
    """out[b] (4, 4) ← P_b · M for the block, M = the 3×4 rows stored at c[col:col + 12]."""
    m00, m01, m02, m03 = c[col + 0], c[col + 1], c[col + 2], c[col + 3]
    m10, m11, m12, m13 = c[col + 4], c[col + 5], c[col + 6], c[col + 7]
    m20, m21, m22, m23 = c[col + 8], c[col + 9], c[col + 10], c[col + 11]
    for b in range(cnt):
        T = out[b]
        for r in range(3):
            x0, x1, x2, x3 = W[4 * r, b], W[4 * r + 1, b], W[4 * r + 2, b], W[4 * r + 3, b]
            T[r, 0] = x0 * m00 + x1 * m10 + x2 * m20
            T[r, 1] = x0 * m01 + x1 * m11 + x2 * m21
            T[r, 2] = x0 * m02 + x1 * m12 + x2 * m22
            T[r, 3] = x0 * m03 + x1 * m13 + x2 * m23 + x3
        T[3, 0] = 0.0
        T[3, 1] = 0.0
        T[3, 2] = 0.0
        T[3, 3] = 1.0


@njit(cache=True, fastmath=FASTMATH)
def _add_space_column(coef, i, W, Jb, cnt):
    """Jb[:, k] += g · Ad_P ξ_i = g (R ω, t × Rω + R v) with P = (R, t) the product before factor i,
    k = variable of factor i, g its multiplier (chain rule of the coupling). Jb is (6 n, block), row r·n + k."""
    c = coef[i]
    n = Jb.shape[0] // 6
    k = int(c[COL_INDEX])
    g = c[COL_MULT]
    w0, w1, w2 = c[COL_TWIST], c[COL_TWIST + 1], c[COL_TWIST + 2]
    v0, v1, v2 = c[COL_TWIST + 3], c[COL_TWIST + 4], c[COL_TWIST + 5]
    j0, j1, j2, j3, j4, j5 = Jb[k], Jb[n + k], Jb[2 * n + k], Jb[3 * n + k], Jb[4 * n + k], Jb[5 * n + k]
    for b in range(cnt):
        r00, r01, r02, tx = W[0, b], W[1, b], W[2, b], W[3, b]
        r10, r11, r12, ty = W[4, b], W[5, b], W[6, b], W[7, b]
        r20, r21, r22, tz = W[8, b], W[9, b], W[10, b], W[11, b]
        ax = r00 * w0 + r01 * w1 + r02 * w2
        ay = r10 * w0 + r11 * w1 + r12 * w2
        az = r20 * w0 + r21 * w1 + r22 * w2
        j0[b] += g * ax
        j1[b] += g * ay
        j2[b] += g * az
        j3[b] += g * (ty * az - tz * ay + r00 * v0 + r01 * v1 + r02 * v2)
        j4[b] += g * (tz * ax - tx * az + r10 * v0 + r11 * v1 + r12 * v2)
        j5[b] += g * (tx * ay - ty * ax + r20 * v0 + r21 * v1 + r22 * v2)


@njit(cache=True, fastmath=FASTMATH)
def _space_to_frame(J, P, c, frame):
    """J (6, n): space columns → ``frame`` (FRAME_CODES) in place, at the tip pose T = P · M (P: the 3×4
    rows as a 12-tuple, M: rows at c[COL_HAT:]). world_aligned: (ω, v − t × ω); body: (Rᵀ ω, Rᵀ (v − t × ω))."""
    if frame == 0:
        return
    h = COL_HAT
    p00, p01, p02, p03, p10, p11, p12, p13, p20, p21, p22, p23 = P
    t0 = p00 * c[h + 3] + p01 * c[h + 7] + p02 * c[h + 11] + p03  # t = P[:, :3] t_M + t_P
    t1 = p10 * c[h + 3] + p11 * c[h + 7] + p12 * c[h + 11] + p13
    t2 = p20 * c[h + 3] + p21 * c[h + 7] + p22 * c[h + 11] + p23
    r00 = p00 * c[h] + p01 * c[h + 4] + p02 * c[h + 8]  # R = P[:, :3] R_M
    r01 = p00 * c[h + 1] + p01 * c[h + 5] + p02 * c[h + 9]
    r02 = p00 * c[h + 2] + p01 * c[h + 6] + p02 * c[h + 10]
    r10 = p10 * c[h] + p11 * c[h + 4] + p12 * c[h + 8]
    r11 = p10 * c[h + 1] + p11 * c[h + 5] + p12 * c[h + 9]
    r12 = p10 * c[h + 2] + p11 * c[h + 6] + p12 * c[h + 10]
    r20 = p20 * c[h] + p21 * c[h + 4] + p22 * c[h + 8]
    r21 = p20 * c[h + 1] + p21 * c[h + 5] + p22 * c[h + 9]
    r22 = p20 * c[h + 2] + p21 * c[h + 6] + p22 * c[h + 10]
    for j in range(J.shape[1]):
        wx, wy, wz = J[0, j], J[1, j], J[2, j]
        ux = J[3, j] - (t1 * wz - t2 * wy)
        uy = J[4, j] - (t2 * wx - t0 * wz)
        uz = J[5, j] - (t0 * wy - t1 * wx)
        if frame == 2:
            J[3, j], J[4, j], J[5, j] = ux, uy, uz
        else:  # Rᵀ applied to ω and to v − t × ω
            J[0, j] = r00 * wx + r10 * wy + r20 * wz
            J[1, j] = r01 * wx + r11 * wy + r21 * wz
            J[2, j] = r02 * wx + r12 * wy + r22 * wz
            J[3, j] = r00 * ux + r10 * uy + r20 * uz
            J[4, j] = r01 * ux + r11 * uy + r21 * uz
            J[5, j] = r02 * ux + r12 * uy + r22 * uz


@njit(cache=True, fastmath=FASTMATH)
def _store_jacobian(W, c, Jb, frame, out, cnt):
    """out[b] (6, n) ← the Jacobian in ``frame`` from the block's space columns Jb and products P_b; the
    frame change of _space_to_frame, done across the block (W needs JACOBIAN_WORK_ROWS rows)."""
    n = Jb.shape[0] // 6
    if frame != 0:
        h = COL_HAT
        for e in range(12):  # tip T = P · M: R (rows ROW_TIP..+8, row-major), t (ROW_TIP + 9..11)
            r, col = e // 4, e % 4
            dst = W[ROW_TIP + 3 * r + col] if col < 3 else W[ROW_TIP + 9 + r]
            x0, x1, x2, x3 = W[4 * r], W[4 * r + 1], W[4 * r + 2], W[4 * r + 3]
            m0, m1, m2 = c[h + col], c[h + 4 + col], c[h + 8 + col]
            add = 1.0 if col == 3 else 0.0
            for b in range(cnt):
                dst[b] = x0[b] * m0 + x1[b] * m1 + x2[b] * m2 + add * x3[b]
        r00, r01, r02 = W[ROW_TIP], W[ROW_TIP + 1], W[ROW_TIP + 2]
        r10, r11, r12 = W[ROW_TIP + 3], W[ROW_TIP + 4], W[ROW_TIP + 5]
        r20, r21, r22 = W[ROW_TIP + 6], W[ROW_TIP + 7], W[ROW_TIP + 8]
        t0, t1, t2 = W[ROW_TIP + 9], W[ROW_TIP + 10], W[ROW_TIP + 11]
        for j in range(n):
            j0, j1, j2, j3, j4, j5 = Jb[j], Jb[n + j], Jb[2 * n + j], Jb[3 * n + j], Jb[4 * n + j], Jb[5 * n + j]
            if frame == 2:  # (ω, v − t × ω)
                for b in range(cnt):
                    wx, wy, wz = j0[b], j1[b], j2[b]
                    j3[b] -= t1[b] * wz - t2[b] * wy
                    j4[b] -= t2[b] * wx - t0[b] * wz
                    j5[b] -= t0[b] * wy - t1[b] * wx
            else:  # (Rᵀ ω, Rᵀ (v − t × ω))
                for b in range(cnt):
                    wx, wy, wz = j0[b], j1[b], j2[b]
                    ux = j3[b] - (t1[b] * wz - t2[b] * wy)
                    uy = j4[b] - (t2[b] * wx - t0[b] * wz)
                    uz = j5[b] - (t0[b] * wy - t1[b] * wx)
                    j0[b] = r00[b] * wx + r10[b] * wy + r20[b] * wz
                    j1[b] = r01[b] * wx + r11[b] * wy + r21[b] * wz
                    j2[b] = r02[b] * wx + r12[b] * wy + r22[b] * wz
                    j3[b] = r00[b] * ux + r10[b] * uy + r20[b] * uz
                    j4[b] = r01[b] * ux + r11[b] * uy + r21[b] * uz
                    j5[b] = r02[b] * ux + r12[b] * uy + r22[b] * uz
    for b in range(cnt):
        J = out[b]
        for r in range(6):
            for j in range(n):
                J[r, j] = Jb[r * n + j, b]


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
            _store_pose(W, coef[i], COL_LINK, L[st:st + cnt, i], cnt)
    if T.shape[0] > 0:
        _store_pose(W, coef[m], COL_HAT, T[st:st + cnt], cnt)
    return 0


@njit(cache=True, fastmath=FASTMATH)
def _jacobian_block(coef, Q, st, cnt, frame, J, T):
    """Block st … st + cnt − 1: J[st + b] (6, n) ← Jacobian in ``frame`` (FRAME_CODES); T[st + b] ← the tip
    pose if T has rows. Returns 1 if an angle is not finite, else 0."""
    m = coef.shape[0] - 1
    n = J.shape[2]
    W = np.empty((JACOBIAN_WORK_ROWS, cnt))
    Jb = np.zeros((6 * n, cnt))
    _init_block(W, cnt)
    for i in range(m):
        if not _load_angles(coef, i, Q, st, cnt, W):
            return 1
        _add_space_column(coef, i, W, Jb, cnt)
        _multiply_factor(coef, i, W, cnt)
    _store_jacobian(W, coef[m], Jb, frame, J[st:st + cnt], cnt)
    if T.shape[0] > 0:
        _store_pose(W, coef[m], COL_HAT, T[st:st + cnt], cnt)
    return 0


# ---------------------------------------------------------------------------------------------- drivers
@njit(cache=True)
def fk_serial(coef, Q, T, L):
    """Poses of all configurations Q (N, n) on this thread: T (N, 4, 4) tip (or (0, 4, 4) to skip),
    L (N, m, 4, 4) links (or (0, m, 4, 4)). Returns the number of blocks with a non-finite angle."""
    N = Q.shape[0]
    bad = 0
    for blk in range((N + BLOCK - 1) // BLOCK):
        st = blk * BLOCK
        bad += _fk_block(coef, Q, st, min(BLOCK, N - st), T, L)
    return bad


@njit(cache=True, parallel=True)
def fk_parallel(coef, Q, T, L):
    """:func:`fk_serial` with the blocks spread over numba's threads."""
    N = Q.shape[0]
    bad = 0
    for blk in prange((N + BLOCK - 1) // BLOCK):
        st = blk * BLOCK
        bad += _fk_block(coef, Q, st, min(BLOCK, N - st), T, L)
    return bad


@njit(cache=True)
def jacobian_serial(coef, Q, frame, J, T):
    """Jacobians J (N, 6, n) in ``frame`` (FRAME_CODES) of all Q (N, n) on this thread; T (N, 4, 4) tip
    poses too, or (0, 4, 4) to skip. Returns the number of blocks with a non-finite angle."""
    N = Q.shape[0]
    bad = 0
    for blk in range((N + BLOCK - 1) // BLOCK):
        st = blk * BLOCK
        bad += _jacobian_block(coef, Q, st, min(BLOCK, N - st), frame, J, T)
    return bad


@njit(cache=True, parallel=True)
def jacobian_parallel(coef, Q, frame, J, T):
    """:func:`jacobian_serial` with the blocks spread over numba's threads."""
    N = Q.shape[0]
    bad = 0
    for blk in prange((N + BLOCK - 1) // BLOCK):
        st = blk * BLOCK
        bad += _jacobian_block(coef, Q, st, min(BLOCK, N - st), frame, J, T)
    return bad


# ---------------------------------------------------------------------------------------------- one configuration
# A single configuration gains nothing from blocks: these loops keep P in registers (12-tuples).
@njit(cache=True, fastmath=FASTMATH)
def _angles_scalar(c, q):
    """(α, β, γ) of factor row c at the variables q: exp(ξ^θ) = I + α ξ^ + β (ξ^)² + γ K."""
    x = c[COL_MULT] * q[int(c[COL_INDEX])] + c[COL_OFFSET]
    if c[COL_KIND] == KIND_PRISMATIC:
        return x, 0.0, 0.0
    if abs(x) <= FAST_SINCOS_LIMIT:
        s, v = _sin_versine(x)
    else:
        s, v = math.sin(x), 1.0 - math.cos(x)
    return s, v, (x - s) if c[COL_KIND] == KIND_HELICAL else 0.0


@njit(cache=True, fastmath=FASTMATH)
def _multiply_scalar(c, P, a, v, g):
    """P · exp(ξ^θ) for the 3×4 rows P (12-tuple, row-major) and one factor row c; as _multiply_factor."""
    h, h2 = COL_HAT, COL_HAT2
    d00, d01, d02 = a * c[h] + v * c[h2], a * c[h + 1] + v * c[h2 + 1], a * c[h + 2] + v * c[h2 + 2]
    d10, d11, d12 = a * c[h + 4] + v * c[h2 + 4], a * c[h + 5] + v * c[h2 + 5], a * c[h + 6] + v * c[h2 + 6]
    d20, d21, d22 = a * c[h + 8] + v * c[h2 + 8], a * c[h + 9] + v * c[h2 + 9], a * c[h + 10] + v * c[h2 + 10]
    d03 = a * c[h + 3] + v * c[h2 + 3] + g * c[COL_PITCH]
    d13 = a * c[h + 7] + v * c[h2 + 7] + g * c[COL_PITCH + 1]
    d23 = a * c[h + 11] + v * c[h2 + 11] + g * c[COL_PITCH + 2]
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
def _store_scalar(P, c, col, T):
    """T (4, 4) ← P · M, M = the 3×4 rows at c[col:col + 12]."""
    for r in range(3):
        x0, x1, x2, x3 = P[4 * r], P[4 * r + 1], P[4 * r + 2], P[4 * r + 3]
        T[r, 0] = x0 * c[col] + x1 * c[col + 4] + x2 * c[col + 8]
        T[r, 1] = x0 * c[col + 1] + x1 * c[col + 5] + x2 * c[col + 9]
        T[r, 2] = x0 * c[col + 2] + x1 * c[col + 6] + x2 * c[col + 10]
        T[r, 3] = x0 * c[col + 3] + x1 * c[col + 7] + x2 * c[col + 11] + x3
    T[3, 0] = 0.0
    T[3, 1] = 0.0
    T[3, 2] = 0.0
    T[3, 3] = 1.0


IDENTITY_ROWS = (1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0)


@njit(cache=True)
def fk_single(coef, q, T):
    """T (4, 4) ← T_base_tip(q) for one configuration q (n,); False if q has a non-finite entry."""
    for j in range(q.shape[0]):
        if not math.isfinite(q[j]):
            return False
    m = coef.shape[0] - 1
    P = IDENTITY_ROWS
    for i in range(m):
        a, v, g = _angles_scalar(coef[i], q)
        P = _multiply_scalar(coef[i], P, a, v, g)
    _store_scalar(P, coef[m], COL_HAT, T)
    return True


@njit(cache=True, fastmath=FASTMATH)
def _add_column_scalar(c, P, J):
    """J[:, k] += g · Ad_P ξ = g (R ω, t × Rω + R v) for factor row c (variable k, multiplier g); as
    _add_space_column for one configuration (P: the 3×4 rows as a 12-tuple)."""
    k, g = int(c[COL_INDEX]), c[COL_MULT]
    w0, w1, w2 = c[COL_TWIST], c[COL_TWIST + 1], c[COL_TWIST + 2]
    v0, v1, v2 = c[COL_TWIST + 3], c[COL_TWIST + 4], c[COL_TWIST + 5]
    r00, r01, r02, tx, r10, r11, r12, ty, r20, r21, r22, tz = P
    ax = r00 * w0 + r01 * w1 + r02 * w2
    ay = r10 * w0 + r11 * w1 + r12 * w2
    az = r20 * w0 + r21 * w1 + r22 * w2
    J[0, k] += g * ax
    J[1, k] += g * ay
    J[2, k] += g * az
    J[3, k] += g * (ty * az - tz * ay + r00 * v0 + r01 * v1 + r02 * v2)
    J[4, k] += g * (tz * ax - tx * az + r10 * v0 + r11 * v1 + r12 * v2)
    J[5, k] += g * (tx * ay - ty * ax + r20 * v0 + r21 * v1 + r22 * v2)


@njit(cache=True)
def jacobian_single(coef, q, frame, J):
    """J (6, n) ← the Jacobian in ``frame`` (FRAME_CODES) at one configuration q (n,); False if q has a
    non-finite entry."""
    for j in range(q.shape[0]):
        if not math.isfinite(q[j]):
            return False
    J[:, :] = 0.0
    m = coef.shape[0] - 1
    P = IDENTITY_ROWS
    for i in range(m):
        _add_column_scalar(coef[i], P, J)
        a, v, g = _angles_scalar(coef[i], q)
        P = _multiply_scalar(coef[i], P, a, v, g)
    _space_to_frame(J, P, coef[m], frame)
    return True
