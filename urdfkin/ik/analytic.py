"""Analytic IK of spatial arms from their joint axes by Paden–Kahan subproblems (numpy reference).

The arm is T(θ) = e^{ξ̂1 θ1} ⋯ e^{ξ̂k θk} M with revolute joints about unit axes ω_i through points o_i
(base frame, θ = 0). For a target T_d the solvers work on G = T_d M⁻¹ = e^{ξ̂1 θ1} ⋯ e^{ξ̂k θk}: a point x
is moved by joint i as e_i x = o_i + R(ω_i, θ_i)(x − o_i), and the rotation of G is R1 ⋯ Rk. Points
on an axis are fixed by its joint, which is what splits the problem (Murray, Li & Sastry §3.3):

- "spherical_wrist" (6R, axes 4, 5, 6 through the wrist centre w): G w = e1 e2 e3 w fixes θ1..θ3 (the
  ``position`` case below), then R4 R5 R6 = R3ᵀR2ᵀR1ᵀ R_G gives θ5, θ4 by SP2 (on ω6) and θ6 by SP1.
  Position cases, by how axes 1–3 meet (c the intersection point):
    "23_parallel"   ω2ᵀ(e1⁻¹ G w) = ω2ᵀ w: SP4 for θ1; then the planar 2R (SP3 θ3, SP1 θ2)
    "12_parallel"   ω1ᵀ(e3 w) = ω1ᵀ G w: SP4 for θ3; then the planar 2R (SP3 θ2, SP1 θ1)
    "12_intersect"  ‖e3 w − c‖ = ‖G w − c‖: SP3 for θ3; then SP2 for θ1, θ2
    "23_intersect"  ‖e1⁻¹ G w − c‖ = ‖w − c‖: SP3 for θ1; then SP2 for θ3, θ2
- "three_parallel" (6R, axes 2, 3, 4 parallel to k, axes 5 and 6 meeting at c; the UR arms): kᵀ is
  unchanged by joints 2–4, so kᵀ(e1⁻¹ G c) = kᵀc (SP4, θ1); kᵀR1ᵀR_G ω6 = kᵀR5 ω6 (SP4, θ5);
  R6 (R_GᵀR1 k) = R5ᵀ k (SP1, θ6); R(k, θ2 + θ3 + θ4) = R1ᵀ R_G R6ᵀ R5ᵀ (SP1); the point o4 of axis 4
  then satisfies e2 e3 o4 = e1⁻¹ G e6⁻¹ e5⁻¹ o4 (planar 2R), and θ4 is the remainder of the sum.
- "pincher" (4R: axis 1, then axes 2, 3, 4 parallel to k; the tutorial's Pincher): the tool point p_t
  gives kᵀ(e1⁻¹ p_d) = kᵀ p_t (SP4, θ1), the tool pitch θ2 + θ3 + θ4 comes from R1ᵀ R_G = R(k, ·)
  (SP1), and the planar 2R places o4. A target whose rotation is not R1 R(k, ·) has no exact solution.
  With p_d on axis 1 (the arm upright, as at home) the position leaves θ1 free, but the rotation does
  not: joints 2–4 keep k, so R_G k = R1 k (SP1, θ1). Within ON_AXIS of the axis θ1 comes from there
  (one root; not a singular target), since near it the position's direction is too noisy for the FK check.

Arms whose axes meet the other way round (a spherical shoulder, axes 3, 4, 5 parallel) are solved as
the inverse chain G⁻¹ = e^{−ξ̂k θk} ⋯ e^{−ξ̂1 θ1} (:mod:`urdfkin.ik.decompose` sets that up).

Every function is batched over N targets and returns every branch, (N, K, k): solutions, least-squares
answers where a subproblem has none (NaN where a subproblem has fewer roots), and ``free`` (N, K): the
branch went through a subproblem free of its angle (a singular target: infinitely many solutions; the
angle is taken from ``q_free``, the caller's q0). Which branches are solutions is decided by FK
afterwards (:mod:`urdfkin.ik.analytic_solve`).
"""

