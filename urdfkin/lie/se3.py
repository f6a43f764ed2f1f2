"""SE(3): 3D rigid transforms as 4×4 matrices T = [[R, t], [0, 1]]; twists ξ = (ω, v) ∈ R⁶.

Twists are ordered as in the tutorial, rotation first: ξ = (ω, v), and ξ^ = [[ [ω]×, v ], [0, 0]].
(Pinocchio's Motion is (v, ω): convert with :func:`urdfkin.lie.screws.pin_to_twist` only.)
All functions are batched over leading axes: ``T`` is ``(..., 4, 4)``, ``xi`` is ``(..., 6)``.
``T_a_b`` maps coordinates in frame b to frame a (the tutorial's T_b^a).
"""

from __future__ import annotations

import numpy as np

from urdfkin.lie import so3
from urdfkin.lie._arrays import as_float_array, log_coefficient, rodrigues_coefficients


def from_rotation_translation(R, t) -> np.ndarray:
    """Assemble T (..., 4, 4) from R (..., 3, 3) and t (..., 3)."""
    R = as_float_array(R, (3, 3), "R")
    t = as_float_array(t, (3,), "t")
    shape = np.broadcast_shapes(R.shape[:-2], t.shape[:-1])
    T = np.zeros(shape + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = t
    T[..., 3, 3] = 1.0
    return T


def translation(t) -> np.ndarray:
    """Pure translation by ``t`` (..., 3) → (..., 4, 4)."""
    t = as_float_array(t, (3,), "t")
    return from_rotation_translation(np.broadcast_to(np.eye(3), t.shape[:-1] + (3, 3)), t)


def hat(xi) -> np.ndarray:
    """ξ = (ω, v) (..., 6) → ξ^ = [[ [ω]×, v ], [0, 0]] (..., 4, 4)."""
    xi = as_float_array(xi, (6,), "xi")
    out = np.zeros(xi.shape[:-1] + (4, 4))
    out[..., :3, :3] = so3.hat(xi[..., :3])
    out[..., :3, 3] = xi[..., 3:]
    return out


def vee(X) -> np.ndarray:
    """Inverse of :func:`hat`: (..., 4, 4) → (ω, v) (..., 6)."""
    X = as_float_array(X, (4, 4), "X")
    return np.concatenate([so3.vee(X[..., :3, :3]), X[..., :3, 3]], axis=-1)


def exp(xi) -> np.ndarray:
    """Exponential map: twist (ω, v) (..., 6) → T (..., 4, 4), smooth at ω = 0.

    R = exp([ω]×), t = V v with V = I + (1 − cos θ)/θ² [ω]× + (θ − sin θ)/θ³ [ω]×², θ = ‖ω‖.
    A pure translation (ω = 0) gives t = v.
    """
    xi = as_float_array(xi, (6,), "xi")
    w, v = xi[..., :3], xi[..., 3:]
    theta2 = np.sum(w * w, axis=-1)
    theta = np.sqrt(theta2)
    A, B, C = rodrigues_coefficients(theta2, theta)
    W = so3.hat(w)
    W2 = W @ W
    R = np.eye(3) + A[..., None, None] * W + B[..., None, None] * W2
    V = np.eye(3) + B[..., None, None] * W + C[..., None, None] * W2
    return from_rotation_translation(R, np.einsum("...ij,...j->...i", V, v))


def log(T) -> np.ndarray:
    """Logarithm: T (..., 4, 4) → twist (ω, v) (..., 6) with ‖ω‖ ∈ [0, π]; inverse of :func:`exp`.

    v = V⁻¹ t with V⁻¹ = I − ½[ω]× + (1/θ²)(1 − θ sin θ / (2(1 − cos θ))) [ω]×², smooth at θ = 0
    (coefficient → 1/12) and finite at θ = π.
    """
    T = as_float_array(T, (4, 4), "T")
    w = so3.log(T[..., :3, :3])
    theta2 = np.sum(w * w, axis=-1)
    theta = np.sqrt(theta2)
    coeff = log_coefficient(theta2, theta)
    W = so3.hat(w)
    Vinv = np.eye(3) - 0.5 * W + coeff[..., None, None] * (W @ W)
    v = np.einsum("...ij,...j->...i", Vinv, T[..., :3, 3])
    return np.concatenate([w, v], axis=-1)


def inverse(T) -> np.ndarray:
    """T⁻¹ = [[Rᵀ, −Rᵀ t], [0, 1]], (..., 4, 4)."""
    T = as_float_array(T, (4, 4), "T")
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    return from_rotation_translation(Rt, -np.einsum("...ij,...j->...i", Rt, T[..., :3, 3]))


def compose(T1, T2) -> np.ndarray:
    """T1 · T2 (apply T2 first), broadcast over leading axes."""
    return as_float_array(T1, (4, 4), "T1") @ as_float_array(T2, (4, 4), "T2")


def act(T, p) -> np.ndarray:
    """Transform points ``p`` (..., 3): R p + t."""
    T = as_float_array(T, (4, 4), "T")
    p = as_float_array(p, (3,), "p")
    return np.einsum("...ij,...j->...i", T[..., :3, :3], p) + T[..., :3, 3]


def adjoint(T) -> np.ndarray:
    """Adjoint Ad_T (..., 6, 6) acting on (ω, v) twists: [[R, 0], [[t]× R, R]].

    Satisfies T ξ^ T⁻¹ = (Ad_T ξ)^ (tutorial App. C).
    """
    T = as_float_array(T, (4, 4), "T")
    R, t = T[..., :3, :3], T[..., :3, 3]
    out = np.zeros(T.shape[:-2] + (6, 6))
    out[..., :3, :3] = R
    out[..., 3:, 3:] = R
    out[..., 3:, :3] = so3.hat(t) @ R
    return out


def is_rigid_transform(T, tol: float = 1e-6) -> np.ndarray:
    """Whether each (..., 4, 4) matrix is a finite rigid transform (rotation block, last row 0 0 0 1)."""
    T = np.asarray(T, dtype=float)
    last = np.all(np.abs(T[..., 3, :] - np.array([0.0, 0.0, 0.0, 1.0])) <= tol, axis=-1)
    return so3.is_rotation(T[..., :3, :3], tol) & last & np.all(np.isfinite(T), axis=(-2, -1))


def check_rigid_transform(T, name: str = "T", tol: float = 1e-6) -> np.ndarray:
    """``T`` as a float (..., 4, 4) array, or :class:`~urdfkin.errors.InvalidInputError` saying why not."""
    from urdfkin.errors import InvalidInputError

    T = as_float_array(T, (4, 4), name)
    if not np.all(np.isfinite(T)):
        raise InvalidInputError(f"{name}: contains NaN or inf")
    if not np.all(is_rigid_transform(T, tol)):
        raise InvalidInputError(
            f"{name}: not a rigid transform (rotation block must be orthonormal with det +1, last row 0 0 0 1)"
        )
    return T
