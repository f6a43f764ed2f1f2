"""``urdfkin.ik.solve(method="analytic")``: every solution from the decomposition, checked by FK.

1. :func:`urdfkin.ik.decompose.decompose` picks the family from the chain's axes (``fixed`` joints held).
2. Branches (N, K_max, n), NaN where a subproblem has fewer roots: numpy (:mod:`urdfkin.ik.analytic`, the
   reference) or compiled (:mod:`urdfkin.kernels.analytic_ik`); planar 2R/3R arms take both elbows of
   :func:`urdfkin.ik.closed_form.planar_solutions`. Each angle is wrapped, then shifted by multiples of
   2π into the limits where that brings it inside (nearest q0, :func:`urdfkin.ik.closed_form.into_limits`).
3. Their poses by ``Chain.fk`` (the numpy backend: ``fk_reference``), errors against the target: a branch
   within the solve's position and rotation tolerances is a solution, else a least-squares answer.
   Duplicates (SAME_SOLUTION, modulo 2π) are dropped; solutions come first, in branch order, NaN-padded.
4. q: the solution within the limits nearest q0, else the first solution, else (no exact solution: out
   of reach) the least-squares answer with the smallest error √(pe² + (L·re)²), L the robot's scale.

When the axes meet (or are parallel) only approximately — geometry.describe allows 1e-5, an rpy of 1.5708
misses π/2 by 4e-6 rad — the subproblems' answers miss the target by about that much: the branches near
it are then refined by a few Newton steps (:func:`refine`, numpy) before the FK check.

A branch that misses the target by less than the tolerances counts as a solution: at the edge of the
workspace (a stretched elbow) the least-squares answer of a subproblem can be within 1e-6 m of a target
that has no exact solution there. Pass tighter tolerances to count only exact ones.
"""

from __future__ import annotations

import numpy as np

from urdfkin import backends
from urdfkin.errors import InvalidInputError
from urdfkin.ik import analytic, closed_form, iterative
from urdfkin.ik.decompose import decompose
from urdfkin.ik.subproblems import FREE_TOLERANCE, TANGENT_TOLERANCE, wrap
from urdfkin.ik.targets import check_q0, planar_pose
from urdfkin.lie import se3, so3

_F64 = np.dtype(np.float64)

SAME_SOLUTION = 1e-9
"""Two solutions whose joint values all differ by less than this (rad, modulo 2π) are one."""

REFINE_STEPS = 4
"""Newton steps on the branches of an approximate decomposition: from ~1e-6 (an rpy of 1.5708) the error
falls quadratically to rounding in two or three."""
REFINE_RADIUS = 1e-3
"""Branches within this of their target (relative to the robot's scale, and rad) are refined."""

SINGULAR_MESSAGE = ("singular target: infinitely many solutions (a joint angle is free, as at a wrist or "
                    "shoulder singularity); a representative set is returned, the free angle taken from q0")


def compiled_available() -> bool:
    """Whether backend "auto" runs the compiled kernel (numba installed)."""
    return backends.numba_installed()


def check_kind(dec, chain, kind: str) -> None:
    """InvalidInputError unless the family takes ``kind`` targets (planar arms as closed_form, + "pose")."""
    if dec.family == "planar":
        allowed = ("position", "planar", "pose") if chain.n == 2 else ("planar", "pose")
    else:
        allowed = ("pose",)
    if kind not in allowed:
        raise InvalidInputError(
            f"method 'analytic': {chain.name} ({dec.description}) takes {' or '.join(allowed)} targets, not "
            f"{kind!r}" + (" (a position alone leaves infinitely many solutions)" if kind == "position" else "")
        )


