"""Small array helpers shared by the Lie group modules (internal)."""

from __future__ import annotations

import numpy as np

from urdfkin.constants import SERIES_ANGLE, SMALL_ANGLE  # noqa: F401  (re-exported for so3)
from urdfkin.errors import InvalidInputError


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


def sinc(x: np.ndarray) -> np.ndarray:
    """sin(x)/x, with its Taylor series near 0 (accurate to round-off everywhere)."""
    x = np.asarray(x, dtype=float)
    small = np.abs(x) < SERIES_ANGLE
    safe = np.where(small, 1.0, x)
    x2 = x * x
    series = 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0)))
    return np.where(small, series, np.sin(safe) / safe)


def rodrigues_coefficients(theta2: np.ndarray, theta: np.ndarray):
    """Rodrigues coefficients A = sinθ/θ, B = (1 − cosθ)/θ², C = (θ − sinθ)/θ³, accurate to round-off
    for every θ ≥ 0 and smooth at θ = 0. All arrays share one shape.

    B is computed as ½ (sin(θ/2)/(θ/2))², which never cancels; C uses its Taylor series below
    :data:`SERIES_ANGLE`, where θ − sinθ would lose digits."""
    A = sinc(theta)
    half = sinc(0.5 * theta)
    B = 0.5 * half * half
    use_series = theta < SERIES_ANGLE
    safe = np.where(use_series, 1.0, theta)
    t2 = theta2
    C_series = (1.0 / 6.0) * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0 * (1.0 - t2 / 110.0))))
    C = np.where(use_series, C_series, (safe - np.sin(safe)) / (safe * safe * safe))
    return A, B, C


def log_coefficient(theta2: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """D = (1 − (θ/2) cot(θ/2)) / θ², the [ω]×² coefficient of V⁻¹ in the SE(3) log, accurate for
    θ ∈ [0, π] (series below :data:`SERIES_ANGLE`, where the closed form cancels)."""
    use_series = theta < SERIES_ANGLE
    safe = np.where(use_series, 1.0, theta)
    h = 0.5 * safe
    closed = (1.0 - h * np.cos(h) / np.sin(h)) / (safe * safe)
    t2 = theta2
    series = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2**3 / 1209600.0 + t2**4 / 47900160.0
    return np.where(use_series, series, closed)


# SMALL_ANGLE (so3.log's series of θ/sin θ) and SERIES_ANGLE (the series of θ − sin θ and
# 1 − (θ/2)cot(θ/2)) are defined, with their reasons, in urdfkin.constants.
