"""The Paden–Kahan subproblems: rotations about known axes that bring points where they must go.

Murray, Li & Sastry, *A Mathematical Introduction to Robotic Manipulation* (1994), §3.2.2 (SP1–SP3);
Elias & Wen, *IK-Geo: Unified robot inverse kinematics using subproblem decomposition* (2022) (SP4,
the least-squares forms and the degenerate cases). Notation:

    R(k, θ) p = p cos θ + (k × p) sin θ + k (k · p)(1 − cos θ)          (Rodrigues, unit k)

Axes pass through the origin: a caller with an axis through the point o passes p − o for every point p.
Every function is batched: vectors (..., 3) and scalars (...) broadcast together, and every angle is
wrapped into [−π, π). Each returns a small named tuple:

- ``theta`` (...) for SP1, or (..., 2) (SP3, SP4; SP2 has ``theta1``, ``theta2``): the answers, NaN in
  the unused column;
- ``count`` (...) int: how many columns hold answers (2: two solutions; 1: one, the double root of a
  tangent case, or the least-squares answer when none is exact);
- ``exact`` (...) bool: the answer's residual is at most ``tol`` × the problem's length scale (else the
  column holds the least-squares answer);
- ``free`` (...) bool: the equation does not depend on the angle (a point on its axis): infinitely many
  solutions when ``exact``; the angle returned is 0. SP2 has ``free1`` and ``free2``, one per angle.

Two roots closer than a relative TANGENT_TOLERANCE of the double-root condition are returned as one
(count 1, exact): at such a root rounding alone would split it into a pair ~1e-8 rad apart.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

EXACT_TOLERANCE = 1e-9
"""Default ``tol``: the residual, relative to the problem's length scale, below which an answer is exact
(rounding leaves ~1e-16; a target built by FK from printed numbers leaves ~1e-12)."""

TANGENT_TOLERANCE = 1e-12
"""Two roots θ = φ ± acos(x) are one when 1 − x² ≤ this: they are then ≤ ~2e-6 rad apart and their
midpoint leaves a residual ≤ ~5e-13 of the scale, while rounding of x (~1e-16) alone splits a true double
root by up to ~3e-8 rad."""

FREE_TOLERANCE = 1e-10
"""An equation is free of its angle when the θ-dependent part is below this times the length scale (a
point within 1e-10 of the axis, relative): the angle is then undetermined at rounding level."""


class Subproblem1(NamedTuple):
    theta: np.ndarray
    exact: np.ndarray
    free: np.ndarray


class Subproblem2(NamedTuple):
    theta1: np.ndarray
    theta2: np.ndarray
    count: np.ndarray
    exact: np.ndarray
    free1: np.ndarray
    free2: np.ndarray


class Subproblem(NamedTuple):
    theta: np.ndarray
    count: np.ndarray
    exact: np.ndarray
    free: np.ndarray


def wrap(a):
    """Angles wrapped into [−π, π)."""
    return a - 2.0 * np.pi * np.floor((a + np.pi) / (2.0 * np.pi))


def _dot(a, b):
    return np.sum(a * b, axis=-1)


def _norm(a):
    return np.sqrt(_dot(a, a))


def rotate(k, theta, p):
    """R(k, θ) p for unit axes k (..., 3), angles θ (...) and points p (..., 3) → (..., 3) (Rodrigues)."""
    k, p = np.asarray(k, dtype=float), np.asarray(p, dtype=float)
    theta = np.asarray(theta, dtype=float)[..., None]
    c, s = np.cos(theta), np.sin(theta)
    return p * c + np.cross(k, p) * s + k * (_dot(k, p)[..., None] * (1.0 - c))


def _scale(*lengths):
    """The problem's length scale: the largest of the lengths, at least the smallest positive double."""
    return np.maximum(np.maximum.reduce(np.broadcast_arrays(*lengths)), np.finfo(float).tiny)


