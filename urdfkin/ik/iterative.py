"""The iterative IK solvers in numpy, vectorised over a batch of targets (the readable reference).

Algorithm 1 of §8.5 for every method of :mod:`urdfkin.ik.settings`, plus limits, restarts and the
per-iteration history. urdfkin.kernels.ik_loop holds the compiled twin of this loop; the two are tested to
take the same iterates.

Residuals (what "e" is, and J with e(q + δq) ≈ e − J δq):
    pose      e = log(T(q)⁻¹ T_d) ∈ R⁶ (ω, v), the SE(3) log in tip coordinates; J = body Jacobian.
    position  e = p_d − p(q) ∈ R³; J = the linear rows of the world-aligned Jacobian.
    planar    e = (x_d − x, y_d − y, wrap(θ_d − θ)); J = rows (v_x, v_y, ω_z) of the world-aligned Jacobian.
    planar_position  e = (x_d − x, y_d − y) = p_d − p(q) ∈ R² (Eq. 8.4); J = rows (v_x, v_y): 2 × n (§8.3).

With a user objective (method "regularised", ``objective=(value, gradient)``: the tutorial's E_user(q)
of §9) the loop minimises E(q) = ½‖e‖² + E_user(q) by damped Gauss–Newton (Levenberg–Marquardt) steps
δq = (JᵀJ + H + λ²I)⁻¹ (Jᵀe − ∇E_user(q)), H the Hessian of E_user by forward differences of the
gradient (n extra gradient calls per accepted step), a step kept only when it lowers E (λ as for "lm").
It runs until E stops falling (a step below STATIONARY_STEP, λ above damping_max, a stall) rather than
until the task error meets the tolerances; success still needs the task error within them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from urdfkin.lie import se3
from urdfkin.chain import UNBOUNDED_SAMPLE_RANGE
from urdfkin.errors import InvalidInputError
from urdfkin.ik.settings import Settings
from urdfkin.wording import counted

RESIDUAL_SIZE = {"pose": 6, "position": 3, "planar": 3, "planar_position": 2}
STATIONARY_STEP = 1e-12
"""With a user objective: an accepted step with max |δq| below this (rad or m) ends the attempt."""
HESSIAN_STEP = 1.5e-8
"""Forward-difference step (relative, at least absolute, rad or m) for the user objective's Hessian:
about √eps, which balances truncation and rounding error."""

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)


def _splitmix64(x: np.ndarray) -> np.ndarray:
    x = x + _GOLDEN
    x = (x ^ (x >> np.uint64(30))) * _MIX1
    x = (x ^ (x >> np.uint64(27))) * _MIX2
    return x ^ (x >> np.uint64(31))


def restart_uniform(seed: int, targets, attempt: int, n: int) -> np.ndarray:
    """Uniform [0, 1) numbers (N, n) for restart ``attempt`` of the targets with global indices ``targets``.

    A counter-based hash of (seed, target index, attempt, joint), so restarts do not depend on how a
    batch is cut into chunks or threads; urdfkin.kernels.ik_loop.restart_uniform computes the same numbers.
    """
    t = np.asarray(targets, dtype=np.uint64).reshape(-1)
    h = _splitmix64(np.full(t.shape, seed, dtype=np.uint64))
    h = _splitmix64(h ^ t)
    h = _splitmix64(h ^ np.uint64(attempt))
    h = _splitmix64(h[:, None] ^ np.arange(n, dtype=np.uint64)[None, :])
    return (h >> np.uint64(11)).astype(np.float64) * (1.0 / 9007199254740992.0)


def sample_bounds(chain) -> tuple[np.ndarray, np.ndarray]:
    """Where restarts are drawn: the limits, or ±UNBOUNDED_SAMPLE_RANGE where a limit is infinite."""
    lo = np.where(np.isfinite(chain.lower), chain.lower, -UNBOUNDED_SAMPLE_RANGE)
    hi = np.where(np.isfinite(chain.upper), chain.upper, UNBOUNDED_SAMPLE_RANGE)
    return lo, hi


def wrap_angle(a):
    """Angles wrapped into [−π, π)."""
    return a - 2.0 * np.pi * np.floor((a + np.pi) / (2.0 * np.pi))


def project(chain, q: np.ndarray) -> np.ndarray:
    """Clip q (..., n) to the limits; wrap continuous joints into [−π, π)."""
    return np.where(chain.continuous, wrap_angle(q), np.clip(q, chain.lower, chain.upper))


def evaluate(chain, kind: str, T_d: np.ndarray, q: np.ndarray):
    """Residual e (N, k), its Jacobian J (N, k, n), position error (N,) [m], rotation error (N,) [rad]."""
    # The numpy references: this loop is the readable twin of the compiled one (kernels/ik_loop.py), so
    # it computes with the numpy backend whatever the chain's backend is.
    T = chain.fk_reference(q)
    d = T_d[:, :3, 3] - T[:, :3, 3]
    if kind == "pose":
        e = se3.log(se3.inverse(T) @ T_d)
        return e, chain.jacobian_reference(q, "body"), np.linalg.norm(d, axis=1), np.linalg.norm(e[:, :3], axis=1)
    Jw = chain.jacobian_reference(q, "world_aligned")
    if kind == "position":
        return d, Jw[:, 3:, :], np.linalg.norm(d, axis=1), np.zeros(len(q))
    if kind == "planar_position":
        return d[:, :2], Jw[:, 3:5, :], np.linalg.norm(d[:, :2], axis=1), np.zeros(len(q))
    dth = wrap_angle(np.arctan2(T_d[:, 1, 0], T_d[:, 0, 0]) - np.arctan2(T[:, 1, 0], T[:, 0, 0]))
    e = np.concatenate([d[:, :2], dth[:, None]], axis=1)
    return e, Jw[:, [3, 4, 2], :], np.linalg.norm(d[:, :2], axis=1), np.abs(dth)


def _user_gradient(gradient, q: np.ndarray) -> np.ndarray:
    """gradient(q) (n,) checked: a finite array of shape (n,), else InvalidInputError."""
    n = q.shape[0]
    try:
        g = np.asarray(gradient(q.copy()), dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"objective: gradient(q) must return {n} numbers: {exc}") from None
    if g.shape != (n,):
        raise InvalidInputError(f"objective: gradient(q) must return shape ({n},), got {g.shape}")
    if not np.all(np.isfinite(g)):
        raise InvalidInputError(f"objective: gradient is NaN or inf at q = {np.array2string(q, precision=6)}")
    return g


def objective_terms(objective, q) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """E_user (N,), ∇E_user (N, n) and its Hessian (N, n, n) by forward differences of the gradient
    (symmetrised), for a user objective ``(value, gradient)`` at each row of q (N, n).

    ``value(q)`` takes one configuration (n,) and returns a number; ``gradient(q)`` returns (n,).
    InvalidInputError when either gives something else, or NaN/inf."""
    value, gradient = objective
    N, n = q.shape
    v, g, H = np.empty(N), np.empty((N, n)), np.empty((N, n, n))
    for i in range(N):
        try:
            v[i] = float(value(q[i].copy()))
        except (TypeError, ValueError) as exc:
            raise InvalidInputError(f"objective: value(q) must return a number: {exc}") from None
        if not np.isfinite(v[i]):
            raise InvalidInputError(f"objective: value is NaN or inf at q = {np.array2string(q[i], precision=6)}")
        g[i] = _user_gradient(gradient, q[i])
        for j in range(n):
            h = HESSIAN_STEP * max(1.0, abs(q[i, j]))
            qh = q[i].copy()
            qh[j] += h
            H[i, :, j] = (_user_gradient(gradient, qh) - g[i]) / h
    return v, g, 0.5 * (H + np.swapaxes(H, 1, 2))


def step(s: Settings, J, e, q, q_ref, lam, free, user=None) -> np.ndarray:
    """δq (N, n) of method ``s.method`` from J (N, k, n) and e (N, k); joints not ``free`` get no column.
    ``user``: (∇E_user (N, n), its Hessian (N, n, n)) of a user objective (regularised): the step is then
    (JᵀJ + H + λ²I)⁻¹ (Jᵀe − ∇E_user) (module docstring)."""
    Jm = J * free[:, None, :]
    g = np.einsum("bkn,bk->bn", Jm, e)  # Jᵀ e
    n = J.shape[2]
    if user is not None:
        grad, hess = user
        A = np.einsum("bkn,bkm->bnm", Jm, Jm) + hess * free[:, :, None] * free[:, None, :]
        A += (lam**2)[:, None, None] * np.eye(n)
        return np.linalg.solve(A, (g - free * grad)[..., None])[..., 0]
    if s.method == "transpose":
        if s.step_size is not None:
            return s.step_size * g
        Jg = np.einsum("bkn,bn->bk", J, g)
        num, den = np.sum(e * Jg, axis=1), np.sum(Jg * Jg, axis=1)
        alpha = np.divide(num, den, out=np.zeros_like(num), where=den > 0)
        return alpha[:, None] * g
    if s.method in ("pinv", "newton"):
        if s.method == "newton" and np.all(free):
            det = np.abs(np.linalg.det(J))
            ok = det > np.finfo(float).eps * np.prod(np.linalg.norm(J, axis=1), axis=1)
            dq = np.zeros_like(q)
            if np.any(ok):
                dq[ok] = np.linalg.solve(J[ok], e[ok][..., None])[..., 0]
            if np.any(~ok):  # singular: the pseudo-inverse, which J⁻¹ becomes where it exists
                dq[~ok] = np.einsum("bnk,bk->bn", np.linalg.pinv(J[~ok], rcond=s.pinv_rcond), e[~ok])
            return dq
        return np.einsum("bnk,bk->bn", np.linalg.pinv(Jm, rcond=s.pinv_rcond), e)
    mu = (np.full(len(q), s.beta**2) if s.method == "regularised" else lam**2)[:, None, None] * np.eye(n)
    A = np.einsum("bkn,bkm->bnm", Jm, Jm) + mu
    # regularised: only free joints feel the pull toward q_ref (a joint frozen at a limit stays put)
    b = g - (s.beta**2) * free * (q - q_ref) if s.method == "regularised" else g
    return np.linalg.solve(A, b[..., None])[..., 0]


@dataclass
class Attempt:
    """One attempt for a batch: final q (N, n), errors, E = ½‖e‖², iterations, converged, history (N, L)."""

    q: np.ndarray
    position_error: np.ndarray
    rotation_error: np.ndarray
    energy: np.ndarray
    iterations: np.ndarray
    converged: np.ndarray
    history: np.ndarray
    path: np.ndarray | None


def attempt(chain, kind: str, T_d, q, q_ref, s: Settings, record_path: bool = False, objective=None) -> Attempt:
    """Run one attempt of Algorithm 1 (§8.5) for every target at once, each stopping on its own.
    ``objective``: a user E_user(q) as (value, gradient), see the module docstring (energy, history
    then include it)."""
    N = len(q)
    q = project(chain, np.array(q, dtype=float))
    e, J, pe, re = evaluate(chain, kind, T_d, q)
    if objective is not None:
        user_value, user_grad, user_hess = objective_terms(objective, q)
    else:
        user_value, user_grad, user_hess = np.zeros(N), None, None
    err = 0.5 * np.sum(e * e, axis=1) + user_value
    adaptive = s.method == "lm" or objective is not None  # λ adapted, a step kept only when E falls
    hist = np.full((N, s.max_iterations + 1), np.nan)
    hist[:, 0] = np.sqrt(2 * err)
    path = np.full((N, s.max_iterations + 1, chain.n), np.nan) if record_path else None
    if record_path:
        path[:, 0] = q
    lam = np.full(N, float(s.damping))
    err_window = err.copy()
    its = np.zeros(N, dtype=int)
    # with an objective the attempt runs until E stops falling, not until the task error is met
    done = (pe <= s.position_tolerance) & (re <= s.rotation_tolerance) if objective is None else np.zeros(N, bool)
    for it in range(1, s.max_iterations + 1):
        a = np.flatnonzero(~done)
        if a.size == 0:
            break
        its[a] = it
        free = np.ones((a.size, chain.n), dtype=bool)
        ua = None if user_grad is None else (user_grad[a], user_hess[a])
        dq = step(s, J[a], e[a], q[a], q_ref[a], lam[a], free, ua)
        at_low = (q[a] <= chain.lower + s.limit_eps) & (dq < 0)
        at_high = (q[a] >= chain.upper - s.limit_eps) & (dq > 0)
        free = ~((at_low | at_high) & ~chain.continuous)
        redo = ~np.all(free, axis=1)
        if np.any(redo):  # joints pushing out of their limits leave J, and the step is taken again
            r = a[redo]
            dq[redo] = step(s, J[r], e[r], q[r], q_ref[r], lam[r], free[redo], None if ua is None else (ua[0][redo], ua[1][redo]))
        qn = project(chain, q[a] + dq)
        en, Jn, pen, ren = evaluate(chain, kind, T_d[a], qn)
        err_new = 0.5 * np.sum(en * en, axis=1)
        if objective is not None:
            value_new, grad_new, hess_new = objective_terms(objective, qn)
            err_new = err_new + value_new
        accept = np.ones(a.size, dtype=bool)
        if adaptive:
            accept = err_new < err[a]
            lam[a] = np.where(accept, np.maximum(lam[a] * s.damping_down, s.damping_min), lam[a] * s.damping_up)
        moved = np.max(np.abs(qn - q[a]), axis=1, initial=0.0)
        acc = a[accept]
        q[acc], J[acc], e[acc] = qn[accept], Jn[accept], en[accept]
        err[acc], pe[acc], re[acc] = err_new[accept], pen[accept], ren[accept]
        if objective is not None:
            user_grad[acc], user_hess[acc] = grad_new[accept], hess_new[accept]
        hist[a, it] = np.sqrt(2 * err[a])
        if record_path:
            path[a, it] = q[a]
        if objective is None:
            stop = (pe[a] <= s.position_tolerance) & (re[a] <= s.rotation_tolerance)
        else:
            stop = accept & (moved <= STATIONARY_STEP)
        if adaptive:
            stop |= lam[a] > s.damping_max
        if s.stall_window is not None and it % s.stall_window == 0:
            stop |= err[a] > s.stall_ratio * err_window[a]
            err_window[a] = err[a]
        done[a[stop]] = True
    converged = (pe <= s.position_tolerance) & (re <= s.rotation_tolerance)
    return Attempt(q, pe, re, err, its, converged, hist, path)


def check_method_fits(chain, kind: str, method: str) -> None:
    """InvalidInputError if ``method`` cannot work for this chain and target kind (Newton needs square J)."""
    if method == "newton" and RESIDUAL_SIZE[kind] != chain.n:
        raise InvalidInputError(
            f"method 'newton' needs a square Jacobian: {chain.name} has {counted(chain.n, 'joint')} and a {kind} "
            f"target fixes {RESIDUAL_SIZE[kind]} coordinates; use 'pinv', 'dls' or 'lm'"
        )


def solve_batch(chain, kind: str, T_d, q0, q_ref, s: Settings, index=None, record_path: bool = False,
                objective=None) -> dict:
    """Attempt 0 from q0, then up to ``s.max_restarts`` restarts from seeded samples within the limits,
    for the targets not yet solved. Returns arrays: q, position_error, rotation_error, iterations,
    attempts, converged, history (N, L) and path (N, L, n) or None. The caller checks that the method
    fits the chain and kind (:func:`check_method_fits`; urdfkin.ik.solve does, once per call).
    ``objective``: a user E_user(q) (value, gradient) for "regularised" (module docstring)."""
    N, n = q0.shape
    index = np.arange(N) if index is None else np.asarray(index)
    L = s.max_iterations + 1
    out = {
        "q": np.array(q0, dtype=float),
        "position_error": np.full(N, np.inf),
        "rotation_error": np.full(N, np.inf),
        "iterations": np.zeros(N, dtype=int),
        "attempts": np.zeros(N, dtype=int),
        "converged": np.zeros(N, dtype=bool),
        "history": np.full((N, L), np.nan),
        "path": np.full((N, L, n), np.nan) if record_path else None,
    }
    best = np.full(N, np.inf)
    lo, hi = sample_bounds(chain)
    todo = np.arange(N)
    for k in range(s.max_restarts + 1):
        if todo.size == 0:
            break
        start = q0[todo] if k == 0 else lo + restart_uniform(s.seed, index[todo], k, n) * (hi - lo)
        r = attempt(chain, kind, T_d[todo], start, q_ref[todo], s, record_path, objective)
        out["iterations"][todo] += r.iterations
        out["attempts"][todo] = k + 1
        keep = r.converged | (r.energy < best[todo])
        t = todo[keep]
        best[t] = r.energy[keep]
        out["q"][t] = r.q[keep]
        out["position_error"][t], out["rotation_error"][t] = r.position_error[keep], r.rotation_error[keep]
        out["converged"][t] = r.converged[keep]
        out["history"][t] = r.history[keep]
        if record_path:
            out["path"][t] = r.path[keep]
        todo = todo[~r.converged]
    return out
