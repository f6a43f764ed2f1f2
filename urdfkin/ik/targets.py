"""IK targets: validation, and their embedding as 4×4 transforms that the solvers share.

Four kinds of target (name the kind; a (3,) array could be a position or a planar pose):
    "pose"      T_base_tip desired, (4, 4) or (N, 4, 4); error from the SE(3) log.
    "position"  tip origin p_d in base coordinates, (3,) or (N, 3), meters.
    "planar"    (x, y, θ) of the tip in the base xy-plane, (3,) or (N, 3), for planar chains whose joints
                all turn about ±z (or slide within the plane) and whose tool z-axis is base +z.
    "planar_position"  (x, y) of the tip in the base xy-plane, (2,) or (N, 2), meters, for planar chains:
                the tutorial's 2-D position target p_d ∈ R² of §8.3 (Eq. 8.4), whose Jacobian is 2 × n
                (2 × 2 for the 2-link arm, so Newton's Eq. 8.7 applies).
Every kind is carried as a (N, 4, 4) transform: a position as a pure translation, a planar pose as the
rotation Rz(θ) with translation (x, y, 0), a planar position as the translation (x, y, 0); the residual
functions read back only what the kind fixes.
"""

from __future__ import annotations

import math

import numpy as np

from urdfkin import backends
from urdfkin.lie import se3, so3
from urdfkin.lie._arrays import as_float_array
from urdfkin.errors import InvalidInputError

_F64 = np.dtype(np.float64)
KINDS = ("pose", "position", "planar", "planar_position")
PLANAR_KINDS = ("planar", "planar_position")  # kinds that need a planar chain
TARGET_SHAPES = {"pose": (4, 4), "position": (3,), "planar": (3,), "planar_position": (2,)}

# A target rotation must be orthonormal with det +1 within this (max |R Rᵀ − I|, |det R − 1|); it is
# then replaced by the nearest rotation (SVD), so that poses printed to 6 decimals are accepted and
# still solvable to the 1e-6 rad tolerance. Solving and the reported rotation error then refer to that
# projection (documented in urdfkin.ik.solve), not to the matrix as given.
RIGID_TOLERANCE = 1e-5
EXACT_ROTATION = 1e-13  # below this max |R Rᵀ − I| a rotation is used as given

# A chain is planar when its joint axes and tool z-axis are within this of base ±z / +z.
PLANAR_TOLERANCE = 1e-9


def is_planar(chain, tol: float = PLANAR_TOLERANCE) -> bool:
    """Whether the chain moves in the base xy-plane: revolute axes ±z, prismatic directions in the
    plane, and the tool's z-axis along base +z at rest (so the tool angle θ is well defined)."""
    S = chain.screw_axes
    revolute = np.linalg.norm(S[:, :3], axis=1) > 0.5
    ok_rev = np.all(np.abs(S[revolute][:, :2]) <= tol) and np.all(np.abs(S[revolute][:, 5]) <= tol)
    ok_pri = np.all(np.abs(S[~revolute][:, 5]) <= tol)
    return bool(ok_rev and ok_pri and abs(chain.home[2, 2] - 1.0) <= tol)


def planar_pose(T) -> np.ndarray:
    """(x, y, θ) (..., 3) of transforms (..., 4, 4) that rotate about z: θ = atan2(R_10, R_00)."""
    T = np.asarray(T, dtype=float)
    return np.stack([T[..., 0, 3], T[..., 1, 3], np.arctan2(T[..., 1, 0], T[..., 0, 0])], axis=-1)


def embed(kind: str, values) -> np.ndarray:
    """Targets of ``kind`` (already validated) → (..., 4, 4) transforms (see the module docstring)."""
    if kind == "pose":
        return np.array(values, dtype=float)
    v = np.asarray(values, dtype=float)
    if kind == "position":
        return se3.translation(v)
    if kind == "planar_position":
        return se3.translation(np.concatenate([v[..., :2], np.zeros(v.shape[:-1] + (1,))], axis=-1))
    R = so3.rotation_about("z", v[..., 2])
    return se3.from_rotation_translation(R, np.concatenate([v[..., :2], np.zeros(v.shape[:-1] + (1,))], axis=-1))


def _entries(batch) -> np.ndarray:
    """The 16 entries of poses (N, 4, 4) as rows (16, N) of a view (row-major: entry 4 i + j is
    T[:, i, j]); a contiguous copy would cost more than the checks below save by it."""
    return batch.reshape(len(batch), 16).T


