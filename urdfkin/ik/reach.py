"""A quick, conservative reach test: targets that no configuration can reach, found without iterating.

For points o_i on consecutive revolute joint axes, o_i and o_{i+1} are both fixed in link i, so their
distance never changes; a prismatic joint changes a distance by at most its travel. Hence for every q

    ‖p_tip(q) − o_1‖ ≤ Σ_i ‖o_{i+1} − o_i‖ (at rest) + Σ_prismatic max(|lower|, |upper|) + ‖p_tip(0) − o_last‖.

A target farther than this from o_1 is out of reach (the converse does not hold: the bound ignores
limits and inner holes). o_1 is the point of axis 1 nearest the base origin; each next o_{i+1} the point
of axis i+1 nearest o_i.
"""

from __future__ import annotations

import numpy as np

from urdfkin.lie.screws import axis_point

# Slack added to the bound (relative and absolute, meters) so rounding never rejects a reachable target.
REACH_SLACK_REL = 1e-9
REACH_SLACK_ABS = 1e-9


def _nearest_on_axis(xi, point) -> np.ndarray:
    w = xi[:3] / np.linalg.norm(xi[:3])
    p = axis_point(xi)
    return p + w * np.dot(point - p, w)


_CACHE: dict = {}
_CACHE_MAX = 64


def reach_bound(chain) -> tuple[np.ndarray, float]:
    """(center o_1 (3,), radius in meters) with ‖p_tip(q) − o_1‖ ≤ radius for all q; radius may be inf.

    Memoised on the chain's geometry and limits (solve() asks for it on every call)."""
    c = chain.coupling
    key = b"".join(
        np.ascontiguousarray(a, dtype=float).tobytes()
        for a in (chain.screw_axes, chain.home, chain.lower, chain.upper, c.variable_index, c.multiplier, c.offset)
    )
    if key not in _CACHE:
        if len(_CACHE) >= _CACHE_MAX:
            _CACHE.clear()
        _CACHE[key] = _reach_bound(chain)
    center, radius = _CACHE[key]
    return center.copy(), radius


def _reach_bound(chain) -> tuple[np.ndarray, float]:
    S = chain.screw_axes
    revolute = np.linalg.norm(S[:, :3], axis=1) > 0.5
    radius = 0.0
    center = None
    last = None
    for i in range(chain.m):
        if not revolute[i]:
            k = chain.coupling.variable_index[i]
            travel = max(abs(chain.lower[k]), abs(chain.upper[k])) * abs(chain.coupling.multiplier[i])
            radius += travel + abs(chain.coupling.offset[i])
            continue
        o = _nearest_on_axis(S[i], np.zeros(3) if last is None else last)
        if last is None:
            center = o
        else:
            radius += float(np.linalg.norm(o - last))
        last = o
    if center is None:  # no revolute joint: measure from the tip at rest
        center = chain.home[:3, 3].copy()
        return center, radius
    radius += float(np.linalg.norm(chain.home[:3, 3] - last))
    return center, radius


def out_of_reach(chain, kind: str, T_d, position_tolerance: float = 0.0) -> tuple[np.ndarray, np.ndarray, float]:
    """For targets T_d (N, 4, 4): (unreachable (N,) bool, distance of each target from o_1, the radius).

    A target counts as unreachable only when it lies farther than radius + position_tolerance [m] (plus
    the rounding slack) from o_1: a point within the tolerance of the reach can still be met to that
    tolerance by a tip on the boundary. Planar targets are measured in the xy-plane (a planar chain keeps
    its tip at one height)."""
    center, radius = reach_bound(chain)
    d = T_d[:, :3, 3] - center
    if kind in ("planar", "planar_position"):
        d = d[:, :2]
    dist = np.linalg.norm(d, axis=1)
    limit = radius * (1 + REACH_SLACK_REL) + REACH_SLACK_ABS + float(position_tolerance)
    return dist > limit, dist, radius
