"""Conversion: a URDF kinematic tree and its Pinocchio model → a :class:`~urdfkin.chain.Chain`.

Two steps, kept apart:

1. :func:`plan_chain` works on the URDF tree only (an :class:`~urdfkin.model.intake.UrdfDocument`): the
   joints on the path base → tip, which of them are POE factors, which are held fixed (``locked``,
   and mimic joints whose leader is locked), and the independent variables with the mimic
   coupling θ_i = multiplier_i · q[variable_index_i] + offset_i.  Fixed joints fold into the home
   pose.  Floating and planar joints on the path are refused.
2. :func:`chain_from_model` reads the numbers from a Pinocchio model built *without* mimic support
   (every URDF 1-dof joint its own variable): at the reference configuration q_ref (every joint at
   0 — continuous joints at (cos, sin) = (1, 0) — except the held joints at their values), the
   WORLD joint Jacobian column of each factor is that joint's unit twist in world coordinates
   (Pinocchio order (v, ω), converted with :func:`urdfkin.lie.screws.pin_to_twist`); re-expressed in the
   base link frame with Ad(T_world_base⁻¹) it is the screw axis ξ̄_i.  The home pose is
   M = T_world_base⁻¹ · T_world_tip at q_ref, and ``link_homes`` the same for each factor's child link.

Units are the URDF's: meters and radians.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from numbers import Real

import numpy as np
import pinocchio as pin

from urdfkin.constants import CONVERTED_UNIT_TOLERANCE

from urdfkin.lie import se3
from urdfkin.chain import Chain, Coupling
from urdfkin.errors import (
    ChainError,
    InvalidInputError,
    UnknownFrameError,
    UnsupportedJointError,
    nearest_names,
)
from urdfkin.model.intake import ONE_DOF_TYPES, JointSpec, UrdfDocument
from urdfkin.lie.screws import pin_to_twist

# Joint types a chain cannot hold: a floating base is no part of a chain, a planar joint has 3 dof.
MULTI_DOF_TYPES = frozenset({"floating", "planar"})

# Pinocchio joint models that are one revolute or prismatic joint (continuous: the "Unbounded" ones).
PIN_REVOLUTE = frozenset({"JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned"})
PIN_CONTINUOUS = frozenset(
    {"JointModelRUBX", "JointModelRUBY", "JointModelRUBZ", "JointModelRevoluteUnboundedUnaligned"}
)
PIN_PRISMATIC = frozenset({"JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned"})

# Tolerance on the unit-ness of the twists read from Pinocchio (its axes are normalised to ~1e-16)
# and on ω·v (a revolute joint has pitch 0; anything else would be a helical joint).
UNIT_TOL = CONVERTED_UNIT_TOLERANCE


@dataclass(frozen=True)
class ChainPlan:
    """Which URDF joints make the chain base → tip, and how they move (no numbers from Pinocchio).

    Attributes:
        robot: the robot's name (for messages).
        base: the base link; ``tip``: the tip frame as asked; ``tip_link``: the link it sits on.
        path: every URDF joint from ``base`` down to ``tip_link``, in order (fixed ones included).
        factors: the moving joints on the path, one POE factor each (m names), in path order.
        variables: the independent joint variables (n names): a factor's own name, or its mimic leader.
        variable_index, multiplier, offset: (m,) the coupling θ_i = multiplier_i q[variable_index_i] + offset_i.
        held: joint name → value of every joint held fixed: the ``locked`` ones and the mimic
            followers of locked leaders (radians or meters).
        lower, upper: (n,) limits of the variables from the URDF (±inf for continuous joints).
        continuous: (n,) whether each variable is a continuous joint.
        variable_types: n letters "R"/"P" (from each variable's URDF joint type).
    """

    robot: str
    base: str
    tip: str
    tip_link: str
    path: tuple[JointSpec, ...]
    factors: tuple[str, ...]
    variables: tuple[str, ...]
    variable_index: np.ndarray
    multiplier: np.ndarray
    offset: np.ndarray
    held: dict[str, float]
    lower: np.ndarray
    upper: np.ndarray
    continuous: np.ndarray
    variable_types: str


def resolve_frame(doc: UrdfDocument, robot: str, name: str) -> str:
    """The link a frame name stands for: a link is itself; a joint's frame coincides with its child link.

    Raises UnknownFrameError (with the nearest link and joint names) for anything else.
    """
    if name in doc.children:
        return name
    for j in doc.joints:
        if j.name == name:
            return j.child
    raise UnknownFrameError(robot, name, list(doc.links) + [j.name for j in doc.joints])


def path_between(doc: UrdfDocument, robot: str, base: str, tip_link: str) -> tuple[JointSpec, ...]:
    """URDF joints from link ``base`` down to link ``tip_link``; ChainError if base is not an ancestor."""
    full = doc.path_to(tip_link)
    if base == doc.root:
        return tuple(full)
    for k, j in enumerate(full):
        if j.parent == base:
            return tuple(full[k:])
    if tip_link == base:
        return ()
    above = " → ".join([doc.root] + [j.child for j in full])
    raise ChainError(
        f"{robot}: base link {base!r} is not an ancestor of tip link {tip_link!r} "
        f"(the tree path to the tip is {above})"
    )


def mimic_table(doc: UrdfDocument) -> dict[str, tuple[str, float, float]]:
    """follower joint → (leader, multiplier, offset) for every honoured ``<mimic>`` of the document."""
    return {
        j.name: (j.mimic.leader, float(j.mimic.multiplier), float(j.mimic.offset))
        for j in doc.joints
        if j.mimic is not None and j.type in ONE_DOF_TYPES
    }


def check_locked(doc: UrdfDocument, robot: str, locked) -> dict[str, float]:
    """Validate ``locked`` (a mapping joint name → finite number within limits, or None): existing
    1-dof, non-mimic joints.  InvalidInputError for a wrong type, UnknownFrameError for an unknown joint."""
    if locked is None:
        return {}
    if not isinstance(locked, Mapping):
        raise InvalidInputError(
            f"{robot}: locked: expected a mapping joint name → value, got {type(locked).__name__} {locked!r}"
        )
    out: dict[str, float] = {}
    specs = {j.name: j for j in doc.joints}
    for name, value in locked.items():
        if not isinstance(name, str):
            raise InvalidInputError(f"{robot}: locked: joint names must be strings, got {name!r}")
        if name not in specs:
            err = UnknownFrameError(robot, name, list(specs))
            hint = nearest_names(name, err.valid)
            err.args = (f"{robot}: locked: no joint named {name!r} to lock"
                        + (f" (nearest: {', '.join(hint)})" if hint else ""),)
            raise err
        spec = specs[name]
        if spec.type not in ONE_DOF_TYPES:
            raise InvalidInputError(f"{robot}: locked: joint {name!r} is a {spec.type} joint; only 1-dof joints lock")
        if spec.mimic is not None:
            raise InvalidInputError(
                f"{robot}: locked: joint {name!r} mimics {spec.mimic.leader!r}; lock its leader instead"
            )
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, Real):
            raise InvalidInputError(f"{robot}: locked: value of {name!r} is not a number: {value!r}")
        v = float(value)
        if not np.isfinite(v) or v < spec.lower or v > spec.upper:
            raise InvalidInputError(
                f"{robot}: locked: {name!r} = {v} is outside its limits [{spec.lower}, {spec.upper}]"
            )
        out[name] = v
    return out


def plan_chain(doc: UrdfDocument, robot: str, base: str, tip: str, locked=None) -> ChainPlan:
    """Plan the chain from link ``base`` to frame ``tip`` of ``doc`` (see :class:`ChainPlan`).

    Raises:
        UnknownFrameError: ``base``, ``tip`` or a ``locked`` joint does not exist.
        ChainError: ``base`` is not an ancestor of ``tip``, the path holds no moving joint, or a variable of the chain also moves a
            joint above the base (a mimic follower there), so the base itself would move.
        UnsupportedJointError: a floating or planar joint on the path.
        InvalidInputError: a bad ``locked`` entry.
    """
    base_link = resolve_frame(doc, robot, base)
    tip_link = resolve_frame(doc, robot, tip)
    path = path_between(doc, robot, base_link, tip_link)
    held = check_locked(doc, robot, locked)
    mimics = mimic_table(doc)
    for follower, (leader, mult, off) in mimics.items():  # followers of locked leaders are held too
        if leader in held:
            held[follower] = mult * held[leader] + off
    specs = {j.name: j for j in doc.joints}

    factors, variables, index, mults, offs = [], [], [], [], []
    for k, j in enumerate(path):
        if j.type in MULTI_DOF_TYPES:
            moves_below = any(b.type in ONE_DOF_TYPES and b.name not in held for b in path[k + 1:])
            hint = (f" (start the chain below it with base={j.child!r})" if moves_below
                    else " (no joint below it moves: no chain ends at this tip)")
            raise UnsupportedJointError(
                robot, j.name,
                f"a {j.type} joint inside the chain {base_link} → {tip}: a serial chain holds 1-dof joints only{hint}",
            )
        if j.type not in ONE_DOF_TYPES or j.name in held:
            continue
        leader, mult, off = mimics.get(j.name, (j.name, 1.0, 0.0))
        if leader not in variables:
            variables.append(leader)
        factors.append(j.name)
        index.append(variables.index(leader))
        mults.append(mult)
        offs.append(off)

    if not factors:
        raise ChainError(
            f"{robot}: the chain from {base_link!r} to {tip!r} has no moving joint "
            f"(every joint on the path is fixed{' or locked' if held else ''}): nothing to compute"
        )
    above = doc.path_to(base_link)
    for j in above:
        if j.name in variables:
            raise ChainError(
                f"{robot}: joint {j.name!r} above the base {base_link!r} leads a mimic joint of the chain: "
                "the base would move with the chain (choose a base above it, or lock it)"
            )
        if j.name in mimics and mimics[j.name][0] in variables:
            raise ChainError(
                f"{robot}: joint {j.name!r} above the base {base_link!r} mimics {mimics[j.name][0]!r}, a joint "
                "of the chain: the base would move with the chain (choose a base above it, or lock the leader)"
            )
    vspecs = [specs[v] for v in variables]
    return ChainPlan(
        robot=robot, base=base_link, tip=tip, tip_link=tip_link, path=path,
        factors=tuple(factors), variables=tuple(variables),
        variable_index=np.array(index, dtype=int), multiplier=np.array(mults, dtype=float),
        offset=np.array(offs, dtype=float), held=held,
        lower=np.array([s.lower for s in vspecs], dtype=float).reshape(-1),
        upper=np.array([s.upper for s in vspecs], dtype=float).reshape(-1),
        continuous=np.array([s.type == "continuous" for s in vspecs], dtype=bool).reshape(-1),
        variable_types="".join("P" if s.type == "prismatic" else "R" for s in vspecs),
    )


# ----------------------------------------------------------------------------------------- Pinocchio


def joint_id(model: pin.Model, robot: str, name: str) -> int:
    """Pinocchio joint index of the URDF joint ``name`` (UnsupportedJointError if the model lacks it)."""
    if not model.existJointName(name):
        raise UnsupportedJointError(robot, name, "Pinocchio's model has no joint of this name")
    return model.getJointId(name)


def link_frame_id(model: pin.Model, robot: str, link: str) -> int:
    """Pinocchio frame index of the BODY frame of URDF link ``link``."""
    if not model.existFrame(link, pin.FrameType.BODY):
        raise UnknownFrameError(robot, link, [f.name for f in model.frames if f.type == pin.FrameType.BODY])
    return model.getFrameId(link, pin.FrameType.BODY)


def set_joint_value(model: pin.Model, q: np.ndarray, jid: int, value: float) -> None:
    """Write the 1-dof joint value (radians or meters) of joint ``jid`` into Pinocchio's ``q`` in place.

    Continuous joints are stored as (cos, sin); mimic joints (nq = 0 in a model with mimic support)
    have no entry of their own and are left alone.
    """
    jm = model.joints[jid]
    if jm.nq == 1:
        q[jm.idx_q] = value
    elif jm.nq == 2 and jm.nv == 1:
        q[jm.idx_q], q[jm.idx_q + 1] = np.cos(value), np.sin(value)
    elif jm.nq != 0:
        raise InvalidInputError(f"joint {model.names[jid]!r} ({jm.shortname()}) is not a 1-dof joint")


def get_joint_value(model: pin.Model, q: np.ndarray, jid: int) -> float:
    """The 1-dof joint value of joint ``jid`` in Pinocchio's ``q`` (the angle for (cos, sin) joints)."""
    jm = model.joints[jid]
    if jm.nq == 1:
        return float(q[jm.idx_q])
    if jm.nq == 2 and jm.nv == 1:
        return float(np.arctan2(q[jm.idx_q + 1], q[jm.idx_q]))
    raise InvalidInputError(f"joint {model.names[jid]!r} ({jm.shortname()}) is not a 1-dof joint")


def reference_configuration(model: pin.Model, plan: ChainPlan) -> np.ndarray:
    """q_ref for the model without mimic support: neutral, held joints at their values, (nq,)."""
    q = pin.neutral(model)
    for name, value in plan.held.items():
        if model.existJointName(name):
            set_joint_value(model, q, model.getJointId(name), value)
    return q


def _check_joint_model(model: pin.Model, plan: ChainPlan, jid: int, urdf_type: str) -> None:
    short = model.joints[jid].shortname()
    expected = {"revolute": PIN_REVOLUTE, "continuous": PIN_CONTINUOUS, "prismatic": PIN_PRISMATIC}[urdf_type]
    if short not in expected:
        raise UnsupportedJointError(
            plan.robot, model.names[jid], f"URDF type {urdf_type} became Pinocchio {short}, which a chain cannot hold"
        )


def _checked_axis(plan: ChainPlan, name: str, xi: np.ndarray, urdf_type: str) -> np.ndarray:
    """The unit twist ``xi`` (6,) after checking it is revolute (‖ω‖ = 1, ω·v = 0) or prismatic (ω = 0, ‖v‖ = 1)."""
    w, v = xi[:3], xi[3:]
    nw = np.linalg.norm(w)
    if urdf_type == "prismatic":
        ok = nw < UNIT_TOL and abs(np.linalg.norm(v) - 1.0) < UNIT_TOL
    else:
        ok = abs(nw - 1.0) < UNIT_TOL and abs(w @ v) < UNIT_TOL
    if not ok:
        raise UnsupportedJointError(
            plan.robot, name, f"the twist read from Pinocchio {np.round(xi, 12).tolist()} is not a unit {urdf_type} twist"
        )
    return xi


def chain_from_model(model: pin.Model, plan: ChainPlan, doc: UrdfDocument, chain_class: type = Chain,
                     data: pin.Data | None = None) -> Chain:
    """Build the :class:`Chain` of ``plan`` from ``model``, a Pinocchio model of ``doc`` WITHOUT mimic support.

    Screw axes (m, 6), (ω, v) in the base link frame at q = 0 (held joints at their values); home
    (4, 4) T_base_tip; link_homes (m, 4, 4) T_base_child for each factor's child link.
    ``chain_class``: :class:`Chain` or a subclass with the same constructor; ``data``: a ``pin.Data``
    of ``model`` to reuse (made here if None).
    """
    specs = {j.name: j for j in doc.joints}
    data = model.createData() if data is None else data
    q_ref = reference_configuration(model, plan)
    pin.computeJointJacobians(model, data, q_ref)  # also runs forwardKinematics
    pin.updateFramePlacements(model, data)
    T_world_base = data.oMf[link_frame_id(model, plan.robot, plan.base)].homogeneous
    T_base_world = se3.inverse(T_world_base)
    Ad_base_world = se3.adjoint(T_base_world)

    # eigenpy hands a 6×1 matrix over as a 1-D vector: reshape so one-joint models work too
    J_world = np.asarray(data.J).reshape(6, model.nv)
    axes, link_homes, link_names = [], [], []
    for name in plan.factors:
        jid = joint_id(model, plan.robot, name)
        spec = specs[name]
        _check_joint_model(model, plan, jid, spec.type)
        column = J_world[:, model.joints[jid].idx_v]  # WORLD, Pinocchio order (v, ω)
        xi = Ad_base_world @ pin_to_twist(column)
        axes.append(_checked_axis(plan, name, xi, spec.type))
        link_names.append(spec.child)
        link_homes.append(T_base_world @ data.oMf[link_frame_id(model, plan.robot, spec.child)].homogeneous)
    home = T_base_world @ data.oMf[link_frame_id(model, plan.robot, plan.tip_link)].homogeneous

    m = len(plan.factors)
    return chain_class(
        np.array(axes, dtype=float).reshape(m, 6),
        home,
        list(plan.variables),
        plan.variable_types,
        plan.lower,
        plan.upper,
        name=plan.robot,
        base=plan.base,
        tip=plan.tip,
        link_names=link_names,
        link_homes=np.array(link_homes, dtype=float).reshape(m, 4, 4),
        continuous=plan.continuous,
        coupling=Coupling(plan.variable_index, plan.multiplier, plan.offset),
        factor_names=list(plan.factors),
    )
