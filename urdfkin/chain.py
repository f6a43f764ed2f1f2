"""`Chain`: a serial chain in product-of-exponentials form (tutorial §6, §10.4, App. C).

    T_base_tip(q) = exp(ξ̄_1 θ_1) · … · exp(ξ̄_m θ_m) · M            (Eq. 6.4 / 10.3)

with ξ̄_i the unit twist (ω, v) of joint i expressed in the base frame at θ = 0 (``screw_axes``) and
M = T_base_tip at θ = 0, the tip pose at rest (``home``). Usually θ_i = q_i. For mimic joints several
factors follow one variable: θ_i = multiplier_i · q[variable_index_i] + offset_i (``coupling``), and
the chain's variables q are the independent joints only.

Two implementations of every computation: the readable numpy reference (``fk_reference``,
``link_poses_reference``, ``jacobian_reference``) and compiled kernels (:mod:`urdfkin.kernels.batch`,
numba), which agree to ~1e-15. ``fk``, ``link_poses`` and ``jacobian`` pick one by the backend
(:func:`set_backend`): ``"auto"`` (default) stays with numpy until the work pays for loading numba
(a batch of at least AUTO_COMPILE_BATCH configurations, AUTO_COMPILE_CALLS calls, or numba already
imported), so a one-off call from the CLI never waits for numba. The kinematic arrays (screw
axes, home, link frames, coupling) are read-only, so the kernels' packed copy is made once; limits
and names are plain attributes.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from urdfkin.lie import se3, so3
from urdfkin.lie._arrays import as_float_array
from urdfkin.errors import InvalidInputError
from urdfkin.wording import counted

JACOBIAN_FRAMES = ("space", "body", "world_aligned")

# How far from 1 the norm of a screw axis' ω (or v, for prismatic joints) may be.
UNIT_TOLERANCE = 1e-6

# A joint whose |ω| is below this is prismatic.
ZERO_ROTATION = 1e-9

# Where a limit is infinite (continuous joints), sample() draws from [-π, π] (meters for prismatic).
UNBOUNDED_SAMPLE_RANGE = np.pi

BACKENDS = ("auto", "numpy", "compiled")
AUTO_COMPILE_BATCH = 2000
"""backend "auto": a batch of at least this many configurations loads the compiled kernels."""
AUTO_COMPILE_CALLS = 100
"""backend "auto": after this many calls (all chains together) the compiled kernels are loaded."""
CHUNK_SIZE = 65536
"""Configurations per chunk where inputs must be converted (not C-contiguous float64) and in fk_chunks."""

_F64 = np.dtype(np.float64)
_NO_POSES = np.empty((0, 4, 4))  # "no tip poses wanted" for the kernels
_state = {"name": "auto", "kernels": None, "calls": 0, "failed": False}
_fast = None  # the kernel module while the compiled path is on; the single-configuration paths read only this


def set_backend(name: str) -> None:
    """Choose how fk / link_poses / jacobian compute: "auto" (see the module docstring), "numpy"
    (the reference only) or "compiled" (numba kernels always; ImportError now if numba is missing)."""
    if name not in BACKENDS:
        raise InvalidInputError(f"backend: must be one of {', '.join(BACKENDS)}, got {name!r}")
    if name == "compiled":
        _load_kernels(required=True)
    _state["name"] = name
    _update_fast()


def get_backend() -> str:
    """The backend set by :func:`set_backend` ("auto" unless changed)."""
    return _state["name"]


def load_kernels() -> bool:
    """Import the compiled kernels now (numba; each kernel compiles or loads from cache on first use),
    so "auto" uses them from the next call on. False if numba is not installed."""
    return _load_kernels(required=False) is not None


def _update_fast() -> None:
    global _fast
    _fast = _state["kernels"] if _state["name"] != "numpy" else None


def _load_kernels(required: bool):
    """Import urdfkin.kernels.batch (and numba); None if numba is missing and not ``required``."""
    if _state["kernels"] is None and not _state["failed"]:
        from urdfkin.kernels import batch as kernels_batch

        if kernels_batch.AVAILABLE:
            _state["kernels"] = kernels_batch
            _update_fast()
        else:
            _state["failed"] = True
    if _state["kernels"] is None and required:
        raise ImportError("the compiled backend needs numba (pip install numba); use set_backend('numpy')")
    return _state["kernels"]


def _kernels_for(count: int):
    """The kernel module to use for a call on ``count`` configurations, or None for the numpy path."""
    name = _state["name"]
    if name == "numpy":
        return None
    if _state["kernels"] is not None:
        return _state["kernels"]
    if name == "compiled":
        return _load_kernels(required=True)
    _state["calls"] += 1
    if count >= AUTO_COMPILE_BATCH or _state["calls"] >= AUTO_COMPILE_CALLS or "numba" in sys.modules:
        return _load_kernels(required=False)
    return None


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
        S = np.array(as_float_array(screw_axes, (6,), "screw_axes"), dtype=float)
        if S.ndim != 2:
            raise InvalidInputError(f"screw_axes: expected shape (m, 6), got {S.shape}")
        m = S.shape[0]
        if not np.all(np.isfinite(S)):
            raise InvalidInputError("screw_axes: contains NaN or inf")
        norms = np.linalg.norm(S[:, :3], axis=1)
        prismatic = norms < ZERO_ROTATION
        if np.any(np.abs(norms[~prismatic] - 1.0) > UNIT_TOLERANCE) or np.any(
            np.abs(np.linalg.norm(S[prismatic, 3:], axis=1) - 1.0) > UNIT_TOLERANCE
        ):
            raise InvalidInputError("screw_axes: every row must be a unit twist (‖ω‖ = 1, or ω = 0 and ‖v‖ = 1)")
        self.screw_axes = S
        home = se3.check_rigid_transform(home, "home")
        if home.shape != (4, 4):
            raise InvalidInputError(f"home: expected one (4, 4) pose, got shape {home.shape}")
        self.home = np.array(home)

        self.coupling = _checked_coupling(coupling, m)
        n = int(self.coupling.variable_index.max()) + 1 if m else 0
        self.n = n

        self.joint_names = list(joint_names) if joint_names is not None else [f"joint{i + 1}" for i in range(n)]
        leaders = [int(np.flatnonzero(self.coupling.variable_index == k)[0]) for k in range(n)]
        derived_types = "".join("P" if prismatic[i] else "R" for i in leaders)
        if joint_types is None:
            joint_types = derived_types
        elif str(joint_types) != derived_types:
            raise InvalidInputError(
                f"joint_types: {joint_types!r} disagrees with the screw axes, which give {derived_types!r} "
                "(R: ‖ω‖ = 1, P: ω = 0)"
            )
        self.joint_types = str(joint_types)
        self.lower = _vector(lower, n, -np.inf, "lower")
        self.upper = _vector(upper, n, np.inf, "upper")
        if np.any(np.isnan(self.lower)) or np.any(np.isnan(self.upper)):
            raise InvalidInputError("lower, upper: contain NaN")
        self.continuous = _vector(continuous, n, False, "continuous").astype(bool)
        self.name, self.base, self.tip = name, base, tip
        self.factor_names = list(factor_names) if factor_names is not None else (
            list(self.joint_names) if m == n else [f"factor{i + 1}" for i in range(m)]
        )
        self.link_names = list(link_names) if link_names is not None else [f"link{i + 1}" for i in range(m)]
        if link_homes is None:
            link_homes = np.broadcast_to(self.home, (m, 4, 4))
        link_homes = se3.check_rigid_transform(link_homes, "link_homes")
        if link_homes.shape != (m, 4, 4):
            raise InvalidInputError(f"link_homes: expected shape ({m}, 4, 4), got {link_homes.shape}")
        self.link_homes = np.array(link_homes)
        if len(self.joint_names) != n or len(self.link_names) != m or len(self.factor_names) != m:
            raise InvalidInputError(
                f"chain with {m} joints and {n} variables: joint_names ({len(self.joint_names)}), "
                f"link_names ({len(self.link_names)}) and factor_names ({len(self.factor_names)}) disagree"
            )
        if np.any(self.lower > self.upper):
            raise InvalidInputError("lower limits must not exceed upper limits")
        for a in (self.screw_axes, self.home, self.link_homes, *vars(self.coupling).values()):
            a.flags.writeable = False  # the compiled kernels pack these once
        self._q_shape = (n,)

    # ------------------------------------------------------------------ inputs
    @property
    def m(self) -> int:
        """Number of exponential factors (joints on the chain, mimic joints included)."""
        return self.screw_axes.shape[0]

    def check_q(self, q) -> np.ndarray:
        """``q`` as a float array of shape (n,) or (N, n) (any leading axes), finite; else InvalidInputError."""
        try:
            raw = np.asarray(q)
            a = None if raw.dtype.kind == "c" else raw.astype(float, copy=False)
        except (TypeError, ValueError):
            raise InvalidInputError(f"q: not an array of numbers: {q!r}") from None
        if a is None:
            raise InvalidInputError("q: complex joint values (the imaginary part would be dropped)")
        if a.ndim == 0 or a.shape[-1] != self.n:
            raise InvalidInputError(
                f"q: {self.name} has {counted(self.n, 'joint variable')} ({', '.join(self.joint_names)}), got shape {a.shape}"
            )
        if not np.all(np.isfinite(a)):
            raise InvalidInputError("q: contains NaN or inf")
        return a

    def factor_angles(self, q) -> np.ndarray:
        """Joint values θ of every factor (..., m) from the variables q (..., n)."""
        c = self.coupling
        return q[..., c.variable_index] * c.multiplier + c.offset

    # ------------------------------------------------------------------ forward kinematics
    def fk(self, q, out=None) -> np.ndarray:
        """Tip pose T_base_tip(q): q (n,) → (4, 4); q (..., n) → (..., 4, 4). Meters.

        out: optional C-contiguous float64 array of the result's shape, filled and returned; on the
        compiled backend a batch then takes no memory beyond chunk conversions of q (the numpy
        reference builds its result and copies it in); see also :meth:`fk_chunks`.
        """
        if (_fast is not None and type(q) is np.ndarray and q.shape == self._q_shape and q.dtype is _F64
                and out is None and q.flags.c_contiguous):
            T = np.empty((4, 4))  # the hot single-configuration path: nothing else to pay for
            if _fast.fk_single(self._coef if self._coef is not None else self._kernel_coef(), q, T):
                return T
        return self._compute("fk", q, out)

    def link_poses(self, q, out=None) -> np.ndarray:
        """Poses in the base frame of every link frame on the chain (``link_names``): (..., m, 4, 4).

        out: as in :meth:`fk`."""
        return self._compute("links", q, out)

    def fk_chunks(self, q, chunk_size: int = CHUNK_SIZE):
        """Tip poses of a long batch, chunk by chunk: yields (start, T (k, 4, 4)) for rows start … start + k − 1.

        q: (N, n) array, or anything with len() whose row slices are (k, n) arrays (np.memmap, h5py).
        Memory: one chunk of q (converted if needed) and its poses (128 bytes per configuration) at a time.
        """
        if int(chunk_size) != chunk_size or chunk_size < 1:
            raise InvalidInputError(f"chunk_size: must be a positive integer, got {chunk_size!r}")
        chunk_size = int(chunk_size)
        if not hasattr(q, "__len__") or not hasattr(q, "__getitem__"):
            raise InvalidInputError(f"q: expected an (N, {self.n}) array, got {type(q).__name__}")
        for start in range(0, len(q), chunk_size):
            rows = q[start:start + chunk_size]
            if np.ndim(rows) != 2:
                raise InvalidInputError(f"q: expected an (N, {self.n}) array, got rows of shape {np.shape(rows)}")
            yield start, self.fk(rows)

    def fk_reference(self, q) -> np.ndarray:
        """Numpy reference of :meth:`fk`: T = exp(ξ̄_1 θ_1) ⋯ exp(ξ̄_m θ_m) M, (..., 4, 4)."""
        q = self.check_q(q)
        return self._prefix_products(q)[..., -1, :, :] @ self.home

    def link_poses_reference(self, q) -> np.ndarray:
        """Numpy reference of :meth:`link_poses`: P_i · link_homes[i], (..., m, 4, 4)."""
        q = self.check_q(q)
        return self._prefix_products(q)[..., 1:, :, :] @ self.link_homes

    def _factor_exps(self, q) -> np.ndarray:
        """exp(ξ̄_i θ_i) for every factor, (..., m, 4, 4), for unit twists ξ̄ = (ω, v) (MLS Prop. 2.9):

            R = I + sin θ [ω]× + (1 − cos θ) [ω]×²,   t = (I − R)(ω × v) + ω ωᵀv θ      (‖ω‖ = 1)
            R = I,                                    t = v θ                          (ω = 0)

        sin and cos of the raw θ, so huge finite joint values give rigid transforms (no θ² to overflow).
        """
        theta = self.factor_angles(q)
        S = self.screw_axes
        w, v = S[:, :3], S[:, 3:]
        prismatic = (np.linalg.norm(w, axis=1) < ZERO_ROTATION)[:, None]
        W = so3.hat(w)
        sin = np.sin(theta)[..., None, None]
        versine = (2.0 * np.sin(0.5 * theta) ** 2)[..., None, None]  # 1 − cos θ without cancellation
        R = np.eye(3) + sin * W + versine * (W @ W)
        axial = np.where(prismatic, v, w * np.sum(w * v, axis=1, keepdims=True))  # translation per unit θ
        t = np.einsum("...mij,mj->...mi", np.eye(3) - R, np.cross(w, v)) + axial * theta[..., None]
        return se3.from_rotation_translation(R, t)

    def _prefix_products(self, q) -> np.ndarray:
        """P_i = exp(ξ̄_1 θ_1)…exp(ξ̄_i θ_i) for i = 0..m, (..., m + 1, 4, 4); P_0 = I."""
        E = self._factor_exps(q)
        P = np.empty(E.shape[:-3] + (self.m + 1, 4, 4))
        P[..., 0, :, :] = np.eye(4)
        for i in range(self.m):
            P[..., i + 1, :, :] = P[..., i, :, :] @ E[..., i, :, :]
        return P

    # ------------------------------------------------------------------ Jacobians
    def jacobian(self, q, frame: str = "space", out=None) -> np.ndarray:
        """Manipulator Jacobian (..., 6, n), rows (ω; v), for q (n,) or (..., n).

        frame:
            "space": the spatial manipulator Jacobian J^s_st of App. C (Pinocchio WORLD): column j is the
                twist, in base coordinates, of joint j at configuration q; dT/dq_j = (J_j)^ T.
            "body": the same twists in tip coordinates (Pinocchio LOCAL): T⁻¹ dT/dq_j = (J_j)^.
            "world_aligned": angular velocity and velocity of the tip origin, both in base axes
                (Pinocchio LOCAL_WORLD_ALIGNED); for planar arms rows (v_x, v_y, ω_z) give J(q) of §7.
        out: as in :meth:`fk`.
        """
        if frame not in JACOBIAN_FRAMES:
            raise InvalidInputError(f"frame: must be one of {', '.join(JACOBIAN_FRAMES)}, got {frame!r}")
        if (_fast is not None and type(q) is np.ndarray and q.shape == self._q_shape and q.dtype is _F64
                and out is None and q.flags.c_contiguous):
            J = np.empty((6, self.n))
            coef = self._coef if self._coef is not None else self._kernel_coef()
            if _fast.jacobian_single(coef, q, _fast.FRAME_CODES[frame], J):
                return J
        return self._compute("jacobian", q, out, frame)

    def jacobian_reference(self, q, frame: str = "space") -> np.ndarray:
        """Numpy reference of :meth:`jacobian`: columns Ad_{P_{i-1}} ξ̄_i (App. C), then the frame change."""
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

    @property
    def body_screw_axes(self) -> np.ndarray:
        """Unit twists of the joints in the tip frame at q = 0: B_i = Ad_{M⁻¹} ξ̄_i, (m, 6)."""
        return (se3.adjoint(se3.inverse(self.home)) @ self.screw_axes.T).T

    # ------------------------------------------------------------------ dispatch to numpy or kernels
    def _compute(self, what: str, q, out, frame: str = "space") -> np.ndarray:
        """fk / links / jacobian of q (..., n) by the backend's choice, into ``out`` if given."""
        if isinstance(q, np.ndarray) and q.dtype.kind in "fiub" and q.ndim >= 1 and q.shape[-1] == self.n:
            a = q  # finiteness is checked by the kernel (or by check_q on the numpy path)
        else:
            a = self.check_q(q)
        lead = a.shape[:-1]
        shape = lead + {"fk": (4, 4), "links": (self.m, 4, 4), "jacobian": (6, self.n)}[what]
        if out is not None:
            _check_out(out, shape)
        count = int(np.prod(lead, dtype=np.int64))
        kernels = _kernels_for(count)
        if kernels is None:
            if what == "fk":
                result = self.fk_reference(a)
            elif what == "links":
                result = self.link_poses_reference(a)
            else:
                result = self.jacobian_reference(a, frame)
            if out is None:
                return result
            out[...] = result
            return out
        out = np.empty(shape) if out is None else out
        self._run_kernels(kernels, what, a.reshape(count, self.n), out.reshape((count,) + shape[len(lead):]), frame)
        return out

    def _run_kernels(self, K, what: str, Q, out, frame: str) -> None:
        """Run the kernel of ``what`` over Q (N, n) into out (N, ...), in chunks where Q must be converted."""
        coef = self._kernel_coef()
        N = Q.shape[0]
        step = N if (Q.dtype is _F64 and Q.flags.c_contiguous) else CHUNK_SIZE
        for start in range(0, N, max(step, 1)):
            Qc = np.ascontiguousarray(Q[start:start + step], dtype=np.float64)
            oc = out[start:start + step]
            parallel = Qc.shape[0] >= K.PARALLEL_MIN
            if what == "jacobian":
                run = K.jacobian_parallel if parallel else K.jacobian_serial
                bad = run(coef, Qc, K.FRAME_CODES[frame], oc, _NO_POSES)
            else:
                run = K.fk_parallel if parallel else K.fk_serial
                if what == "fk":
                    bad = run(coef, Qc, oc, np.empty((0, self.m, 4, 4)))
                else:
                    bad = run(coef, Qc, _NO_POSES, oc)
            if bad:
                self.check_q(Qc)  # raises with the reference path's message
                raise InvalidInputError("q: a joint angle multiplier · q + offset is not finite")

    def _kernel_coef(self) -> np.ndarray:
        """The chain's constants packed for urdfkin.kernels.batch, made on first use (see __setattr__)."""
        if self._coef is None:
            self._coef = _load_kernels(required=True).pack(self)
        return self._coef

    def __setattr__(self, name, value):
        if name in _PACKED_ATTRIBUTES:  # replacing a kinematic array invalidates the packed copy
            object.__setattr__(self, "_coef", None)
        object.__setattr__(self, name, value)

    # ------------------------------------------------------------------ configurations
    def from_degrees(self, values) -> np.ndarray:
        """Joint values (..., n) with the revolute ones converted from degrees to radians (prismatic
        ones stay meters), as the CLI's ``--deg`` reads them."""
        return np.where(self._revolute, np.radians(values), values)

    def to_degrees(self, values) -> np.ndarray:
        """The inverse of :meth:`from_degrees`: revolute joint values (..., n) in degrees."""
        return np.where(self._revolute, np.degrees(values), values)

    @property
    def _revolute(self) -> np.ndarray:
        return np.array([t == "R" for t in self.joint_types], dtype=bool)

    def within_limits(self, q, tol: float = 0.0) -> np.ndarray:
        """Whether each configuration (..., n) lies within [lower − tol, upper + tol]; shape (...)."""
        q = self.check_q(q)
        return np.all((q >= self.lower - tol) & (q <= self.upper + tol), axis=-1)

    def sample(self, count: int, rng: np.random.Generator | int | None = None) -> np.ndarray:
        """``count`` configurations (count, n) drawn uniformly within the limits (±π where unbounded)."""
        if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
            raise InvalidInputError(f"count: must be a non-negative integer, got {count!r}")
        rng = np.random.default_rng(rng)
        lo = np.where(np.isfinite(self.lower), self.lower, -UNBOUNDED_SAMPLE_RANGE)
        hi = np.where(np.isfinite(self.upper), self.upper, UNBOUNDED_SAMPLE_RANGE)
        return rng.uniform(lo, hi, size=(count, self.n))

    def __repr__(self) -> str:
        return f"Chain({self.name!r}: {self.base} → {self.tip}, {counted(self.n, 'joint')} {self.joint_types})"