from __future__ import annotations

import numpy as np

from urdfkin.ik.subproblems import rotate, sp1, sp2, sp3, sp4, wrap
from urdfkin.lie import so3

NEAR_WRIST = 1e-6
"""Three-parallel arms: a branch with |sin θ5| at most this is (nearly) wrist-singular. θ6 is free or
ill-conditioned there (SP4 returns θ5 within ~1e-6 of 0 as its tangent root 0), so it is chosen where
the elbow reaches o4 (:func:`wrist_free_theta6`)."""

ON_AXIS = 1e-6
"""Pincher: the SP4 of θ1 is taken as free (p_d on axis 1, θ1 from the rotation) to this relative
tolerance (its ``free_tol``: the same test as FREE_TOLERANCE, looser). Beyond it θ1 from the position
errs by ~1e-16 / ON_AXIS rad; within it, for a target whose rotation is not R1 R(k, ·) (no exact
solution), using the rotation moves the least-squares answer's position by at most ~2 ON_AXIS × scale."""


def _rot(k, theta):
    """R(k, θ) (..., 3, 3) for a unit axis k (3,) and angles θ (...)."""
    return so3.exp(np.asarray(k) * np.asarray(theta)[..., None])


def _apply(R, p):
    """R p for rotations (..., 3, 3) and vectors (..., 3)."""
    return np.einsum("...ij,...j->...i", R, p)


def _dot(a, b):
    return np.sum(a * b, axis=-1)


def _roots(s, free_value):
    """The (..., 2) angles of an SP3/SP4 result, with the caller's value (...) where it is free of it."""
    fv = np.broadcast_to(free_value, s.free.shape)
    return np.where(s.free[..., None], np.stack([fv, np.full(fv.shape, np.nan)], axis=-1), s.theta), s.free


def _one(s, free_value):
    """The angle (...) of an SP1 result, with the caller's value where it is free of it."""
    return np.where(s.free, free_value, s.theta), s.free


def _expand(a, shape):
    """a (N, ...) broadcast on trailing branch axes to ``shape``."""
    return np.broadcast_to(a.reshape(a.shape + (1,) * (len(shape) - a.ndim)), shape)


def planar_2r(ka, oa, kb, ob, x, y, qa, qb):
    """θa, θb with e_a(θa) e_b(θb) x = y for parallel axes a, b (directions ka, kb = ±ka through oa, ob).

    x, y (..., 3); qa, qb (...): values for a free angle. Returns θa, θb (..., 2) (the two elbows, SP3 for
    θb and SP1 for θa) and free (..., 2). y is first projected onto the plane through x perpendicular to
    the axes (exact targets lie in it; for others this gives the least-squares answer in the plane).
    """
    oa2 = oa + ka * _dot(x - oa, ka)[..., None]  # the point of axis a in x's plane
    y2 = y - ka * _dot(y - x, ka)[..., None]
    tb, free_b = _roots(sp3(x - ob, oa2 - ob, kb, np.linalg.norm(y2 - oa2, axis=-1)), qb)
    xb = ob + rotate(kb, tb, (x - ob)[..., None, :])
    ta, free_a = _one(sp1(xb - oa2[..., None, :], (y2 - oa2)[..., None, :], ka), qa[..., None])
    return ta, tb, free_a | free_b[..., None]


