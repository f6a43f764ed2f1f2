"""Which analytic decomposition (urdfkin.ik.analytic) solves a chain, read from its axis geometry.

:func:`decompose` returns a :class:`Decomposition`: the family, the position case, whether the inverse
chain is solved, and the axes and points in solving order. It uses :func:`urdfkin.geometry.describe`
(relations of consecutive axes, spherical wrists, parallel runs) on the chain, or on the chain with the
joints of ``fixed`` held at their values (a 7R arm with one joint fixed is a 6R arm):

    T(q) = e1 ⋯ e_j(v) ⋯ en M = e1 ⋯ e_{j−1} · e^{Ad_C ξ_{j+1} θ_{j+1}} ⋯ e^{Ad_C ξ_n θ_n} · C M,  C = e^{ξ_j v}

Families (indices from 1, as in words):
    "spherical_wrist"   6R, axes 4, 5, 6 through one point, and among axes 1–3: 2 ∥ 3, 1 ∥ 2, 1 ∩ 2 or 2 ∩ 3
                        (Puma, KUKA KR, ABB IRB, Fanuc; a spherical shoulder 1, 2, 3 the same way reversed)
    "three_parallel"    6R, axes 2, 3, 4 parallel and axes 5 ∩ 6 (UR3/5/10/e; reversed: 3, 4, 5 and 1 ∩ 2)
    "pincher"           4R, axes 2, 3, 4 parallel, axis 1 not (the tutorial's Pincher: position and pitch)
    "planar"            planar 2R / 3R arms (urdfkin.ik.closed_form)
Anything else raises InvalidInputError naming the geometry's family and suggesting the iterative methods.
"""

from __future__ import annotations

import math
import re
import weakref
from dataclasses import dataclass, field

import numpy as np

from urdfkin.chain import Chain
from urdfkin.errors import InvalidInputError
from urdfkin.geometry import describe, robot_scale
from urdfkin.lie import se3

MAX_SOLUTIONS = {"spherical_wrist": 8, "three_parallel": 8, "pincher": 4, "planar": 2}
# Words for each family and position case, with the axes numbered in solving order ({0} is axis 1).
FAMILY_WORDS = {
    "spherical_wrist": "spherical wrist (axes {3}, {4}, {5} through one point)",
    "three_parallel": "three parallel axes ({1}, {2}, {3}) and axes {4} ∩ {5}",
    "pincher": "4R: axis {0}, then three parallel axes ({1}, {2}, {3}): position and tool pitch",
    "planar": "planar 2R/3R closed form",
}
POSITION_WORDS = {"23_parallel": "axes {1} ∥ {2}", "12_parallel": "axes {0} ∥ {1}", "12_intersect": "axes {0} ∩ {1}",
                  "23_intersect": "axes {1} ∩ {2}"}


def _words(family: str, position: str, reverse: bool, solved) -> str:
    """The decomposition in words, axes numbered as the chain's joints (from 1)."""
    numbers = [str(i + 1) for i in (solved[::-1] if reverse else solved)]
    text = FAMILY_WORDS[family].format(*numbers)
    if position:
        text += ", " + POSITION_WORDS[position].format(*numbers)
    if reverse:
        text = text.replace("spherical wrist", "spherical shoulder") + " (solved as the inverse chain)"
    return _ascending(text)


def _ascending(text: str) -> str:
    """Axis lists and pairs written in ascending order ("axes 6, 5, 4" → "axes 4, 5, 6", "5 ∩ 4" → "4 ∩ 5")."""

    def sort_list(m):
        items = sorted(m.group(0).split(", "), key=int)
        return ", ".join(items)

    text = re.sub(r"\d+(?:, \d+)+", sort_list, text)
    return re.sub(r"(\d+) ([∥∩]) (\d+)", lambda m: f"{min(m.group(1), m.group(3), key=int)} {m.group(2)} "
                  f"{max(m.group(1), m.group(3), key=int)}", text)


EXACT_GEOMETRY = 1e-10
"""Assumed intersections (relative to the robot's scale) and parallels (rad) closer than this are exact:
the subproblems' answers then miss by ≲ 1e-10 × the scale, far inside the 1e-6 default tolerance.
Exact URDF and DH angles leave 1e-16–1e-12 (kinova's chain: 1.8e-12); an rpy of 1.5708 leaves ~4e-6."""