def _det3(e) -> np.ndarray:
    """det R (N,) of the rotation blocks of poses given as entries e (16, N), by cofactors (np.linalg.det
    pays a LAPACK call per matrix)."""
    return (e[0] * (e[5] * e[10] - e[6] * e[9]) - e[1] * (e[4] * e[10] - e[6] * e[8])
            + e[2] * (e[4] * e[9] - e[5] * e[8]))


def _orthonormality_gap(e) -> np.ndarray:
    """max |R Rᵀ − I| (N,) of the rotation blocks of poses given as entries e (16, N): the six distinct
    entries of R Rᵀ as row dot products (R Rᵀ is symmetric)."""
    def dot(a, b):
        return e[a] * e[b] + e[a + 1] * e[b + 1] + e[a + 2] * e[b + 2]

    gap = np.abs(dot(0, 0) - 1.0)
    for g in (dot(4, 4) - 1.0, dot(8, 8) - 1.0, dot(0, 4), dot(0, 8), dot(4, 8)):
        np.maximum(gap, np.abs(g), out=gap)
    return gap


def _checked_pose(entries: list) -> np.ndarray:
    """check_targets's pose checks and projection for one finite pose given as its 16 entries (row by
    row, Python floats) → a fresh (1, 4, 4): the same formulas as the batch form on Python floats (on
    arrays of one pose, the ~30 numpy calls of the batch form cost ~100 µs)."""
    (r00, r01, r02, _, r10, r11, r12, _, r20, r21, r22, _, l0, l1, l2, l3) = entries
    dev = max(abs(r00 * r00 + r01 * r01 + r02 * r02 - 1.0), abs(r10 * r10 + r11 * r11 + r12 * r12 - 1.0),
              abs(r20 * r20 + r21 * r21 + r22 * r22 - 1.0), abs(r00 * r10 + r01 * r11 + r02 * r12),
              abs(r00 * r20 + r01 * r21 + r02 * r22), abs(r10 * r20 + r11 * r21 + r12 * r22))
    det = (r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20) + r02 * (r10 * r21 - r11 * r20))
    if dev > RIGID_TOLERANCE or abs(det - 1.0) > RIGID_TOLERANCE:
        raise _not_a_rotation(0, dev, np.array(entries).reshape(4, 4)[:3, :3])
    if max(abs(l0), abs(l1), abs(l2), abs(l3 - 1.0)) > RIGID_TOLERANCE:
        raise _not_rigid_last_row(0)
    batch = np.array(entries[:12] + [0.0, 0.0, 0.0, 1.0]).reshape(1, 4, 4)
    if dev > EXACT_ROTATION:
        U, _, Vt = np.linalg.svd(batch[0, :3, :3])
        batch[0, :3, :3] = U @ Vt
    return batch


def _not_a_rotation(i: int, gap: float, R) -> InvalidInputError:
    """The error for target i whose rotation block R (3, 3) is not a rotation (gap: max |R Rᵀ − I|)."""
    return InvalidInputError(f"target: rotation block of target {i} is not a rotation (orthonormal, det +1): "
                             f"max |R Rᵀ − I| = {gap:.3g}, det = {np.linalg.det(R):.6g} (at most {RIGID_TOLERANCE:g} "
                             "is accepted: give the entries to 6 decimals or more, e.g. from `urdfkin fk --json`)")


def _not_rigid_last_row(i: int) -> InvalidInputError:
    return InvalidInputError(f"target: last row of target {i} is not (0, 0, 0, 1)")


def check_kind(kind) -> str:
    if kind not in KINDS:
        raise InvalidInputError(f"kind: must be one of {', '.join(KINDS)}, got {kind!r}")
    return kind


COMPILED_CHECKS = 64
"""Pose batches from this size are checked by the compiled kernel (backend "auto"): below it numpy's ~30
calls cost less than numba's dispatch and the first load of the kernel."""


def _deviations(batch, compiled: bool):
    """(max |R Rᵀ − I|, |det R − 1|, max |last row − (0, 0, 0, 1)|), each (N,), of finite poses (N, 4, 4)."""
    if compiled:
        from urdfkin.kernels.pose_checks import pose_deviations

        dev = np.empty((len(batch), 3))
        pose_deviations(np.ascontiguousarray(batch, dtype=float), dev)
        return dev[:, 0], dev[:, 1], dev[:, 2]
    e = _entries(batch)
    last = np.abs(e[15] - 1.0)
    for r in (12, 13, 14):
        np.maximum(last, np.abs(e[r]), out=last)
    return _orthonormality_gap(e), np.abs(_det3(e) - 1.0), last


