"""SE(2): planar rigid transforms as 3×3 matrices T = [[R, t], [0, 1]]; twists ξ = (v_x, v_y, ω).

Note the 2D twist order of the tutorial (§6.1, App. B.1): linear velocity first, ω last.
ξ^ = [[0, −ω, v_x], [ω, 0, v_y], [0, 0, 0]]. Batched: ``T`` (..., 3, 3), ``xi`` (..., 3).
Planar poses are also written (x, y, θ): see :func:`from_pose` / :func:`to_pose`.
"""

from __future__ import annotations

import numpy as np

from urdfkin.lie import so2
from urdfkin.lie._arrays import as_float_array, sinc


def from_pose(pose) -> np.ndarray:
    """(x, y, θ) (..., 3) → T (..., 3, 3)."""
    pose = as_float_array(pose, (3,), "pose")
    T = np.zeros(pose.shape[:-1] + (3, 3))
    T[..., :2, :2] = so2.exp(pose[..., 2])
    T[..., :2, 2] = pose[..., :2]
    T[..., 2, 2] = 1.0
    return T


def to_pose(T) -> np.ndarray:
    """T (..., 3, 3) → (x, y, θ) (..., 3) with θ in (−π, π]."""
    T = as_float_array(T, (3, 3), "T")
    return np.concatenate([T[..., :2, 2], so2.log(T[..., :2, :2])[..., None]], axis=-1)


def hat(xi) -> np.ndarray:
    """(v_x, v_y, ω) (..., 3) → ξ^ (..., 3, 3)."""
    xi = as_float_array(xi, (3,), "xi")
    out = np.zeros(xi.shape[:-1] + (3, 3))
    out[..., :2, :2] = so2.hat(xi[..., 2])
    out[..., :2, 2] = xi[..., :2]
    return out


def vee(X) -> np.ndarray:
    """Inverse of :func:`hat`: (..., 3, 3) → (v_x, v_y, ω)."""
    X = as_float_array(X, (3, 3), "X")
    return np.concatenate([X[..., :2, 2], so2.vee(X[..., :2, :2])[..., None]], axis=-1)


def _arc_coefficients(w):
    """sin(ω)/ω and (1 − cos ω)/ω = ω · ½ (sin(ω/2)/(ω/2))² (Eq. B.1 with t = 1), accurate for all ω."""
    half = sinc(0.5 * w)
    return sinc(w), 0.5 * w * half * half


def exp(xi) -> np.ndarray:
    """Exponential map (Eq. B.1 with t = 1): (v_x, v_y, ω) (..., 3) → T (..., 3, 3).

    t = (1/ω) [[v_x, −v_y], [v_y, v_x]] (sin ω, 1 − cos ω); a pure translation for ω = 0.
    """
    xi = as_float_array(xi, (3,), "xi")
    vx, vy, w = xi[..., 0], xi[..., 1], xi[..., 2]
    a, b = _arc_coefficients(w)
    T = np.zeros(xi.shape[:-1] + (3, 3))
    T[..., :2, :2] = so2.exp(w)
    T[..., 0, 2] = vx * a - vy * b
    T[..., 1, 2] = vy * a + vx * b
    T[..., 2, 2] = 1.0
    return T


def log(T) -> np.ndarray:
    """Logarithm: T (..., 3, 3) → (v_x, v_y, ω) with ω in (−π, π]; inverse of :func:`exp`."""
    T = as_float_array(T, (3, 3), "T")
    w = so2.log(T[..., :2, :2])
    a, b = _arc_coefficients(w)
    det = a * a + b * b  # t = [[a, −b], [b, a]] v  ⇒  v = [[a, b], [−b, a]] t / (a² + b²)
    tx, ty = T[..., 0, 2], T[..., 1, 2]
    vx = (a * tx + b * ty) / det
    vy = (-b * tx + a * ty) / det
    return np.stack([vx, vy, w], axis=-1)


def inverse(T) -> np.ndarray:
    """T⁻¹ = [[Rᵀ, −Rᵀ t], [0, 1]]."""
    T = as_float_array(T, (3, 3), "T")
    out = np.zeros_like(T)
    Rt = np.swapaxes(T[..., :2, :2], -1, -2)
    out[..., :2, :2] = Rt
    out[..., :2, 2] = -np.einsum("...ij,...j->...i", Rt, T[..., :2, 2])
    out[..., 2, 2] = 1.0
    return out


def compose(T1, T2) -> np.ndarray:
    """T1 · T2 (Eq. 3.1)."""
    return as_float_array(T1, (3, 3), "T1") @ as_float_array(T2, (3, 3), "T2")


def act(T, p) -> np.ndarray:
    """Transform points ``p`` (..., 2): R p + t."""
    T = as_float_array(T, (3, 3), "T")
    p = as_float_array(p, (2,), "p")
    return np.einsum("...ij,...j->...i", T[..., :2, :2], p) + T[..., :2, 2]


def adjoint(T) -> np.ndarray:
    """Adjoint (..., 3, 3) on (v_x, v_y, ω): [[R, (t_y, −t_x)ᵀ], [0, 1]]; T ξ^ T⁻¹ = (Ad_T ξ)^."""
    T = as_float_array(T, (3, 3), "T")
    out = np.zeros_like(T)
    out[..., :2, :2] = T[..., :2, :2]
    out[..., 0, 2] = T[..., 1, 2]
    out[..., 1, 2] = -T[..., 0, 2]
    out[..., 2, 2] = 1.0
    return out


def revolute_twist(point) -> np.ndarray:
    """Unit twist of a revolute joint about the planar point p (..., 2): (p_y, −p_x, 1) (§6.1)."""
    p = as_float_array(point, (2,), "point")
    return np.stack([p[..., 1], -p[..., 0], np.ones(p.shape[:-1])], axis=-1)


def rotation_point(xi) -> np.ndarray:
    """Instantaneous centre of rotation p = v⊥/ω of a twist with ω ≠ 0 (App. B.1), (..., 2)."""
    xi = as_float_array(xi, (3,), "xi")
    return np.stack([-xi[..., 1], xi[..., 0]], axis=-1) / xi[..., 2:3]