GENERIC_VALUES = (0.7, -1.3)
"""Values at which analytic_support tries fixing each joint of a 7R arm (a joint that decomposes only at
special values, e.g. the Panda's joint 5 at 0, is not offered)."""

@dataclass(frozen=True)
class Decomposition:
    """How urdfkin.ik.analytic solves a chain. Arrays in the base frame at θ = 0, in solving order.

    family: a key of MAX_SOLUTIONS; position: the spherical wrist's position case (urdfkin.ik.analytic),
    else ""; reverse: the inverse chain is solved (axes, points reversed; angles −θ in reverse order);
    axes, points: (k, 3) unit directions and a point of each solved joint's axis; centre: (3,) the wrist
    centre (spherical_wrist), the 5 ∩ 6 point (three_parallel) or the tool point (pincher); meet: (3,) the
    1 ∩ 2 or 2 ∩ 3 point of those position cases (else zeros); home: (4, 4) M of the solved chain (the
    reduced one when joints are fixed), in the chain's order; solved: (k,) indices of the chain's variables
    that are solved, in the chain's order; fixed: ((index, value), ...) the others; max_solutions: K_max;
    description: words for messages and ``urdfkin info``; scale: robot_scale (m) of the chain;
    approximate: the axes meet or are parallel only within geometry's tolerances, not exactly (the
    branches are then refined by Newton steps, urdfkin.ik.analytic_solve); cache:
    what the solver keeps between calls (the compiled path's packed arrays, the message table).
    """

    family: str
    position: str
    reverse: bool
    axes: np.ndarray
    points: np.ndarray
    centre: np.ndarray
    meet: np.ndarray
    home: np.ndarray
    solved: np.ndarray
    fixed: tuple
    max_solutions: int
    description: str
    scale: float = 1.0
    approximate: bool = False
    cache: dict = field(default_factory=dict, compare=False, repr=False)


def reduced_chain(chain, fixed: dict | None) -> tuple[Chain, np.ndarray, tuple]:
    """The chain with the joints named in ``fixed`` ({name: value}, radians) held: (chain, solved indices,
    ((index, value), ...)). Raises InvalidInputError for unknown names or values that are not finite."""
    if not fixed:
        return chain, np.arange(chain.n), ()
    if not isinstance(fixed, dict):
        raise InvalidInputError(f"fixed: expected a dict {{joint_name: value}}, got {type(fixed).__name__}")
    held = {}
    for name, value in fixed.items():
        if name not in chain.joint_names:
            raise InvalidInputError(f"fixed: {chain.name} has no joint {name!r} (joints: {', '.join(chain.joint_names)})")
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise InvalidInputError(f"fixed: the value of {name!r} must be a number, got {value!r}") from None
        if not math.isfinite(v):
            raise InvalidInputError(f"fixed: the value of {name!r} must be finite, got {value!r}")
        held[chain.joint_names.index(name)] = v
    _check_plain(chain)
    C = np.eye(4)
    axes, keep = [], []
    for i, xi in enumerate(chain.screw_axes):
        if i in held:
            C = C @ se3.exp(xi * held[i])
        else:
            axes.append(se3.adjoint(C) @ xi)
            keep.append(i)
    keep = np.array(keep, dtype=int)
    sub = Chain(np.array(axes), C @ chain.home, joint_names=[chain.joint_names[i] for i in keep],
                lower=chain.lower[keep], upper=chain.upper[keep], name=chain.name, base=chain.base, tip=chain.tip)
    return sub, keep, tuple(sorted(held.items()))


def _check_plain(chain) -> None:
    c = chain.coupling
    if chain.m != chain.n or not np.array_equal(c.variable_index, np.arange(chain.n)) or np.any(c.multiplier != 1) \
            or np.any(c.offset != 0):
        raise InvalidInputError(f"method 'analytic': {chain.name} has mimic joints; use an iterative method (e.g. 'lm')")


def _unknown(chain, family: str, why: str = "") -> InvalidInputError:
    hint = " (a 7R arm: fix one joint with fixed={name: value})" if chain.n == 7 else ""
    return InvalidInputError(
        f"method 'analytic': no known decomposition for {chain.name} ({family}){': ' + why if why else ''}{hint}; "
        f"use an iterative method (method='lm', 'dls', ...)"
    )


