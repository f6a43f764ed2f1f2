"""`Chain`: a serial chain in product-of-exponentials form (tutorial §6, §10.4, App. C).

    T_base_tip(q) = exp(ξ̄_1 θ_1) · … · exp(ξ̄_m θ_m) · M            (Eq. 6.4 / 10.3)

with ξ̄_i the unit twist (ω, v) of joint i expressed in the base frame at q = 0 (``screw_axes``) and
M = T_base_tip(0) the tip pose at rest (``home``). Usually θ_i = q_i. For mimic joints several
factors follow one variable: θ_i = multiplier_i · q[variable_index_i] + offset_i (``coupling``), and
the chain's variables q are the independent joints only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import se3
from ._arrays import as_float_array
from .errors import InvalidInputError

JACOBIAN_FRAMES = ("space", "body", "world_aligned")

# A joint whose |ω| is below this is prismatic.
ZERO_ROTATION = 1e-9

# Where a limit is infinite (continuous joints), sample() draws from [-π, π] (meters for prismatic).
UNBOUNDED_SAMPLE_RANGE = np.pi


@dataclass(frozen=True)
class Coupling:
    """How the m exponential factors follow the n joint variables: θ_i = multiplier_i q[index_i] + offset_i."""

    variable_index: np.ndarray  # (m,) int
    multiplier: np.ndarray  # (m,)
    offset: np.ndarray  # (m,)


class Chain:
    """A serial kinematic chain from a base frame to a tip frame in POE form.

    Attributes:
        screw_axes: (m, 6) unit twists (ω, v), one row per joint, in the base frame at q = 0.
        home: (4, 4) T_base_tip at q = 0.
        joint_names: n names of the independent joint variables.
        joint_types: string of n letters, "R" revolute, "P" prismatic (e.g. "RRRP").
        lower, upper: (n,) joint limits, radians or meters (±inf where unbounded).
        continuous: (n,) bool, revolute joints without limits (angles wrap).
        link_names: m names of the frames moved by each joint (the joint's child link).
        link_homes: (m, 4, 4) pose of each link frame in the base frame at q = 0.
        name, base, tip: the robot's name and the base and tip frame names.
        coupling: :class:`Coupling` (identity unless the chain holds mimic joints).
    """

    def __init__(
        self,
        screw_axes,
        home,
        joint_names=None,
        joint_types=None,
        lower=None,
        upper=None,
        *,
        name: str = "chain",
        base: str = "base",
        tip: str = "tool",
        link_names=None,
        link_homes=None,
        continuous=None,
        coupling: Coupling | None = None,
        factor_names=None,
    ):
        S = np.array(as_float_array(screw_axes, (6,), "screw_axes"), dtype=float).reshape(-1, 6)
        m = S.shape[0]
        if not np.all(np.isfinite(S)):
            raise InvalidInputError("screw_axes: contains NaN or inf")
        norms = np.linalg.norm(S[:, :3], axis=1)
        prismatic = norms < ZERO_ROTATION
        if np.any(np.abs(norms[~prismatic] - 1.0) > 1e-6) or np.any(
            np.abs(np.linalg.norm(S[prismatic, 3:], axis=1) - 1.0) > 1e-6
        ):
            raise InvalidInputError("screw_axes: every row must be a unit twist (‖ω‖ = 1, or ω = 0 and ‖v‖ = 1)")
        self.screw_axes = S
        self.home = np.array(se3.check_rigid_transform(home, "home"))

        if coupling is None:
            coupling = Coupling(np.arange(m), np.ones(m), np.zeros(m))
        self.coupling = Coupling(
            np.asarray(coupling.variable_index, dtype=int).reshape(m),
            np.asarray(coupling.multiplier, dtype=float).reshape(m),
            np.asarray(coupling.offset, dtype=float).reshape(m),
        )
        n = int(self.coupling.variable_index.max()) + 1 if m else 0
        self.n = n

        self.joint_names = list(joint_names) if joint_names is not None else [f"joint{i + 1}" for i in range(n)]
        if joint_types is None:
            leaders = [int(np.flatnonzero(self.coupling.variable_index == k)[0]) for k in range(n)]
            joint_types = "".join("P" if prismatic[i] else "R" for i in leaders)
        self.joint_types = str(joint_types)
        self.lower = np.full(n, -np.inf) if lower is None else np.asarray(lower, dtype=float).reshape(n)
        self.upper = np.full(n, np.inf) if upper is None else np.asarray(upper, dtype=float).reshape(n)
        self.continuous = (
            np.zeros(n, dtype=bool) if continuous is None else np.asarray(continuous, dtype=bool).reshape(n)
        )
        self.name, self.base, self.tip = name, base, tip
        self.factor_names = list(factor_names) if factor_names is not None else (
            list(self.joint_names) if m == n else [f"factor{i + 1}" for i in range(m)]
        )
        self.link_names = list(link_names) if link_names is not None else [f"link{i + 1}" for i in range(m)]
        if link_homes is None:
            link_homes = np.broadcast_to(self.home, (m, 4, 4))
        self.link_homes = np.array(se3.check_rigid_transform(link_homes, "link_homes")).reshape(m, 4, 4)
        if len(self.joint_names) != n or len(self.joint_types) != n or len(self.link_names) != m:
            raise InvalidInputError(
                f"chain with {m} joints and {n} variables: joint_names ({len(self.joint_names)}), "
                f"joint_types ({len(self.joint_types)}) and link_names ({len(self.link_names)}) disagree"
            )
        if np.any(self.lower > self.upper):
            raise InvalidInputError("lower limits must not exceed upper limits")

    # ------------------------------------------------------------------ inputs
    @property
    def m(self) -> int:
        """Number of exponential factors (joints on the chain, mimic joints included)."""
        return self.screw_axes.shape[0]

    def check_q(self, q) -> np.ndarray:
        """``q`` as a float array of shape (n,) or (N, n) (any leading axes), finite; else InvalidInputError."""
        try:
            a = np.asarray(q, dtype=float)
        except (TypeError, ValueError):
            raise InvalidInputError(f"q: not an array of numbers: {q!r}") from None
        if a.ndim == 0 or a.shape[-1] != self.n:
            raise InvalidInputError(
                f"q: {self.name} has {self.n} joint variables ({', '.join(self.joint_names)}), got shape {a.shape}"
            )
        if not np.all(np.isfinite(a)):
            raise InvalidInputError("q: contains NaN or inf")
        return a

    def factor_angles(self, q) -> np.ndarray:
        """Joint values θ of every factor (..., m) from the variables q (..., n)."""
        c = self.coupling
        return q[..., c.variable_index] * c.multiplier + c.offset

    # ------------------------------------------------------------------ forward kinematics
    def _factor_exps(self, q) -> np.ndarray:
        """exp(ξ̄_i θ_i) for every factor, (..., m, 4, 4)."""
        theta = self.factor_angles(q)
        return se3.exp(self.screw_axes * theta[..., :, None])

    def _prefix_products(self, q) -> np.ndarray:
        """P_i = exp(ξ̄_1 θ_1)…exp(ξ̄_i θ_i) for i = 0..m, (..., m + 1, 4, 4); P_0 = I."""
        E = self._factor_exps(q)
        P = np.empty(E.shape[:-3] + (self.m + 1, 4, 4))
        P[..., 0, :, :] = np.eye(4)
        for i in range(self.m):
            P[..., i + 1, :, :] = P[..., i, :, :] @ E[..., i, :, :]
        return P

    def fk(self, q) -> np.ndarray:
        """Tip pose T_base_tip(q): q (n,) → (4, 4); q (N, n) → (N, 4, 4). Meters."""
        q = self.check_q(q)
        return self._prefix_products(q)[..., -1, :, :] @ self.home

    def link_poses(self, q) -> np.ndarray:
        """Poses in the base frame of every link frame on the chain (``link_names``): (..., m, 4, 4)."""
        q = self.check_q(q)
        return self._prefix_products(q)[..., 1:, :, :] @ self.link_homes

    # ------------------------------------------------------------------ Jacobians
    def _space_factor_columns(self, P) -> np.ndarray:
        """ξ̄'_i = Ad_{P_{i-1}} ξ̄_i (App. C), one column per factor, (..., 6, m)."""
        Ad = se3.adjoint(P[..., :-1, :, :])  # (..., m, 6, 6)
        cols = np.einsum("...mij,mj->...mi", Ad, self.screw_axes)
        return np.swapaxes(cols, -1, -2)

    def _combine_factors(self, cols) -> np.ndarray:
        """Sum factor columns (..., 6, m) into variable columns (..., 6, n) by the chain rule of the coupling."""
        c = self.coupling
        if self.m == self.n and np.array_equal(c.variable_index, np.arange(self.m)) and np.all(c.multiplier == 1):
            return cols
        out = np.zeros(cols.shape[:-1] + (self.n,))
        for i in range(self.m):
            out[..., c.variable_index[i]] += c.multiplier[i] * cols[..., i]
        return out

    def jacobian(self, q, frame: str = "space") -> np.ndarray:
        """Manipulator Jacobian (..., 6, n), rows (ω; v), for q (n,) or (N, n).

        frame:
            "space": the spatial manipulator Jacobian J^s_st of App. C (Pinocchio WORLD): column j is the
                twist, in base coordinates, of joint j at configuration q; dT/dq_j = (J_j)^ T.
            "body": the same twists in tip coordinates (Pinocchio LOCAL): T⁻¹ dT/dq_j = (J_j)^.
            "world_aligned": angular velocity and velocity of the tip origin, both in base axes
                (Pinocchio LOCAL_WORLD_ALIGNED); for planar arms rows (v_x, v_y, ω_z) give J(q) of §7.
        """
        if frame not in JACOBIAN_FRAMES:
            raise InvalidInputError(f"frame: must be one of {', '.join(JACOBIAN_FRAMES)}, got {frame!r}")
        q = self.check_q(q)
        P = self._prefix_products(q)
        Js = self._combine_factors(self._space_factor_columns(P))
        if frame == "space":
            return Js
        T = P[..., -1, :, :] @ self.home
        if frame == "body":
            return se3.adjoint(se3.inverse(T)) @ Js
        t = T[..., :3, 3]
        w, v = Js[..., :3, :], Js[..., 3:, :]
        v_tip = v - np.cross(t[..., :, None], w, axis=-2)
        return np.concatenate([w, v_tip], axis=-2)

    @property
    def body_screw_axes(self) -> np.ndarray:
        """Unit twists of the joints in the tip frame at q = 0: B_i = Ad_{M⁻¹} ξ̄_i, (m, 6)."""
        return (se3.adjoint(se3.inverse(self.home)) @ self.screw_axes.T).T

    # ------------------------------------------------------------------ configurations
    def within_limits(self, q, tol: float = 0.0) -> np.ndarray:
        """Whether each configuration (..., n) lies within [lower − tol, upper + tol]; shape (...)."""
        q = self.check_q(q)
        return np.all((q >= self.lower - tol) & (q <= self.upper + tol), axis=-1)

    def sample(self, count: int, rng: np.random.Generator | int | None = None) -> np.ndarray:
        """``count`` configurations (count, n) drawn uniformly within the limits (±π where unbounded)."""
        rng = np.random.default_rng(rng)
        lo = np.where(np.isfinite(self.lower), self.lower, -UNBOUNDED_SAMPLE_RANGE)
        hi = np.where(np.isfinite(self.upper), self.upper, UNBOUNDED_SAMPLE_RANGE)
        return rng.uniform(lo, hi, size=(count, self.n))

    def __repr__(self) -> str:
        return f"Chain({self.name!r}: {self.base} → {self.tip}, {self.n} joints {self.joint_types})"
