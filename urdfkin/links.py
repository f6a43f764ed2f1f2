"""The link-frame form of a serial chain (tutorial Eq. 5.1 / 10.2), and its conversion to POE.

    T_base_tool(q) = X_1 · Z_1(q_1) · X_2 · Z_2(q_2) · … · X_n · Z_n(q_n) · X_t            (Eq. 10.2)

X_1 = X_1^s places joint 1 in the base frame, X_j = X_j^{j-1} places joint j in the frame of link j-1,
and X_t = X_t^n places the tool in the frame of link n: all fixed 4×4 rigid transforms, stored as one
array ``fixed`` of shape (n + 1, 4, 4) = (X_1, …, X_n, X_t). Z_j(q) is the joint's own motion, about or
along a unit axis a_j given in the joint's frame (local z by default, as in the DH convention):

    revolute  "R":  Z_j(q) = [[Rot(a_j, q), 0], [0, 1]]      (q in radians)
    prismatic "P":  Z_j(q) = [[I, a_j q], [0, 1]]            (q in meters)

Link frame j is T_j^s(q) = X_1 Z_1(q_1) … X_j Z_j(q_j): the frame of joint j, carried by link j.
:meth:`LinkChain.to_chain` turns the form into product-of-exponentials form: the screw axis of joint j
is the local unit twist carried to the base at rest, ξ̄_j = Ad_{T_j^s(0)} (a_j, 0) (revolute) or
Ad_{T_j^s(0)} (0, a_j) (prismatic), and the home pose is X_1 X_2 … X_n X_t.

Twists are (ω, v), rotation first. Units: meters, radians.
"""

from __future__ import annotations

import numpy as np

from urdfkin.constants import MIN_AXIS_NORM  # shorter joint axes have no direction
from urdfkin.lie import se3
from urdfkin.lie._arrays import as_float_array
from urdfkin.chain import Chain
from urdfkin.errors import InvalidInputError
from urdfkin.planar import embed_se2
from urdfkin.wording import counted

JOINT_TYPES = "RP"

# Local joint axis used when none is given: z, as in the DH convention (App. A).
DEFAULT_AXIS = (0.0, 0.0, 1.0)



def check_joint_types(joint_types, n: int) -> str:
    """``joint_types`` as a string of ``n`` letters "R"/"P" (default all "R"); else InvalidInputError."""
    if joint_types is None:
        return "R" * n
    if not isinstance(joint_types, str):
        raise InvalidInputError(f"joint_types: must be a string of 'R'/'P' letters, got {joint_types!r}")
    if len(joint_types) != n:
        raise InvalidInputError(f"joint_types: {joint_types!r} has {len(joint_types)} letters for {counted(n, 'joint')}")
    bad = sorted(set(joint_types) - set(JOINT_TYPES))
    if bad:
        raise InvalidInputError(
            f"joint_types: {joint_types!r} holds {', '.join(map(repr, bad))}; use 'R' (revolute) or 'P' (prismatic)"
        )
    return joint_types


def _check_limits(values, n: int, name: str, fill: float) -> np.ndarray:
    if values is None:
        return np.full(n, fill)
    a = np.asarray(values, dtype=float)
    if a.shape != (n,):
        raise InvalidInputError(f"{name}: expected shape ({n},), got {a.shape}")
    if np.any(np.isnan(a)):
        raise InvalidInputError(f"{name}: contains NaN")
    return a


def joint_transforms(joint_types: str, axes, q) -> np.ndarray:
    """Z_j(q_j) for every joint, (..., n, 4, 4).

    joint_types: n letters "R"/"P"; axes: (n, 3) unit axes in each joint's frame; q: (..., n).
    """
    axes = np.asarray(axes, dtype=float)
    q = np.asarray(q, dtype=float)
    revolute = np.array([t == "R" for t in joint_types])
    # Z_j = exp(ξ_local q_j) with ξ_local = (a_j, 0) for "R" and (0, a_j) for "P".
    local = np.zeros(axes.shape[:-1] + (6,))
    local[revolute, :3] = axes[revolute]
    local[~revolute, 3:] = axes[~revolute]
    return se3.exp(local * q[..., :, None])


