"""Motion control (tutorial §7): joint-space and Cartesian proportional control, straight-line paths.

Joint space:  q_{t+1} = q_t + K_p (q_d − q_t)                       (Fig. 7.1: straight in q, curved for the tool)
Cartesian:    q_{t+1} = q_t + K_p J(q_t)⁻¹ (ξ_d − ξ(q_t))            (Eq. 7.2; Fig. 7.3: straight for the tool)

J⁻¹ is the pseudo-inverse J† by default (it is J⁻¹ whenever J is square and invertible) or the damped
inverse Jᵀ(JJᵀ + λ²I)⁻¹. The Cartesian error ξ_d − ξ(q) and its J, by target kind:
    "planar"   (x_d − x, y_d − y, wrap(θ_d − θ)) with the 3 × n planar Jacobian of Eq. 7.1
               (rows v_x, v_y, ω_z of the world-aligned Jacobian);
    "position" p_d − p with the linear rows of the world-aligned Jacobian;
    "planar_position" (x_d − x, y_d − y) with the rows v_x, v_y (2 × n; §8.3);
    "pose"     (log(R_d Rᵀ), p_d − p): rotation vector and position error, both in base axes, with the
               world-aligned Jacobian, so the tool origin heads straight for p_d.
Every function returns a :class:`Trajectory` of q and of the tool pose T_base_tip at each step. Joint
limits are not enforced (the tutorial's controllers ignore them); ``within_limits`` reports them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from urdfkin.lie import so3
from urdfkin.errors import InvalidInputError
from urdfkin.ik.iterative import wrap_angle
from urdfkin.ik.targets import check_targets, embed, planar_pose

SOLVERS = ("pinv", "dls")
JOINT_GAIN = 0.1  # K_p of joint-space control, per step
CARTESIAN_GAIN = 0.1  # K_p of Cartesian control toward a fixed goal, per step
PATH_GAIN = 1.0  # K_p while tracking the moving setpoint of a straight-line path
TOLERANCE = 1e-6  # stop when the error (rad / m, max-norm) is below this
MAX_STEPS = 2000
STEPS_PER_SEGMENT = 50
SETTLE_STEPS = 20  # steps on the last waypoint after the path, to close the tracking lag
DAMPING = 0.01  # λ of the damped inverse
PINV_RCOND = 1e-10


@dataclass
class Trajectory:
    """q (T + 1, n) and tool poses (T + 1, 4, 4) from the start; converged: the last error met the tolerance.

    setpoints: Cartesian paths only (else None): (T + 1, 4, 4), the target each step chased as a 4×4
    transform for every kind (urdfkin.ik.targets.embed): a "position" setpoint is a pure translation,
    a "planar" one (x, y, θ) is Rz(θ) with translation (x, y, 0) (read it back with targets.planar_pose)."""

    q: np.ndarray
    poses: np.ndarray
    within_limits: np.ndarray
    converged: bool
    setpoints: np.ndarray | None = None


def _check_gain(gain) -> float:
    if not (np.isfinite(gain) and 0.0 < gain <= 1.0):
        raise InvalidInputError(f"gain: K_p must lie in (0, 1], got {gain!r}")
    return float(gain)


def _trajectory(chain, qs, converged, setpoints=None) -> Trajectory:
    q = np.array(qs)
    return Trajectory(q, chain.fk(q), chain.within_limits(q), bool(converged), setpoints)


def _joint_error(chain, qd, q) -> np.ndarray:
    """q_d − q (n,), wrapped into [−π, π) for continuous joints (they take the short way round)."""
    d = qd - q
    return np.where(chain.continuous, wrap_angle(d), d)


def joint_control(chain, q_start, q_goal, *, gain: float = JOINT_GAIN, tolerance: float = TOLERANCE,
                  max_steps: int = MAX_STEPS) -> Trajectory:
    """q_{t+1} = q_t + K_p (q_d − q_t) from q_start (n,) until max|q_d − q| ≤ tolerance or max_steps.

    For continuous joints q_d − q is wrapped into [−π, π): they turn the short way (and q is not
    wrapped, so the trajectory stays continuous; it ends at q_d up to a multiple of 2π)."""
    gain = _check_gain(gain)
    q = chain.check_q(q_start).astype(float).reshape(chain.n)
    qd = chain.check_q(q_goal).astype(float).reshape(chain.n)
    qs = [q.copy()]
    for _ in range(int(max_steps)):
        if np.max(np.abs(_joint_error(chain, qd, q))) <= tolerance:
            break
        q = q + gain * _joint_error(chain, qd, q)
        qs.append(q.copy())
    return _trajectory(chain, qs, np.max(np.abs(_joint_error(chain, qd, q))) <= tolerance)


def joint_path(chain, q_start, waypoints, **kwargs) -> Trajectory:
    """:func:`joint_control` through joint-space waypoints (K, n) in turn; the pieces joined end to end."""
    wps = chain.check_q(waypoints).reshape(-1, chain.n)
    qs, ok = [chain.check_q(q_start).astype(float).reshape(chain.n)], True
    for wp in wps:
        piece = joint_control(chain, qs[-1], wp, **kwargs)
        qs.extend(piece.q[1:])
        ok = piece.converged
    return _trajectory(chain, qs, ok)


def cartesian_error(chain, kind: str, T_d, q):
    """(ξ_d − ξ(q) (k,), J (k, n)) for one target T_d (4, 4) embedded as in urdfkin.ik.targets."""
    T = chain.fk(q)
    Jw = chain.jacobian(q, "world_aligned")
    if kind == "planar":
        d = planar_pose(T_d) - planar_pose(T)
        return np.array([d[0], d[1], wrap_angle(d[2])]), Jw[[3, 4, 2], :]
    if kind == "position":
        return T_d[:3, 3] - T[:3, 3], Jw[3:, :]
    if kind == "planar_position":
        return T_d[:2, 3] - T[:2, 3], Jw[3:5, :]
    w = so3.log(T_d[:3, :3] @ T[:3, :3].T)
    return np.concatenate([w, T_d[:3, 3] - T[:3, 3]]), Jw


def inverse_step(J, e, solver: str = "pinv", damping: float = DAMPING) -> np.ndarray:
    """J⁻¹ e as the pseudo-inverse J† e ("pinv") or the damped Jᵀ(JJᵀ + λ²I)⁻¹ e ("dls")."""
    if solver == "pinv":
        return np.linalg.pinv(J, rcond=PINV_RCOND) @ e
    if solver == "dls":
        return J.T @ np.linalg.solve(J @ J.T + damping**2 * np.eye(J.shape[0]), e)
    raise InvalidInputError(f"solver: must be one of {', '.join(SOLVERS)}, got {solver!r}")


def cartesian_control(chain, q_start, target, *, kind: str = "pose", gain: float = CARTESIAN_GAIN,
                      solver: str = "pinv", damping: float = DAMPING, tolerance: float = TOLERANCE,
                      max_steps: int = MAX_STEPS) -> Trajectory:
    """q_{t+1} = q_t + K_p J⁻¹(ξ_d − ξ(q_t)) toward one fixed target of ``kind`` until the error's
    max-norm is ≤ tolerance or max_steps."""
    gain = _check_gain(gain)
    T_d = check_targets(chain, target, kind)[0]
    if len(T_d) != 1:
        raise InvalidInputError("target: cartesian_control takes one target; use cartesian_path for waypoints")
    q = chain.check_q(q_start).astype(float).reshape(chain.n)
    qs = [q.copy()]
    e, J = cartesian_error(chain, kind, T_d[0], q)
    for _ in range(int(max_steps)):
        if np.max(np.abs(e)) <= tolerance:
            break
        q = q + gain * inverse_step(J, e, solver, damping)
        qs.append(q.copy())
        e, J = cartesian_error(chain, kind, T_d[0], q)
    return _trajectory(chain, qs, np.max(np.abs(e)) <= tolerance)


def _interpolate(kind: str, a, b, s: float) -> np.ndarray:
    """The point at fraction s of the straight segment a → b (4, 4): positions linear, rotations on the
    geodesic R_a exp(s log(R_aᵀ R_b)) (planar: θ linear along the wrapped difference)."""
    out = np.eye(4)
    out[:3, 3] = (1 - s) * a[:3, 3] + s * b[:3, 3]
    if kind in ("position", "planar_position"):
        return out
    out[:3, :3] = a[:3, :3] @ so3.exp(s * so3.log(a[:3, :3].T @ b[:3, :3]))
    return out


def cartesian_path(chain, q_start, waypoints, *, kind: str = "pose", steps_per_segment: int = STEPS_PER_SEGMENT,
                   gain: float = PATH_GAIN, solver: str = "pinv", damping: float = DAMPING,
                   settle_steps: int = SETTLE_STEPS) -> Trajectory:
    """Straight lines from the tool's start through each waypoint of ``kind`` in turn ((K, 4, 4) poses,
    (K, 3) positions or planar poses): the setpoint ξ_d slides along each segment in
    ``steps_per_segment`` steps and q_{t+1} = q_t + K_p J⁻¹(ξ_d(t+1) − ξ(q_t)) tracks it; then
    ``settle_steps`` more steps on the last waypoint (the tracking lags the moving setpoint by a
    little; these steps close that gap). ``setpoints`` holds ξ_d per step (4, 4 form)."""
    gain = _check_gain(gain)
    if int(steps_per_segment) < 1:
        raise InvalidInputError(f"steps_per_segment: must be a positive integer, got {steps_per_segment!r}")
    wps = check_targets(chain, waypoints, kind)[0]
    q = chain.check_q(q_start).astype(float).reshape(chain.n)
    T0 = chain.fk(q)
    start = {"pose": T0, "position": embed("position", T0[:3, 3]), "planar": embed("planar", planar_pose(T0)),
             "planar_position": embed("planar_position", T0[:2, 3])}[kind]
    qs, setpoints = [q.copy()], [start]
    prev = start
    for wp in wps:
        for i in range(1, int(steps_per_segment) + 1):
            sp = _interpolate(kind, prev, wp, i / int(steps_per_segment))
            e, J = cartesian_error(chain, kind, sp, q)
            q = q + gain * inverse_step(J, e, solver, damping)
            qs.append(q.copy())
            setpoints.append(sp)
        prev = wp
    for _ in range(int(settle_steps)):
        e, J = cartesian_error(chain, kind, prev, q)
        q = q + gain * inverse_step(J, e, solver, damping)
        qs.append(q.copy())
        setpoints.append(prev)
    e, _ = cartesian_error(chain, kind, prev, q)
    return _trajectory(chain, qs, np.max(np.abs(e)) <= TOLERANCE, np.array(setpoints))
