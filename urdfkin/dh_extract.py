"""Chains → Denavit–Hartenberg tables (tutorial App. A), in both conventions: the inverse of :func:`urdfkin.from_dh`.

:func:`to_dh` works from the screw axes (the joint axes as lines in the base frame at q = 0, see
:mod:`urdfkin.geometry`), never from the URDF's link frames. The returned :class:`DHTable` satisfies

    from_dh(t.params, convention=t.convention, joint_types=t.joint_types, base=t.base, tool=t.tool).fk(q)
        == chain.fk(q)      for every q (same joint order, same signs of q)

Conventions, written once here (columns (θ, d, a, α) as ``from_dh`` takes them; q_j adds to θ_j for a
revolute joint, to d_j for a prismatic one):

- **z along the joint's positive axis.** DH frame z_j points along +ω (revolute) or +v (prismatic) of
  joint j, so q enters with a plus sign; a URDF axis "0 0 −1" shows up as a twist α of π, never as −q.
- **x along the common normal, a ≥ 0.** x_j points from axis j to axis j + 1 along their common
  normal, so every a is ≥ 0 (published tables with a < 0 have x reversed: (a, α) → (−a, −α), θ offsets
  shifted by π). Intersecting axes (a = 0): x_j = z_j × z_{j+1} normalised, so α ∈ (0, π).
- **Parallel axes** (common normal not unique): the normal through the previous DH origin on axis j,
  so that d_j = 0 where it is free (Craig's and Spong's rule). **Coincident axes**: a = 0, α = 0 or π,
  x kept (θ = 0), d = 0.
- **Prismatic joints** have a direction but no line; the line is placed to make a's vanish: on the
  next (or previous) axis when parallel to it, else through both neighbouring axes where possible,
  else through one, else through its link frame's origin.
- **Base.** DH frame 0 lies on axis 1 at the point nearest the base origin with x_0 the base x axis
  projected perpendicular to axis 1 (the base y axis if x is nearly along it), so ``base`` is the
  identity whenever joint 1 turns about the base z axis.
- **Tool.** The last DH frame is placed as near the tool frame as the convention allows (the tutorial:
  "link frame n is defined to be identical to the tool frame"). Standard: d_n reaches the tool origin's
  foot on axis n, x_n points from there to the tool origin (a_n its distance; the tool's x projected
  perpendicular to axis n if the origin is on the axis), α_n turns z_n towards the tool's z. Modified
  (no a_n, α_n): the foot of the tool origin on axis n, x_n the tool's x projected. ``tool`` is what
  remains (the identity for a tool frame DH can reach; a planar arm's tool length is its last a).
- The two conventions share frames 0 … n − 1 and every other number: standard rows are
  (θ_j, d_j, a_j, α_j), modified rows are (θ_j, d_j, a_{j−1}, α_{j−1}) with the first row's a, α = 0;
  ``base`` is the same for both.

Nearly parallel axes make DH ill-conditioned: their common normal lies ~offset/angle away, so d's
become huge and cancel. Such a pair (0 < angle < PARALLEL_TOL) is taken exactly or as parallel
(error ~angle × robot size) by an estimate of the two costs (the far normal's rounding ~2e-16 × its
distance); when a chain has such pairs, the tables built three ways (by the estimate, all exact, all
parallel) are compared on a few configurations and the best is kept; ``DHTable.notes`` and
``measured_error`` say which and how much. Float64 DH cannot do well on every such pair: ~1e-9 m for
axes 1e-8 rad apart with a 0.1 m offset on a 0.5 m arm (no example-robot-data chain comes near:
worst round trip 7e-13).

A mimic joint alone on the chain (its leader elsewhere: θ = ±q + b) is taken at q = 0 with its sign
folded into its axis; mimic joints that move together with one variable, multipliers other than ±1
and helical joints have no DH table: InvalidInputError.
"""

from __future__ import annotations

import numpy as np

