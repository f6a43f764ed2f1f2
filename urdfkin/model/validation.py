"""Cross-validation of a chain against Pinocchio (FK, three Jacobians) and against yourdfpy.

For random chain configurations q within the limits (±π where unbounded), every other joint of the
robot at a random value too (free-flyer root included, so the base moves in the world), Pinocchio's
own ``framesForwardKinematics`` and ``computeFrameJacobian`` give the reference:

- FK: T_base_tip = oMf[base]⁻¹ · oMf[tip].
- space Jacobian (ours, base coordinates) = Ad(oMf[base]⁻¹) · WORLD, rows swapped (v; ω) → (ω; v).
- body Jacobian = LOCAL (tip coordinates do not depend on the base).
- world-aligned Jacobian = blockdiag(R_base_world, R_base_world) · LOCAL_WORLD_ALIGNED: the tip
  origin's velocity and the angular velocity, in base axes.

The chain's joints never move the base (a mimic follower above the base is refused when planning),
so columns of a Pinocchio Jacobian taken w.r.t. the chain's joints are the chain's.  Columns are
gathered with the velocity map G (nv, n) of :class:`~urdfkin.model.loading.LoadedRobot`: with Pinocchio's
mimic support (``pin.buildModelFromUrdf(..., mimic=True)``) Pinocchio itself sums the mimic joints
into their leader's column; when Pinocchio cannot build the model with mimic support (e.g.
example-robot-data's romeo), the followers are written into q and their columns summed with their
multipliers, and the report says so (``pinocchio_mimic``).  Errors are max absolute differences;
a non-finite difference (NaN or inf anywhere) makes the error inf, and the report fails.

The tolerance is relative to the chain's size, since round-off grows with it (a mobile base's
±999,999 m virtual joints put the tip 10⁶ m away, where every engine differs by ~1e-10 m): the
**length scale** L (meters) is the largest distance, at the sampled configurations, of the tip or any
link frame of the chain from the base origin, and of the base and the tip from Pinocchio's world
origin.  Position errors, and the linear-velocity rows of revolute Jacobian columns (m/rad), are
divided by L; rotation errors, the angular rows and the prismatic columns (unitless) are taken as they
are (the yourdfpy check likewise, see :mod:`urdfkin.model.yourdfpy_check`).  ``passed`` is
``max_relative_error <= tol``: with the default 1e-10, a 1 m arm passes within 1e-10 m, a 1 mm one
within 1e-13 m and a 10⁶ m one within 1e-4 m.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from numbers import Integral, Real

import numpy as np
import pinocchio as pin

from urdfkin import defaults
from urdfkin.lie import se3
from urdfkin.chain import Chain
from urdfkin.errors import InvalidInputError
from urdfkin.model.loading import LoadedRobot, UrdfChain, load_robot
from urdfkin.lie.screws import pin_jacobian_to_ours
from urdfkin.model.yourdfpy_check import YourdfpyCheck, scaled, yourdfpy_check

DEFAULT_TOL = defaults.VALIDATION_TOL
DEFAULT_SAMPLES = defaults.VALIDATION_SAMPLES


def worst_error(*errors) -> float:
    """The largest of ``errors`` (numbers or arrays of absolute errors), inf if any is NaN or infinite
    (Python's ``max`` would drop a NaN: ``max(0.0, nan) == 0.0``); 0.0 when there is nothing."""
    parts = [np.ravel(np.asarray(e, dtype=float)) for e in errors]
    a = np.concatenate(parts) if parts else np.zeros(0)
    if a.size == 0:
        return 0.0
    if not np.all(np.isfinite(a)):
        return float(np.inf)
    return float(np.max(a))


def jsonable(x):
    """``x`` made JSON-ready: arrays and tuples to lists, numpy scalars to Python ones, non-finite
    floats to None (JSON has no inf/NaN), recursively through dicts and lists."""
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, (float, np.floating)):
        return float(x) if np.isfinite(x) else None
    if isinstance(x, (np.integer, np.bool_)):
        return x.item()
    if isinstance(x, dict):
        return {k: jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    return x


def _check_samples(samples) -> int:
    if isinstance(samples, (bool, np.bool_)) or not isinstance(samples, Integral) or samples < 1:
        raise InvalidInputError(f"samples: must be an integer of at least 1, got {samples!r}")
    return int(samples)


def _check_tol(tol) -> float:
    if isinstance(tol, (bool, np.bool_)) or not isinstance(tol, Real) or not np.isfinite(tol) or tol <= 0:
        raise InvalidInputError(f"tol: must be a finite number > 0, got {tol!r}")
    return float(tol)


@dataclass
class ValidationReport:
    """Maximum absolute errors of the chain against Pinocchio and yourdfpy (meters, radians, unitless).

    ``tol``: the relative tolerance; ``length_scale``: L in meters (module docstring);
    ``max_relative_error``: the worst error with lengths divided by L, what ``tol`` is compared with.
    ``pinocchio_mimic``: None if the chain's robot has no mimic joint, else whether Pinocchio was built
    with mimic support; ``pinocchio_mimic_problem``: the first line of Pinocchio's message why not.
    ``passed``: every error finite, ``max_relative_error`` within ``tol``, and yourdfpy agrees (a NaN
    error fails).
    """

    robot: str
    base: str
    tip: str
    n: int
    joint_names: list[str]
    samples: int
    seed: int
    tol: float
    fk_position_max_error: float
    fk_rotation_max_error: float
    jacobian_space_max_error: float
    jacobian_body_max_error: float
    jacobian_world_aligned_max_error: float
    yourdfpy_max_error: float
    yourdfpy_problems: list[str] = field(default_factory=list)
    pinocchio_mimic: bool | None = None
    pinocchio_mimic_problem: str | None = None
    length_scale: float = 1.0
    max_relative_error: float = 0.0

    @property
    def position_tol(self) -> float:
        """The tolerance on positions in meters: tol · L."""
        return self.tol * self.length_scale

    @property
    def fk_max_error(self) -> float:
        return worst_error(self.fk_position_max_error, self.fk_rotation_max_error)

    @property
    def pinocchio_max_error(self) -> float:
        """Worst of the FK and Jacobian errors (inf if any is NaN or inf)."""
        return worst_error(self.fk_max_error, self.jacobian_space_max_error, self.jacobian_body_max_error,
                           self.jacobian_world_aligned_max_error)

    @property
    def max_error(self) -> float:
        return worst_error(self.pinocchio_max_error, self.yourdfpy_max_error)

    @property
    def passed(self) -> bool:
        err = self.max_relative_error
        return bool(np.isfinite(self.max_error) and np.isfinite(err) and err <= self.tol
                    and not self.yourdfpy_problems)

    def to_dict(self) -> dict:
        """JSON-ready dict: the CLI's keys (robot, tip, samples, fk_max_error, jacobian_*_max_error,
        yourdfpy_max_error, passed), ``tol_kind`` ("relative"), ``position_tol`` (m) and the details;
        a non-finite error becomes None."""
        d = asdict(self)
        d["fk_max_error"] = self.fk_max_error
        d["tol_kind"] = "relative"
        d["position_tol"] = self.position_tol
        d["passed"] = self.passed
        return jsonable(d)


def first_line(message: str | None) -> str | None:
    """The first non-empty line of a (possibly multi-line C++) message."""
    if message is None:
        return None
    lines = [line.strip() for line in str(message).splitlines() if line.strip()]
    return lines[0] if lines else ""


def _as_loaded(robot_or_chain, tip, base, locked) -> LoadedRobot:
    if isinstance(robot_or_chain, LoadedRobot):
        return robot_or_chain
    if isinstance(robot_or_chain, UrdfChain):
        if tip is not None or base is not None or locked is not None:
            raise InvalidInputError("validate: tip, base and locked come from the chain; do not pass them with a chain")
        c = robot_or_chain
        # Pinocchio's model as loaded (never changed by edits to the chain's arrays), the caller's numbers
        return LoadedRobot(c.loaded.robot, c.loaded.plan, c, c.loaded.locked)
    if isinstance(robot_or_chain, Chain):
        raise InvalidInputError(
            "validate: this Chain does not come from a URDF (use urdfkin.load); nothing to compare it with"
        )
    return load_robot(robot_or_chain, tip, base=base, locked=locked)


def pinocchio_reference(loaded: LoadedRobot, q_pin: np.ndarray) -> dict[str, np.ndarray]:
    """Pinocchio's T_base_tip (4, 4) ("fk"), the chain's three Jacobians (6, n), rows (ω; v), and the
    world positions of the base and the tip (2, 3) ("world_positions"), at q_pin (nq,)."""
    model, data = loaded.model, loaded.data
    G = loaded.velocity_map()
    pin.framesForwardKinematics(model, data, q_pin)
    T_world_base = data.oMf[loaded.base_frame_id].homogeneous
    T_base_world = se3.inverse(T_world_base)
    T = T_base_world @ data.oMf[loaded.tip_frame_id].homogeneous
    R = T_base_world[:3, :3]
    rotate = np.zeros((6, 6))
    rotate[:3, :3] = rotate[3:, 3:] = R

    def jac(ref):
        J = np.asarray(pin.computeFrameJacobian(model, data, q_pin, loaded.tip_frame_id, ref)).reshape(6, model.nv)
        return pin_jacobian_to_ours(J @ G)

    return {
        "fk": T,
        "world_positions": np.array([T_world_base[:3, 3], data.oMf[loaded.tip_frame_id].translation]),
        "space": se3.adjoint(T_base_world) @ jac(pin.ReferenceFrame.WORLD),
        "body": jac(pin.ReferenceFrame.LOCAL),
        "world_aligned": rotate @ jac(pin.ReferenceFrame.LOCAL_WORLD_ALIGNED),
    }


def validate(robot_or_chain, tip: str | None = None, *, base: str | None = None, locked=None,
             samples: int = DEFAULT_SAMPLES, seed: int = 0, tol: float = DEFAULT_TOL,
             yourdfpy_urdf=None) -> ValidationReport:
    """Compare a chain with Pinocchio and yourdfpy over ``samples`` random configurations.

    Args:
        robot_or_chain: a robot reference (name or path; then ``tip``, ``base``, ``locked`` as in
            :func:`urdfkin.load`), a chain from :func:`urdfkin.load`, or a :class:`LoadedRobot`.
        samples: random configurations (≥ 1); the chain's home configuration q = 0 is not among them.
        seed: seed of the random generator (chain q and the background joints).
        tol: relative tolerance for ``passed`` (lengths relative to the length scale, see the module
            docstring).
        yourdfpy_urdf: an already parsed ``yourdfpy.URDF`` of the same file (saves re-reading it).
    """
    samples, tol = _check_samples(samples), _check_tol(tol)
    loaded = _as_loaded(robot_or_chain, tip, base, locked)
    chain = loaded.chain
    rng = np.random.default_rng(seed)
    qs = chain.sample(samples, rng)
    ours = {"fk": chain.fk(qs)}
    for frame in ("space", "body", "world_aligned"):
        ours[frame] = chain.jacobian(qs, frame)
    diffs = {k: [] for k in ("position", "rotation", "space", "body", "world_aligned")}
    # distances from the base origin of the tip and every link frame, then from the world origin
    reach = [np.linalg.norm(chain.link_poses(qs)[..., :3, 3], axis=-1).ravel(),
             np.linalg.norm(ours["fk"][:, :3, 3], axis=-1)]
    for k, q in enumerate(qs):
        ref = pinocchio_reference(loaded, loaded.pinocchio_q(q, loaded.random_background(rng)))
        reach.append(np.linalg.norm(ref["world_positions"], axis=-1))
        diffs["position"].append(np.abs(ours["fk"][k, :3, 3] - ref["fk"][:3, 3]))
        diffs["rotation"].append(np.abs(ours["fk"][k, :3, :3] - ref["fk"][:3, :3]))
        for frame in ("space", "body", "world_aligned"):
            diffs[frame].append(np.abs(ours[frame][k] - ref[frame]))
    worst = {k: worst_error(*v) for k, v in diffs.items()}  # NaN anywhere → inf
    length = worst_error(*reach)
    relative = {"position": scaled(worst["position"], length), "rotation": worst["rotation"]}
    column_scale = np.ones((6, chain.n))  # (ω; v) rows: v of a revolute column is a length (m/rad)
    column_scale[3:, np.array([t == "R" for t in chain.joint_types], dtype=bool)] = length
    for frame in ("space", "body", "world_aligned"):
        relative[frame] = worst_error(*(scaled(d, column_scale) for d in diffs[frame]))

    robot = loaded.robot
    check: YourdfpyCheck = yourdfpy_check(
        chain, yourdfpy_urdf if yourdfpy_urdf is not None else robot.document.data,  # the checked bytes
        locked=chain.locked,
        ignore_broken_mimic=robot.ignore_broken_mimic, tol=tol,
        base=loaded.plan.base, tip=loaded.plan.tip_link,  # the links urdfkin resolved the names to
    )
    has_mimic = any(j.mimic is not None for j in robot.document.joints)
    return ValidationReport(
        robot=robot.name, base=chain.base, tip=chain.tip, n=chain.n, joint_names=list(chain.joint_names),
        samples=samples, seed=int(seed), tol=tol,
        fk_position_max_error=worst["position"], fk_rotation_max_error=worst["rotation"],
        jacobian_space_max_error=worst["space"], jacobian_body_max_error=worst["body"],
        jacobian_world_aligned_max_error=worst["world_aligned"],
        yourdfpy_max_error=check.max_error, yourdfpy_problems=list(check.problems),
        pinocchio_mimic=robot.check_mimic if has_mimic else None,
        pinocchio_mimic_problem=first_line(robot.check_mimic_problem) if has_mimic else None,
        length_scale=length,
        max_relative_error=worst_error(*relative.values(), check.max_relative_error),
    )
