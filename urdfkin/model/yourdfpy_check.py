"""An independent second reading of a chain with yourdfpy (no Pinocchio, no urdfkin.model.intake).

yourdfpy parses the URDF; here the path base → tip is walked through yourdfpy's joints and the
chain is rebuilt from first principles with plain numpy:

    T_base_child(joint) = T_base_parent · origin · motion(held value)      (motion = I for moving joints)
    revolute / continuous:  ξ̄ = (ω, p × ω),  ω = R a / ‖a‖, p = joint origin, in base coordinates
    prismatic:              ξ̄ = (0, R a / ‖a‖)

with ``origin`` yourdfpy's 4×4 joint origin and ``a`` the joint axis as written (un-normalised axes
are normalised here).  Held joints (``locked``, and mimic followers of locked leaders) move by their
value.  :func:`yourdfpy_check` compares the result with a :class:`~urdfkin.chain.Chain`: screw axes,
home pose, link homes, factor and variable names, mimic coupling, limits.  Every disagreement is
reported (``problems``), never hidden.  Units: meters, radians.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np
import yourdfpy

MOVING_TYPES = ("revolute", "continuous", "prismatic")
DEFAULT_TOL = 1e-10


@dataclass
class YourdfpyReading:
    """The chain as yourdfpy reads it: factor names (m), screw axes (m, 6) (ω, v) in the base frame,
    home (4, 4), link_homes (m, 4, 4), variables (n names), coupling (variable_index, multiplier,
    offset) (m,) each, lower/upper (n,)."""

    factor_names: list[str]
    screw_axes: np.ndarray
    home: np.ndarray
    link_homes: np.ndarray
    variables: list[str]
    variable_index: np.ndarray
    multiplier: np.ndarray
    offset: np.ndarray
    lower: np.ndarray
    upper: np.ndarray


@dataclass
class YourdfpyCheck:
    """Result of the comparison: ``max_error`` (max abs difference of all numbers compared, inf when
    the structure differs), ``problems`` (one line per disagreement), ``passed``."""

    max_error: float
    problems: list[str] = field(default_factory=list)
    tol: float = DEFAULT_TOL

    @property
    def passed(self) -> bool:
        return bool(not self.problems and np.isfinite(self.max_error) and self.max_error <= self.tol)


def open_urdf(path) -> yourdfpy.URDF:
    """yourdfpy's reading of the file at ``path`` (no meshes, no scene graph)."""
    return yourdfpy.URDF.load(
        os.fspath(path), build_scene_graph=False, load_meshes=False,
        build_collision_scene_graph=False, load_collision_meshes=False,
    )


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' rotation about unit ``axis`` by ``angle`` (3, 3), written out here on purpose."""
    K = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


def _motion(joint, value: float) -> np.ndarray:
    """The 4×4 motion of a 1-dof joint by ``value`` in its joint frame."""
    a = np.asarray(joint.axis, dtype=float)
    a = a / np.linalg.norm(a)
    T = np.eye(4)
    if joint.type == "prismatic":
        T[:3, 3] = a * value
    else:
        T[:3, :3] = _rotation(a, value)
    return T


