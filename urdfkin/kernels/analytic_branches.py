"""Compiled (numba) analytic IK, stage A: every branch of one target from the Paden–Kahan subproblems.

The numpy modules are the reference: same subproblems (:mod:`urdfkin.ik.subproblems`), same families and
branch order (:mod:`urdfkin.ik.analytic`), same tolerances (passed in through ``geo``). Vectors are
tuples of three floats, so nothing is allocated per target; an angle travels as (θ, cos θ, sin θ, y, x)
so that rotations reuse its cosine and sine, where θ is either given or DEFERRED: atan2(y, x), computed
for all of a target's branches at once at the end of the family (:func:`urdfkin.kernels.arctan.resolve_deferred`,
one vectorised loop instead of ~30 scalar calls in the middle of the subproblems). :func:`branches_block` is what :mod:`urdfkin.kernels.analytic_ik`
(the solve: FK check and selection) calls per target.

Arguments shared by the kernels (``geometry`` packs the decomposition, :func:`pack`):
    family   0 spherical wrist, 1 three parallel, 2 pincher (FAMILY_CODES)
    case     spherical wrist's position case: 0 "23_parallel", 1 "12_parallel", 2 "12_intersect", 3 "23_intersect"
    reverse  solve the inverse chain (angles −θ in reverse order)
    geo      (k + 2, 2, 3): rows 0..k−1 (axis direction, axis point) in solving order [base frame at the
             home pose, m], row k (centre, meet), row k + 1 (free tolerance, tangent tolerance, 0) and (0, 0, 0)
    Minv     (4, 4) the home pose's inverse; solved (k,) int: chain indices of the solved joints;
    fixed_index (f,) int and fixed_value (f,) [rad]: the held joints; lower, upper (n,) the joint limits.
"""

import math

import numpy as np

from urdfkin.constants import LIMIT_SLACK
from urdfkin.kernels.arctan import DEFERRED, resolve_deferred
from urdfkin.kernels.jit import njit

FAMILY_CODES = {"spherical_wrist": 0, "three_parallel": 1, "pincher": 2}
CASE_CODES = {"23_parallel": 0, "12_parallel": 1, "12_intersect": 2, "23_intersect": 3}

TWO_PI = 2.0 * math.pi
NAN = math.nan
TINY = 2.2250738585072014e-308


def pack(dec, free_tolerance: float, tangent_tolerance: float, on_axis: float, near_wrist: float) -> np.ndarray:
    """The decomposition's arrays as the kernels' ``geo`` (k + 2, 2, 3) float array: axes and points,
    centre and meet, then the tolerances (urdfkin.ik.subproblems; urdfkin.ik.analytic.ON_AXIS and
    NEAR_WRIST) in row k + 1."""
    k = len(dec.axes)
    geo = np.zeros((k + 2, 2, 3))
    geo[:k, 0], geo[:k, 1] = dec.axes, dec.points
    geo[k, 0], geo[k, 1] = dec.centre, dec.meet
    geo[k + 1, 0] = free_tolerance, tangent_tolerance, on_axis
    geo[k + 1, 1, 0] = near_wrist
    return geo


