"""Trailing joints a positions-only workspace map can skip: revolute joints at the end of the chain
whose axis passes through the tip point and is the approach axis, so that they move neither the tip
position nor the approach direction — the only things such a map reads (e.g. a UR arm's last wrist
joint about tool0's z).

With P = e^{ξ_1 θ_1} ⋯ e^{ξ_m θ_m} M, the last factor leaves the point p and the direction a of M
where they are for every θ_m exactly when ξ_m = (ω, v) is a revolute twist without pitch with
v + ω × p = 0 (the point's velocity) and ω × a = 0; then it is dropped and the factor before it is
checked against the same M, and so on. Within :data:`urdfkin.constants.FIXED_TAIL_TOLERANCE` (not
exactly: URDF angles are typed to a few digits), so the skipped map equals the map of the chain
without those factors bit for bit and the full chain's up to samples within ~1e-9 of a boundary.
"""

from __future__ import annotations

import numpy as np

from urdfkin.constants import FIXED_TAIL_TOLERANCE


def fixed_tail(chain, axis: int) -> int:
    """How many trailing factors of ``chain`` move neither its tip point nor its tool axis ``axis``
    (0/1/2: x, y, z) at home, to the tolerance; revolute, without pitch, with a finite coupling."""
    from urdfkin.kernels.packing import COL_KIND, COL_MULT, COL_OFFSET, KIND_REVOLUTE

    coef = chain.packed
    S = np.asarray(chain.screw_axes, dtype=float)
    M = np.asarray(chain.home, dtype=float)
    p, a = M[:3, 3], M[:3, axis]
    skipped = 0
    for i in range(S.shape[0] - 1, 0, -1):  # factor 0 stays: a map needs one
        w, v = S[i, :3], S[i, 3:]
        if (coef[i, COL_KIND] != KIND_REVOLUTE or not np.isfinite(coef[i, [COL_MULT, COL_OFFSET]]).all()
                or np.linalg.norm(v + np.cross(w, p)) > FIXED_TAIL_TOLERANCE
                or np.linalg.norm(np.cross(w, a)) > FIXED_TAIL_TOLERANCE):
            break
        skipped += 1
    return skipped


def free_head(chain) -> int:
    """1 if the world-aligned Jacobian's singular values (the measures of a map) may be computed with
    factor 0 at θ = 0, else 0: its variable drives no other factor (a mimic coupling would move them
    too), with a finite coupling, and at least one more factor follows.

    T = e^{ξ_0 θ_0} T' moves the whole arm rigidly: the world-aligned column (ω; v − t × ω) of every
    joint is that of T' rotated by e^{ξ_0 θ_0}'s R (revolute, helical; the identity for prismatic), so
    J(θ) = diag(R, R) J(θ with θ_0 = 0), and with the tip rows scaled by one L the task Jacobian's
    singular values do not depend on θ_0 (tests/test_workspace_kernels.py checks it with Pinocchio)."""
    from urdfkin.kernels.packing import COL_MULT, COL_OFFSET

    coef = chain.packed
    index = np.asarray(chain.coupling.variable_index)
    return int(len(index) > 1 and not np.any(index[1:] == index[0])
               and bool(np.isfinite(coef[0, [COL_MULT, COL_OFFSET]]).all()))


def drawn_variables(chain, factors: int) -> np.ndarray:
    """The variables (int64, increasing) that the first ``factors`` factors of ``chain`` read."""
    return np.unique(np.asarray(chain.coupling.variable_index[:factors], dtype=np.int64))