from urdfkin.chain import Chain
from urdfkin.dh import A, ALPHA, D, THETA, _check_convention, dh_frames_at_rest
from urdfkin.dh_table import DHTable
from urdfkin.errors import InvalidInputError
from urdfkin.geometry import PARALLEL_TOL, AxisLine, axis_lines, cross3, has_mimic, is_parallel, robot_scale
from urdfkin.lie import se3

ROUNDING_PER_METRE = 2e-16
"""FK rounding a DH table costs per metre of |d| (measured ~1e-16 in float64 on pairs whose common
normal lies 1e4-1e6 m away; doubled): the price of taking a nearly parallel pair exactly, weighed
against ~angle × robot size, the error of calling it parallel."""

NOTE_ERROR = 1e-12
"""A table whose measured FK error (nearly parallel axes) exceeds this (m) says so in ``DHTable.notes``."""

ROUNDING_ANGLE = 1e-12
"""Directions closer than this (rad) differ by float rounding only: such a pair is taken by the cost
estimate alone (as parallel unless the lines nearly meet; FK error ≲ 1e-12 × robot size), unremarked."""

DECISION_SAMPLES = 8
"""Random configurations (with q = 0) on which the ways of taking nearly parallel pairs are compared."""

ZERO_REL = 1e-13
"""Table entries below this (radians, or this × robot size in metres) are written as exact zeros, and a
common normal that short counts as a = 0: moves FK by far less than 1e-10."""

MAX_PITCH = 1e-9
"""Largest |ω · v| (m/rad) of a revolute twist; a larger pitch is a helical joint, which DH cannot express."""

PROJECTION_MIN = 0.5
"""A base (tool) x axis whose projection perpendicular to the first (last) joint axis is shorter than
this is nearly along that axis; its y axis is projected instead (at least √3/2 long then)."""


def _signed_angle(a, b, axis) -> float:
    """Angle (rad, (−π, π]) turning unit a into unit b about unit ``axis`` (a, b ⊥ axis)."""
    return float(np.arctan2(cross3(a, b) @ axis, a @ b))


def _perpendicular(v, axis) -> np.ndarray:
    """v projected perpendicular to unit ``axis`` (not normalised)."""
    return v - (v @ axis) * axis


def _x_from_frame(R, axis) -> np.ndarray:
    """The frame's x axis (column 0 of R) projected perpendicular to ``axis``, else its y axis; unit."""
    for k in (0, 1):
        x = _perpendicular(R[:, k], axis)
        if np.linalg.norm(x) >= PROJECTION_MIN:
            return x / np.linalg.norm(x)
    raise AssertionError("unreachable: x or y of an orthonormal frame projects to ≥ √3/2")


def _plain_chain(chain: Chain) -> Chain:
    """``chain`` with one unit factor per variable and no offsets, its screw axes checked for DH.

    A chain whose factors each follow a distinct variable as θ_i = ±q_i + b_i (a mimic joint whose leader
    is off the chain) is the plain chain of its configuration q = 0: screw axes = the columns of its space
    Jacobian there (sign included), home = FK(0). Several factors on one variable (a mimic pair on the
    chain), a multiplier other than ±1 or a helical joint: InvalidInputError.
    """
    if chain.m == 0:
        raise InvalidInputError(f"{chain.name}: the chain has no joints, so there is no DH table")
    c = chain.coupling
    if chain.m != chain.n or not np.array_equal(c.variable_index, np.arange(chain.m)):
        followers = [name for k, name in enumerate(chain.factor_names)
                     if np.count_nonzero(c.variable_index == c.variable_index[k]) > 1]
        raise InvalidInputError(
            f"{chain.name}: mimic joints ({', '.join(followers)}) move together with one variable; a DH table "
            "has one independent variable per row, so it cannot express them (lock or drop the mimic joints)")
    scaled = [name for name, mu in zip(chain.factor_names, c.multiplier) if abs(mu) != 1]
    if scaled:
        raise InvalidInputError(f"{chain.name}: mimic joints ({', '.join(scaled)}) turn by a multiple of their "
                                "variable other than ±1; a DH joint moves by exactly q")
    S = np.asarray(chain.screw_axes)
    for k, xi in enumerate(S):
        if np.linalg.norm(xi[:3]) > 0.5 and abs(xi[:3] @ xi[3:]) > MAX_PITCH:
            raise InvalidInputError(f"{chain.name}: joint {chain.factor_names[k]!r} is helical (pitch "
                                    f"{xi[:3] @ xi[3:]:.3g} m/rad); DH joints are pure rotations or translations")
    if not has_mimic(chain):
        return chain
    zero = np.zeros(chain.n)
    return Chain(chain.jacobian(zero, "space").T, chain.fk(zero), chain.joint_names, chain.joint_types, chain.lower,
                 chain.upper, name=chain.name, base=chain.base, tip=chain.tip, link_names=chain.link_names,
                 link_homes=chain.link_poses(zero), continuous=chain.continuous)