def _position_case(pairs) -> tuple[str, np.ndarray]:
    """The position case of axes 1–3 from their two pair relations, and the meeting point (or zeros)."""
    r12, r23 = pairs[0].relation, pairs[1].relation
    if r23 == "parallel" and r12 not in ("parallel", "coincident"):
        return "23_parallel", np.zeros(3)
    if r12 == "parallel" and r23 not in ("parallel", "coincident"):
        return "12_parallel", np.zeros(3)
    if r12 == "intersecting":
        return "12_intersect", pairs[0].point
    if r23 == "intersecting":
        return "23_intersect", pairs[1].point
    return "", np.zeros(3)


def _wrist_centre(geo):
    """The point where axes 4 and 5 meet if axis 6 passes through it too, else None. Not
    geometry.spherical_wrists, which also asks axes 4 and 6 not to be parallel: Puma's DH table has them
    coincident at θ = 0 (a wrist singularity at home), still a spherical wrist."""
    p45, p56 = geo.pairs[3], geo.pairs[4]
    if p45.relation != "intersecting" or p56.relation != "intersecting":
        return None
    return np.asarray(p45.point, dtype=float) if geo.lines[5].distance_to(p45.point) <= geo.tolerances["intersect_m"] \
        else None


def _match_6r(geo, lines):
    """(family, position, centre, meet) for a 6R geometry solved in the given order, or None."""
    pairs = geo.pairs
    centre = _wrist_centre(geo)
    if centre is not None:
        position, meet = _position_case(pairs)
        if position:
            return "spherical_wrist", position, centre, meet
    if (1, 2, 3) in geo.parallel_runs and pairs[4].relation == "intersecting":
        return "three_parallel", "", np.asarray(pairs[4].point, dtype=float), np.zeros(3)
    return None


def _reversed_geometry(chain):
    """describe() of the chain with its joints in reverse order (the axes are the same lines)."""
    flipped = Chain(chain.screw_axes[::-1].copy(), np.eye(4), name=chain.name)
    return describe(flipped)


def _detect(chain, solved, held, names) -> Decomposition:
    geo = describe(chain)
    if set(chain.joint_types) - {"R"}:
        raise _unknown(chain, geo.family, "analytic IK here is for revolute joints only")
    lines = geo.lines
    found, reverse = None, False
    if chain.n == 6:
        found = _match_6r(geo, lines)
        if found is None:
            rgeo = _reversed_geometry(chain)
            found = _match_6r(rgeo, rgeo.lines)
            reverse = found is not None
            lines = rgeo.lines if reverse else lines
    elif chain.n == 4 and (1, 2, 3) in geo.parallel_runs:
        found = ("pincher", "", np.asarray(chain.home[:3, 3], dtype=float), np.zeros(3))
    elif chain.n in (2, 3):
        from urdfkin.ik.closed_form import planar_arm

        try:
            planar_arm(chain)
            found = ("planar", "", np.zeros(3), np.zeros(3))
        except InvalidInputError:
            found = None
    if found is None:
        raise _unknown(chain, geo.family)
    family, position, centre, meet = found
    scale = robot_scale(chain)
    words = _words(family, position, reverse, solved)
    miss = 0.0 if family == "planar" else _inexactness(family, position, lines, centre, meet, scale)
    if miss > EXACT_GEOMETRY:
        words += f"; the axes meet only to {miss:.2g} (relative): branches refined by Newton steps"
    if held:
        words += "; " + ", ".join(f"{names[i]} fixed at {v:g} rad" for i, v in held)  # revolute joints only
    return Decomposition(
        family=family, position=position, reverse=reverse,
        axes=np.array([line.direction for line in lines]), points=np.array([line.point for line in lines]),
        centre=centre, meet=np.asarray(meet, dtype=float), home=np.array(chain.home), solved=solved, fixed=held,
        max_solutions=MAX_SOLUTIONS[family], description=words, scale=scale, approximate=miss > EXACT_GEOMETRY,
    )