def sp1(p1, p2, k, tol: float = EXACT_TOLERANCE) -> Subproblem1:
    """SP1: θ with R(k, θ) p1 = p2 (MLS §3.2.2, subproblem 1).

    Args: p1, p2 (..., 3) points relative to a point of the axis; k (..., 3) unit axis; tol (relative).
    Returns ``Subproblem1(theta, exact, free)``, each (...). θ minimises ‖R(k, θ) p1 − p2‖ always: it
    is the angle between the components of p1 and p2 perpendicular to k. Exact when ‖p1‖ = ‖p2‖ and
    k · p1 = k · p2 (to ``tol``). ``free``: p1 lies on the axis (every θ gives the same point), θ = 0.
    """
    p1, p2, k = (np.asarray(x, dtype=float) for x in (p1, p2, k))
    kxp = np.cross(k, p1)
    # R p1 = k (k·p1) + sin θ (k × p1) − cos θ k × (k × p1): project p2 on the two θ-dependent directions
    x_sin = _dot(kxp, p2)
    x_cos = -_dot(np.cross(k, kxp), p2)
    scale = _scale(_norm(p1), _norm(p2))
    free = _norm(kxp) <= FREE_TOLERANCE * scale
    theta = np.where(free, 0.0, wrap(np.arctan2(x_sin, x_cos)))
    residual = _norm(rotate(k, theta, p1) - p2)
    return Subproblem1(theta, residual <= tol * scale, free)


def sp4(h, p, k, d, tol: float = EXACT_TOLERANCE, free_tol: float = FREE_TOLERANCE) -> Subproblem:
    """SP4: θ with hᵀ R(k, θ) p = d (IK-Geo subproblem 4: rotate p onto the plane hᵀx = d).

    Args: h (..., 3) the plane's normal (any length), p (..., 3) the point, k (..., 3) unit axis, d (...).
    Returns ``Subproblem(theta (..., 2), count, exact, free)``. With x_s = hᵀ(k × p), x_c = hᵀ(p − k kᵀp),
    r = ‖(x_s, x_c)‖, φ = atan2(x_s, x_c) and b = d − (hᵀk)(kᵀp) the equation is r cos(θ − φ) = b, so
    θ = φ ± acos(b / r): two solutions for |b| < r, one at |b| = r (tangent), none beyond; then the
    least-squares answer (minimising |hᵀR p − d|) is θ = φ (b > 0) or φ + π. ``free``: r = 0 (p on the
    axis, or h parallel to k), to ``free_tol`` relative: θ = 0, exact when b = 0.
    """
    h, p, k = (np.asarray(x, dtype=float) for x in (h, p, k))
    d = np.asarray(d, dtype=float)
    kp = _dot(k, p)
    hk = _dot(h, k)
    x_s = _dot(h, np.cross(k, p))
    x_c = _dot(h, p) - hk * kp
    b = d - hk * kp
    r = np.hypot(x_s, x_c)
    scale = _scale(_norm(h) * _norm(p), np.abs(d))
    free = r <= free_tol * scale
    ratio = np.clip(b / np.where(free, 1.0, r), -1.0, 1.0)
    phi = np.arctan2(x_s, x_c)
    half = np.arccos(ratio)
    two = ~free & (1.0 - ratio * ratio > TANGENT_TOLERANCE) & (np.abs(b) < r)
    theta = np.stack([np.where(free, 0.0, phi + half), np.where(two, phi - half, np.nan)], axis=-1)
    theta = wrap(theta)
    residual = np.abs(np.where(free, b, r * np.cos(theta[..., 0] - phi) - b))
    return Subproblem(theta, np.where(two, 2, 1), residual <= tol * scale, free)


def sp3(p1, p2, k, d, tol: float = EXACT_TOLERANCE) -> Subproblem:
    """SP3: θ with ‖R(k, θ) p1 − p2‖ = d (MLS §3.2.2, subproblem 3), d ≥ 0.

    Args: p1, p2 (..., 3) relative to a point of the axis; k (..., 3) unit axis; d (...) the distance.
    Returns ``Subproblem(theta (..., 2), count, exact, free)``. Squaring, ‖R p1‖² + ‖p2‖² − 2 p2ᵀR p1 = d²:
    the SP4 p2ᵀ R(k, θ) p1 = (‖p1‖² + ‖p2‖² − d²) / 2. Its least-squares answer minimises
    |‖R p1 − p2‖ − d| too (both are monotone in p2ᵀR p1). ``free``: p1 or p2 on the axis (the distance
    does not depend on θ).
    """
    p1, p2 = np.asarray(p1, dtype=float), np.asarray(p2, dtype=float)
    d = np.asarray(d, dtype=float)
    s = sp4(p2, p1, k, 0.5 * (_dot(p1, p1) + _dot(p2, p2) - d * d), tol)
    dist = _norm(rotate(k, s.theta[..., 0], p1) - p2)
    exact = np.abs(dist - d) <= tol * _scale(_norm(p1), _norm(p2), np.abs(d))
    return Subproblem(s.theta, s.count, exact, s.free)


