"""Compiled checks of pose targets (N, 4, 4): how far each is from a rigid transform, in one pass.

:func:`pose_deviations` computes, per pose, what :func:`urdfkin.ik.targets.check_targets` compares with its
tolerances, by the same formulas in the same order (no fastmath: the same bits as the numpy reference in
urdfkin.ik.targets, which tests/test_ik_inputs.py checks):

- gap = max |R Rᵀ − I| over the six distinct entries of R Rᵀ (row dot products),
- |det R − 1| by cofactors along the first row,
- max |last row − (0, 0, 0, 1)|,

and NaN in all three for a pose with a non-finite entry.
"""

from __future__ import annotations

import math

from urdfkin.kernels.jit import njit, prange, serial_and_parallel

__all__ = ["PARALLEL_MIN", "pose_deviations"]

PARALLEL_MIN = 4096
"""Batches smaller than this run on the calling thread (starting the thread pool costs ~10 µs; a pose ~10 ns)."""


def _deviations_driver(T, out):
    """out (N, 3) ← (gap, |det R − 1|, last-row deviation) of each pose T[i] (see the module docstring)."""
    for i in prange(T.shape[0]):
        finite = True
        for a in range(4):
            for b in range(4):
                finite = finite and math.isfinite(T[i, a, b])
        if not finite:
            out[i, 0] = out[i, 1] = out[i, 2] = math.nan
            continue
        r00, r01, r02, r10, r11, r12 = T[i, 0, 0], T[i, 0, 1], T[i, 0, 2], T[i, 1, 0], T[i, 1, 1], T[i, 1, 2]
        r20, r21, r22 = T[i, 2, 0], T[i, 2, 1], T[i, 2, 2]
        gap = max(abs(r00 * r00 + r01 * r01 + r02 * r02 - 1.0), abs(r10 * r10 + r11 * r11 + r12 * r12 - 1.0),
                  abs(r20 * r20 + r21 * r21 + r22 * r22 - 1.0), abs(r00 * r10 + r01 * r11 + r02 * r12),
                  abs(r00 * r20 + r01 * r21 + r02 * r22), abs(r10 * r20 + r11 * r21 + r12 * r22))
        det = r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20) + r02 * (r10 * r21 - r11 * r20)
        last = max(abs(T[i, 3, 0]), abs(T[i, 3, 1]), abs(T[i, 3, 2]), abs(T[i, 3, 3] - 1.0))
        out[i, 0], out[i, 1], out[i, 2] = gap, abs(det - 1.0), last


_deviations_serial, _deviations_parallel = serial_and_parallel(_deviations_driver)


def pose_deviations(T, out) -> None:
    """out (N, 3) float64 ← per pose of T (N, 4, 4) float64: max |R Rᵀ − I|, |det R − 1|, max |last row −
    (0, 0, 0, 1)| (NaN, NaN, NaN where the pose has a non-finite entry)."""
    (_deviations_parallel if len(T) >= PARALLEL_MIN else _deviations_serial)(T, out)
