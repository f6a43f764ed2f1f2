"""The one packed representation of a chain that every kernel reads (plain numpy, no numba).

``pack`` returns a (m + 1, NCOEF) float64 array: row i < m describes exponential factor i, row m the
home pose. The exponential of a unit twist ξ = (ω, v) (tutorial App. B, Eq. B.3) is a polynomial in ξ^,
because with ‖ω‖ = 1, (ξ^)³ = −ξ^ + K where K = [[0, ω(ω·v)], [0, 0]]:

    revolute (‖ω‖ = 1):  exp(ξ^ θ) = I + sin θ ξ^ + (1 − cos θ) (ξ^)² + (θ − sin θ) K   (K = 0 at pitch 0)
    prismatic (ω = 0):   exp(ξ^ θ) = I + θ ξ^

so the constant matrices ξ^, (ξ^)² and K are packed once per chain and a factor costs one sine and one
versine. Column layout: the COL_* names; factor kinds: KIND_*.
"""

from __future__ import annotations

import numpy as np

from urdfkin.constants import ZERO_PITCH, ZERO_ROTATION

KIND_PRISMATIC, KIND_REVOLUTE, KIND_HELICAL = 0, 1, 2

COL_INDEX, COL_MULT, COL_OFFSET, COL_KIND = 0, 1, 2, 3  # θ_i = mult · q[index] + offset
COL_HAT = 4  # ξ^ rows 0..2, row-major 3×4 (12 values); row m: home M rows 0..2
COL_HAT2 = 16  # (ξ^)² rows 0..2 (12 values)
COL_PITCH = 28  # ω (ω·v) (3 values): the translation column of K
COL_TWIST = 31  # ξ = (ω, v) (6 values)
COL_LINK = 37  # link home pose rows 0..2 (12 values)
NCOEF = 49

FRAME_CODES = {"space": 0, "body": 1, "world_aligned": 2}
"""Jacobian frames as the kernels number them (space = Pinocchio WORLD, body = LOCAL,
world_aligned = LOCAL_WORLD_ALIGNED)."""


def pack(screw_axes, home, link_homes, variable_index, multiplier, offset) -> np.ndarray:
    """The chain's constants for the kernels, (m + 1, NCOEF) float64.

    screw_axes (m, 6) unit twists (ω, v) in the base frame at q = 0; home (4, 4) T_base_tip(0);
    link_homes (m, 4, 4) link frames at q = 0; the coupling θ_i = multiplier_i q[variable_index_i] + offset_i.
    """
    S = np.asarray(screw_axes, dtype=float)
    m = S.shape[0]
    coef = np.zeros((m + 1, NCOEF))
    for i in range(m):
        w, v = S[i, :3], S[i, 3:]
        hat = np.zeros((4, 4))
        hat[:3, :3] = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]]
        hat[:3, 3] = v
        pitch = float(w @ v)
        if np.linalg.norm(w) < ZERO_ROTATION:
            kind = KIND_PRISMATIC
        else:
            kind = KIND_HELICAL if abs(pitch) > ZERO_PITCH else KIND_REVOLUTE
        coef[i, COL_INDEX] = variable_index[i]
        coef[i, COL_MULT] = multiplier[i]
        coef[i, COL_OFFSET] = offset[i]
        coef[i, COL_KIND] = kind
        coef[i, COL_HAT:COL_HAT + 12] = hat[:3].ravel()
        coef[i, COL_HAT2:COL_HAT2 + 12] = (hat @ hat)[:3].ravel() if kind != KIND_PRISMATIC else 0.0
        coef[i, COL_PITCH:COL_PITCH + 3] = w * pitch if kind == KIND_HELICAL else 0.0
        coef[i, COL_TWIST:COL_TWIST + 6] = S[i]
        coef[i, COL_LINK:COL_LINK + 12] = np.asarray(link_homes[i], dtype=float)[:3].ravel()
    coef[m, COL_HAT:COL_HAT + 12] = np.asarray(home, dtype=float)[:3].ravel()
    return coef