def branches(chain, dec, kind: str, T_d, Q0, position_tolerance: float):
    """Every branch (N, K_max, n) in the chain's joint order, wrapped into the limits, and free (N, K_max)."""
    N = len(T_d)
    if dec.family == "planar":
        arm = closed_form.planar_arm(chain)
        xyt = planar_pose(T_d)
        theta = None if kind == "position" else xyt[:, 2]
        Q, _, _, free = closed_form.planar_solutions(arm, xyt[:, 0], xyt[:, 1], theta, tol=position_tolerance,
                                                     q1=Q0[:, 0])
        free = np.broadcast_to(free[:, None], Q.shape[:2])
    else:
        G = T_d @ se3.inverse(dec.home)
        q_free = Q0[:, dec.solved]
        if dec.reverse:
            G, q_free = se3.inverse(G), -q_free[:, ::-1]
        theta, free = analytic.SOLVERS[dec.family](dec, G, q_free)
        if dec.reverse:
            theta = -theta[..., ::-1]
        Q = np.empty((N, dec.max_solutions, chain.n))
        Q[..., dec.solved] = theta
        for i, v in dec.fixed:
            Q[..., i] = np.where(np.isfinite(theta[..., 0]), v, np.nan)
    Q = np.where(np.isfinite(Q), closed_form.into_limits(chain, wrap(Q), Q0[:, None, :]), np.nan)
    return Q, free


def _poses(chain, Q, backend: str):
    """Poses (N, K, 4, 4) of the branches Q (N, K, n) (NaN rows give the pose at 0, never used)."""
    flat = Q.reshape(-1, chain.n)
    Qfk = np.where(np.isnan(flat), 0.0, flat)
    return chain.fk(Qfk, backend=backend).reshape(Q.shape[:2] + (4, 4))


def refine(chain, dec, T_d, Q, T, Q0, backend: str):
    """Newton steps δq = J⁺ e (e = log(T⁻¹ T_d), J the body Jacobian of the solved joints) on the branches
    within REFINE_RADIUS of their target, for decompositions whose axes meet only approximately (the
    subproblems' answers then miss by about that much). Returns Q, T with those branches replaced."""
    pe, re = pose_errors("pose", T_d, T)
    rows = np.nonzero(np.all(np.isfinite(Q), axis=-1) & (pe <= REFINE_RADIUS * dec.scale) & (re <= REFINE_RADIUS))
    if not rows[0].size:
        return Q, T
    q, Td = Q[rows], T_d[rows[0]]
    cols = dec.solved
    for _ in range(REFINE_STEPS):
        e, J, _, _ = iterative.evaluate(chain, "pose", Td, q)
        q[:, cols] += np.einsum("mke,me->mk", np.linalg.pinv(J[:, :, cols]), e)
    Q, T = Q.copy(), T.copy()
    Q[rows] = closed_form.into_limits(chain, wrap(q), Q0[rows[0]])
    T[rows] = _poses(chain, Q[rows][:, None], backend)[:, 0]
    return Q, T


def rotation_angle(Ra, Rb):
    """Angle [rad] of Raᵀ Rb (..., 3, 3) → (...): atan2(sin, cos), accurate near 0 and π."""
    M = np.swapaxes(Ra, -1, -2) @ Rb
    return np.arctan2(np.linalg.norm(so3.vee(M), axis=-1), 0.5 * (np.trace(M, axis1=-2, axis2=-1) - 1.0))


def pose_errors(kind: str, T_d, T):
    """Position error [m] and rotation error [rad] of poses T (N, K, 4, 4) against T_d (N, 4, 4)."""
    Td = T_d[:, None]
    if kind == "planar":
        d = planar_pose(Td) - planar_pose(T)
        return np.linalg.norm(d[..., :2], axis=-1), np.abs(wrap(d[..., 2]))
    pe = np.linalg.norm(Td[..., :3, 3] - T[..., :3, 3], axis=-1)
    re = np.zeros(pe.shape) if kind == "position" else rotation_angle(T[..., :3, :3], Td[..., :3, :3])
    return pe, re