def _meet_lines(point: np.ndarray, u: np.ndarray, targets: list[AxisLine]) -> np.ndarray:
    """A point p such that the line p + t u meets every line of ``targets`` (one or two lines not parallel
    to u), as close to ``point`` as possible; returned as the line's point nearest the base origin."""
    e1 = _perpendicular(np.eye(3)[int(np.argmin(np.abs(u)))], u)
    e1 /= np.linalg.norm(e1)
    e2 = cross3(u, e1)
    E = np.stack([e1, e2])  # (2, 3): coordinates in the plane perpendicular to u
    projected = [(E @ t.point, E @ t.direction / np.linalg.norm(E @ t.direction)) for t in targets]
    p0 = E @ point
    if len(projected) == 2:
        (a, da), (b, db) = projected
        M = np.column_stack([da, -db])
        if abs(np.linalg.det(M)) > np.sin(PARALLEL_TOL):
            s = np.linalg.solve(M, b - a)[0]
            return (a + s * da) @ E
    a, da = projected[0]
    return (a + ((p0 - a) @ da) * da) @ E


def dh_lines(chain: Chain) -> list[AxisLine]:
    """The axis lines the DH frames use: :func:`urdfkin.geometry.axis_lines`, with each prismatic line
    moved where it makes a's vanish (module docstring)."""
    lines = list(axis_lines(chain))
    for k, line in enumerate(lines):
        if line.kind != "P":
            continue
        u = line.direction
        nxt = lines[k + 1] if k + 1 < len(lines) and lines[k + 1].kind == "R" else None
        prev = lines[k - 1] if k > 0 else None
        if nxt is not None and is_parallel(line, nxt):
            point = nxt.foot(np.zeros(3))
        elif prev is not None and is_parallel(line, prev):
            point = prev.foot(np.zeros(3))
        else:
            targets = [t for t in (prev, nxt) if t is not None]
            point = _meet_lines(line.point, u, targets) if targets else line.point
        point = point - (point @ u) * u
        lines[k] = AxisLine(point, u, "P")
    return lines


NEAR_POLICIES = ("cost", "exact", "parallel")
"""How a nearly parallel pair is taken: by the cheaper estimated cost, always exactly, always as parallel."""


def _common_normal(lp: AxisLine, ln: AxisLine, origin, x_prev, scale: float, policy: str):
    """DH normal from line ``lp`` (axis j, whose previous DH origin is ``origin``) to ``ln`` (axis j + 1).

    Returns (foot on lp, x (3,), a ≥ 0, α, relation, near): ``near`` describes a nearly parallel pair
    (ROUNDING_ANGLE ≤ angle < PARALLEL_TOL) and how ``policy`` took it (None for other pairs)."""
    u, w = lp.direction, ln.direction
    cross = cross3(u, w)
    sin = float(np.linalg.norm(cross))
    zero = ZERO_REL * scale
    near = None
    if sin > 0:
        r = lp.point - ln.point
        s = ((u @ w) * (w @ r) - u @ r) / sin**2
        t = ((w @ r) - (u @ w) * (u @ r)) / sin**2
        foot, far_foot = lp.point + s * u, ln.point + t * w
        reach = max(np.linalg.norm(foot - origin), np.linalg.norm(far_foot - origin))
        exact = sin >= np.sin(PARALLEL_TOL) or policy == "exact" or (
            policy == "cost" and ROUNDING_PER_METRE * (reach + scale) <= sin * scale)
        angle = f"{np.arctan2(sin, abs(u @ w)):.2g} rad from parallel"
        if exact:
            n = cross / sin
            a = float((far_foot - foot) @ n)
            x = n if a >= 0 else -n
            a = abs(a) if abs(a) > zero else 0.0
            if ROUNDING_ANGLE <= sin < np.sin(PARALLEL_TOL):
                near = f"{angle}, taken exactly (its common normal lies {reach:.3g} m from the previous DH origin)"
            return foot, x, a, _signed_angle(u, w, x), "intersecting" if a == 0 else "skew", near
        if sin >= ROUNDING_ANGLE:
            near = f"{angle}, treated as parallel (the exact common normal lies {reach:.3g} m away)"
    offset = _perpendicular(_perpendicular(ln.point - origin, w), u)
    a = float(np.linalg.norm(offset))
    if a > zero:
        x = offset / a
        relation = "parallel"
    else:
        x = _perpendicular(x_prev, u)
        x /= np.linalg.norm(x)
        a, relation = 0.0, "coincident"
    return origin.copy(), x, a, _signed_angle(u, w, x), relation, near


