"""SO(3): 3D rotations as 3×3 matrices; tangent vectors are rotation vectors ω ∈ R³ (axis · angle).

All functions are batched over leading axes: ``R`` is ``(..., 3, 3)``, ``w`` is ``(..., 3)``.
``R_a_b`` maps coordinates in frame b to frame a (the tutorial's R_b^a).
"""

from __future__ import annotations

import numpy as np

from urdfkin.constants import NEAR_PI  # log() reads the axis from R's symmetric part within NEAR_PI of π
from urdfkin.errors import InvalidInputError
from urdfkin.lie._arrays import SMALL_ANGLE, as_float_array, rodrigues_coefficients



def hat(w) -> np.ndarray:
    """Skew-symmetric matrix [ω]× of ``w`` (..., 3) → (..., 3, 3), so that hat(w) @ p = w × p."""
    w = as_float_array(w, (3,), "w")
    out = np.zeros(w.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -w[..., 2], w[..., 1]
    out[..., 1, 0], out[..., 1, 2] = w[..., 2], -w[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -w[..., 1], w[..., 0]
    return out


def vee(W) -> np.ndarray:
    """Inverse of :func:`hat`: (..., 3, 3) → (..., 3), using the antisymmetric part of ``W``."""
    W = as_float_array(W, (3, 3), "W")
    return 0.5 * np.stack(
        [W[..., 2, 1] - W[..., 1, 2], W[..., 0, 2] - W[..., 2, 0], W[..., 1, 0] - W[..., 0, 1]], axis=-1
    )


def exp(w) -> np.ndarray:
    """Rodrigues' formula: rotation vector (..., 3) → rotation matrix (..., 3, 3).

    R = I + sin‖ω‖/‖ω‖ [ω]× + (1 − cos‖ω‖)/‖ω‖² [ω]×², smooth at ω = 0.
    """
    w = as_float_array(w, (3,), "w")
    theta2 = np.sum(w * w, axis=-1)
    theta = np.sqrt(theta2)
    A, B, _ = rodrigues_coefficients(theta2, theta)
    W = hat(w)
    return np.eye(3) + A[..., None, None] * W + B[..., None, None] * (W @ W)


def log(R) -> np.ndarray:
    """Rotation matrix (..., 3, 3) → rotation vector (..., 3) with angle in [0, π].

    Accurate near the identity (series) and near θ = π (axis from the symmetric part of R).
    At exactly θ = π both ±axis are valid; the sign is chosen from the largest axis component.
    """
    R = as_float_array(R, (3, 3), "R")
    trace = np.trace(R, axis1=-2, axis2=-1)
    cos_t = np.clip(0.5 * (trace - 1.0), -1.0, 1.0)
    s = vee(R)  # = sin θ · axis
    sin_t = np.linalg.norm(s, axis=-1)
    theta = np.arctan2(sin_t, cos_t)
    small = theta < SMALL_ANGLE
    safe_sin = np.where(small, 1.0, sin_t)
    # θ / sin θ, with its series 1 + θ²/6 + 7θ⁴/360 near zero
    t2 = theta * theta
    factor = np.where(small, 1.0 + t2 / 6.0 + 7.0 * t2 * t2 / 360.0, theta / safe_sin)
    w = factor[..., None] * s

    near_pi = theta > np.pi - NEAR_PI
    if np.any(near_pi):
        Rp = R[near_pi]
        cp = cos_t[near_pi]
        # (R + Rᵀ)/2 − cos θ · I = (1 − cos θ) a aᵀ
        B = 0.5 * (Rp + np.swapaxes(Rp, -1, -2)) - cp[:, None, None] * np.eye(3)
        k = np.argmax(np.diagonal(B, axis1=-2, axis2=-1), axis=-1)
        col = np.take_along_axis(B, k[:, None, None].repeat(3, axis=1), axis=2)[..., 0]
        axis = col / np.linalg.norm(col, axis=-1, keepdims=True)
        # the antisymmetric part still carries the sign of the axis (sin θ > 0 for θ < π)
        sign = np.sign(np.sum(axis * s[near_pi], axis=-1))
        sign = np.where(sign == 0.0, 1.0, sign)
        w[near_pi] = (sign * theta[near_pi])[:, None] * axis
    return w


def inverse(R) -> np.ndarray:
    """Inverse rotation Rᵀ, (..., 3, 3)."""
    R = as_float_array(R, (3, 3), "R")
    return np.swapaxes(R, -1, -2)


def compose(R1, R2) -> np.ndarray:
    """R1 · R2, broadcast over leading axes."""
    return as_float_array(R1, (3, 3), "R1") @ as_float_array(R2, (3, 3), "R2")


def act(R, p) -> np.ndarray:
    """Rotate points ``p`` (..., 3): R p."""
    R = as_float_array(R, (3, 3), "R")
    p = as_float_array(p, (3,), "p")
    return np.einsum("...ij,...j->...i", R, p)


def adjoint(R) -> np.ndarray:
    """Adjoint of SO(3) on rotation vectors: Ad_R = R, so that R [ω]× Rᵀ = [R ω]×."""
    return as_float_array(R, (3, 3), "R").copy()


def is_rotation(R, tol: float = 1e-6) -> np.ndarray:
    """Whether each (..., 3, 3) matrix is orthonormal with determinant +1, within ``tol``."""
    R = as_float_array(R, (3, 3), "R")
    orth = np.max(np.abs(R @ np.swapaxes(R, -1, -2) - np.eye(3)), axis=(-2, -1)) <= tol
    return orth & (np.abs(np.linalg.det(R) - 1.0) <= tol) & np.all(np.isfinite(R), axis=(-2, -1))


def rotation_about(axis: str, angle) -> np.ndarray:
    """Rotation about a coordinate axis ``"x"``, ``"y"`` or ``"z"`` by ``angle`` (...) radians."""
    axes = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
    if axis not in axes:
        raise InvalidInputError(f"axis: must be 'x', 'y' or 'z', got {axis!r}")
    e = axes[axis]
    angle = np.asarray(angle, dtype=float)
    return exp(angle[..., None] * np.asarray(e))