def _inexactness(family, position, lines, centre, meet, scale) -> float:
    """How far the geometry the family assumes is from the axes' (solving order): the largest distance of
    an assumed common point from its axes (relative to ``scale``) and angle (rad) between axes assumed
    parallel. geometry.describe calls axes parallel or intersecting within 1e-5; the subproblems are exact
    only when they are exactly so."""
    def angle(i, j):
        c = abs(float(lines[i].direction @ lines[j].direction))
        return float(np.arccos(min(1.0, c)))

    def dist(point, *axes):
        return max(lines[i].distance_to(point) for i in axes) / scale

    if family == "spherical_wrist":
        miss = [dist(centre, 3, 4, 5)]
        miss.append({"23_parallel": lambda: angle(1, 2), "12_parallel": lambda: angle(0, 1),
                     "12_intersect": lambda: dist(meet, 0, 1), "23_intersect": lambda: dist(meet, 1, 2)}[position]())
    elif family == "three_parallel":
        miss = [angle(1, 2), angle(1, 3), dist(centre, 4, 5)]
    else:  # pincher
        miss = [angle(1, 2), angle(1, 3)]
    return max(miss)


_CACHE: "weakref.WeakKeyDictionary[Chain, dict]" = weakref.WeakKeyDictionary()


def _same_arrays(entry: dict, chain) -> bool:
    """Whether the cache entry was made from the chain's current (read-only) axes, home and limits: the
    kernels' arrays kept on a Decomposition hold copies of them."""
    return (entry["axes"] is chain.screw_axes and entry["home"] is chain.home and entry["lower"] is chain.lower
            and entry["upper"] is chain.upper)


def decompose(chain, fixed: dict | None = None) -> Decomposition:
    """The :class:`Decomposition` that solves ``chain`` (with the joints of ``fixed`` held), or
    InvalidInputError naming its family and suggesting the iterative methods. Cached per chain (and its
    screw axes, home and limit arrays) and ``fixed``."""
    key = _cache_key(fixed)
    entry = _CACHE.get(chain)
    if entry is not None and _same_arrays(entry, chain) and key in entry["by"]:
        return entry["by"][key]
    if chain.n == 7 and not fixed:
        raise _unknown(chain, describe(chain).family, "a 7R arm has infinitely many solutions per pose")
    _check_plain(chain)
    sub, solved, held = reduced_chain(chain, fixed)
    try:
        dec = _detect(sub, solved, held, chain.joint_names)
    except InvalidInputError as exc:
        names = fixable_joints(chain) if chain.n == 7 else []
        if not names:
            raise
        raise InvalidInputError(f"{exc}; on {chain.name}, fixing one of {', '.join(names)} instead leaves an arm "
                                "that has one") from None
    if entry is None or not _same_arrays(entry, chain):
        entry = {"axes": chain.screw_axes, "home": chain.home, "lower": chain.lower, "upper": chain.upper, "by": {}}
        _CACHE[chain] = entry
    entry["by"][key] = dec
    return dec


def _cache_key(fixed) -> tuple | None:
    """``fixed`` as sorted (name, float value) pairs; None when a value is not a number (reduced_chain
    then raises the error that names it)."""
    if not (isinstance(fixed, dict) and fixed):
        return ()
    try:
        return tuple(sorted((str(k), float(v)) for k, v in fixed.items()))
    except (TypeError, ValueError):
        return None


def _detect_reduced(chain, fixed) -> Decomposition:
    """The decomposition of the chain with the joints of ``fixed`` held (uncached)."""
    sub, solved, held = reduced_chain(chain, fixed)
    return _detect(sub, solved, held, chain.joint_names)


def fixable_joints(chain) -> list[str]:
    """The joints of a 7R chain that, held at generic values (GENERIC_VALUES; some joints decompose only
    at special ones), leave a 6R arm with a decomposition."""
    names = []
    for name in chain.joint_names:
        try:
            for v in GENERIC_VALUES:
                _detect_reduced(chain, {name: v})
            names.append(name)
        except InvalidInputError:
            pass
    return names


def analytic_support(chain) -> str:
    """One line for ``urdfkin info``: whether method="analytic" solves the chain, and how."""
    try:
        return "yes: " + decompose(chain).description
    except InvalidInputError:
        pass
    names = fixable_joints(chain) if chain.n == 7 else []
    if names:
        return f"with one joint fixed (fixed={{name: value}}), one of: {', '.join(names)}"
    return "no (use an iterative method)"