def _clean(params: np.ndarray, scale: float) -> np.ndarray:
    """Exact zeros for rounding-level entries, α = π rather than −π."""
    P = params.copy()
    P[:, [THETA, ALPHA]] = np.where(np.abs(P[:, [THETA, ALPHA]]) < ZERO_REL, 0.0, P[:, [THETA, ALPHA]])
    P[:, [D, A]] = np.where(np.abs(P[:, [D, A]]) < ZERO_REL * scale, 0.0, P[:, [D, A]])
    P[:, [THETA, ALPHA]] = np.where(P[:, [THETA, ALPHA]] <= -np.pi + ZERO_REL, np.pi, P[:, [THETA, ALPHA]])
    return P


def _tidy(T: np.ndarray, scale: float) -> np.ndarray:
    """A base or tool transform with rounding-level entries written exactly: rotation entries within
    ZERO_REL of −1, 0 or 1, translations within ZERO_REL × scale of 0 (FK moves by ≲ 1e-13 · scale)."""
    T = np.array(T)
    R = T[:3, :3]
    nearest = np.round(R)
    R[np.abs(R - nearest) < ZERO_REL] = nearest[np.abs(R - nearest) < ZERO_REL]
    t = T[:3, 3]
    t[np.abs(t) < ZERO_REL * scale] = 0.0
    return T + 0.0  # no −0.0


def to_dh(chain: Chain, convention: str = "standard") -> DHTable:
    """The DH table of ``chain`` (see the module docstring for every convention it fixes).

    Args:
        chain: a serial chain with one factor per variable (θ_i = ±q_i + b_i), no helical joints.
        convention: "standard" (distal) or "modified" (proximal, Craig); "distal"/"proximal" also accepted.
    Returns: a :class:`DHTable` whose :meth:`DHTable.to_chain` has the chain's FK at every q.
    Raises: InvalidInputError for mimic joints sharing a variable, multipliers other than ±1, helical
        joints or a chain without joints.
    """
    convention = _check_convention(convention)
    chain = _plain_chain(chain)
    lines = dh_lines(chain)
    scale = robot_scale(chain, lines)  # revolute points only: the moved prismatic lines do not count
    table = _table(chain, lines, convention, scale, "cost")
    if not table.relations or all(note is None for note in table.notes):
        table.notes = []
        return table
    # nearly parallel pairs: keep whichever way of taking them reproduces the chain best, measured
    Q = np.vstack([np.zeros(chain.n), chain.sample(DECISION_SAMPLES, 0)])
    expected = chain.fk(Q)
    best = None
    for policy in NEAR_POLICIES:
        candidate = table if policy == "cost" else _table(chain, lines, convention, scale, policy)
        error = float(np.max(np.abs(candidate.to_chain().fk(Q) - expected)))
        if best is None or error < best.measured_error:
            candidate.measured_error = error
            best = candidate
    best.notes = [f"axes {j + 1}–{j + 2}: {note}" for j, note in enumerate(best.notes) if note is not None]
    if best.measured_error > NOTE_ERROR:
        best.notes.append(f"FK error of this table (nearly parallel axes), measured at q = 0 and {DECISION_SAMPLES} "
                          f"random configurations: {best.measured_error:.1g}")
    return best


