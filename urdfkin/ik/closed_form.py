"""Closed-form IK of planar 2R and 3R arms (tutorial §8.2, Eq. 8.2–8.3 as corrected in errata.md).

Two links l1, l2 from the origin reach (x, y) at relative elbow angle b and link-1 direction a:

    b = ±2 atan( sqrt( ((l1 + l2)² − r²) / (r² − (l1 − l2)²) ) ),   r² = x² + y²
    a = atan2(y, x) − atan2(l2 sin b, l1 + l2 cos b)

For l1 = l2 = L the first line is the errata's Eq. 8.2, θ2 = ±2 atan( sqrt( (2L)²/(x² + y²) − 1 ) ), and
the second is Eq. 8.3 without its −π/2. That −π/2 belongs to arms whose link 1 points along +y at rest:
here the rest directions are read from the chain (φ1 of link 1, φ2 of link 2, and the sign of each
joint axis, ±z), and joint angles are measured from rest: θ1 = a − φ1, θ2 = b − (φ2 − φ1).

A 3R arm with a tool pose (x, y, θ) first backs off from the tool to the joint-3 axis (§8.2, x_d = x'_d
+ 2.5 sin β ... for the tutorial arm), solves the 2R problem for that point, then θ3 = θ − θ1 − θ2 − θ_tool(0).
Each elbow sign gives one solution; at the edge of the workspace the two coincide (one solution).

The degenerate origin: when l1 = l2 and the point (the 2R tool, or the 3R wrist on the joint-3 axis)
lies on the joint-1 axis (r ≤ the position tolerance), b = π folds link 2 back onto link 1 and *every* a
is a solution: the solution set is infinite (a circle of θ1). One member is returned: for a 2R "planar"
target the θ1 that gives the tool angle θ; otherwise (2R "position", 3R "planar", where θ3 absorbs the
tool angle) the θ1 of q0. The message says "infinitely many solutions".
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from urdfkin.constants import LIMIT_SLACK
from urdfkin.errors import InvalidInputError
from urdfkin.lie.screws import axis_point
from urdfkin.ik.iterative import wrap_angle
from urdfkin.ik.targets import is_planar, planar_pose
from urdfkin.wording import counted

MAX_SOLUTIONS = 2
# Two solutions closer than this (radians, max over joints) are the same solution.
SAME_SOLUTION = 1e-9
# Links whose lengths differ by less than this (relative) are equal: the origin is then reachable with
# θ1 free. A point within DEGENERATE_RADIUS (m; plus the position tolerance) of it counts as on it.
EQUAL_LINKS = 1e-12
DEGENERATE_RADIUS = 1e-12
INFINITE_MESSAGE = (
    "closed form: infinitely many solutions (equal links and the point on the joint-1 axis: θ1 is free; "
    "one is returned)"
)


def degenerate_origin(x, y, l1: float, l2: float, tol: float = 0.0):
    """(...) bool: the point (x, y) [m] lies on the joint-1 axis of an arm with equal links, where θ1 is
    free and the solutions form a circle (see the module docstring)."""
    r = np.hypot(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    equal = abs(l1 - l2) <= EQUAL_LINKS * max(l1, l2)
    return equal & (r <= tol + DEGENERATE_RADIUS)


def two_link(x, y, l1: float, l2: float, tol: float = 0.0, direction=None):
    """Both elbow solutions of a 2-link arm at the origin whose links lie along +x at rest (Eq. 8.1).

    Args: target x, y (...) [m]; link lengths l1, l2 > 0; tol [m] of slack at the workspace edges;
    direction (...) [rad]: the link-1 angle θ1 to use where the point is the degenerate origin (l1 = l2,
    r ≤ tol: :func:`degenerate_origin`), where every θ1 solves it with θ2 = π (default 0 there).
    Returns (theta (..., 2, 2) with [..., k, :] = (θ1, θ2) for elbow sign k = +, −; reachable (...) bool;
    why (...) str: "" when reachable, else "beyond l1 + l2 = ..." or "inside |l1 − l2| = ..."). Angles
    wrapped into [−π, π); unreachable entries are NaN. At the degenerate origin both rows hold the one
    returned member (θ1 = direction, θ2 = π) of the infinite solution set.
    """
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    r2 = x * x + y * y
    r = np.sqrt(r2)
    outer, inner = l1 + l2, abs(l1 - l2)
    too_far = r > outer + tol
    too_near = r < inner - tol
    num = np.maximum(outer**2 - r2, 0.0)
    den = r2 - inner**2
    half = np.where(den > 0, np.arctan(np.sqrt(num / np.where(den > 0, den, 1.0))), np.pi / 2)
    b = np.stack([2 * half, -2 * half], axis=-1)  # elbow +, −
    a = np.arctan2(y, x)[..., None] - np.arctan2(l2 * np.sin(b), l1 + l2 * np.cos(b))
    free = degenerate_origin(x, y, l1, l2, tol)
    if np.any(free):  # θ1 is free: the given direction, θ2 = π for both elbows (one member of a circle)
        d = np.broadcast_to(np.zeros(x.shape) if direction is None else np.asarray(direction, dtype=float), x.shape)
        a = np.where(free[..., None], d[..., None], a)
        b = np.where(free[..., None], np.pi, b)
    theta = wrap_angle(np.stack([a, b], axis=-1))
    reachable = ~(too_far | too_near)
    theta = np.where(reachable[..., None, None], theta, np.nan)
    why = np.where(
        too_far,
        f"the point is beyond the reach l1 + l2 = {outer:.6g} m",
        np.where(too_near, f"the point is inside the inner radius |l1 − l2| = {inner:.6g} m", ""),
    )
    return theta, reachable, why


@dataclass(frozen=True)
class PlanarArm:
    """Geometry of a planar 2R/3R chain read from its screw axes and home pose (all in the base xy-plane)."""

    origin: np.ndarray  # (2,) joint-1 axis point
    lengths: tuple  # (l1, l2): joint 1 → joint 2, joint 2 → joint 3 (3R) or tool (2R)
    rest: tuple  # (φ1, φ2): directions of those two links at rest [rad]
    signs: np.ndarray  # (n,) +1 for a +z axis, −1 for −z
    tool_offset: np.ndarray  # (2,) 3R: tool origin − joint-3 axis point at rest
    tool_angle: float  # θ of the tool at rest [rad]
    n: int


def planar_arm(chain) -> PlanarArm:
    """The geometry of a planar 2R or 3R chain, or InvalidInputError saying why it is not one."""
    if not (chain.n in (2, 3) and chain.m == chain.n and chain.joint_types == "R" * chain.n and is_planar(chain)):
        raise InvalidInputError(
            f"method 'closed_form': needs a planar 2R or 3R chain (revolute joints about ±z); "
            f"{chain.name} has {counted(chain.n, 'joint')} {chain.joint_types!r}: use an iterative method"
        )
    pts = [axis_point(xi)[:2] for xi in chain.screw_axes] + [chain.home[:2, 3]]
    d1, d2 = pts[1] - pts[0], pts[2] - pts[1]
    return PlanarArm(
        origin=pts[0],
        lengths=(float(np.linalg.norm(d1)), float(np.linalg.norm(d2))),
        rest=(float(np.arctan2(d1[1], d1[0])), float(np.arctan2(d2[1], d2[0]))),
        signs=np.sign(chain.screw_axes[:, 2]),
        tool_offset=(pts[3] - pts[2]) if chain.n == 3 else np.zeros(2),
        tool_angle=float(np.arctan2(chain.home[1, 0], chain.home[0, 0])),
        n=chain.n,
    )


def planar_solutions(arm: PlanarArm, x, y, theta=None, tol: float = 0.0, q1=None):
    """All solutions (..., 2, n) for tool (x, y) [2R] or tool pose (x, y, θ) [3R]; plus reachable, why,
    and free (...) bool: the point is the degenerate origin (module docstring), where the solutions are
    infinitely many and the one returned has θ1 from the tool angle θ (2R, θ given) or θ1 = q1 (default 0)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    phi1, phi2 = arm.rest
    q1 = np.zeros(np.shape(x)) if q1 is None else np.asarray(q1, dtype=float)
    if arm.n == 3:
        turn = np.asarray(theta, dtype=float) - arm.tool_angle  # total joint rotation s·q summed
        c, s = np.cos(turn), np.sin(turn)
        ox, oy = arm.tool_offset
        x, y = x - (c * ox - s * oy), y - (s * ox + c * oy)  # back off to the joint-3 axis
        direction = phi1 + arm.signs[0] * q1
    elif theta is not None:  # 2R tool angle θ = tool_angle + a + b − φ2 with b = π at the origin
        direction = np.asarray(theta, dtype=float) - arm.tool_angle + phi2 - np.pi
    else:
        direction = phi1 + arm.signs[0] * q1
    xl, yl = x - arm.origin[0], y - arm.origin[1]
    ab, reachable, why = two_link(xl, yl, *arm.lengths, tol=tol, direction=direction)
    free = degenerate_origin(xl, yl, *arm.lengths, tol)
    t1 = (ab[..., 0] - phi1) * arm.signs[0]
    t2 = (ab[..., 1] - (phi2 - phi1)) * arm.signs[1]
    cols = [t1, t2]
    if arm.n == 3:
        cols.append((turn[..., None] - arm.signs[0] * t1 - arm.signs[1] * t2) * arm.signs[2])
    return wrap_angle(np.stack(cols, axis=-1)), reachable, why, free