_PACKED_ATTRIBUTES = frozenset({"screw_axes", "home", "link_homes", "coupling"})


def _vector(values, n: int, default, name: str) -> np.ndarray:
    """``values`` as an (n,) float array (``default`` everywhere when None), or InvalidInputError."""
    if values is None:
        return np.full(n, default, dtype=float)
    try:
        a = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name}: not an array of numbers") from None
    if a.shape != (n,):
        raise InvalidInputError(f"{name}: expected shape ({n},), got {a.shape}")
    return a


def _checked_coupling(coupling, m: int) -> Coupling:
    """The identity coupling, or ``coupling`` checked: (m,) arrays, integer indices 0..n−1 each used."""
    if coupling is None:
        return Coupling(np.arange(m), np.ones(m), np.zeros(m))
    index = np.array(coupling.variable_index)
    if index.shape != (m,) or (m and (index.dtype.kind not in "iu" or index.min() < 0)):
        raise InvalidInputError(f"coupling.variable_index: expected {m} non-negative integers, got {index!r}")
    if m and set(index.tolist()) != set(range(int(index.max()) + 1)):
        raise InvalidInputError("coupling.variable_index: every variable 0..n−1 must drive at least one joint")
    multiplier = _vector(coupling.multiplier, m, 1.0, "coupling.multiplier")
    offset = _vector(coupling.offset, m, 0.0, "coupling.offset")
    if not (np.all(np.isfinite(multiplier)) and np.all(np.isfinite(offset))):
        raise InvalidInputError("coupling: multipliers and offsets must be finite")
    return Coupling(index.astype(int), multiplier, offset)


def _check_out(out, shape: tuple) -> None:
    """``out`` must be a writable C-contiguous float64 array of ``shape``; else InvalidInputError."""
    if not (isinstance(out, np.ndarray) and out.shape == shape and out.dtype == _F64
            and out.flags.c_contiguous and out.flags.writeable):
        got = f"{out.dtype} array of shape {out.shape}" if isinstance(out, np.ndarray) else type(out).__name__
        raise InvalidInputError(f"out: expected a writable C-contiguous float64 array of shape {shape}, got {got}")
