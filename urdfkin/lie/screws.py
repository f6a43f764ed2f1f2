"""Unit twists of joints, screw parameters of general twists (App. B), and the (ω, v) ↔ (v, ω) swap.

Our twists are ordered (ω, v) as in the tutorial. Pinocchio orders Motion vectors and Jacobian rows
(v, ω); :func:`pin_to_twist` and :func:`twist_to_pin` are the one place that converts between them.
"""

from __future__ import annotations

import numpy as np

from urdfkin.lie import se3, so3
from urdfkin.lie._arrays import as_float_array
from urdfkin.errors import InvalidInputError

# Below this norm an axis or angular velocity counts as zero.
ZERO_NORM = 1e-12


def _unit(x, name: str) -> np.ndarray:
    x = as_float_array(x, (3,), name)
    n = np.linalg.norm(x, axis=-1, keepdims=True)
    if np.any(n < ZERO_NORM) or not np.all(np.isfinite(x)):
        raise InvalidInputError(f"{name}: must be a finite, non-zero 3-vector")
    return x / n


def revolute_twist(axis, point) -> np.ndarray:
    """Unit twist (ω̄, p × ω̄) (..., 6) of a rotation about ``axis`` (normalised here) through ``point``."""
    w = _unit(axis, "axis")
    p = as_float_array(point, (3,), "point")
    return np.concatenate(np.broadcast_arrays(w, np.cross(p, w)), axis=-1)


def prismatic_twist(direction) -> np.ndarray:
    """Unit twist (0, v̄) (..., 6) of a translation along ``direction`` (normalised here)."""
    v = _unit(direction, "direction")
    return np.concatenate([np.zeros_like(v), v], axis=-1)


def helical_twist(axis, point, pitch) -> np.ndarray:
    """Unit twist (ω̄, p × ω̄ + h ω̄) of a screw motion with ``pitch`` h (meters per radian)."""
    xi = revolute_twist(axis, point)
    h = np.asarray(pitch, dtype=float)
    if not np.all(np.isfinite(h)):
        raise InvalidInputError("pitch: must be finite")
    w = xi[..., :3]
    w, v = np.broadcast_arrays(w * np.ones_like(h)[..., None], xi[..., 3:] + h[..., None] * w)
    return np.concatenate([w, v], axis=-1)


def axis_point(xi) -> np.ndarray:
    """The point on the screw axis closest to the origin: p = (ω × v)/‖ω‖² (App. B.3, errata), (..., 3).

    For a pure translation (ω = 0) there is no axis: returns NaN.
    """
    xi = as_float_array(xi, (6,), "xi")
    w, v = xi[..., :3], xi[..., 3:]
    n2 = np.sum(w * w, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n2 > ZERO_NORM**2, np.cross(w, v) / np.where(n2 > 0, n2, 1.0), np.nan)


def pitch(xi) -> np.ndarray:
    """Pitch h = ωᵀv / ‖ω‖² (meters of translation per radian of rotation), (...).

    0 for a revolute joint; inf for a pure translation (ω = 0, v ≠ 0). The tutorial's App. B writes
    h = ωᵀv/‖ω‖ as the speed along the axis; it equals this pitch times ‖ω‖ (both agree for unit twists).
    """
    xi = as_float_array(xi, (6,), "xi")
    w, v = xi[..., :3], xi[..., 3:]
    n2 = np.sum(w * w, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n2 > ZERO_NORM**2, np.sum(w * v, axis=-1) / np.where(n2 > 0, n2, 1.0), np.inf)


def exp_by_conjugation(xi, t=1.0) -> np.ndarray:
    """exp(ξ t) by Eq. B.3: translate to the axis point p, rotate and slide along the axis, translate back.

    [[I, p], [0, 1]] · [[R(ω, t), (ω/‖ω‖) h t], [0, 1]] · [[I, −p], [0, 1]] with p = (ω × v)/‖ω‖² and
    h = ωᵀv/‖ω‖ (the errata's reading). Requires ω ≠ 0; equals :func:`urdfkin.lie.se3.exp` (tested).
    """
    xi = as_float_array(xi, (6,), "xi")
    t = np.asarray(t, dtype=float)
    w, v = xi[..., :3], xi[..., 3:]
    nw = np.linalg.norm(w, axis=-1)
    if np.any(nw < ZERO_NORM):
        raise InvalidInputError("xi: exp_by_conjugation needs ω ≠ 0 (use se3.exp for pure translations)")
    p = axis_point(xi)
    h = np.sum(w * v, axis=-1) / nw
    R = so3.exp(w * t[..., None])
    slide = (w / nw[..., None]) * (h * t)[..., None]
    middle = se3.from_rotation_translation(R, slide)
    return se3.translation(p) @ middle @ se3.translation(-p)


def pin_to_twist(m) -> np.ndarray:
    """Pinocchio Motion order (v, ω) → ours (ω, v), for 6-vectors (..., 6)."""
    m = as_float_array(m, (6,), "motion")
    return np.concatenate([m[..., 3:6], m[..., 0:3]], axis=-1)


def twist_to_pin(xi) -> np.ndarray:
    """Ours (ω, v) → Pinocchio Motion order (v, ω), for 6-vectors (..., 6)."""
    return pin_to_twist(xi)  # the swap is its own inverse


def pin_jacobian_to_ours(J) -> np.ndarray:
    """A Pinocchio Jacobian (..., 6, n) with rows (v; ω) → ours, rows (ω; v)."""
    J = np.asarray(J, dtype=float)
    if J.ndim < 2 or J.shape[-2] != 6:
        raise InvalidInputError(f"J: expected shape (..., 6, n), got {J.shape}")
    return np.concatenate([J[..., 3:6, :], J[..., 0:3, :]], axis=-2)