def into_limits(chain, q, q0):
    """Shift each angle by multiples of 2π to lie within the limits, nearest q0 among the choices; one
    still outside by at most constants.LIMIT_SLACK is put on the limit."""
    k = np.round((q0 - q) / (2 * np.pi))
    best = q + 2 * np.pi * k
    for shift in (0.0, -1.0, 1.0, -2.0, 2.0):
        cand = q + 2 * np.pi * (k + shift)
        inside = (cand >= chain.lower) & (cand <= chain.upper)
        best_inside = (best >= chain.lower) & (best <= chain.upper)
        best = np.where(inside & ~best_inside, cand, best)
    best = np.where((best < chain.lower) & (best >= chain.lower - LIMIT_SLACK), chain.lower, best)
    return np.where((best > chain.upper) & (best <= chain.upper + LIMIT_SLACK), chain.upper, best)


def solve_chain(chain, kind: str, T_d, Q0, position_tolerance: float, rotation_tolerance: float) -> dict:
    """urdfkin.ik.solve(method="closed_form") for targets T_d (N, 4, 4) of ``kind``: every solution.

    2R chains take "position" (z must lie in the arm's plane), "planar_position" (x, y) or "planar" targets
    (the angle must be the one the position forces); 3R chains take "planar" targets. q is the solution within the limits nearest
    q0 (solutions keep the elbow order +, −).
    """
    arm = planar_arm(chain)
    allowed = ("position", "planar_position", "planar") if arm.n == 2 else ("planar",)
    if kind not in allowed:
        raise InvalidInputError(
            f"method 'closed_form': a planar {arm.n}R arm takes {' or '.join(allowed)} targets, not {kind!r}"
            + (" (a position leaves a 3R arm infinitely many solutions)" if arm.n == 3 and kind == "position" else "")
        )
    N = len(T_d)
    xyt = planar_pose(T_d)
    theta = xyt[:, 2] if kind == "planar" else None  # a 2R "position" target fixes no tool angle
    sols, reachable, why, free = planar_solutions(arm, xyt[:, 0], xyt[:, 1], theta, tol=position_tolerance,
                                                  q1=Q0[:, 0])
    why = why.astype(object)
    sols = into_limits(chain, sols, Q0[:, None, :])
    same = np.all(np.abs(sols[:, 0] - sols[:, 1]) <= SAME_SOLUTION, axis=1)
    sols[same, 1] = np.nan
    flat = sols.reshape(N * MAX_SOLUTIONS, chain.n)
    rows_ok = np.all(np.isfinite(flat), axis=1)
    pe = np.full(N * MAX_SOLUTIONS, np.inf)
    re = np.full(N * MAX_SOLUTIONS, np.inf)
    if np.any(rows_ok):
        T = chain.fk(flat[rows_ok])
        Td = np.repeat(T_d, MAX_SOLUTIONS, axis=0)[rows_ok]
        if kind == "position":
            pe[rows_ok] = np.linalg.norm(Td[:, :3, 3] - T[:, :3, 3], axis=1)
            re[rows_ok] = 0.0
        elif kind == "planar_position":
            pe[rows_ok] = np.linalg.norm(Td[:, :2, 3] - T[:, :2, 3], axis=1)
            re[rows_ok] = 0.0
        else:
            d = planar_pose(Td) - planar_pose(T)
            pe[rows_ok] = np.linalg.norm(d[:, :2], axis=1)
            re[rows_ok] = np.abs(wrap_angle(d[:, 2]))
    meets = ((pe <= position_tolerance) & (re <= rotation_tolerance)).reshape(N, MAX_SOLUTIONS)
    if kind == "planar" and arm.n == 2:  # a 2R arm's tool angle follows from its position
        wrong_angle = reachable & ~np.any(meets, axis=1)
        why[wrong_angle] = "orientation unreachable: a 2R arm's tool angle is fixed by the position"
    if kind == "position":
        off_plane = np.abs(T_d[:, 2, 3] - chain.home[2, 3]) > position_tolerance
        why[off_plane] = f"the target is off the arm's plane z = {chain.home[2, 3]:.6g} m"
        meets &= ~off_plane[:, None]
    sols = np.where(meets[..., None], sols, np.nan)  # keep exact solutions only
    inside = meets & np.all((sols >= chain.lower) & (sols <= chain.upper), axis=-1)
    dist = np.where(inside, np.linalg.norm(sols - Q0[:, None, :], axis=-1), np.inf)
    pick = np.argmin(dist, axis=1)
    any_inside = np.any(inside, axis=1)
    pick = np.where(any_inside, pick, np.argmax(meets, axis=1))
    rows = np.arange(N)
    found = np.any(meets, axis=1)
    q = np.where(found[:, None], sols[rows, pick], Q0)
    pe2, re2 = pe.reshape(N, MAX_SOLUTIONS)[rows, pick], re.reshape(N, MAX_SOLUTIONS)[rows, pick]
    count = np.sum(meets, axis=1)
    reason = np.array(
        [
            (
                (INFINITE_MESSAGE if f else f"closed form: {c} solution{'s' if c != 1 else ''}")
                + ("" if ins else ", none within the joint limits")
            )
            if c else ("out of reach: " + str(w) if w else "no exact solution within the tolerances")
            for c, ins, w, f in zip(count, any_inside, why, free)
        ],
        dtype=object,
    )
    return {
        "q": q,
        "position_error": np.where(found, pe2, np.nan),
        "rotation_error": np.where(found, re2, np.nan),
        "iterations": np.zeros(N, dtype=int),
        "attempts": np.ones(N, dtype=int),
        "converged": found,
        "history": np.zeros((N, 0)),
        "solutions": sols,
        "reason": reason,
    }