def _table(chain: Chain, lines: list[AxisLine], convention: str, scale: float, policy: str) -> DHTable:
    """The DH table from the axis lines, nearly parallel pairs taken by ``policy`` (NEAR_POLICIES); its
    ``notes`` hold, per pair, the nearly-parallel remark or None."""
    n = len(lines)
    M = np.asarray(chain.home, dtype=float)
    u1 = lines[0].direction
    origin = lines[0].foot(np.zeros(3))  # DH frame 0 origin; then, in turn, the previous DH origin on axis j
    x_prev = _x_from_frame(np.eye(3), u1)
    base = _tidy(se3.from_rotation_translation(np.column_stack([x_prev, cross3(u1, x_prev), u1]), origin), scale)

    theta, d, a, alpha = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)  # a[j], alpha[j]: normal j → j + 1
    relations, near = [], []
    for j in range(n - 1):
        foot, x, a[j], alpha[j], relation, remark = _common_normal(lines[j], lines[j + 1], origin, x_prev, scale, policy)
        u = lines[j].direction
        theta[j] = _signed_angle(x_prev, x, u)
        d[j] = float((foot - origin) @ u)
        relations.append(relation)
        near.append(remark)
        origin = lines[j + 1].foot(foot + a[j] * x)
        x_prev = x
    # the last DH frame, as near the tool frame as the convention allows (module docstring)
    u_last, tool_origin, tool_rotation = lines[-1].direction, M[:3, 3], M[:3, :3]
    d[-1] = float((tool_origin - origin) @ u_last)
    off_axis = _perpendicular(tool_origin - origin, u_last)
    if convention == "standard" and np.linalg.norm(off_axis) > ZERO_REL * scale:
        x_last = off_axis / np.linalg.norm(off_axis)
        a[-1] = float(np.linalg.norm(off_axis))
    else:
        x_last = _x_from_frame(tool_rotation, u_last)
    tool_z = _perpendicular(tool_rotation[:, 2], x_last)
    if convention == "standard" and np.linalg.norm(tool_z) >= PROJECTION_MIN:
        alpha[-1] = _signed_angle(u_last, tool_z / np.linalg.norm(tool_z), x_last)
    x_prev = _perpendicular(x_prev, u_last)
    theta[-1] = _signed_angle(x_prev / np.linalg.norm(x_prev), x_last, u_last)

    if convention == "standard":
        params = np.column_stack([theta, d, a, alpha])
    else:
        params = np.column_stack([theta, d, np.r_[0.0, a[:-1]], np.r_[0.0, alpha[:-1]]])
    params = _clean(params, scale)
    last_frame = dh_frames_at_rest(params, convention, base)[-1]
    tool = _tidy(se3.inverse(last_frame) @ M, scale)
    return DHTable(params, convention, chain.joint_types, base, tool, list(chain.joint_names),
                   np.array(chain.lower), np.array(chain.upper), chain.name, relations, near)


ROUND_TRIP_SAMPLES = 20
"""Random configurations per chain in :func:`round_trip_error` (FK only, so cheap)."""


def round_trip_error(chain: Chain, samples: int = ROUND_TRIP_SAMPLES, seed: int = 0) -> float:
    """Largest entry of |from_dh(to_dh(chain, c)).fk(q) − chain.fk(q)| (metres; rotation entries unitless)
    over both conventions c, q = 0 and ``samples`` configurations drawn within the limits (±π where
    unbounded). Raises InvalidInputError where :func:`to_dh` does (mimic chains)."""
    Q = np.vstack([np.zeros(chain.n), chain.sample(samples, seed)])
    expected = chain.fk(Q)
    return max(float(np.max(np.abs(to_dh(chain, convention).to_chain().fk(Q) - expected)))
               for convention in ("standard", "modified"))
