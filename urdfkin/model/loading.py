"""``urdfkin.load``: a robot reference (name or URDF path) → a :class:`Chain` base → tip.

The data path: :func:`urdfkin.model.robots.resolve_robot` (names → files) → :func:`urdfkin.model.intake.read_urdf`
(safe reading and structural checks; Pinocchio never sees a file intake refused; a ``.xacro`` is
expanded first, :mod:`urdfkin.model.xacro`) → ``pin.buildModelFromXML`` of the checked bytes (no meshes,
no geometry) → :mod:`urdfkin.model.convert` (plan the path, read the
screw axes) → :class:`UrdfChain`.

Defaults:
- base: the URDF root link; when the path from the root to the tip starts with floating or planar
  joints (before any 1-dof joint), the chain starts at the child link of the last of them (a floating
  base is no part of a chain).
- tip: the robot's only leaf; for the tutorial arms (kind ``"tutorial"``) the link ``tool``;
  otherwise a robot with several leaves is refused with :class:`AmbiguousTipError` listing them.
- ``ignore_broken_mimic``: ``None`` = True for example-robot-data robots (a ``<mimic>`` whose leader
  does not exist is ignored, as Pinocchio does), False for files and tutorial arms.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from urdfkin.model import convert
from urdfkin.chain import Chain
from urdfkin.errors import AmbiguousTipError, InvalidInputError, UrdfReadError
from urdfkin.model.intake import ONE_DOF_TYPES, UrdfDocument
from urdfkin.model.quirks import read_limits_as_intake
from urdfkin.model.sources import read_source
from urdfkin.model.robots import KIND_EXAMPLE_ROBOT_DATA, KIND_TUTORIAL, RobotSource, resolve_robot

TUTORIAL_DEFAULT_TIP = "tool"
"""The tip of the tutorial arms when none is given (their gripper branches are other leaves)."""

# Half-width of the box from which validation draws free-flyer and planar translations (meters).
RANDOM_TRANSLATION = 1.0


class UrdfChain(Chain):
    """A :class:`Chain` read from a URDF, carrying what it was loaded from in one object, ``loaded``
    (:class:`LoadedRobot`: the opened robot with its URDF document and Pinocchio models and data, the
    chain's plan, the locked joints and the q mapping), so that validation, pages and reports reuse it
    instead of reading the URDF again.

    Shortcuts: ``source`` (:class:`~urdfkin.model.robots.RobotSource`), ``locked`` (joint → value held
    fixed), ``ignore_broken_mimic`` (how the file was read).
    """

    loaded: "LoadedRobot"

    @property
    def source(self) -> RobotSource:
        return self.loaded.robot.source

    @property
    def locked(self) -> dict:
        return dict(self.loaded.locked)

    @property
    def ignore_broken_mimic(self) -> bool:
        return self.loaded.robot.ignore_broken_mimic


@dataclass(eq=False)
class RobotModel:
    """An opened robot: its source, URDF document and Pinocchio models, built once for all its chains.

    Attributes:
        source: where the URDF is.
        document: intake's reading of the kinematic tree.
        ignore_broken_mimic: how intake read it.
        model: Pinocchio model without mimic support and without added root joint (for conversion).
        check_model: Pinocchio model for validation: with mimic support when Pinocchio can build it,
            and a free-flyer root joint when the example-robot-data loader adds one.
        check_mimic: whether ``check_model`` has mimic support; ``check_mimic_problem``: why not.
        data, check_data: a ``pin.Data`` of each model, reused by every computation on it.
    """

    source: RobotSource
    document: UrdfDocument
    ignore_broken_mimic: bool
    model: pin.Model
    check_model: pin.Model
    check_mimic: bool
    check_mimic_problem: str | None = None

    def __post_init__(self):
        # pin.Data of each model, made once: createData costs ~40 ms on a 100-joint robot
        self.data = self.model.createData()
        self.check_data = self.check_model.createData()

    @property
    def name(self) -> str:
        return self.source.name

    def leaves(self, base: str | None = None) -> list[str]:
        """Leaf links below ``base`` (default: the root), depth first, children in file order."""
        doc = self.document
        _check_frame_arg("base", base)
        start = doc.root if base is None else convert.resolve_frame(doc, self.name, base)
        out, todo = [], [start]
        while todo:
            link = todo.pop()
            kids = doc.children[link]
            if not kids:
                out.append(link)
            todo.extend(reversed(kids))
        return out

    def default_base(self, tip_link: str) -> str:
        """The root link, moved below any floating/planar joints that precede the first 1-dof joint."""
        base = self.document.root
        for j in self.document.path_to(tip_link):
            if j.type in ONE_DOF_TYPES:
                break
            if j.type in convert.MULTI_DOF_TYPES:
                base = j.child
        return base

    def default_tip(self, base: str | None = None) -> str:
        """The only leaf (below ``base``), or ``tool`` for a tutorial arm; AmbiguousTipError otherwise."""
        leaves = self.leaves(base)
        if len(leaves) == 1:
            return leaves[0]
        if self.source.kind == KIND_TUTORIAL and TUTORIAL_DEFAULT_TIP in leaves:
            return TUTORIAL_DEFAULT_TIP
        raise AmbiguousTipError(self.name, leaves)

    def chain(self, tip: str | None = None, base: str | None = None, locked=None,
              backend: str = "auto") -> "LoadedRobot":
        """The chain base → tip as a :class:`LoadedRobot` (chain + the Pinocchio mapping).

        ``tip``, ``base``: frame names (str) or None; ``locked``: a mapping joint name → finite value,
        or None; ``backend``: the chain's (see :class:`~urdfkin.chain.Chain`). InvalidInputError for
        anything else."""
        _check_frame_arg("tip", tip)
        _check_frame_arg("base", base)
        doc = self.document
        tip = self.default_tip(base) if tip is None else tip
        tip_link = convert.resolve_frame(doc, self.name, tip)
        base = self.default_base(tip_link) if base is None else base
        plan = convert.plan_chain(doc, self.name, base, tip, locked)
        chain = convert.chain_from_model(self.model, plan, doc, chain_class=UrdfChain, data=self.data)
        chain.backend = backend
        held = {name: plan.held[name] for name in dict(locked or {})}
        chain.loaded = LoadedRobot(self, plan, chain, held)
        return chain.loaded


def _check_frame_arg(what: str, name) -> None:
    """A tip/base argument must be a frame name (str) or None (InvalidInputError otherwise)."""
    if name is not None and not isinstance(name, str):
        raise InvalidInputError(f"{what}: expected a link or joint name (str) or None, got {type(name).__name__} {name!r}")


def _default_ignore_broken_mimic(source: RobotSource, flag: bool | None) -> bool:
    return source.kind == KIND_EXAMPLE_ROBOT_DATA if flag is None else bool(flag)


def open_robot(robot, *, ignore_broken_mimic: bool | None = None) -> RobotModel:
    """Resolve, read (intake first) and build the Pinocchio models of ``robot``.

    Args:
        robot: a name, a URDF path, a :class:`RobotSource` or an already opened :class:`RobotModel`.
        ignore_broken_mimic: see the module docstring.

    Raises:
        UnknownRobotError, UrdfReadError, UrdfStructureError subclasses (from robots and intake);
        UrdfReadError if Pinocchio cannot build a model of a file intake accepted.
    """
    if isinstance(robot, RobotModel):
        return robot
    source = robot if isinstance(robot, RobotSource) else resolve_robot(robot)
    ignore = _default_ignore_broken_mimic(source, ignore_broken_mimic)
    document = read_source(source, ignore_broken_mimic=ignore)  # before Pinocchio sees the text
    path = os.fspath(source.urdf_path)
    root_args = (pin.JointModelFreeFlyer(),) if source.free_flyer else ()
    xml = document.text  # the bytes intake checked, not the file again: what is checked is what is built
    try:
        model = pin.buildModelFromXML(xml)
        problem = None
        try:
            check_model, mimic = pin.buildModelFromXML(xml, *root_args, mimic=True), True
        except (ValueError, RuntimeError) as err:  # e.g. "The parent joint of the mimic joint is not in the kinematic tree"
            check_model, mimic, problem = pin.buildModelFromXML(xml, *root_args), False, str(err)
    except (ValueError, RuntimeError) as err:
        raise UrdfReadError(f"{path}: Pinocchio cannot build a model of it: {err}") from err
    for m in (model, check_model):
        read_limits_as_intake(m, document)  # lower > upper: no limit, as intake read it
    if not convert.mimic_table(document):
        problem = None
    return RobotModel(source, document, ignore, model, check_model, mimic, problem)


def list_tips(robot, base: str | None = None, *, ignore_broken_mimic: bool | None = None) -> list[str]:
    """The candidate tips of ``robot``: the leaf links (below ``base``), depth first in file order."""
    return open_robot(robot, ignore_broken_mimic=ignore_broken_mimic).leaves(base)


def load_robot(robot, tip: str | None = None, *, base: str | None = None, locked=None,
               ignore_broken_mimic: bool | None = None, backend: str = "auto") -> "LoadedRobot":
    """Like :func:`load`, returning the :class:`LoadedRobot` (chain, Pinocchio model, q mapping)."""
    return open_robot(robot, ignore_broken_mimic=ignore_broken_mimic).chain(tip, base, locked, backend)


def load(robot, tip: str | None = None, *, base: str | None = None, locked=None,
         ignore_broken_mimic: bool | None = None, backend: str = "auto") -> UrdfChain:
    """The chain of ``robot`` from ``base`` to ``tip`` in product-of-exponentials form.

    Args:
        robot: tutorial arm name (``"pincher"``), example-robot-data name (``"ur5"``) or URDF path.
        tip: any link or joint name (a joint's frame is its child link's); default: see module docstring.
        base: a link that is an ancestor of the tip; default: the URDF root link, moved below the
            floating/planar joints that precede the first 1-dof joint on the way to the tip.
        locked: joint name → value (radians/meters) held fixed and removed from the chain (grippers).
        ignore_broken_mimic: see module docstring.
        backend: the chain's backend, "auto" (default), "numpy" or "compiled" (see :class:`Chain`).

    Returns:
        :class:`UrdfChain` with screw axes (m, 6) (ω, v) in the base frame at q = 0, home T_base_tip,
        the URDF's joint names and limits (continuous joints unbounded), the mimic coupling, and
        ``loaded`` (:class:`LoadedRobot`): the Pinocchio model and data it was built from.

    Raises:
        UnknownRobotError, UrdfReadError, UrdfStructureError (bad robot or file), UnknownFrameError
        (tip/base/locked name), AmbiguousTipError (several leaves, no tip), ChainError (base is not an
        ancestor of tip, or no moving joint between them), UnsupportedJointError (floating/planar joint
        inside the chain), InvalidInputError (tip/base not a str, locked not a mapping of finite numbers).
    """
    return load_robot(robot, tip, base=base, locked=locked, ignore_broken_mimic=ignore_broken_mimic,
                      backend=backend).chain


@dataclass(eq=False)
class LoadedRobot:
    """A chain together with the Pinocchio model it is checked against and the map between their q.

    ``chain.q`` (n,) ↔ ``check_model`` q (nq,): the variables are written into their joints (angles as
    (cos, sin) for continuous joints), held joints at their values; without Pinocchio mimic support the
    followers are written as multiplier · q_leader + offset, with q_leader the chain's own value (or the
    held value) when the leader is a variable (or held) — never read back from (cos, sin), which
    would wrap a continuous leader's angle into (−π, π].  Joints off the chain keep the values of a
    background configuration (neutral by default).
    """

    robot: RobotModel
    plan: convert.ChainPlan
    chain: Chain
    locked: dict = None  # joint → value held fixed, as the caller gave them (plan.held has every held joint)

    def __post_init__(self):
        self.locked = dict(self.locked or {})
        m = self.robot.check_model
        name = self.robot.name
        self.base_frame_id = convert.link_frame_id(m, name, self.plan.base)
        self.tip_frame_id = convert.link_frame_id(m, name, self.plan.tip_link)
        self._var_ids = [convert.joint_id(m, name, v) for v in self.plan.variables]
        self._held = [(m.getJointId(j), v) for j, v in self.plan.held.items() if m.existJointName(j)]
        self._followers = []  # (follower id, leader name, leader id, multiplier, offset)
        if not self.robot.check_mimic:
            for f, (leader, mult, off) in convert.mimic_table(self.robot.document).items():
                if m.existJointName(f) and m.existJointName(leader):
                    self._followers.append((m.getJointId(f), leader, m.getJointId(leader), mult, off))

    @property
    def source(self) -> RobotSource:
        return self.robot.source

    @property
    def document(self) -> UrdfDocument:
        return self.robot.document

    @property
    def model(self) -> pin.Model:
        return self.robot.check_model

    @property
    def data(self) -> pin.Data:
        return self.robot.check_data

    def neutral(self) -> np.ndarray:
        """Pinocchio's neutral configuration of ``model``, (nq,)."""
        return pin.neutral(self.model)

    def random_background(self, rng: np.random.Generator) -> np.ndarray:
        """A random configuration (nq,) of every joint of ``model``: 1-dof joints within their limits
        (±π when unbounded), free flyers and planar joints anywhere in a ±1 m box with any orientation."""
        m = self.model
        q = pin.neutral(m)
        for jid in range(1, m.njoints):
            jm = m.joints[jid]
            i, nq, nv = jm.idx_q, jm.nq, jm.nv
            if nq == 1:
                lo, hi = m.lowerPositionLimit[i], m.upperPositionLimit[i]
                q[i] = rng.uniform(lo if np.isfinite(lo) else -np.pi, hi if np.isfinite(hi) else np.pi)
            elif nq == 2 and nv == 1:
                a = rng.uniform(-np.pi, np.pi)
                q[i:i + 2] = np.cos(a), np.sin(a)
            elif nq == 7 and nv == 6:  # free flyer: x y z, quaternion x y z w
                quat = rng.normal(size=4)
                q[i:i + 3] = rng.uniform(-RANDOM_TRANSLATION, RANDOM_TRANSLATION, 3)
                q[i + 3:i + 7] = quat / np.linalg.norm(quat)
            elif nq == 4 and nv == 3:  # planar: x y cos sin
                a = rng.uniform(-np.pi, np.pi)
                q[i:i + 4] = *rng.uniform(-RANDOM_TRANSLATION, RANDOM_TRANSLATION, 2), np.cos(a), np.sin(a)
        return q

    def pinocchio_q(self, q, background=None) -> np.ndarray:
        """Pinocchio configuration(s) of ``model`` for chain configuration(s) q (n,) → (nq,), (N, n) → (N, nq)."""
        q = self.chain.check_q(q)
        if q.ndim > 1:
            return np.stack([self.pinocchio_q(row, background) for row in q.reshape(-1, q.shape[-1])]).reshape(
                q.shape[:-1] + (self.model.nq,)
            )
        m = self.model
        out = (self.neutral() if background is None else np.array(background, dtype=float)).copy()
        if out.shape != (m.nq,):
            raise InvalidInputError(f"background: expected shape ({m.nq},), got {out.shape}")
        for jid, value in self._held:
            convert.set_joint_value(m, out, jid, value)
        for jid, value in zip(self._var_ids, q):
            convert.set_joint_value(m, out, jid, value)
        # joint → value as the chain knows it (unwrapped angles); the background only for leaders off the chain
        values = {**self.plan.held, **dict(zip(self.plan.variables, q.tolist()))}
        for fid, leader, lid, mult, off in self._followers:
            lead = values[leader] if leader in values else convert.get_joint_value(m, out, lid)
            convert.set_joint_value(m, out, fid, mult * lead + off)
        return out

    def velocity_map(self) -> np.ndarray:
        """G (nv, n) with v_pinocchio = G · q̇_chain: a Pinocchio Jacobian J (6, nv) gives the chain's as J G."""
        m = self.model
        G = np.zeros((m.nv, self.chain.n))
        for k, jid in enumerate(self._var_ids):
            G[m.joints[jid].idx_v, k] = 1.0
        for fid, _, lid, mult, _ in self._followers:
            if lid in self._var_ids:
                G[m.joints[fid].idx_v, self._var_ids.index(lid)] += mult
        return G