class LinkChain:
    """A serial chain in link-frame form, Eq. 5.1 / 10.2.

    Args:
        fixed: (n + 1, 4, 4) fixed transforms (X_1^s, X_2^1, …, X_n^{n-1}, X_t^n), meters.
        joint_types: string of n letters, "R" revolute or "P" prismatic (default all "R").
        axes: (n, 3) joint axes in each joint's own frame (normalised here); default local z.
        joint_names, lower, upper: n names and limits (radians or meters, default ±inf).
        name, base, tip: the robot's name and the names of the base and tool frames.
        link_names: n names of the link frames T_j^s (default "link1" … "linkn").

    Attributes: ``n``, ``fixed``, ``joint_types``, ``axes``, ``joint_names``, ``lower``, ``upper``,
    ``name``, ``base``, ``tip``, ``link_names``.
    """

    def __init__(
        self,
        fixed,
        joint_types=None,
        axes=None,
        joint_names=None,
        lower=None,
        upper=None,
        *,
        name: str = "link_chain",
        base: str = "base",
        tip: str = "tool",
        link_names=None,
    ):
        X = as_float_array(fixed, (4, 4), "fixed")
        if X.ndim != 3 or X.shape[0] < 2:
            raise InvalidInputError(
                f"fixed: expected (n + 1, 4, 4) transforms X_1 … X_n, X_t for n ≥ 1 joints, got shape {X.shape}"
            )
        self.fixed = np.array(se3.check_rigid_transform(X, "fixed"))
        n = X.shape[0] - 1
        self.n = n
        self.joint_types = check_joint_types(joint_types, n)
        if axes is None:
            axes = np.broadcast_to(DEFAULT_AXIS, (n, 3))
        A = as_float_array(axes, (3,), "axes")
        if A.shape != (n, 3):
            raise InvalidInputError(f"axes: expected shape ({n}, 3), got {A.shape}")
        norms = np.linalg.norm(A, axis=-1)
        if not np.all(np.isfinite(A)) or np.any(norms < MIN_AXIS_NORM):
            raise InvalidInputError("axes: every joint axis must be a finite, non-zero 3-vector")
        self.axes = A / norms[:, None]
        self.joint_names = list(joint_names) if joint_names is not None else [f"joint{i + 1}" for i in range(n)]
        self.link_names = list(link_names) if link_names is not None else [f"link{i + 1}" for i in range(n)]
        if len(self.joint_names) != n or len(self.link_names) != n:
            raise InvalidInputError(
                f"{n} joints but {len(self.joint_names)} joint_names and {len(self.link_names)} link_names"
            )
        self.lower = _check_limits(lower, n, "lower", -np.inf)
        self.upper = _check_limits(upper, n, "upper", np.inf)
        if np.any(self.lower > self.upper):
            raise InvalidInputError("lower limits must not exceed upper limits")
        self.name, self.base, self.tip = name, base, tip

    def check_q(self, q) -> np.ndarray:
        """``q`` as a float array (..., n), finite; else InvalidInputError."""
        try:
            a = np.asarray(q, dtype=float)
        except (TypeError, ValueError):
            raise InvalidInputError(f"q: not an array of numbers: {q!r}") from None
        if a.ndim == 0 or a.shape[-1] != self.n:
            raise InvalidInputError(f"q: {self.name} has {counted(self.n, 'joint variable')}, got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise InvalidInputError("q: contains NaN or inf")
        return a

    def joint_transforms(self, q) -> np.ndarray:
        """Z_j(q_j) for every joint, (..., n, 4, 4)."""
        return joint_transforms(self.joint_types, self.axes, self.check_q(q))

    def link_poses(self, q) -> np.ndarray:
        """Link frames T_j^s(q) = X_1 Z_1(q_1) … X_j Z_j(q_j) in the base frame, (..., n, 4, 4)."""
        Z = self.joint_transforms(q)
        out = np.empty(Z.shape)
        T = np.broadcast_to(np.eye(4), Z.shape[:-3] + (4, 4))
        for j in range(self.n):
            T = T @ self.fixed[j] @ Z[..., j, :, :]
            out[..., j, :, :] = T
        return out

    def fk(self, q) -> np.ndarray:
        """Tool pose T_base_tool(q) = T_n^s(q) X_t, Eq. 10.2: q (..., n) → (..., 4, 4)."""
        return self.link_poses(q)[..., -1, :, :] @ self.fixed[-1]

    @property
    def link_homes(self) -> np.ndarray:
        """Link frames at rest, T_j^s(0) = X_1 … X_j, (n, 4, 4)."""
        return self.link_poses(np.zeros(self.n))

    @property
    def home(self) -> np.ndarray:
        """Tool pose at rest, X_1 X_2 … X_n X_t, (4, 4)."""
        return self.fk(np.zeros(self.n))

    def local_twists(self) -> np.ndarray:
        """Unit twist of each joint in its own frame: (a_j, 0) for "R", (0, a_j) for "P", (n, 6)."""
        out = np.zeros((self.n, 6))
        for j, t in enumerate(self.joint_types):
            out[j, :3] = self.axes[j] if t == "R" else 0.0
            out[j, 3:] = self.axes[j] if t == "P" else 0.0
        return out

    def screw_axes(self) -> np.ndarray:
        """Screw axes in the base frame at rest, ξ̄_j = Ad_{T_j^s(0)} (local unit twist), (n, 6)."""
        return np.einsum("nij,nj->ni", se3.adjoint(self.link_homes), self.local_twists())

    def to_chain(self, link_homes=None) -> Chain:
        """The same chain in POE form (Eq. 10.3): a :class:`~urdfkin.chain.Chain` with equal FK.

        ``link_homes`` (n, 4, 4) overrides the link frames at rest (default T_j^s(0)); use it when the
        frames the caller calls links differ from the joint frames by a fixed offset (e.g. distal DH).
        """
        return Chain(
            self.screw_axes(),
            self.home,
            self.joint_names,
            self.joint_types,
            self.lower,
            self.upper,
            name=self.name,
            base=self.base,
            tip=self.tip,
            link_names=self.link_names,
            link_homes=self.link_homes if link_homes is None else link_homes,
        )

    def __repr__(self) -> str:
        return f"LinkChain({self.name!r}: {self.base} → {self.tip}, {counted(self.n, 'joint')} {self.joint_types})"


def planar_link_chain(fixed, joint_types=None, directions=None, **kwargs) -> LinkChain:
    """A planar chain in link-frame form, from 3×3 SE(2) transforms (Eq. 5.1, §5).

    Args:
        fixed: (n + 1, 3, 3) planar transforms (X_1^s, …, X_n^{n-1}, X_t^n), embedded in the plane z = 0.
        joint_types: n letters "R"/"P". Revolute joints turn about the local z axis (Eq. 5.2).
        directions: (n, 2) sliding directions of the prismatic joints in their frames' xy plane
            (rows of revolute joints are ignored); default local x.
        **kwargs: passed to :class:`LinkChain` (joint_names, lower, upper, name, base, tip, link_names).
    """
    X2 = as_float_array(fixed, (3, 3), "fixed")
    if X2.ndim != 3 or X2.shape[0] < 2:
        raise InvalidInputError(f"fixed: expected (n + 1, 3, 3) planar transforms, got shape {X2.shape}")
    n = X2.shape[0] - 1
    joint_types = check_joint_types(joint_types, n)
    if directions is None:
        directions = np.broadcast_to((1.0, 0.0), (n, 2))
    D = as_float_array(directions, (2,), "directions")
    if D.shape != (n, 2):
        raise InvalidInputError(f"directions: expected shape ({n}, 2), got {D.shape}")
    axes = np.zeros((n, 3))
    for j, t in enumerate(joint_types):
        axes[j] = DEFAULT_AXIS if t == "R" else (D[j, 0], D[j, 1], 0.0)
    return LinkChain(embed_se2(X2), joint_types, axes, **kwargs)