def select(chain, kind, T_d, Q, free, T, Q0, position_tolerance, rotation_tolerance, scale):
    """Stage C (numpy): (solutions (N, K, n), inside (N, K), q (N, n), count, pe, re of q, any inside,
    singular); see the module docstring."""
    N, K, _ = Q.shape
    pe, re = pose_errors(kind, T_d, T)
    finite = np.all(np.isfinite(Q), axis=-1)
    pe, re = np.where(finite, pe, np.inf), np.where(finite, re, np.inf)
    exact = (pe <= position_tolerance) & (re <= rotation_tolerance)
    diff = np.max(np.abs(wrap(Q[:, :, None, :] - Q[:, None, :, :])), axis=-1)  # (N, K, K)
    earlier = np.tril(np.ones((K, K), dtype=bool), -1)  # [r, j]: j < r
    keep = exact & ~np.any(earlier & exact[:, None, :] & (diff <= SAME_SOLUTION), axis=2)
    order = np.argsort(~keep, axis=1, kind="stable")
    keep = np.take_along_axis(keep, order, axis=1)
    rows = np.arange(N)[:, None]
    Q, pe, re, free = Q[rows, order], pe[rows, order], re[rows, order], free[rows, order]
    inside = keep & np.all((Q >= chain.lower) & (Q <= chain.upper), axis=-1)
    count = np.sum(keep, axis=1)
    dist = np.where(inside, np.sum((Q - Q0[:, None, :]) ** 2, axis=-1), np.inf)
    ls = np.where(np.isfinite(pe), np.hypot(pe, scale * re), np.inf)
    pick = np.where(np.any(inside, axis=1), np.argmin(dist, axis=1), np.where(count > 0, 0, np.argmin(ls, axis=1)))
    r = np.arange(N)
    q = Q[r, pick]
    none = ~np.all(np.isfinite(q), axis=1)
    q[none] = Q0[none]
    sols = np.where(keep[..., None], Q, np.nan)
    pq, rq = np.where(none, np.nan, pe[r, pick]), np.where(none, np.nan, re[r, pick])
    return sols, inside, q, count, pq, rq, np.any(inside, axis=1), np.any(keep & free, axis=1)


def messages(dec, kind, count, any_inside, singular, pe, re) -> np.ndarray:
    """One message per target, (N,) object array of str: "analytic (family): K solutions[, none within the
    joint limits][; singular ...]" or "out of reach: ..." with the least-squares answer's errors. The
    (K + 1) × 2 × 2 possible messages of a solved target are made once per decomposition; the array holds
    references to them (a str array would copy each, padded to the longest: ~1 kB per target)."""
    out = message_table(dec).take(4 * np.minimum(count, dec.max_solutions) + 2 * any_inside + singular)
    for i in np.flatnonzero(count == 0):
        out[i] = out_of_reach_message(dec, kind, pe[i], re[i])
    return out


def message_table(dec) -> np.ndarray:
    """The messages of a solved target, (4 (K + 1),) object array: entry 4 count + 2 any_inside + singular
    (made once per decomposition)."""
    if "messages" not in dec.cache:
        K = dec.max_solutions
        table = np.empty(4 * (K + 1), dtype=object)
        for c in range(K + 1):
            for a in range(2):
                for s in range(2):
                    table[4 * c + 2 * a + s] = (f"analytic ({dec.description}): {c} solution{'s' if c != 1 else ''}"
                                                + ("" if a else ", none within the joint limits")
                                                + (f"; {SINGULAR_MESSAGE}" if s else ""))
        dec.cache["messages"] = table
    return dec.cache["messages"]


def out_of_reach_message(dec, kind: str, pe: float, re: float) -> str:
    """The message of a target without an exact solution, with the least-squares answer's errors [m, rad]."""
    return (f"out of reach: no exact solution (analytic, {dec.description}); q is the least-squares answer: "
            f"position error {pe:.3g} m" + ("" if kind == "position" else f", rotation error {re:.3g} rad"))


def _kernel_args(chain, dec):
    """The plain arrays of urdfkin.kernels.analytic_ik for this decomposition (made once, kept on it)."""
    if "args" not in dec.cache:
        from urdfkin.kernels import analytic_branches as kb

        fixed_index = np.array([i for i, _ in dec.fixed], dtype=np.int64)
        fixed_value = np.array([v for _, v in dec.fixed], dtype=float)
        dec.cache["args"] = (
            kb.FAMILY_CODES[dec.family], kb.CASE_CODES.get(dec.position, 0), bool(dec.reverse),
            kb.pack(dec, FREE_TOLERANCE, TANGENT_TOLERANCE, analytic.ON_AXIS, analytic.NEAR_WRIST), se3.inverse(dec.home),
            np.ascontiguousarray(dec.solved, dtype=np.int64), fixed_index, fixed_value,
            np.array(chain.lower, dtype=float), np.array(chain.upper, dtype=float),
        )  # the limits copied: writable like the one-target kernel's (a read-only array compiles the kernels again)
    return dec.cache["args"]