def sp2(p1, p2, k1, k2, tol: float = EXACT_TOLERANCE) -> Subproblem2:
    """SP2: θ1, θ2 with R(k1, θ1) p1 = R(k2, θ2) p2 (MLS §3.2.2, subproblem 2).

    Args: p1, p2 (..., 3) points relative to the axes' common point; k1, k2 (..., 3) unit axes.
    Returns ``Subproblem2(theta1 (..., 2), theta2 (..., 2), count, exact, free1, free2)``; column j of both
    angles belongs to the same solution. The common image x of the unit directions u1 = p1/‖p1‖,
    u2 = p2/‖p2‖ satisfies k1ᵀx = k1ᵀu1, k2ᵀx = k2ᵀu2, ‖x‖ = 1: x = α k1 + β k2 ± γ (k1 × k2) with
    γ² = (1 − ‖α k1 + β k2‖²) / ‖k1 × k2‖², two solutions for γ² > 0, one at γ² = 0. When γ² < 0 (the
    circles miss) the least-squares answer takes γ = 0: the points of both circles nearest the plane of
    k1 and k2; when ‖p1‖ ≠ ‖p2‖ no answer is exact and the directions are matched. ``free1``: p1 lies
    on k1 (θ1 = 0 is returned; any θ1 pairs with the θ2 found); ``free2`` likewise; both when k1 ∥ k2:
    then only θ1 − (k1·k2) θ2 is fixed, θ2 = 0 and θ1 solves SP1 for R(k1, θ1) p1 = p2.
    """
    p1, p2, k1, k2 = (np.asarray(x, dtype=float) for x in (p1, p2, k1, k2))
    n1, n2 = _norm(p1), _norm(p2)
    u1 = p1 / np.where(n1 > 0, n1, 1.0)[..., None]
    u2 = p2 / np.where(n2 > 0, n2, 1.0)[..., None]
    a1, a2 = _dot(k1, u1), _dot(k2, u2)
    c = _dot(k1, k2)
    n = np.cross(k1, k2)
    nn = _dot(n, n)
    parallel = nn <= FREE_TOLERANCE**2
    denom = np.where(parallel, 1.0, nn)
    alpha = (a1 - c * a2) / denom
    beta = (a2 - c * a1) / denom
    x0 = alpha[..., None] * k1 + beta[..., None] * k2
    g2 = (1.0 - _dot(x0, x0)) / denom
    two = ~parallel & (g2 * nn > TANGENT_TOLERANCE)
    g = np.sqrt(np.maximum(g2, 0.0))[..., None]
    x = np.stack([x0 + g * n, x0 - g * n], axis=-2)  # (..., 2, 3)
    s1 = sp1(u1[..., None, :], x, k1[..., None, :])
    s2 = sp1(u2[..., None, :], x, k2[..., None, :])
    t1, t2 = s1.theta, s2.theta
    if np.any(parallel):  # R(k1, θ1 − (k1·k2) θ2) p1 = p2: θ2 = 0
        sp = sp1(u1, u2, k1)
        t1 = np.where(parallel[..., None], sp.theta[..., None], t1)
        t2 = np.where(parallel[..., None], 0.0, t2)
    t1 = np.stack([t1[..., 0], np.where(two, t1[..., 1], np.nan)], axis=-1)
    t2 = np.stack([t2[..., 0], np.where(two, t2[..., 1], np.nan)], axis=-1)
    residual = _norm(rotate(k1, t1[..., 0], p1) - rotate(k2, t2[..., 0], p2))
    exact = residual <= tol * _scale(n1, n2)
    return Subproblem2(t1, t2, np.where(two, 2, 1), exact, parallel | s1.free[..., 0], parallel | s2.free[..., 0])