def position_3r(case, axes, points, meet, w, p, q_free):
    """θ1, θ2, θ3 (N, 4) with e1 e2 e3 w = p (N, 3), and free (N, 4); ``case`` as in the module docstring."""
    (k1, k2, k3), (o1, o2, o3) = axes[:3], points[:3]
    q1, q2, q3 = q_free[:, 0], q_free[:, 1], q_free[:, 2]
    if case == "23_parallel":
        t1, f1 = _roots(sp4(p - o1, k2, k1, _dot(k2, w - o1)), q1)  # (N, 2)
        q = o1 + rotate(k1, -t1, (p - o1)[:, None, :])  # e1⁻¹ p, (N, 2, 3)
        t2, t3, f23 = planar_2r(k2, o2, k3, o3, w, q, q2[:, None], q3[:, None])
        t1 = np.broadcast_to(t1[..., None], t2.shape)
        free = f1[:, None, None] | f23
    elif case == "12_parallel":
        t3, f3 = _roots(sp4(k1, w - o3, k3, _dot(k1, p - o3)), q3)
        x = o3 + rotate(k3, t3, w - o3)  # e3 w, (N, 2, 3)
        t1, t2, f12 = planar_2r(k1, o1, k2, o2, x, p[:, None, :], q1[:, None], q2[:, None])
        t3 = np.broadcast_to(t3[..., None], t1.shape)
        free = f3[:, None, None] | f12
    elif case == "12_intersect":
        t3, f3 = _roots(sp3(w - o3, meet - o3, k3, np.linalg.norm(p - meet, axis=-1)), q3)
        x = o3 + rotate(k3, t3, w - o3)
        s = sp2((p - meet)[:, None, :], x - meet, -k1, k2)  # R1ᵀ (p − c) = R2 (e3 w − c)
        t1 = np.where(s.free1[..., None] & np.isfinite(s.theta1), q1[:, None, None], s.theta1)
        t2 = np.where(s.free2[..., None] & np.isfinite(s.theta2), q2[:, None, None], s.theta2)
        t3 = np.broadcast_to(t3[..., None], t1.shape)
        free = f3[:, None, None] | (s.free1 | s.free2)[..., None]
    elif case == "23_intersect":
        t1, f1 = _roots(sp3(p - o1, meet - o1, -k1, np.linalg.norm(w - meet)), q1)
        q = o1 + rotate(k1, -t1, (p - o1)[:, None, :])
        s = sp2(w - meet, q - meet, k3, -k2)  # R3 (w − c) = R2ᵀ (e1⁻¹ p − c)
        t3 = np.where(s.free1[..., None] & np.isfinite(s.theta1), q3[:, None, None], s.theta1)
        t2 = np.where(s.free2[..., None] & np.isfinite(s.theta2), q2[:, None, None], s.theta2)
        t1 = np.broadcast_to(t1[..., None], t3.shape)
        free = f1[:, None, None] | (s.free1 | s.free2)[..., None]
    else:
        raise ValueError(f"unknown position case {case!r}")
    N = len(p)
    return (t1.reshape(N, 4), t2.reshape(N, 4), t3.reshape(N, 4), np.broadcast_to(free, t1.shape).reshape(N, 4))


def spherical_wrist(dec, G, q_free):
    """Every branch (N, 8, 6) and free (N, 8) of a 6R arm with a spherical wrist (module docstring)."""
    axes, points = dec.axes, dec.points
    R, t = G[:, :3, :3], G[:, :3, 3]
    p = _apply(R, dec.centre) + t
    t1, t2, t3, free = position_3r(dec.position, axes, points, dec.meet, dec.centre, p, q_free)
    R123 = _rot(axes[0], t1) @ _rot(axes[1], t2) @ _rot(axes[2], t3)  # (N, 4, 3, 3)
    Rw = np.swapaxes(R123, -1, -2) @ R[:, None]
    k4, k5, k6 = axes[3:6]
    s = sp2(k6, _apply(Rw, k6), k5, -k4)  # R5 ω6 = R4ᵀ Rw ω6: (θ5, θ4) per column
    t5 = s.theta1
    t4 = np.where(s.free2[..., None] & np.isfinite(s.theta2), q_free[:, None, None, 3], s.theta2)
    v = np.cross(k6, k5)
    v /= np.linalg.norm(v)
    R45 = _rot(k4, t4) @ _rot(k5, t5)  # (N, 4, 2, 3, 3)
    s6 = sp1(v, _apply(np.swapaxes(R45, -1, -2) @ Rw[:, :, None], v), k6)
    t6, f6 = _one(s6, q_free[:, None, None, 5])
    shape = t4.shape
    Q = np.stack([_expand(t1, shape), _expand(t2, shape), _expand(t3, shape), t4, t5, t6], axis=-1)
    free = _expand(free, shape) | (s.free1 | s.free2)[..., None] | f6
    return wrap(Q.reshape(len(G), 8, 6)), free.reshape(len(G), 8)


