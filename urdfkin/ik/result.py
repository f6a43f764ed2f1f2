"""`IKResult`: what every IK solver returns.

For one target the fields are scalars (``q`` is (n,)); for a batch of N targets every field gains the
leading N (``q`` (N, n), ``success`` (N,), ``history`` (N, L) padded with NaN ...).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass
class IKResult:
    """The answer of :func:`urdfkin.ik.solve`.

    Attributes:
        q: joint values (n,) or (N, n), radians / meters; for a failure, the attempt with the lowest error.
        success: True only when the answer meets both tolerances **and** lies within the joint limits.
        position_error: ‖p_d − p(q)‖ in meters (for planar targets the distance in the xy-plane).
        rotation_error: angle in radians of R(q)ᵀ R_d (planar: |θ_d − θ| wrapped); NaN for position-only targets.
            R_d is the target rotation projected onto SO(3) (nearest rotation; see urdfkin.ik.solve).
        iterations: solver iterations spent, summed over all attempts (restarts included).
        attempts: starts used: 1 for the first (from q0), +1 for each random restart.
        within_limits: whether q lies within the chain's joint limits.
        method: the solver's name (one of urdfkin.ik.METHODS).
        kind: "pose", "position", "planar" or "planar_position".
        history: residual norm ‖e‖ after each iteration of the attempt that produced q (L,) or (N, L);
            history[0] is the error at the start of that attempt (for plots such as Fig. 9.2).
        message: "converged", or why not ("out of reach: ...", "no solution within tolerance ..."); for a
            batch an (N,) object array of str (``message == "converged"`` compares element by element).
        solutions: "closed_form" and "analytic" only (else None): every solution, (K, n) for one target,
            (N, K_max, n) NaN-padded for N (solutions first; K_max = 2 for planar arms, 4 for the
            Pincher, 8 for the 6R families). Solutions outside the joint limits are kept.
        n_solutions: how many solutions (int, or (N,)); None for iterative methods.
        solutions_within_limits: (K,) or (N, K_max) bool, which solutions lie within the limits (False
            on padding); None for iterative methods.
        path: with ``record_path=True`` (numpy backend), q after each iteration of the final attempt.
        backend: what computed it, "numpy" or "compiled" (urdfkin.backends).
    """

    q: np.ndarray
    success: bool | np.ndarray
    position_error: float | np.ndarray
    rotation_error: float | np.ndarray
    iterations: int | np.ndarray
    attempts: int | np.ndarray
    within_limits: bool | np.ndarray
    method: str
    kind: str
    history: np.ndarray
    message: str | np.ndarray
    solutions: np.ndarray | None = None
    path: np.ndarray | None = field(default=None, repr=False)
    n_solutions: int | np.ndarray | None = None
    solutions_within_limits: np.ndarray | None = None
    backend: str = "numpy"

    def to_dict(self) -> dict:
        """JSON-ready dict (lists and floats; NaN becomes None) with the CLI's keys and a few more."""
        out = {
            "success": _plain(self.success),
            "q": _plain(self.q),
            "solutions": _plain(self.solutions) if self.solutions is not None else None,
            "n_solutions": _plain(self.n_solutions) if self.n_solutions is not None else None,
            "solutions_within_limits": (_plain(self.solutions_within_limits)
                                        if self.solutions_within_limits is not None else None),
            "position_error": _plain(self.position_error),
            "rotation_error": _plain(self.rotation_error),
            "iterations": _plain(self.iterations),
            "attempts": _plain(self.attempts),
            "within_limits": _plain(self.within_limits),
            "method": self.method,
            "kind": self.kind,
            "message": _plain(self.message),
            "backend": self.backend,
        }
        return out


def _plain(x):
    """numpy values → Python values for json, NaN/inf → None."""
    if isinstance(x, np.ndarray):
        return [_plain(v) for v in x]
    if isinstance(x, (np.bool_, bool)):
        return bool(x)
    if isinstance(x, (np.integer, int)):
        return int(x)
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.str_):
        return str(x)
    return x