# ------------------------------------------------------------------ 3-vectors as tuples
@njit(cache=True)
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True)
def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(cache=True)
def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(cache=True)
def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(cache=True)
def _mul(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


@njit(cache=True)
def _norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


@njit(cache=True)
def _angle(t):
    """A given angle θ as (θ, cos θ, sin θ, 0, 1)."""
    return (t, math.cos(t), math.sin(t), 0.0, 1.0)


@njit(cache=True)
def _held_when_free(a, b, free, value):
    """The two roots (a, b) of a subproblem's angle or, when the subproblem is free (any angle solves it),
    the held angle ``value`` (rad) for both; b stays NO_ANGLE where the subproblem had one root."""
    if not free:
        return a, b
    held = _angle(value)
    return held, (held if b[0] == b[0] else NO_ANGLE)


@njit(cache=True)
def _deferred(y, x, c, s):
    """The angle atan2(y, x) (computed later, :func:`_resolve`) with cosine c and sine s."""
    return (DEFERRED, c, s, y, x)


@njit(cache=True)
def _signed(a, sign):
    """The angle sign · θ (sign ±1) of the angle a: atan2 is odd in y, so a deferred θ stays deferred
    with y negated (the same bits as negating the arc tangent)."""
    if a[0] == DEFERRED:
        return (DEFERRED, a[1], sign * a[2], sign * a[3], a[4])
    return (sign * a[0], a[1], sign * a[2], a[3], a[4])


@njit(cache=True)
def _neg(a):
    """(−θ, cos θ, −sin θ): the inverse rotation's angle, for :func:`_rot` only."""
    return (-a[0], a[1], -a[2])


NO_ANGLE = (NAN, NAN, NAN, NAN, NAN)
ZERO_ANGLE = (0.0, 1.0, 0.0, 0.0, 1.0)


@njit(cache=True)
def _rot(k, a, p):
    """R(k, θ) p (Rodrigues) for the angle a = (θ, cos θ, sin θ)."""
    c, s = a[1], a[2]
    kp = _dot(k, p) * (1.0 - c)
    x = _cross(k, p)
    return (p[0] * c + x[0] * s + k[0] * kp, p[1] * c + x[1] * s + k[1] * kp, p[2] * c + x[2] * s + k[2] * kp)


@njit(cache=True)
def _mat(G, p):
    """G[:3, :3] p."""
    return (G[0, 0] * p[0] + G[0, 1] * p[1] + G[0, 2] * p[2], G[1, 0] * p[0] + G[1, 1] * p[1] + G[1, 2] * p[2],
            G[2, 0] * p[0] + G[2, 1] * p[1] + G[2, 2] * p[2])


@njit(cache=True)
def _matT(G, p):
    """G[:3, :3]ᵀ p."""
    return (G[0, 0] * p[0] + G[1, 0] * p[1] + G[2, 0] * p[2], G[0, 1] * p[0] + G[1, 1] * p[1] + G[2, 1] * p[2],
            G[0, 2] * p[0] + G[1, 2] * p[1] + G[2, 2] * p[2])


@njit(cache=True)
def _wrap(a):
    return a - TWO_PI * math.floor((a + math.pi) / TWO_PI)


@njit(cache=True)
def _round_half_even(x):
    """np.round of a scalar: to the nearest integer, halves to even."""
    r = math.floor(x + 0.5)
    if r - x == 0.5 and r % 2.0 != 0.0:
        r -= 1.0
    return r


# ------------------------------------------------------------------ subproblems (urdfkin.ik.subproblems)
@njit(cache=True)
def _from_cs(c, s):
    """The angle with cosine ∝ c and sine ∝ s (not both 0)."""
    n = math.sqrt(c * c + s * s)
    return _deferred(s, c, c / n, s / n)


@njit(cache=True)
def _sp1(p1, p2, k, free_tol):
    """SP1 R(k, θ) p1 = p2 (least squares): (angle, free: p1 on the axis, angle 0). Tolerances compare
    squares (no square roots)."""
    kxp = _cross(k, p1)
    xs = _dot(kxp, p2)
    xc = -_dot(_cross(k, kxp), p2)
    free = _dot(kxp, kxp) <= free_tol * free_tol * max(_dot(p1, p1), _dot(p2, p2), TINY)
    if free or (xs == 0.0 and xc == 0.0):
        return ZERO_ANGLE, free
    return _from_cs(xc, xs), False


@njit(cache=True)
def _sp4(h, p, k, d, free_tol, tangent_tol):
    """SP4 hᵀ R(k, θ) p = d: θ = φ ± acos(b / r) as (angle a, angle b (NaN unless two roots), free); the
    cosines and sines of φ ± h come from those of φ and h, so each root costs one atan2."""
    kp = _dot(k, p)
    hk = _dot(h, k)
    xs = _dot(h, _cross(k, p))
    xc = _dot(h, p) - hk * kp
    b = d - hk * kp
    r2 = xs * xs + xc * xc
    if r2 <= free_tol * free_tol * max(_dot(h, h) * _dot(p, p), d * d, TINY):
        return ZERO_ANGLE, NO_ANGLE, True
    r = math.sqrt(r2)
    ratio = min(1.0, max(-1.0, b / r))
    cp, sp = xc / r, xs / r
    sh = math.sqrt(max(0.0, 1.0 - ratio * ratio))
    ca, sa = cp * ratio - sp * sh, sp * ratio + cp * sh  # φ + h
    a = _deferred(sa, ca, ca, sa)
    if 1.0 - ratio * ratio > tangent_tol and abs(b) < r:
        cb, sb = cp * ratio + sp * sh, sp * ratio - cp * sh  # φ − h
        return a, _deferred(sb, cb, cb, sb), False
    return a, NO_ANGLE, False


@njit(cache=True)
def _sp3(p1, p2, k, d, free_tol, tangent_tol):
    """SP3 ‖R(k, θ) p1 − p2‖ = d, as the SP4 p2ᵀ R p1 = (‖p1‖² + ‖p2‖² − d²) / 2."""
    return _sp4(p2, p1, k, 0.5 * (_dot(p1, p1) + _dot(p2, p2) - d * d), free_tol, tangent_tol)


@njit(cache=True)
def _sp2(p1, p2, k1, k2, free_tol, tangent_tol):
    """SP2 R(k1, θ1) p1 = R(k2, θ2) p2: (θ1 a, θ2 a, θ1 b, θ2 b (NaN unless two), free1, free2), angles."""
    n1, n2 = _norm(p1), _norm(p2)
    u1 = _mul(p1, 1.0 / n1) if n1 > 0 else p1
    u2 = _mul(p2, 1.0 / n2) if n2 > 0 else p2
    a1, a2 = _dot(k1, u1), _dot(k2, u2)
    c = _dot(k1, k2)
    n = _cross(k1, k2)
    nn = _dot(n, n)
    if nn <= free_tol * free_tol:
        t, _ = _sp1(u1, u2, k1, free_tol)
        return t, ZERO_ANGLE, NO_ANGLE, NO_ANGLE, True, True
    alpha = (a1 - c * a2) / nn
    beta = (a2 - c * a1) / nn
    x0 = _add(_mul(k1, alpha), _mul(k2, beta))
    g2 = (1.0 - _dot(x0, x0)) / nn
    g = math.sqrt(max(g2, 0.0))
    xa = _add(x0, _mul(n, g))
    t1a, f1 = _sp1(u1, xa, k1, free_tol)
    t2a, f2 = _sp1(u2, xa, k2, free_tol)
    if g2 * nn > tangent_tol:
        xb = _sub(x0, _mul(n, g))
        t1b, _ = _sp1(u1, xb, k1, free_tol)
        t2b, _ = _sp1(u2, xb, k2, free_tol)
        return t1a, t2a, t1b, t2b, f1, f2
    return t1a, t2a, NO_ANGLE, NO_ANGLE, f1, f2


@njit(cache=True)
def _plane_basis(ka):
    """(e1, e2): an orthonormal basis of the plane perpendicular to the unit axis ka, e1 × e2 = ka."""
    e1 = _cross(ka, (1.0, 0.0, 0.0) if abs(ka[0]) < 0.9 else (0.0, 1.0, 0.0))
    e1 = _mul(e1, 1.0 / _norm(e1))
    return e1, _cross(ka, e1)


@njit(cache=True)
def _planar_2r(ka, e1, e2, oa, kb, ob, x, y, qa, qb, free_tol, tangent_tol):
    """urdfkin.ik.analytic.planar_2r for one x, y: (θa, θb, free) for elbow 0 then elbow 1 (angles).

    The same SP3 and SP1, written in the plane perpendicular to the axes (coordinates on the basis e1, e2
    of :func:`_plane_basis` (ka), origin on axis a): b = ob, u = x − ob, t = y; joint b turns u by
    φ = (ka·kb) θb, and ‖b + R(φ) u‖ = ‖t‖ is cos φ (b·u) + sin φ (b2 u1 − b1 u2) = (‖t‖² − ‖b‖² − ‖u‖²) / 2;
    then θa turns z = b + R(φ) u onto t."""
    rb, rx, ry = _sub(ob, oa), _sub(x, oa), _sub(y, oa)
    b1, b2 = _dot(rb, e1), _dot(rb, e2)
    u1, u2 = _dot(rx, e1) - b1, _dot(rx, e2) - b2
    t1, t2 = _dot(ry, e1), _dot(ry, e2)
    sb = 1.0 if _dot(ka, kb) > 0 else -1.0
    P, Q = b1 * u1 + b2 * u2, b2 * u1 - b1 * u2
    bb, uu, tt_ = b1 * b1 + b2 * b2, u1 * u1 + u2 * u2, t1 * t1 + t2 * t2
    c = 0.5 * (tt_ - bb - uu)
    r2 = P * P + Q * Q
    if r2 <= free_tol * free_tol * max(bb * uu, c * c, TINY):  # u on axis b: θb is free
        phis = (_angle(qb * sb), NO_ANGLE)
        fb = True
    else:
        r = math.sqrt(r2)
        ratio = min(1.0, max(-1.0, c / r))
        cp, sp = P / r, Q / r
        sh = math.sqrt(max(0.0, 1.0 - ratio * ratio))
        # roots φ0 ± h; SP3 in 3D (about kb, from ob towards oa) lists φ0 − (ka·kb) h first
        sh = sh * sb
        ca, sa = cp * ratio + sp * sh, sp * ratio - cp * sh  # φ0 − sb h
        first = _deferred(sa, ca, ca, sa)
        if 1.0 - ratio * ratio > tangent_tol and abs(c) < r:
            cb, sb_ = cp * ratio - sp * sh, sp * ratio + cp * sh  # φ0 + sb h
            phis = (first, _deferred(sb_, cb, cb, sb_))
        else:
            phis = (first, NO_ANGLE)
        fb = False
    a0, f0 = _planar_elbow(phis[0], b1, b2, u1, u2, t1, t2, tt_, qa, free_tol)
    if phis[1][0] != phis[1][0]:
        return a0, _signed(phis[0], sb), f0 or fb, NO_ANGLE, NO_ANGLE, False
    a1, f1 = _planar_elbow(phis[1], b1, b2, u1, u2, t1, t2, tt_, qa, free_tol)
    return a0, _signed(phis[0], sb), f0 or fb, a1, _signed(phis[1], sb), f1 or fb


@njit(cache=True)
def _planar_elbow(ph, b1, b2, u1, u2, t1, t2, tt_, qa, free_tol):
    """θa turning z = b + R(φ) u onto t (in the plane), and whether z is on axis a (θa = qa then)."""
    z1 = b1 + ph[1] * u1 - ph[2] * u2
    z2 = b2 + ph[2] * u1 + ph[1] * u2
    zz = z1 * z1 + z2 * z2
    xs, xc = z1 * t2 - z2 * t1, z1 * t1 + z2 * t2
    if zz <= free_tol * free_tol * max(zz, tt_, TINY):
        return _angle(qa), True
    if xs == 0.0 and xc == 0.0:
        return ZERO_ANGLE, False
    return _from_cs(xc, xs), False


# ------------------------------------------------------------------ families (urdfkin.ik.analytic)
@njit(cache=True, inline="always")
def _ax(geo, i):
    """Axis direction i of geo (a load only: inlined at numba's level, since a call with each literal index
    would compile a copy of its own)."""
    return (geo[i, 0, 0], geo[i, 0, 1], geo[i, 0, 2])


@njit(cache=True, inline="always")
def _pt(geo, i):
    """Point i of geo (inlined like :func:`_ax`)."""
    return (geo[i, 1, 0], geo[i, 1, 1], geo[i, 1, 2])


@njit(cache=True)
def _minus(a):
    return (-a[0], -a[1], -a[2])


@njit(cache=True)
def _position_branch(case, geo, w, p, qf, A, B, fa, ft, tt):
    """The two position branches (θ1, θ2, θ3) that follow the first angle A (and its free flag fa) of the
    position case: ((θ1, θ2, θ3, free) for each, NaN angles where a subproblem has one root)."""
    k1, k2, k3 = _ax(geo, 0), _ax(geo, 1), _ax(geo, 2)
    o1, o2, o3 = _pt(geo, 0), _pt(geo, 1), _pt(geo, 2)
    meet = _pt(geo, 6)
    if case == 0:  # A = θ1; the 2R of axes 2 ∥ 3 places w at e1⁻¹ p
        q = _add(o1, _rot(k1, _neg(A), _sub(p, o1)))
        e1, e2 = _plane_basis(k2)
        a0, b0, f0, a1, b1, f1 = _planar_2r(k2, e1, e2, o2, k3, o3, w, q, qf[1], qf[2], ft, tt)
        return (A, a0, b0, fa or f0), (A, a1, b1, fa or f1)
    if case == 1:  # A = θ3; the 2R of axes 1 ∥ 2 places e3 w at p
        x = _add(o3, _rot(k3, A, _sub(w, o3)))
        e1, e2 = _plane_basis(k1)
        a0, b0, f0, a1, b1, f1 = _planar_2r(k1, e1, e2, o1, k2, o2, x, p, qf[0], qf[1], ft, tt)
        return (a0, b0, A, fa or f0), (a1, b1, A, fa or f1)
    if case == 2:  # A = θ3; SP2 R1ᵀ (p − c) = R2 (e3 w − c)
        x = _add(o3, _rot(k3, A, _sub(w, o3)))
        s1a, s2a, s1b, s2b, g1, g2 = _sp2(_sub(p, meet), _sub(x, meet), _minus(k1), k2, ft, tt)
        s1a, s1b = _held_when_free(s1a, s1b, g1, qf[0])
        s2a, s2b = _held_when_free(s2a, s2b, g2, qf[1])
        f = fa or g1 or g2
        return (s1a, s2a, A, f), (s1b, s2b, A, f)
    # case 3: A = θ1; SP2 R3 (w − c) = R2ᵀ (e1⁻¹ p − c)
    q = _add(o1, _rot(k1, _neg(A), _sub(p, o1)))
    s3a, s2a, s3b, s2b, g3, g2 = _sp2(_sub(w, meet), _sub(q, meet), k3, _minus(k2), ft, tt)
    s3a, s3b = _held_when_free(s3a, s3b, g3, qf[2])
    s2a, s2b = _held_when_free(s2a, s2b, g2, qf[1])
    f = fa or g2 or g3
    return (A, s2a, s3a, f), (A, s2b, s3b, f)


@njit(cache=True)
def _first_angle(case, geo, w, p, qf, ft, tt):
    """The position case's first subproblem: θ1 (cases 0, 3) or θ3 (cases 1, 2): (angle a, angle b, free)."""
    k1, k2, k3 = _ax(geo, 0), _ax(geo, 1), _ax(geo, 2)
    o1, o3 = _pt(geo, 0), _pt(geo, 2)
    meet = _pt(geo, 6)
    if case == 0:
        a, b, f = _sp4(_sub(p, o1), k2, k1, _dot(k2, _sub(w, o1)), ft, tt)
    elif case == 1:
        a, b, f = _sp4(k1, _sub(w, o3), k3, _dot(k1, _sub(p, o3)), ft, tt)
    elif case == 2:
        a, b, f = _sp3(_sub(w, o3), _sub(meet, o3), k3, _norm(_sub(p, meet)), ft, tt)
    else:
        a, b, f = _sp3(_sub(p, o1), _sub(meet, o1), _minus(k1), _norm(_sub(w, meet)), ft, tt)
    if f:
        return _angle(qf[0] if (case == 0 or case == 3) else qf[2]), NO_ANGLE, True
    return a, b, False


@njit(cache=True)
def _put(th, fr, fr0, row, angles, free):
    """Row ``row`` of th (3, K, k) ← the angles (k 5-tuples): θ (or DEFERRED), y, x; fr[fr0 + row] ← free."""
    for c in range(len(angles)):
        a = angles[c]
        th[0, row, c], th[1, row, c], th[2, row, c] = a[0], a[3], a[4]
    fr[fr0 + row] = free


@njit(cache=True)
def _clear(th):
    """Every row of th (3, K, k) without a root (θ NaN) and with the regular pair (y, x) = (0, 1)."""
    for r in range(th.shape[1]):
        for c in range(th.shape[2]):
            th[0, r, c], th[1, r, c], th[2, r, c] = NAN, 0.0, 1.0


@njit(cache=True)
def _resolve(th):
    """The DEFERRED angles of th (3, K, k) computed (:func:`urdfkin.kernels.arctan.resolve_deferred`)."""
    resolve_deferred(th.reshape((3, th.shape[1] * th.shape[2])))


@njit(cache=True)
def _fourth_from_total(th, s3, s4):
    """Column 3 of th's θ plane ← s4 (total − θ2 − s3 θ3), column 3 holding the total angle of the three
    parallel axes (about their common direction) and s3, s4 = ±1 the senses of axes 3 and 4 on it."""
    for r in range(th.shape[1]):
        if th[0, r, 0] == th[0, r, 0]:
            th[0, r, 3] = s4 * (th[0, r, 3] - th[0, r, 1] - s3 * th[0, r, 2])


@njit(cache=True)
def _spherical_wrist(case, geo, G, qf, th, fr, fr0, ft, tt):
    """Rows 2j, 2j + 1 of th (3, 8, 6) (and fr from fr0): position branch j = 2i + e (first angle i, second e),
    wrist flip."""
    k1, k2, k3, k4, k5, k6 = _ax(geo, 0), _ax(geo, 1), _ax(geo, 2), _ax(geo, 3), _ax(geo, 4), _ax(geo, 5)
    w = _ax(geo, 6)  # the centre
    p = _add(_mat(G, w), (G[0, 3], G[1, 3], G[2, 3]))
    v = _cross(k6, k5)
    v = _mul(v, 1.0 / _norm(v))
    Gk6, Gv = _mat(G, k6), _mat(G, v)
    mk4 = _minus(k4)
    _clear(th)
    A0, A1, fa = _first_angle(case, geo, w, p, qf, ft, tt)
    for i in range(2):
        A = A0 if i == 0 else A1
        if A[0] != A[0]:
            continue
        branch0, branch1 = _position_branch(case, geo, w, p, qf, A, A, fa, ft, tt)
        for e in range(2):
            t1, t2, t3, fpos = branch0 if e == 0 else branch1
            if t1[0] != t1[0] or t2[0] != t2[0] or t3[0] != t3[0]:
                continue
            a = _rot(k3, _neg(t3), _rot(k2, _neg(t2), _rot(k1, _neg(t1), Gk6)))  # Rw ω6
            b = _rot(k3, _neg(t3), _rot(k2, _neg(t2), _rot(k1, _neg(t1), Gv)))  # Rw v
            t5a, t4a, t5b, t4b, f5, f4 = _sp2(k6, a, k5, mk4, ft, tt)
            t4a, t4b = _held_when_free(t4a, t4b, f4, qf[3])
            for f in range(2):
                t5 = t5a if f == 0 else t5b
                t4 = t4a if f == 0 else t4b
                if t5[0] != t5[0]:
                    continue
                t6, f6 = _sp1(v, _rot(k5, _neg(t5), _rot(k4, _neg(t4), b)), k6, ft)
                if f6:
                    t6 = _angle(qf[5])
                _put(th, fr, fr0, 4 * i + 2 * e + f, (t1, t2, t3, t4, t5, t6), fpos or f4 or f5 or f6)
    _resolve(th)


@njit(cache=True)
def _three_parallel(geo, G, qf, th, fr, fr0, ft, tt):
    """Row 4i + 2j + e of th (3, 8, 6) (and fr from fr0): θ1 root i, θ5 root j, elbow e."""
    w1, w2, w3, w4, w5, w6 = _ax(geo, 0), _ax(geo, 1), _ax(geo, 2), _ax(geo, 3), _ax(geo, 4), _ax(geo, 5)
    o1, o2, o3, o4, o5, o6 = _pt(geo, 0), _pt(geo, 1), _pt(geo, 2), _pt(geo, 3), _pt(geo, 4), _pt(geo, 5)
    k = w2
    c = _ax(geo, 6)  # the 5 ∩ 6 point
    t = (G[0, 3], G[1, 3], G[2, 3])
    pc = _add(_mat(G, c), t)
    near_wrist = geo[7, 1, 0]  # pack(): the fourth tolerance (row k + 1, k = 6)
    a0, a1, f1 = _sp4(_sub(pc, o1), k, w1, _dot(k, _sub(c, o1)), ft, tt)
    if f1:
        a0, a1 = _angle(qf[0]), NO_ANGLE
    Rw6 = _mat(G, w6)
    vv = _cross(k, w5 if abs(_dot(k, w5)) < 0.9 else w6)
    vv = _mul(vv, 1.0 / _norm(vv))
    s3, s4 = _dot(w3, k), _dot(w4, k)
    e1, e2 = _plane_basis(w2)
    _clear(th)
    for i in range(2):
        t1 = a0 if i == 0 else a1
        if t1[0] != t1[0]:
            continue
        R1k = _rot(w1, t1, k)
        b0, b1, f5 = _sp4(k, w6, w5, _dot(R1k, Rw6), ft, tt)
        if f5:
            b0, b1 = _angle(qf[4]), NO_ANGLE
        a = _matT(G, R1k)
        for j in range(2):
            t5 = b0 if j == 0 else b1
            if t5[0] != t5[0]:
                continue
            m5 = _neg(t5)
            t6, f6 = _sp1(a, _rot(w5, m5, k), w6, ft)
            if f6:
                t6 = _angle(qf[5])
            if f6 or abs(t5[2]) <= near_wrist:  # θ6 free or ill-conditioned: where the elbow reaches o4
                t6 = _wrist_free_theta6(geo, G, t, t1, m5, t6, ft, tt)
            m6 = _neg(t6)
            total, _ = _sp1(vv, _rot(w1, _neg(t1), _mat(G, _rot(w6, m6, _rot(w5, m5, vv)))), k, ft)
            y = _add(o5, _rot(w5, m5, _sub(o4, o5)))
            y = _add(o6, _rot(w6, m6, _sub(y, o6)))
            y = _add(_mat(G, y), t)
            y = _add(o1, _rot(w1, _neg(t1), _sub(y, o1)))
            ta0, tb0, fe0, ta1, tb1, fe1 = _planar_2r(w2, e1, e2, o2, w3, o3, o4, y, qf[1], qf[2], ft, tt)
            for e in range(2):
                t2 = ta0 if e == 0 else ta1
                t3 = tb0 if e == 0 else tb1
                if t2[0] != t2[0]:
                    continue
                _put(th, fr, fr0, 4 * i + 2 * j + e, (t1, t2, t3, total, t5, t6),  # total: θ4 below
                     f1 or f5 or f6 or (fe0 if e == 0 else fe1))
    _resolve(th)
    _fourth_from_total(th, s3, s4)


@njit(cache=True)
def _wrist_free_theta6(geo, G, t, t1, m5, t6, ft, tt):
    """urdfkin.ik.analytic.wrist_free_theta6 (an angle): θ6 = t6 if o4 then lies within the elbow's
    reach, else the SP3 root nearest t6 that puts o4 mid-reach (t the target's translation, t1 the
    branch's θ1, m5 its −θ5)."""
    w1, w2, w5, w6 = _ax(geo, 0), _ax(geo, 1), _ax(geo, 4), _ax(geo, 5)
    o1, o2, o3, o4, o5, o6 = _pt(geo, 0), _pt(geo, 1), _pt(geo, 2), _pt(geo, 3), _pt(geo, 4), _pt(geo, 5)
    m1 = _neg(t1)
    y5 = _add(o5, _rot(w5, m5, _sub(o4, o5)))
    c = _add(_add(_rot(w1, m1, _mat(G, o6)), o1), _rot(w1, m1, _sub(t, o1)))
    d = _sub(_add(c, _rot(w1, m1, _mat(G, _rot(w6, _neg(t6), _sub(y5, o6))))), o2)
    h = _dot(d, w2)
    rho = _norm(_sub(d, _mul(w2, h)))
    va, vb = _sub(o3, o2), _sub(o4, o3)
    la, lb = _norm(_sub(va, _mul(w2, _dot(va, w2)))), _norm(_sub(vb, _mul(w2, _dot(vb, w2))))
    if abs(la - lb) <= rho <= la + lb:
        return t6
    mid = 0.5 * (abs(la - lb) + la + lb)
    r0, r1, _ = _sp3(_rot(w1, m1, _mat(G, _sub(y5, o6))), _sub(o2, c), _mul(_rot(w1, m1, _mat(G, w6)), -1.0),
                     math.sqrt(mid * mid + h * h), ft, tt)
    if r1[0] == r1[0] and r1[1] * t6[1] + r1[2] * t6[2] > r0[1] * t6[1] + r0[2] * t6[2]:
        return r1
    return r0


@njit(cache=True)
def _pincher(geo, G, qf, th, fr, fr0, ft, tt):
    """Row 2i + e of th (3, 4, 4) (and fr from fr0): θ1 root i, elbow e."""
    w1, w2, w3, w4 = _ax(geo, 0), _ax(geo, 1), _ax(geo, 2), _ax(geo, 3)
    o1, o2, o3, o4 = _pt(geo, 0), _pt(geo, 1), _pt(geo, 2), _pt(geo, 3)
    k = w2
    pt = _ax(geo, 4)  # the tool point
    pd = _add(_mat(G, pt), (G[0, 3], G[1, 3], G[2, 3]))
    on_axis = geo[5, 0, 2]  # pack(): the third tolerance (row k + 1, k = 4)
    a0, a1, near = _sp4(_sub(pd, o1), k, w1, _dot(k, _sub(pt, o1)), on_axis, tt)
    if near:  # p_d on (or near) axis 1: θ1 from the rotation, R_G k = R1 k (urdfkin.ik.analytic)
        a0, _ = _sp1(k, _mat(G, k), w1, ft)
        a1 = NO_ANGLE
    vv = _cross(k, w1)
    vv = _mul(vv, 1.0 / _norm(vv))
    Gv = _mat(G, vv)
    s3, s4 = _dot(w3, k), _dot(w4, k)
    e1, e2 = _plane_basis(w2)
    _clear(th)
    for i in range(2):
        t1 = a0 if i == 0 else a1
        if t1[0] != t1[0]:
            continue
        m1 = _neg(t1)
        total, _ = _sp1(vv, _rot(w1, m1, Gv), k, ft)
        q = _add(o1, _rot(w1, m1, _sub(pd, o1)))
        q4 = _sub(q, _rot(k, total, _sub(pt, o4)))
        ta0, tb0, fe0, ta1, tb1, fe1 = _planar_2r(w2, e1, e2, o2, w3, o3, o4, q4, qf[1], qf[2], ft, tt)
        for e in range(2):
            t2 = ta0 if e == 0 else ta1
            t3 = tb0 if e == 0 else tb1
            if t2[0] != t2[0]:
                continue
            _put(th, fr, fr0, 2 * i + e, (t1, t2, t3, total), fe0 if e == 0 else fe1)  # total: θ4 below
    _resolve(th)
    _fourth_from_total(th, s3, s4)


# ------------------------------------------------------------------ stage A: the branches of one target
@njit(cache=True)
def branches_block(family, case, reverse, geo, Minv, solved, fixed_index, fixed_value, lower, upper, Td, Q0, st, cnt,
                   G, qf, th, Q, free, skip):
    """Every branch of targets i = st … st + cnt − 1, T_d = Td[i] (4, 4) [base frame, m]: target st + t
    into rows t K … t K + K − 1 of Q [rad, the chain's joint order] and free (a free angle: singular),
    with q0 = Q0[i] (n,) deciding the 2π shifts into the limits and the free angles. Rows without a root
    are NaN; skip[t] ← whether Td[st + t] has a non-finite entry (its rows are NaN then). G (4, 4), qf (k,)
    and th (3, K, k) are work arrays (G = T_d M⁻¹, inverted when reverse); K = th.shape[1].

    One call per block, arrays indexed rather than sliced: numba updates the reference count of every
    array argument of a call and of every view (atomic, on cache lines the threads share), which per
    target cost ~10% of the solve."""
    n = Q.shape[1]
    K = th.shape[1]
    for t in range(cnt):
        i = st + t
        row = t * K
        finite = True
        for a in range(4):
            for b in range(4):
                finite = finite and math.isfinite(Td[i, a, b])
        skip[t] = not finite
        if not finite:
            for r in range(row, row + K):
                for c in range(n):
                    Q[r, c] = NAN
            continue
        _branches_one(family, case, reverse, geo, Minv, solved, fixed_index, fixed_value, lower, upper, Td, Q0, i,
                      G, qf, th, Q, free, row)


@njit(cache=True, inline="always")
def _branches_one(family, case, reverse, geo, Minv, solved, fixed_index, fixed_value, lower, upper, Td, Q0, i,
                  G, qf, th, Q, free, row):
    """Target i of :func:`branches_block` (rows row … row + K − 1); inlined at numba's level into that
    loop (the same flags: none), so that its array arguments are not reference-counted per target."""
    k = solved.shape[0]
    K = th.shape[1]
    for r in range(3):
        for c in range(4):
            s = 0.0
            for m in range(4):
                s += Td[i, r, m] * Minv[m, c]
            G[r, c] = s
    if reverse:  # G⁻¹ = [Rᵀ, −Rᵀ t]
        t0, t1, t2 = G[0, 3], G[1, 3], G[2, 3]
        for r in range(3):
            for c in range(r + 1, 3):
                G[r, c], G[c, r] = G[c, r], G[r, c]
        G[0, 3] = -(G[0, 0] * t0 + G[0, 1] * t1 + G[0, 2] * t2)
        G[1, 3] = -(G[1, 0] * t0 + G[1, 1] * t1 + G[1, 2] * t2)
        G[2, 3] = -(G[2, 0] * t0 + G[2, 1] * t1 + G[2, 2] * t2)
    for j in range(k):
        qf[j] = -Q0[i, solved[k - 1 - j]] if reverse else Q0[i, solved[j]]
    for r in range(K):
        free[row + r] = False
    ft, tt = geo[k + 1, 0, 0], geo[k + 1, 0, 1]
    if family == 0:
        _spherical_wrist(case, geo, G, qf, th, free, row, ft, tt)
    elif family == 1:
        _three_parallel(geo, G, qf, th, free, row, ft, tt)
    else:
        _pincher(geo, G, qf, th, free, row, ft, tt)
    for r in range(K):
        valid = th[0, r, 0] == th[0, r, 0]  # the families leave rows without a root at NaN in column 0
        for j in range(k):
            v = -th[0, r, k - 1 - j] if reverse else th[0, r, j]
            c = solved[j]
            if valid:  # into the limits by multiples of 2π, nearest q0 (closed_form.into_limits of the wrapped v)
                m = _round_half_even((Q0[i, c] - v) / TWO_PI)
                best = v + TWO_PI * m
                if not (best >= lower[c] and best <= upper[c]):
                    for shift in (-1.0, 1.0, -2.0, 2.0):
                        cand = v + TWO_PI * (m + shift)
                        if cand >= lower[c] and cand <= upper[c]:
                            best = cand
                            break
                if best < lower[c] and best >= lower[c] - LIMIT_SLACK:  # on the limit (constants.LIMIT_SLACK)
                    best = lower[c]
                elif best > upper[c] and best <= upper[c] + LIMIT_SLACK:
                    best = upper[c]
                v = best
            Q[row + r, c] = v if valid else NAN
        for f in range(fixed_index.shape[0]):
            Q[row + r, fixed_index[f]] = fixed_value[f] if valid else NAN
