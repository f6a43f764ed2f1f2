"""Dexterity measures of Jacobians: Yoshikawa's manipulability and the condition number.

Manipulability is Yoshikawa's w = √det(J Jᵀ).  For a Jacobian J (r, n) with n < r the r×r J Jᵀ is
always singular, so w is the product of the min(r, n) largest singular values of J (= √det(J Jᵀ) for
n ≥ r, √det(Jᵀ J) for n ≤ r).  Condition number: largest / smallest of those singular values (inf at
a singularity).  Used by the report (:mod:`urdfkin.report`) and the interactive pages; importing this
module loads numpy only.
"""

from __future__ import annotations

import numpy as np

SINGULAR_RTOL = 1e-12
"""A singular value below this fraction of the largest one counts as 0 (a singular configuration)."""


def manipulability(J) -> tuple[np.ndarray, np.ndarray]:
    """Yoshikawa's measure and the condition number of Jacobians J (..., r, n): products and ratios of
    the min(r, n) largest singular values, shapes (...) each.  Singular values below SINGULAR_RTOL
    times the largest count as 0 (w = 0, condition inf); also for n = 0."""
    J = np.asarray(J, dtype=float)
    k = min(J.shape[-2], J.shape[-1])
    if k == 0:
        return np.zeros(J.shape[:-2]), np.full(J.shape[:-2], np.inf)
    s = np.linalg.svd(J, compute_uv=False)[..., :k]
    s = np.where(s > SINGULAR_RTOL * s[..., :1], s, 0.0)  # rounding noise at a singularity is 0
    cond = np.where(s[..., -1] > 0, s[..., 0] / np.where(s[..., -1] > 0, s[..., -1], 1.0), np.inf)
    return np.prod(s, axis=-1), cond