def _checked_poses(batch, backend, default: str):
    """check_targets's pose checks and projection for a batch (N, 4, 4) of finite poses: a fresh copy,
    rotations not exactly orthonormal replaced by the nearest rotation, last rows exactly (0, 0, 0, 1)."""
    compiled = backends.resolve(backend, default, compiled_pays=len(batch) >= COMPILED_CHECKS) == backends.COMPILED
    gap, det_error, last = _deviations(batch, compiled)
    bad = (gap > RIGID_TOLERANCE) | (det_error > RIGID_TOLERANCE)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise _not_a_rotation(i, gap[i], batch[i, :3, :3])
    far = last > RIGID_TOLERANCE
    if far.any():
        raise _not_rigid_last_row(int(np.flatnonzero(far)[0]))
    batch = np.array(batch)
    fix = gap > EXACT_ROTATION
    if fix.any():
        U, _, Vt = np.linalg.svd(batch[fix, :3, :3])
        batch[fix, :3, :3] = U @ Vt  # the nearest rotation (det stays +1: det R ≈ 1 was checked)
    batch[:, 3, :] = (0.0, 0.0, 0.0, 1.0)
    return batch


def check_targets(chain, target, kind: str, backend: str | None = None) -> tuple[np.ndarray, bool]:
    """Validate ``target`` for ``kind`` → (T_d (N, 4, 4), single) where single means one target was given.

    backend (None: the chain's; urdfkin.backends): "compiled" or "auto" checks batches of COMPILED_CHECKS
    poses or more by :func:`urdfkin.kernels.pose_checks.pose_deviations`, the same formulas in one pass.

    Raises InvalidInputError (a ValueError) naming the problem: wrong shape, NaN or inf, a rotation that
    is not orthonormal, a planar target for a chain that is not planar.
    """
    if kind == "pose" and type(target) is np.ndarray and target.dtype == _F64 and target.shape == (4, 4):
        entries = target.ravel().tolist()  # one pose as a float64 array, the common case: no conversion
        if all(map(math.isfinite, entries)):
            return _checked_pose(entries), True
    check_kind(kind)
    trailing = TARGET_SHAPES[kind]
    shape_txt = "a 4×4 pose or (N, 4, 4) poses" if kind == "pose" else f"({trailing[0]},) or (N, {trailing[0]})"
    try:
        a = as_float_array(target, trailing, "target")
    except InvalidInputError:
        got = np.shape(target) if not isinstance(target, str) else "a string"
        raise InvalidInputError(f"target: expected {shape_txt} for kind={kind!r}, got {got}") from None
    if a.ndim not in (len(trailing), len(trailing) + 1):
        raise InvalidInputError(f"target: expected {shape_txt} for kind={kind!r}, got shape {a.shape}")
    single = a.ndim == len(trailing)
    batch = a.reshape((-1,) + trailing)
    if batch.shape[0] == 0:
        raise InvalidInputError("target: empty batch")
    if not np.isfinite(batch).all():  # the whole batch at once; the culprit's index only on failure
        finite = np.all(np.isfinite(batch.reshape(batch.shape[0], -1)), axis=1)
        raise InvalidInputError(f"target: contains NaN or inf (target {int(np.flatnonzero(~finite)[0])})")
    if kind == "pose" and len(batch) == 1:
        batch = _checked_pose(batch.ravel().tolist())
    elif kind == "pose":
        batch = _checked_poses(batch, backend, chain.backend)
    if kind in PLANAR_KINDS and not is_planar(chain):
        raise InvalidInputError(
            f"target: kind={kind!r} needs a chain moving in the base xy-plane (joint axes ±z, tool z along +z); "
            f"{chain.name} is not planar: give a 'pose' or 'position' target"
        )
    return (batch if kind == "pose" else embed(kind, batch)), single  # a pose batch is a fresh copy already


def check_q0(chain, q0, count: int, name: str = "q0") -> np.ndarray:
    """q0 given as None, (n,) or (count, n) → (count, n). None: the middle of the limits (0 where unbounded)."""
    if q0 is None:  # on Python floats: numpy's calls on (n,) arrays cost ~10 µs, more than a one-target solve
        mid = [0.5 * (lo + up) if math.isfinite(lo) and math.isfinite(up) else 0.0
               for lo, up in zip(chain.lower.tolist(), chain.upper.tolist())]
        return np.array([mid]).repeat(count, 0)  # a copy per row (np.broadcast_to(...).copy() costs ~6× more)
    try:
        q = chain.check_q(q0)
    except InvalidInputError as exc:
        raise InvalidInputError(str(exc).replace("q:", f"{name}:", 1)) from None
    if q.ndim == 1:
        return q[None].repeat(count, 0)
    if q.shape != (count, chain.n):
        raise InvalidInputError(f"{name}: expected ({chain.n},) or ({count}, {chain.n}), got {q.shape}")
    return np.array(q)