def one_target_arrays(chain, dec, ptol: float, rtol: float):
    """(codes, data, flags) of kernels.analytic_ik.pack_one for these tolerances (q0 zero: the caller writes
    its own into a copy), and the slices of q0, q, info and sols in data; kept on the decomposition for the
    last tolerances used. Callers copy the three arrays before running the kernel on them."""
    entry = dec.cache.get("one_target")
    if entry is None or entry[0] != (ptol, rtol):
        from urdfkin.kernels import analytic_ik as kern

        K, n = dec.max_solutions, chain.n
        codes, data, flags = kern.pack_one(_kernel_args(chain, dec), chain.packed, K, ptol, rtol, SAME_SOLUTION,
                                           dec.scale, np.zeros(n))
        lay = kern.one_layout(len(dec.solved), len(dec.fixed), n, K, chain.packed.size)
        at = {name: slice(*lay[name]) for name in ("q0", "q", "info", "sols")}
        entry = dec.cache["one_target"] = ((ptol, rtol), (codes, data, flags, at))
    return entry[1]


def _solve_compiled(chain, dec, T_d, Q0, ptol, rtol, scale):
    """Stages 2–4 in one compiled call (pose targets): branches, their FK (the chain's packed FK kernel)
    and the selection per block of targets; memory beyond the outputs is a few kB per thread."""
    from urdfkin.kernels import analytic_ik as kern

    N, K, n = len(T_d), dec.max_solutions, chain.n
    sols, inside = np.empty((N, K, n)), np.empty((N, K), dtype=bool)
    q, info = np.empty((N, n)), np.empty((N, 5))
    T_d, Q0 = np.ascontiguousarray(T_d, dtype=float), np.ascontiguousarray(Q0, dtype=float)
    if kern.solve_batch(_kernel_args(chain, dec), chain.packed, T_d, Q0, ptol, rtol, SAME_SOLUTION, scale, sols,
                        inside, q, info):
        raise InvalidInputError("analytic IK: a branch has a non-finite joint value")  # the FK refused it
    count = info[:, 0].astype(int)
    return sols, inside, q, count, info[:, 1], info[:, 2], info[:, 3] > 0, info[:, 4] > 0


def solve_chain(chain, kind: str, T_d, Q0, position_tolerance: float, rotation_tolerance: float, fixed=None,
                backend: str = "numpy") -> dict:
    """urdfkin.ik.solve(method="analytic") for targets T_d (N, 4, 4): the dict urdfkin.ik.solve assembles,
    with ``solutions`` (N, K_max, n) NaN-padded, ``n_solutions``, ``solutions_within_limits``, ``reason``.
    backend "compiled" runs the kernels (pose targets of the 6R and 4R families; planar arms stay numpy)."""
    dec = decompose(chain, fixed)
    check_kind(dec, chain, kind)
    N = len(T_d)
    scale = dec.scale
    if backend == "compiled" and dec.family != "planar" and not dec.approximate:
        sols, inside, q, count, pe, re, any_inside, singular = _solve_compiled(
            chain, dec, T_d, Q0, position_tolerance, rotation_tolerance, scale)
    else:
        with np.errstate(invalid="ignore"):
            Q, free = branches(chain, dec, kind, T_d, Q0, position_tolerance)
        T = _poses(chain, Q, backend)
        if dec.approximate:
            Q, T = refine(chain, dec, T_d, Q, T, Q0, backend)
        sols, inside, q, count, pe, re, any_inside, singular = select(
            chain, kind, T_d, Q, free, T, Q0, position_tolerance, rotation_tolerance, scale)
    return {
        "q": q,
        "position_error": pe,
        "rotation_error": re,
        "iterations": np.zeros(N, dtype=int),
        "attempts": np.ones(N, dtype=int),
        "converged": count > 0,
        "history": np.zeros((N, 0)),
        "solutions": sols,
        "n_solutions": count,
        "solutions_within_limits": inside,
        "reason": messages(dec, kind, count, any_inside, singular, pe, re),
    }