def three_parallel(dec, G, q_free):
    """Every branch (N, 8, 6) and free (N, 8) of a 6R arm with axes 2, 3, 4 parallel and axes 5, 6 meeting."""
    (w1, w2, w3, w4, w5, w6), (o1, o2, o3, o4, o5, o6) = dec.axes, dec.points
    k, c = w2, dec.centre
    R, t = G[:, :3, :3], G[:, :3, 3]
    pc = _apply(R, c) + t
    t1, f1 = _roots(sp4(pc - o1, k, w1, _dot(k, c - o1)), q_free[:, 0])  # (N, 2)
    R1 = _rot(w1, t1)
    Rw6 = _apply(R, w6)[:, None, :]
    d5 = _dot(_apply(R1, k), Rw6)
    t5, f5 = _roots(sp4(k, w6, w5, d5), q_free[:, None, 4])  # (N, 2, 2)
    a = _apply(np.swapaxes(R, -1, -2)[:, None], _apply(R1, k))[:, :, None, :]  # R_Gᵀ R1 k
    t6, f6 = _one(sp1(a, rotate(w5, -t5, k), w6), q_free[:, None, None, 5])
    near = (f6 | (np.abs(np.sin(t5)) <= NEAR_WRIST)) & np.isfinite(t6)
    if np.any(near):  # wrist singular: θ6 is free, but not every θ6 leaves o4 within the elbow's reach
        t6 = np.array(t6)
        for b in zip(*np.nonzero(near)):
            t6[b] = wrist_free_theta6(dec.axes, dec.points, R[b[0]], t[b[0]], t1[b[:2]], t5[b], t6[b])
    R1T_R = np.swapaxes(R1, -1, -2) @ R[:, None]  # (N, 2, 3, 3)
    R65T = np.swapaxes(_rot(w5, t5) @ _rot(w6, t6), -1, -2)  # (R5 R6)ᵀ, (N, 2, 2, 3, 3)
    v = np.cross(k, w5 if abs(_dot(k, w5)) < 0.9 else w6)
    v /= np.linalg.norm(v)
    total = sp1(v, _apply(R1T_R[:, :, None] @ R65T, v), k).theta  # θ2 + s3 θ3 + s4 θ4
    # the point o4 of axis 4: e2 e3 o4 = e1⁻¹ G e6⁻¹ e5⁻¹ o4
    y = o5 + rotate(w5, -t5, o4 - o5)
    y = o6 + rotate(w6, -t6, y - o6)
    y = _apply(R[:, None, None], y) + t[:, None, None]
    y = o1 + rotate(w1, -t1[..., None], y - o1)
    t2, t3, f23 = planar_2r(w2, o2, w3, o3, o4, y, q_free[:, None, None, 1], q_free[:, None, None, 2])
    s3, s4 = _dot(w3, k), _dot(w4, k)
    t4 = s4 * (total[..., None] - t2 - s3 * t3)
    shape = t2.shape  # (N, 2, 2, 2): θ1, θ5, elbow
    Q = np.stack([_expand(t1, shape), t2, t3, t4, _expand(t5, shape), _expand(t6, shape)], axis=-1)
    free = _expand(f1, shape) | _expand(f5, shape) | _expand(f6, shape) | f23
    return wrap(Q.reshape(len(G), 8, 6)), free.reshape(len(G), 8)


