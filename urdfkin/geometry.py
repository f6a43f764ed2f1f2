"""Axis geometry of a chain: the joint axes as lines, how consecutive axes relate, and the kinematic family.

Everything is in the base frame at q = 0 and is read off the screw axes (``Chain.screw_axes``), one
line per exponential factor (mimic joints included), numbered from 0 in the data and from 1 in words
("axes 2 ∥ 3" are factors 1 and 2):

- a revolute factor ξ = (ω, v) (unit ω, no pitch) turns about the line through p = ω × v (the point of
  the axis closest to the base origin, App. B.3) with direction ω;
- a prismatic factor ξ = (0, v) only has a direction v; its line is placed through the origin of the
  link frame it moves (``Chain.link_homes``), at the point of that line closest to the base origin.
  Only its direction is physical: a prismatic line is never reported as intersecting or coincident.

Two lines are *parallel* when the angle between their directions (or their reversals) is at most
``PARALLEL_TOL`` radians, *coincident* when parallel and closer than the intersection tolerance,
*intersecting* when not parallel and their common normal is shorter than the intersection tolerance,
else *skew*. The intersection tolerance is relative to the robot's size: ``INTERSECT_REL_TOL ×
robot_scale(chain)`` metres. Both are reported (``ChainGeometry.tolerances``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from urdfkin.chain import ZERO_ROTATION, Chain
from urdfkin.text import markdown_text

PARALLEL_TOL = 1e-5
"""Largest angle (rad) between two axis directions called parallel. URDF angles are often written to
five or six digits: rpy 1.5708 misses π/2 by 3.7e-6 rad (iCub's knee and ankle axes), a designer's
deliberate angles are ≥ 1e-2 rad in every example-robot-data robot."""

INTERSECT_REL_TOL = 1e-5
"""Largest common-normal length, as a fraction of :func:`robot_scale`, for two axes called intersecting
(or two parallel axes called coincident): 10 µm on a 1 m arm. Covers the ~2e-7 m that rounded URDF
numbers leave (so101's wrist, hextilt's arm); tiago_pro's 6.7e-5 m wrist offset stays skew."""

SCALE_FLOOR = 1e-3
"""Smallest characteristic length (m) :func:`robot_scale` returns, so a chain whose axes all pass through
the base origin (and has its tip there) still gets a positive length tolerance."""

RELATIONS = ("parallel", "coincident", "intersecting", "skew")

_NUMBER_WORDS = {2: "two", 3: "three", 4: "four", 5: "five", 6: "six", 7: "seven"}


def cross3(a, b) -> np.ndarray:
    """a × b for two (3,) vectors: np.cross costs ~20 µs per call on single vectors, this ~2 µs."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


@dataclass(frozen=True)
class AxisLine:
    """One joint axis in the base frame at q = 0: ``point`` (3,) m, ``direction`` (3,) unit, ``kind`` "R"/"P".

    Revolute: ``point`` is the point of the axis closest to the base origin. Prismatic: the point of
    the line through the moved link frame's origin closest to the base origin (the direction is the
    motion; the line's place is a convention, see the module docstring).
    """

    point: np.ndarray
    direction: np.ndarray
    kind: str

    def distance_to(self, p) -> float:
        """Distance (m) of the point ``p`` (3,) from this line."""
        r = np.asarray(p, dtype=float) - self.point
        return float(np.linalg.norm(r - (r @ self.direction) * self.direction))

    def foot(self, p) -> np.ndarray:
        """The point of this line closest to ``p`` (3,)."""
        r = np.asarray(p, dtype=float) - self.point
        return self.point + (r @ self.direction) * self.direction


@dataclass(frozen=True)
class PairRelation:
    """How axis ``i`` relates to axis ``j`` (indices from 0).

    relation: "parallel", "coincident", "intersecting" or "skew".
    point: (3,) the intersection (midpoint of the common normal) for "intersecting", else None.
    normal: (3,) unit direction of the common normal: from foot_i towards foot_j for "skew" and
        "parallel"; ±(d_i × d_j) normalised for "intersecting" (d_i × d_j exactly); None for "coincident".
    distance: common-normal length (m): the distance between the lines for "skew" and "parallel",
        0 for "intersecting" and "coincident" (the rounding left is ``gap``).
    foot_i, foot_j: (3,) feet of the common normal on the two lines, or None ("coincident"). For
        "parallel" axes the normal is not unique: the one through axis i's ``point``.
    angle: angle (rad) between the directions, in [0, π] (π: anti-parallel).
    gap: the measured common-normal length (m) before classification.
    """

    i: int
    j: int
    relation: str
    point: np.ndarray | None
    normal: np.ndarray | None
    distance: float
    foot_i: np.ndarray | None
    foot_j: np.ndarray | None
    angle: float = 0.0
    gap: float = 0.0

    def to_dict(self) -> dict:
        """JSON-ready: arrays as lists, indices from 0."""
        out = {"i": self.i, "j": self.j, "relation": self.relation, "distance": self.distance,
               "angle": self.angle, "gap": self.gap}
        for key in ("point", "normal", "foot_i", "foot_j"):
            value = getattr(self, key)
            out[key] = None if value is None else [float(x) for x in value]
        return out


def axis_lines(chain: Chain) -> list[AxisLine]:
    """The m joint axes of ``chain`` (one per exponential factor) as lines in the base frame at q = 0."""
    lines = []
    for k, xi in enumerate(np.asarray(chain.screw_axes, dtype=float)):
        w, v = xi[:3], xi[3:]
        if np.linalg.norm(w) < ZERO_ROTATION:
            direction = v / np.linalg.norm(v)
            through = np.asarray(chain.link_homes[k][:3, 3], dtype=float)
            point = through - (through @ direction) * direction
            lines.append(AxisLine(point, direction, "P"))
        else:
            direction = w / np.linalg.norm(w)
            lines.append(AxisLine(cross3(direction, v), direction, "R"))
    return lines


def robot_scale(chain: Chain, lines: list[AxisLine] | None = None) -> float:
    """Characteristic length (m) of ``chain`` for relative tolerances: the largest distance from the base
    origin of the revolute axes' points and the home (tip) position, at least ``SCALE_FLOOR``."""
    lines = axis_lines(chain) if lines is None else lines
    points = [line.point for line in lines if line.kind == "R"] + [np.asarray(chain.home)[:3, 3]]
    return max(SCALE_FLOOR, max(float(np.linalg.norm(p)) for p in points))


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    """Angle in [0, π] between unit vectors, accurate near 0 and π (atan2 of |a × b| and a · b)."""
    return float(np.arctan2(np.linalg.norm(cross3(a, b)), a @ b))


def is_parallel(a: AxisLine, b: AxisLine, tol: float = PARALLEL_TOL) -> bool:
    """Whether the directions of ``a`` and ``b`` are parallel or anti-parallel within ``tol`` rad."""
    angle = _angle(a.direction, b.direction)
    return min(angle, np.pi - angle) <= tol


def intersection_point(a: AxisLine, b: AxisLine) -> np.ndarray | None:
    """The midpoint of the common normal of two non-parallel lines (their intersection if they meet),
    (3,); None for parallel lines (within ``PARALLEL_TOL``). Does not judge whether they meet: see :func:`relate`."""
    feet = _normal_feet(a, b)
    return None if feet is None else 0.5 * (feet[0] + feet[1])


def _normal_feet(a: AxisLine, b: AxisLine):
    """Feet (foot on a, foot on b) of the common normal of two non-parallel lines, or None if parallel."""
    if is_parallel(a, b):
        return None
    da, db = a.direction, b.direction
    c = da @ db
    r = a.point - b.point
    denom = float(np.sum(cross3(da, db) ** 2))  # 1 − c², without the cancellation near parallel
    s = (c * (db @ r) - da @ r) / denom
    t = ((db @ r) - c * (da @ r)) / denom
    return a.point + s * da, b.point + t * db


def relate(a: AxisLine, b: AxisLine, *, scale: float, i: int = 0, j: int = 1) -> PairRelation:
    """The relation of line ``a`` (index ``i``) to line ``b`` (index ``j``); ``scale`` (m) sets the
    intersection tolerance ``INTERSECT_REL_TOL × scale``. A prismatic line (kind "P") has no place, so a
    pair with one is only "parallel" or "skew"."""
    tol = INTERSECT_REL_TOL * scale
    located = a.kind == "R" and b.kind == "R"
    angle = _angle(a.direction, b.direction)
    feet = _normal_feet(a, b)
    if feet is None:
        foot_j = b.foot(a.point)
        offset = foot_j - a.point
        gap = float(np.linalg.norm(offset))
        if gap <= tol and located:
            return PairRelation(i, j, "coincident", None, None, 0.0, None, None, angle, gap)
        normal = offset / gap if gap > 0 else None
        return PairRelation(i, j, "parallel", None, normal, gap, a.point.copy(), foot_j, angle, gap)
    foot_i, foot_j = feet
    gap = float(np.linalg.norm(foot_j - foot_i))
    cross = cross3(a.direction, b.direction)
    if gap <= tol and located:
        return PairRelation(i, j, "intersecting", 0.5 * (foot_i + foot_j), cross / np.linalg.norm(cross), 0.0,
                            foot_i, foot_j, angle, gap)
    normal = (foot_j - foot_i) / gap if gap > 0 else cross / np.linalg.norm(cross)
    return PairRelation(i, j, "skew", None, normal, gap, foot_i, foot_j, angle, gap)


def common_point(lines: list[AxisLine]) -> tuple[np.ndarray, float]:
    """The point closest (least squares) to all ``lines`` and its largest distance (m) from any of them."""
    A = np.zeros((3, 3))
    rhs = np.zeros(3)
    for line in lines:
        P = np.eye(3) - np.outer(line.direction, line.direction)
        A += P
        rhs += P @ line.point
    point = np.linalg.lstsq(A, rhs, rcond=None)[0]
    return point, max(line.distance_to(point) for line in lines)


@dataclass
class ChainGeometry:
    """The axis geometry of a chain (see the module docstring). Indices from 0.

    lines: m :class:`AxisLine`; pairs: m − 1 :class:`PairRelation` of consecutive axes (k, k + 1);
    spherical_wrists: (i, i + 1, i + 2, point (3,)) for three consecutive revolute axes through one point,
    the middle one parallel to neither neighbour (the outer two may coincide, as at a wrist's home); parallel_runs: maximal runs (tuples of ≥ 2 consecutive indices) of mutually
    parallel axes; family: the kinematic family in words ("6R, spherical wrist"); scale: robot_scale (m);
    tolerances: {"parallel_rad", "intersect_rel", "intersect_m"}; joint_types: "R"/"P" per factor;
    mimic: whether some factors follow another joint's variable.
    """

    lines: list[AxisLine]
    pairs: list[PairRelation]
    spherical_wrists: list[tuple]
    parallel_runs: list[tuple]
    family: str
    scale: float
    tolerances: dict
    joint_types: str
    mimic: bool = False
    names: list[str] = field(default_factory=list)

    def to_dict(self) -> dict:
        """JSON-ready form (indices from 0, lengths in m, angles in rad)."""
        return {
            "family": self.family,
            "joint_types": self.joint_types,
            "mimic": self.mimic,
            "scale": self.scale,
            "tolerances": dict(self.tolerances),
            "axes": [{"name": name, "kind": line.kind, "point": [float(x) for x in line.point],
                      "direction": [float(x) for x in line.direction]}
                     for name, line in zip(self.names, self.lines)],
            "pairs": [p.to_dict() for p in self.pairs],
            "spherical_wrists": [{"axes": list(w[:3]), "point": [float(x) for x in w[3]]} for w in self.spherical_wrists],
            "parallel_runs": [list(run) for run in self.parallel_runs],
        }

    def markdown(self) -> str:
        """The pair table in Markdown (:func:`markdown`)."""
        return markdown(self.to_dict())


def markdown(geometry: dict) -> str:
    """The family, the consecutive-pair table (axes numbered from 1) and the tolerances in Markdown, from
    :meth:`ChainGeometry.to_dict` (so a report's JSON renders the same)."""
    rows = [f"Kinematic family: **{markdown_text(geometry['family'])}**", "",
            "| axes | relation | distance (m) | angle (°) | intersection / common normal |",
            "| --- | --- | ---: | ---: | --- |"]
    for p in geometry["pairs"]:
        if p["relation"] == "intersecting":
            where = "at " + _vector_text(p["point"])
        elif p["relation"] in ("skew", "parallel") and p["normal"] is not None:
            where = "normal " + _vector_text(p["normal"]) + " from " + _vector_text(p["foot_i"])
        else:
            where = ""
        rows.append(f"| {p['i'] + 1}–{p['j'] + 1} | {p['relation']} | {p['distance']:.6g} | "
                    f"{np.degrees(p['angle']):.4g} | {where} |")
    for w in geometry["spherical_wrists"]:
        rows += ["", f"Axes {', '.join(str(k + 1) for k in w['axes'])} pass through {_vector_text(w['point'])}."]
    t = geometry["tolerances"]
    rows += ["", f"Tolerances: parallel ≤ {t['parallel_rad']:g} rad; intersecting or coincident ≤ "
                 f"{t['intersect_rel']:g} × {geometry['scale']:.4g} m (robot scale) = {t['intersect_m']:.3g} m. "
                 "Prismatic axes have a direction only (never intersecting)."]
    return "\n".join(rows)


def _vector_text(v) -> str:
    return "(" + ", ".join(f"{x:.4g}" if abs(x) > 5e-13 else "0" for x in v) + ")"


def has_mimic(chain: Chain) -> bool:
    """Whether some factor of ``chain`` is not simply θ_i = q_i (mimic joints: shared, scaled or offset)."""
    c = chain.coupling
    return not (chain.m == chain.n and np.array_equal(c.variable_index, np.arange(chain.m))
                and np.all(c.multiplier == 1) and np.all(c.offset == 0))


def _spherical_wrists(lines: list[AxisLine], scale: float) -> list[tuple]:
    tol = INTERSECT_REL_TOL * scale
    out = []
    for k in range(len(lines) - 2):
        triple = lines[k:k + 3]
        if any(line.kind != "R" for line in triple):
            continue
        if is_parallel(triple[0], triple[1]) or is_parallel(triple[1], triple[2]):
            continue  # the outer two may be coincident (a wrist at its home singularity)
        point, worst = common_point(triple)
        if worst <= tol:
            out.append((k, k + 1, k + 2, point))
    return out


def _parallel_runs(lines: list[AxisLine]) -> list[tuple]:
    runs, current = [], [0] if lines else []
    for k in range(1, len(lines)):
        if all(is_parallel(lines[k], lines[i]) for i in current):
            current.append(k)
        else:
            if len(current) >= 2:
                runs.append(tuple(current))
            current = [k]
    if len(current) >= 2:
        runs.append(tuple(current))
    return runs


def _family(joint_types: str, n: int, wrists, runs, mimic: bool) -> str:
    """The family in words from the factors' types, the number n of joint variables and the relations."""
    m = len(joint_types)
    if m == 0:
        return "no joints"
    label = f"{m}R" if set(joint_types) == {"R"} else (f"{m}P" if set(joint_types) == {"P"} else joint_types)
    parts = [label + (" redundant" if n > 6 else "")]
    if mimic:
        parts.append(f"mimic-coupled ({n} variable{'s' if n != 1 else ''})")
    if m >= 2 and runs == [tuple(range(m))]:
        parts.append("all axes parallel (planar)" if set(joint_types) == {"R"} else "all axes parallel")
        return ", ".join(parts)
    for w in wrists:
        if w[2] == m - 1:
            parts.append("spherical wrist")
        elif w[0] == 0:
            parts.append("spherical shoulder")
        else:
            parts.append(f"axes {w[0] + 1}, {w[1] + 1}, {w[2] + 1} through one point")
    for run in runs:
        if len(run) >= 3:
            inner = " inner" if run[0] > 0 and run[-1] < m - 1 else ""
            parts.append(f"{_NUMBER_WORDS.get(len(run), str(len(run)))} parallel{inner} axes "
                         f"({', '.join(str(k + 1) for k in run)})")
        else:
            parts.append(f"axes {run[0] + 1} ∥ {run[1] + 1}")
    return ", ".join(parts)


def describe(chain: Chain) -> ChainGeometry:
    """The axis geometry of ``chain``: consecutive-pair relations, spherical wrists, parallel runs and the
    kinematic family ("6R, spherical wrist", "6R, three parallel inner axes (2, 3, 4)", "7R redundant").
    Mimic chains are described factor by factor (the family says "mimic-coupled")."""
    lines = axis_lines(chain)
    scale = robot_scale(chain, lines)
    pairs = [relate(lines[k], lines[k + 1], scale=scale, i=k, j=k + 1) for k in range(len(lines) - 1)]
    wrists = _spherical_wrists(lines, scale)
    runs = _parallel_runs(lines)
    types = "".join(line.kind for line in lines)
    mimic = has_mimic(chain)
    tolerances = {"parallel_rad": PARALLEL_TOL, "intersect_rel": INTERSECT_REL_TOL, "intersect_m": INTERSECT_REL_TOL * scale}
    return ChainGeometry(lines, pairs, wrists, runs, _family(types, chain.n, wrists, runs, mimic), scale, tolerances,
                         types, mimic, list(chain.factor_names))