class AnalyticIK:
    """A prepared analytic solver for one chain: the decomposition and the kernel's arrays are made once,
    so one target at a time costs little (:meth:`solutions`).

        solver = AnalyticIK(chain)            # fixed={name: value}, tolerances, backend as in solve
        Q = solver.solutions(T_d)             # (K, n): every solution of the pose T_d, checked by FK
        r = solver.solve(T_d, q0=q0)          # the IKResult of urdfkin.ik.solve(..., method="analytic")

    :meth:`solutions` checks only that T_d is a finite (4, 4) array (a matrix that is not a rigid
    transform simply has no solution); :meth:`solve` validates like urdfkin.ik.solve.
    """

    def __init__(self, chain, fixed=None, position_tolerance: float | None = None,
                 rotation_tolerance: float | None = None, backend: str = "auto"):
        from urdfkin.ik.settings import POSITION_TOLERANCE, ROTATION_TOLERANCE

        self.chain, self.fixed = chain, fixed
        self.position_tolerance = POSITION_TOLERANCE if position_tolerance is None else float(position_tolerance)
        self.rotation_tolerance = ROTATION_TOLERANCE if rotation_tolerance is None else float(rotation_tolerance)
        backends.check(backend)
        self.dec = decompose(chain, fixed)
        if self.dec.family == "planar":
            raise InvalidInputError("AnalyticIK: planar arms take planar targets: use urdfkin.ik.solve(method='analytic')")
        self.backend = backends.resolve(backend, chain.backend, compiled_pays=True)
        self._fused = self.backend == "compiled" and not self.dec.approximate  # refinement runs in numpy
        self._q0 = check_q0(chain, None, 1)
        if self._fused:
            from urdfkin.kernels import analytic_ik as kern

            codes, data, flags, at = one_target_arrays(chain, self.dec, self.position_tolerance,
                                                       self.rotation_tolerance)
            self._solve_one = kern.solve_one
            self._packed = (codes.copy(), data.copy(), flags.copy())  # this solver's own outputs and work
            data = self._packed[1]
            self._q0_slot = data[at["q0"]]
            self._q0_slot[:] = self._q0[0]
            self._sols = data[at["sols"]].reshape(self.dec.max_solutions, chain.n)
            self._q0_given = False

    def solutions(self, T_d, q0=None) -> np.ndarray:
        """Every solution (K, n) of one pose T_d (4, 4), solutions first in branch order (q0 (n,) only
        decides the 2π shifts into the limits and the free angle of a singular target)."""
        if type(T_d) is np.ndarray and T_d.dtype is _F64 and T_d.shape == (4, 4) and T_d.flags.c_contiguous:
            T = T_d  # the hot path: nothing to convert
        else:
            T = np.ascontiguousarray(T_d, dtype=float)
            if T.shape != (4, 4):
                raise InvalidInputError(f"T_d: expected one (4, 4) pose, got shape {T.shape}")
        q0 = None if q0 is None else check_q0(self.chain, q0, 1)  # (1, n); its errors name q0
        if not self._fused:
            if not np.isfinite(T).all():
                raise InvalidInputError("T_d: contains NaN or inf")
            out = solve_chain(self.chain, "pose", T[None], self._q0 if q0 is None else q0, self.position_tolerance,
                              self.rotation_tolerance,
                              self.fixed, self.backend)
            sols = out["solutions"][0]
            return sols[np.all(np.isfinite(sols), axis=1)]
        if q0 is None:
            if self._q0_given:  # back to the default q0 in the kernel's arrays
                self._q0_slot[:] = self._q0[0]
                self._q0_given = False
        else:
            self._q0_slot[:] = q0[0]
            self._q0_given = True
        count = self._solve_one(*self._packed, T)
        if count < 0:
            raise InvalidInputError("T_d: contains NaN or inf" if count == -1
                                    else "analytic IK: a branch has a non-finite joint value")
        return self._sols[:count].copy()

    def solve(self, T_d, q0=None):
        """urdfkin.ik.solve(chain, T_d, method="analytic", ...) with this solver's settings."""
        from urdfkin.ik.solve import solve

        return solve(self.chain, T_d, method="analytic", q0=q0, fixed=self.fixed, backend=self.backend,
                     position_tolerance=self.position_tolerance, rotation_tolerance=self.rotation_tolerance)
