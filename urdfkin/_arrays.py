"""Small array helpers shared by the Lie group modules (internal)."""

from __future__ import annotations

import numpy as np

from .errors import InvalidInputError


def as_float_array(x, trailing: tuple[int, ...], name: str) -> np.ndarray:
    """``x`` as a float64 array whose last axes are ``trailing``; raise InvalidInputError otherwise."""
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name}: not an array of numbers ({exc})") from None
    k = len(trailing)
    if a.ndim < k or a.shape[a.ndim - k:] != trailing:
        raise InvalidInputError(f"{name}: expected shape (..., {', '.join(map(str, trailing))}), got {a.shape}")
    return a


def skew_coefficients_small(theta2: np.ndarray, theta: np.ndarray, small: np.ndarray):
    """Rodrigues coefficients A = sinθ/θ, B = (1 − cosθ)/θ², C = (θ − sinθ)/θ³, with Taylor series
    below the small-angle threshold so they are smooth at θ = 0. All arrays share one shape."""
    safe = np.where(small, 1.0, theta)
    safe2 = safe * safe
    A = np.where(small, 1.0 - theta2 / 6.0 + theta2 * theta2 / 120.0, np.sin(safe) / safe)
    B = np.where(small, 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0, (1.0 - np.cos(safe)) / safe2)
    C = np.where(small, 1.0 / 6.0 - theta2 / 120.0 + theta2 * theta2 / 5040.0, (safe - np.sin(safe)) / (safe2 * safe))
    return A, B, C


# Below this angle (radians) the Rodrigues coefficients use their Taylor series: the error of the
# series is O(θ^6) ≈ 1e-18 here, while the closed forms lose digits to cancellation.
SMALL_ANGLE = 1e-3