def wrist_free_theta6(axes, points, R, t, t1, t5, t6):
    """θ6 [rad] of a three-parallel arm when it is free (θ5 = 0: axis 6 along axis 4): ``t6`` (q0's) if
    o4 then lies within the elbow's reach, else the θ6 nearest t6 that puts o4 in the middle of it (SP3;
    the least-squares answer where no θ6 does). Axis 6 is offset from axis 4, so θ6 moves o4 on a circle
    around axis 6: the representative of a singular target must pick θ6 where the 2R arm reaches o4.
    R (3, 3), t (3,): the target G; t1, t5 [rad] the branch's θ1, θ5."""
    (w1, w2, w3, w4, w5, w6), (o1, o2, o3, o4, o5, o6) = axes, points

    def moved(p):  # R1ᵀ R_G p
        return rotate(w1, -t1, R @ p)

    y5 = o5 + rotate(w5, -t5, o4 - o5)
    c = moved(o6) + o1 + rotate(w1, -t1, t - o1)  # y(θ6) = c + R(A w6, −θ6) A (y5 − o6), A = R1ᵀ R_G
    lo, hi = elbow_reach(w2, o2, o3, o4)
    d = c + moved(rotate(w6, -t6, y5 - o6)) - o2
    h = _dot(d, w2)
    rho = np.linalg.norm(d - h * w2)
    if lo <= rho <= hi:
        return t6
    s = sp3(moved(y5 - o6), o2 - c, -moved(w6), np.hypot(0.5 * (lo + hi), h))
    roots = s.theta[np.isfinite(s.theta)]
    return float(roots[np.argmax(np.cos(roots - t6))])


def elbow_reach(k, oa, ob, x):
    """(lo, hi): the distances from axis a (through oa, direction k) in its plane at which the planar 2R
    of axes a, b (ob, parallel) puts the point x (its position at θ = 0)."""
    def across(v):
        return np.linalg.norm(v - k * _dot(v, k))

    la, lb = across(ob - oa), across(x - ob)
    return abs(la - lb), la + lb


def pincher(dec, G, q_free):
    """Every branch (N, 4, 4) and free (N, 4) of a 4R arm: axis 1, then axes 2, 3, 4 parallel (tool point
    ``dec.centre``): θ1 from the position, the pitch θ2 + θ3 + θ4 from the rotation, then the planar 2R."""
    (w1, w2, w3, w4), (o1, o2, o3, o4) = dec.axes, dec.points
    k, pt = w2, dec.centre
    R, t = G[:, :3, :3], G[:, :3, 3]
    pd = _apply(R, pt) + t
    s = sp4(pd - o1, k, w1, _dot(k, pt - o1), free_tol=ON_AXIS)  # free: p_d on (or near) axis 1
    by_rotation = sp1(k, _apply(R, k), w1).theta  # θ1 from the rotation there: R_G k = R1 k (module docstring)
    t1 = np.where(s.free[:, None], np.stack([by_rotation, np.full(len(G), np.nan)], axis=-1), s.theta)  # (N, 2)
    R1T_R = np.swapaxes(_rot(w1, t1), -1, -2) @ R[:, None]
    v = np.cross(k, w1)
    v /= np.linalg.norm(v)
    total = sp1(v, _apply(R1T_R, v), k).theta  # (N, 2)
    q = o1 + rotate(w1, -t1, (pd - o1)[:, None, :])  # e2 e3 e4 p_t
    q4 = q - _apply(_rot(k, total), pt - o4)  # e2 e3 o4
    t2, t3, f23 = planar_2r(w2, o2, w3, o3, o4, q4, q_free[:, None, 1], q_free[:, None, 2])
    s3, s4 = _dot(w3, k), _dot(w4, k)
    t4 = s4 * (total[..., None] - t2 - s3 * t3)
    Q = np.stack([np.broadcast_to(t1[..., None], t2.shape), t2, t3, t4], axis=-1)
    return wrap(Q.reshape(len(G), 4, 4)), f23.reshape(len(G), 4)


SOLVERS = {"spherical_wrist": spherical_wrist, "three_parallel": three_parallel, "pincher": pincher}
