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

Tolerances are relative to the chain's size: lengths (home and link-home translations, the ``v`` of
revolute screw axes) are compared relative to the chain's length scale at home (the largest distance of
a link frame from the base origin, :func:`home_length_scale`), limits relative to max(1, |limit|), the
rest (rotations, unit axes, mimic numbers) absolutely.  A ``<limit>`` with lower > upper reads as no
limit, as intake reads it (:mod:`urdfkin.model.quirks`).
"""

from __future__ import annotations

import io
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
    the structure differs), ``max_relative_error`` (the same, lengths divided by the length scale and
    limits by max(1, |limit|)), ``problems`` (one line per disagreement), ``passed``."""

    max_error: float
    problems: list[str] = field(default_factory=list)
    tol: float = DEFAULT_TOL
    max_relative_error: float | None = None

    @property
    def passed(self) -> bool:
        rel = self.max_error if self.max_relative_error is None else self.max_relative_error
        return bool(not self.problems and np.isfinite(rel) and rel <= self.tol)


def open_urdf(urdf) -> yourdfpy.URDF:
    """yourdfpy's reading (no meshes, no scene graph) of ``urdf``: the URDF text as bytes (e.g. intake's
    checked ``document.data``), or the path of a file."""
    source = io.BytesIO(urdf) if isinstance(urdf, (bytes, bytearray)) else os.fspath(urdf)
    return yourdfpy.URDF.load(
        source, build_scene_graph=False, load_meshes=False,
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
    """Read the chain ``base`` → ``tip`` (link or joint names) from ``urdf`` (bytes, a path or a yourdfpy.URDF).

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
        lower, upper = float(j.limit.lower or 0.0), float(j.limit.upper or 0.0)
        return (-np.inf, np.inf) if lower > upper else (lower, upper)  # lower > upper: no limit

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


def home_length_scale(chain) -> float:
    """The chain's length scale at home (meters): the largest distance from the base origin of the tip
    and of every link frame on the chain at q = 0 (0.0 when they all sit at the origin)."""
    points = np.concatenate([np.asarray(chain.link_homes, float).reshape(-1, 4, 4)[:, :3, 3],
                             np.asarray(chain.home, float)[None, :3, 3]])
    return float(np.max(np.linalg.norm(points, axis=1)))


def scaled(error, scale) -> np.ndarray:
    """``error / scale`` elementwise, with 0 / 0 = 0 (an exact zero where the scale is zero) and
    x / 0 = inf; NaN stays NaN."""
    error, scale = np.asarray(error, dtype=float), np.asarray(scale, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = error / scale
    return np.where((error == 0) & (scale == 0), 0.0, np.where((scale == 0) & (error != 0), np.inf, out))


def _abs_diff(a, b) -> np.ndarray | None:
    """|a - b| elementwise (equal infinities agree, NaN → inf), None when the shapes differ."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return None
    with np.errstate(invalid="ignore"):
        diff = np.where(a == b, 0.0, np.abs(a - b))
    return np.where(np.isnan(diff), np.inf, diff)


def _worst(x) -> float:
    return float(np.max(x)) if x is not None and np.size(x) else (0.0 if x is not None else np.inf)


def yourdfpy_check(chain, urdf, *, locked=None, ignore_broken_mimic: bool = False, tol: float = DEFAULT_TOL,
                   base: str | None = None, tip: str | None = None) -> YourdfpyCheck:
    """Compare ``chain`` with yourdfpy's reading of ``urdf`` (URDF bytes, a path or a yourdfpy.URDF)
    from ``base`` to ``tip`` (default ``chain.base`` and ``chain.tip``; pass the links urdfkin resolved
    them to) with the same ``locked`` joints.  ``tol`` is relative (see the module docstring).
    Returns a :class:`YourdfpyCheck`."""
    base = chain.base if base is None else base
    tip = chain.tip if tip is None else tip
    try:
        r = read_chain(urdf, base, tip, locked, ignore_broken_mimic=ignore_broken_mimic)
    except (KeyError, ValueError) as err:
        return YourdfpyCheck(np.inf, [f"yourdfpy cannot read the chain {base} → {tip}: {err}"], tol, np.inf)
    problems = []
    if list(r.factor_names) != list(chain.factor_names):
        problems.append(f"joints on the chain: yourdfpy {r.factor_names}, urdfkin {chain.factor_names}")
    if list(r.variables) != list(chain.joint_names):
        problems.append(f"joint variables: yourdfpy {r.variables}, urdfkin {chain.joint_names}")
    length = home_length_scale(chain)
    S = np.asarray(chain.screw_axes, dtype=float)
    revolute = np.linalg.norm(S[:, :3], axis=1) > 0  # a prismatic axis has ω = 0, its v is a unit vector
    screw_scale = np.ones_like(S)
    screw_scale[:, 3:] = np.where(revolute, length, 1.0)[:, None]
    pose_scale = np.ones((4, 4))
    pose_scale[:3, 3] = length  # translations are lengths, rotations unitless

    def limit_scale(v):
        return np.maximum(1.0, np.where(np.isfinite(v), np.abs(np.asarray(v, dtype=float)), 1.0))

    pairs = {  # what -> (|yourdfpy - urdfkin| or None when the shapes differ, scale)
        "screw axes": (_abs_diff(r.screw_axes, S), screw_scale),
        "home pose": (_abs_diff(r.home, chain.home), pose_scale),
        "link homes": (_abs_diff(r.link_homes, chain.link_homes), pose_scale),
        "mimic multipliers": (_abs_diff(r.multiplier, chain.coupling.multiplier), 1.0),
        "mimic offsets": (_abs_diff(r.offset, chain.coupling.offset), 1.0),
        "lower limits": (_abs_diff(r.lower, chain.lower), limit_scale(chain.lower)),
        "upper limits": (_abs_diff(r.upper, chain.upper), limit_scale(chain.upper)),
    }
    errors, relative = {}, {}
    for what, (diff, scale) in pairs.items():
        errors[what] = _worst(diff)
        relative[what] = _worst(None if diff is None else scaled(diff, np.broadcast_to(scale, diff.shape)))
    if not np.array_equal(r.variable_index, chain.coupling.variable_index):
        errors["mimic variable index"] = relative["mimic variable index"] = np.inf
    for what, err in relative.items():
        if not err <= tol:
            problems.append(f"{what}: yourdfpy and urdfkin differ by {errors[what]:.3g} (relative {err:.3g}, "
                            f"tolerance {tol:g} relative to the length scale {length:.3g} m)")
    worst = float(np.max(list(errors.values()))) if errors else 0.0  # np.max keeps a NaN (max() would drop it)
    worst_rel = float(np.max(list(relative.values()))) if relative else 0.0
    return YourdfpyCheck(worst if np.isfinite(worst) else np.inf, problems, tol,
                         worst_rel if np.isfinite(worst_rel) else np.inf)
