"""`Chain`: a serial chain in product-of-exponentials form (tutorial §6, §10.4, App. C).

    T_base_tip(q) = exp(ξ̄_1 θ_1) · … · exp(ξ̄_m θ_m) · M            (Eq. 6.4 / 10.3)

with ξ̄_i the unit twist (ω, v) of joint i expressed in the base frame at θ = 0 (``screw_axes``) and
M = T_base_tip at θ = 0, the tip pose at rest (``home``). Usually θ_i = q_i. For mimic joints several
factors follow one variable: θ_i = multiplier_i · q[variable_index_i] + offset_i (``coupling``), and
the chain's variables q are the independent joints only.

Two implementations of every computation: the readable numpy reference (``fk_reference``,
``link_poses_reference``, ``jacobian_reference``) and the compiled kernels of :mod:`urdfkin.kernels.fk`
(numba), which agree to ~1e-15. ``fk``, ``link_poses`` and ``jacobian`` run on the chain's ``backend``
("auto" by default) or the one a call names (``backend=``): see :mod:`urdfkin.backends` — "auto"
compiles calls of at least AUTO_COMPILE_BATCH configurations and leaves smaller ones to numpy, decided
by the call's size alone, so a one-off call never waits for numba and a repeated call always gives the
same bits. The kinematic arrays (screw axes, home, link frames, coupling) are read-only, so the
kernels' packed copy (``packed``) is made once; limits and names are plain attributes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from urdfkin import backends
from urdfkin.constants import AUTO_COMPILE_BATCH, CHUNK_SIZE, UNIT_TOLERANCE, ZERO_ROTATION
from urdfkin.errors import InvalidInputError
from urdfkin.kernels.packing import FRAME_CODES  # plain numpy: importing it loads no numba
from urdfkin.lie import se3, so3
from urdfkin.lie._arrays import as_float_array
from urdfkin.wording import counted

JACOBIAN_FRAMES = ("space", "body", "world_aligned")
BACKENDS = backends.BACKENDS

# Where a limit is infinite (continuous joints), sample() draws from [-π, π] (meters for prismatic).
UNBOUNDED_SAMPLE_RANGE = np.pi

_F64 = np.dtype(np.float64)
_NO_TIPS = np.empty((0, 4, 4))  # "no tip poses wanted" for the kernels
_K = None  # urdfkin.kernels.fk once imported (an import cache: it never changes a result)


def _fk_kernels():
    """urdfkin.kernels.fk, imported on the first compiled call (numba costs ~0.3 s to import)."""
    global _K
    if _K is None:
        from urdfkin.kernels import fk

        _K = fk
    return _K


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
        backend: "auto" (default), "numpy" or "compiled": how fk / link_poses / jacobian compute unless
            a call says otherwise (see :meth:`backend_for`). May be reassigned.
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
        backend: str = "auto",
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
        for a in (self.screw_axes, self.home, self.link_homes, self.lower, self.upper, *vars(self.coupling).values()):
            a.flags.writeable = False  # the compiled kernels pack these once (the limits: analytic IK)
        self._q_shape = (n,)
        self.backend = backend
        self._packed = None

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
    @property
    def backend(self) -> str:
        """The chain's backend: "auto", "numpy" or "compiled" (see :meth:`backend_for`)."""
        return self._backend

    @backend.setter
    def backend(self, name: str) -> None:
        object.__setattr__(self, "_backend", backends.check(name))
        # what a call on one configuration runs on: fixed by the backend alone, so resolved once here
        object.__setattr__(self, "_backend_single", self.backend_for(1))

    def backend_for(self, count: int = 1, backend: str | None = None) -> str:
        """The backend ("numpy" or "compiled") a call on ``count`` configurations runs on, with the call's
        ``backend`` (None: the chain's). "auto": compiled from AUTO_COMPILE_BATCH configurations on,
        when numba is installed."""
        return backends.resolve(backend, self._backend, compiled_pays=count >= AUTO_COMPILE_BATCH)

    def fk(self, q, out=None, *, backend: str | None = None) -> np.ndarray:
        """Tip pose T_base_tip(q): q (n,) → (4, 4); q (..., n) → (..., 4, 4). Meters.

        out: optional C-contiguous float64 array of the result's shape, filled and returned; on the
        compiled backend a batch then takes no memory beyond chunk conversions of q (the numpy
        reference builds its result and copies it in); see also :meth:`fk_chunks`.
        backend: None (the chain's), "auto", "numpy" or "compiled" (see :meth:`backend_for`).
        """
        if out is None and self._one_compiled(q, backend):
            T = np.empty((4, 4))  # one configuration, compiled: straight to the kernel (~1 µs of work)
            if (_K or _fk_kernels()).fk_one(self._packed if self._packed is not None else self.packed, q, T) == 0:
                return T
        return self._compute("fk", q, out, backend)

    def link_poses(self, q, out=None, *, backend: str | None = None) -> np.ndarray:
        """Poses in the base frame of every link frame on the chain (``link_names``): (..., m, 4, 4).

        out, backend: as in :meth:`fk`."""
        return self._compute("links", q, out, backend)

    def fk_chunks(self, q, chunk_size: int = CHUNK_SIZE, *, backend: str | None = None):
        """Tip poses of a long batch, chunk by chunk: yields (start, T (k, 4, 4)) for rows start … start + k − 1.

        q: (N, n) array, or anything with len() whose row slices are (k, n) arrays (np.memmap, h5py).
        Memory: one chunk of q (converted if needed) and its poses (128 bytes per configuration) at a time.
        backend: as in :meth:`fk`, decided once for the whole batch (N configurations).
        """
        if int(chunk_size) != chunk_size or chunk_size < 1:
            raise InvalidInputError(f"chunk_size: must be a positive integer, got {chunk_size!r}")
        chunk_size = int(chunk_size)
        if not hasattr(q, "__len__") or not hasattr(q, "__getitem__"):
            raise InvalidInputError(f"q: expected an (N, {self.n}) array, got {type(q).__name__}")
        chosen = self.backend_for(len(q), backend)
        for start in range(0, len(q), chunk_size):
            rows = q[start:start + chunk_size]
            if np.ndim(rows) != 2:
                raise InvalidInputError(f"q: expected an (N, {self.n}) array, got rows of shape {np.shape(rows)}")
            yield start, self.fk(rows, backend=chosen)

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
    def jacobian(self, q, frame: str = "space", out=None, *, backend: str | None = None) -> np.ndarray:
        """Manipulator Jacobian (..., 6, n), rows (ω; v), for q (n,) or (..., n).

        frame:
            "space": the spatial manipulator Jacobian J^s_st of App. C (Pinocchio WORLD): column j is the
                twist, in base coordinates, of joint j at configuration q; dT/dq_j = (J_j)^ T.
            "body": the same twists in tip coordinates (Pinocchio LOCAL): T⁻¹ dT/dq_j = (J_j)^.
            "world_aligned": angular velocity and velocity of the tip origin, both in base axes
                (Pinocchio LOCAL_WORLD_ALIGNED); for planar arms rows (v_x, v_y, ω_z) give J(q) of §7.
        out, backend: as in :meth:`fk`.
        """
        code = FRAME_CODES.get(frame) if isinstance(frame, str) else None
        if code is None:
            raise InvalidInputError(f"frame: must be one of {', '.join(JACOBIAN_FRAMES)}, got {frame!r}")
        if out is None and self._one_compiled(q, backend):
            J = np.empty((6, self.n))  # one configuration, compiled: as in fk
            if (_K or _fk_kernels()).jacobian_one(self._packed if self._packed is not None else self.packed,
                                                   q, code, J) == 0:
                return J
        return self._compute("jacobian", q, out, backend, frame)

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
    def _one_compiled(self, q, backend) -> bool:
        """q is one configuration the kernels read as it is (:meth:`_is_one_configuration`, written out:
        a nested call costs ~0.15 µs of a ~3 µs call), and this call runs compiled."""
        return (type(q) is np.ndarray and q.dtype is _F64 and q.shape == self._q_shape and q.flags.c_contiguous
                and (self._backend_single if backend is None else self.backend_for(1, backend)) == backends.COMPILED)

    def _is_one_configuration(self, q) -> bool:
        """q is one configuration the kernels can read as it is: a C-contiguous float64 (n,) array."""
        return type(q) is np.ndarray and q.dtype is _F64 and q.shape == self._q_shape and q.flags.c_contiguous

    def _compute(self, what: str, q, out, backend, frame: str = "space") -> np.ndarray:
        """fk / links / jacobian of q (..., n) on the resolved backend, into ``out`` if given."""
        if self._is_one_configuration(q):
            a = q  # finiteness is checked by the kernel or check_q
        elif isinstance(q, np.ndarray) and q.dtype.kind in "fiub" and q.ndim >= 1 and q.shape[-1] == self.n:
            a = q
        else:
            a = self.check_q(q)
        lead = a.shape[:-1]
        shape = lead + {"fk": (4, 4), "links": (self.m, 4, 4), "jacobian": (6, self.n)}[what]
        if out is not None:
            _check_out(out, shape)
        count = math.prod(lead)  # Python ints: np.prod costs ~10 µs, a single fk ~1 µs
        if self.backend_for(count, backend) == backends.NUMPY:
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
        self._run_kernels(what, a.reshape(count, self.n), out.reshape((count,) + shape[len(lead):]), frame)
        return out

    def _run_kernels(self, what: str, Q, out, frame: str) -> None:
        """Run the kernel of ``what`` over Q (N, n) into out (N, ...), in chunks where Q must be converted."""
        K = _fk_kernels()
        coef = self.packed
        N = Q.shape[0]
        direct = Q.dtype is _F64 and Q.flags.c_contiguous  # else converted chunk by chunk (also when N == CHUNK_SIZE)
        step = N if direct else CHUNK_SIZE
        no_links = self._no_links if what != "links" else None
        for start in range(0, N, max(step, 1)):
            # C-contiguous float64 always, so that each kernel compiles once (not again for a strided Q)
            Qc = Q if direct else np.ascontiguousarray(Q[start:start + step], dtype=np.float64)
            oc = out if step == N else out[start:start + step]
            parallel = Qc.shape[0] >= K.PARALLEL_MIN
            if what == "jacobian":
                run = K.jacobian_batch_parallel if parallel else K.jacobian_batch
                bad = run(coef, Qc, FRAME_CODES[frame], oc, _NO_TIPS)
            else:
                run = K.fk_batch_parallel if parallel else K.fk_batch
                bad = run(coef, Qc, oc, no_links) if what == "fk" else run(coef, Qc, _NO_TIPS, oc)
            if bad:
                self.check_q(Qc)  # raises with the reference path's message
                raise InvalidInputError("q: a joint angle multiplier · q + offset is not finite")

    @property
    def _no_links(self) -> np.ndarray:
        """A (0, m, 4, 4) array: "no link poses wanted" for the FK kernel (made once per chain)."""
        if self._empty_links is None:
            object.__setattr__(self, "_empty_links", np.empty((0, self.m, 4, 4)))
        return self._empty_links

    @property
    def packed(self) -> np.ndarray:
        """The chain packed for the kernels (:func:`urdfkin.kernels.packing.pack`), made on first use."""
        if self._packed is None:
            from urdfkin.kernels.packing import pack

            c = self.coupling
            object.__setattr__(self, "_packed", pack(self.screw_axes, self.home, self.link_homes,
                                                     c.variable_index, c.multiplier, c.offset))
        return self._packed

    def __setattr__(self, name, value):
        if name in _PACKED_ATTRIBUTES:  # replacing a kinematic array invalidates the packed copy
            object.__setattr__(self, "_packed", None)
            object.__setattr__(self, "_empty_links", None)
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
