"""SO(2): planar rotations as 2×2 matrices; the tangent is the angle θ (a scalar, shape (...)).

Batched over leading axes: ``R`` is ``(..., 2, 2)``, ``theta`` is ``(...)``.
"""

from __future__ import annotations

import numpy as np

from urdfkin.lie._arrays import as_float_array


def hat(theta) -> np.ndarray:
    """θ (...) → [[0, −θ], [θ, 0]] (..., 2, 2)."""
    theta = np.asarray(theta, dtype=float)
    out = np.zeros(theta.shape + (2, 2))
    out[..., 0, 1], out[..., 1, 0] = -theta, theta
    return out


def vee(W) -> np.ndarray:
    """Inverse of :func:`hat` (antisymmetric part): (..., 2, 2) → (...)."""
    W = as_float_array(W, (2, 2), "W")
    return 0.5 * (W[..., 1, 0] - W[..., 0, 1])


def exp(theta) -> np.ndarray:
    """Angle (...) → rotation matrix R(θ) = [[cos θ, −sin θ], [sin θ, cos θ]] (..., 2, 2)."""
    theta = np.asarray(theta, dtype=float)
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def log(R) -> np.ndarray:
    """Rotation matrix (..., 2, 2) → angle in (−π, π]."""
    R = as_float_array(R, (2, 2), "R")
    theta = np.arctan2(R[..., 1, 0] - R[..., 0, 1], R[..., 0, 0] + R[..., 1, 1])
    return np.where(theta <= -np.pi, theta + 2 * np.pi, theta)  # atan2 gives −π for (−0, −x)


def inverse(R) -> np.ndarray:
    """Rᵀ, (..., 2, 2)."""
    return np.swapaxes(as_float_array(R, (2, 2), "R"), -1, -2)


def compose(R1, R2) -> np.ndarray:
    """R1 · R2."""
    return as_float_array(R1, (2, 2), "R1") @ as_float_array(R2, (2, 2), "R2")


def act(R, p) -> np.ndarray:
    """Rotate points ``p`` (..., 2)."""
    return np.einsum("...ij,...j->...i", as_float_array(R, (2, 2), "R"), as_float_array(p, (2,), "p"))


def adjoint(R) -> np.ndarray:
    """Adjoint of SO(2) on angles: 1 for every rotation (rotations commute), shape (...)."""
    R = as_float_array(R, (2, 2), "R")
    return np.ones(R.shape[:-2])