def read_chain(urdf, base: str, tip: str, locked=None, *, ignore_broken_mimic: bool = False) -> YourdfpyReading:
    """Read the chain ``base`` → ``tip`` (link or joint names) from ``urdf`` (a path or a yourdfpy.URDF).

    A name is a link if there is a link of that name (even when a joint has it too), else a joint
    standing for its child link — the same rule as :func:`urdfkin.model.convert.resolve_frame`."""
    urdf = urdf if isinstance(urdf, yourdfpy.URDF) else open_urdf(urdf)
    joints = {j.name: j for j in urdf.robot.joints}
    links = {link.name for link in urdf.robot.links}
    by_child = {j.child: j for j in urdf.robot.joints}
    base = joints[base].child if base not in links and base in joints else base
    tip = joints[tip].child if tip not in links and tip in joints else tip

    def mimic_of(j):
        mm = j.mimic
        if mm is None or j.type not in MOVING_TYPES or (ignore_broken_mimic and mm.joint not in joints):
            return None
        return mm.joint, 1.0 if mm.multiplier is None else float(mm.multiplier), 0.0 if mm.offset is None else float(mm.offset)

    held = {k: float(v) for k, v in dict(locked or {}).items()}
    for j in urdf.robot.joints:
        mm = mimic_of(j)
        if mm is not None and mm[0] in held:
            held[j.name] = mm[1] * held[mm[0]] + mm[2]

    path, link = [], tip
    while link != base:
        if link not in by_child:
            raise ValueError(f"yourdfpy: {base!r} is not an ancestor of {tip!r}")
        path.append(by_child[link])
        link = by_child[link].parent
    path.reverse()

    T = np.eye(4)
    names, axes, homes, variables, index, mults, offs = [], [], [], [], [], [], []
    for j in path:
        T = T @ np.asarray(j.origin if j.origin is not None else np.eye(4), dtype=float)
        if j.type not in MOVING_TYPES:
            continue
        if j.name in held:
            T = T @ _motion(j, held[j.name])
            continue
        a = np.asarray(j.axis, dtype=float)
        w = T[:3, :3] @ (a / np.linalg.norm(a))
        xi = np.concatenate([np.zeros(3), w]) if j.type == "prismatic" else np.concatenate([w, np.cross(T[:3, 3], w)])
        leader, mult, off = mimic_of(j) or (j.name, 1.0, 0.0)
        if leader not in variables:
            variables.append(leader)
        names.append(j.name)
        axes.append(xi)
        homes.append(T.copy())
        index.append(variables.index(leader))
        mults.append(mult)
        offs.append(off)

    def limits(name):
        j = joints[name]
        if j.type == "continuous" or j.limit is None:
            return -np.inf, np.inf
        return float(j.limit.lower or 0.0), float(j.limit.upper or 0.0)

    lim = np.array([limits(v) for v in variables], dtype=float).reshape(-1, 2)
    m = len(names)
    return YourdfpyReading(
        names, np.array(axes, dtype=float).reshape(m, 6), T, np.array(homes, dtype=float).reshape(m, 4, 4),
        variables, np.array(index, dtype=int), np.array(mults), np.array(offs), lim[:, 0], lim[:, 1],
    )


def _max_abs(a, b) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return np.inf
    if a.size == 0:
        return 0.0
    same = a == b  # equal infinities (unbounded limits) agree; a NaN never does
    with np.errstate(invalid="ignore"):
        diff = np.where(same, 0.0, np.abs(a - b))
    return float(np.max(np.where(np.isnan(diff), np.inf, diff)))


def yourdfpy_check(chain, urdf, *, locked=None, ignore_broken_mimic: bool = False, tol: float = DEFAULT_TOL,
                   base: str | None = None, tip: str | None = None) -> YourdfpyCheck:
    """Compare ``chain`` with yourdfpy's reading of ``urdf`` (path or yourdfpy.URDF) from ``base`` to
    ``tip`` (default ``chain.base`` and ``chain.tip``; pass the links urdfkin resolved them to) with the
    same ``locked`` joints.  Returns a :class:`YourdfpyCheck`."""
    base = chain.base if base is None else base
    tip = chain.tip if tip is None else tip
    try:
        r = read_chain(urdf, base, tip, locked, ignore_broken_mimic=ignore_broken_mimic)
    except (KeyError, ValueError) as err:
        return YourdfpyCheck(np.inf, [f"yourdfpy cannot read the chain {base} → {tip}: {err}"], tol)
    problems = []
    if list(r.factor_names) != list(chain.factor_names):
        problems.append(f"joints on the chain: yourdfpy {r.factor_names}, urdfkin {chain.factor_names}")
    if list(r.variables) != list(chain.joint_names):
        problems.append(f"joint variables: yourdfpy {r.variables}, urdfkin {chain.joint_names}")
    errors = {
        "screw axes": _max_abs(r.screw_axes, chain.screw_axes),
        "home pose": _max_abs(r.home, chain.home),
        "link homes": _max_abs(r.link_homes, chain.link_homes),
        "mimic multipliers": _max_abs(r.multiplier, chain.coupling.multiplier),
        "mimic offsets": _max_abs(r.offset, chain.coupling.offset),
        "lower limits": _max_abs(r.lower, chain.lower),
        "upper limits": _max_abs(r.upper, chain.upper),
    }
    if not np.array_equal(r.variable_index, chain.coupling.variable_index):
        errors["mimic variable index"] = np.inf
    for what, err in errors.items():
        if not err <= tol:
            problems.append(f"{what}: yourdfpy and urdfkin differ by {err:.3g} (tolerance {tol:g})")
    values = np.array(list(errors.values()), dtype=float)
    worst = float(np.max(values)) if values.size else 0.0  # np.max keeps a NaN (max() would drop it)
    return YourdfpyCheck(worst if np.isfinite(worst) else np.inf, problems, tol)
