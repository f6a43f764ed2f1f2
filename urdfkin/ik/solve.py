"""`solve`: inverse kinematics for a chain, one target or a batch, by any method of METHODS."""

from __future__ import annotations

import math

import numpy as np

from urdfkin import backends
from urdfkin.errors import InvalidInputError
from urdfkin.ik import closed_form, compiled, iterative
from urdfkin.ik.reach import out_of_reach
from urdfkin.ik.result import IKResult
from urdfkin.ik.settings import (
    BETA,
    CHUNK_SIZE,
    DAMPING_DOWN,
    DAMPING_MAX,
    DAMPING_MIN,
    DAMPING_UP,
    METHODS,
    POSITION_TOLERANCE,
    ROTATION_TOLERANCE,
    STALL_RATIO,
    Settings,
)
from urdfkin.ik.targets import check_kind, check_q0, check_targets
from urdfkin.wording import counted

# What the compiled kernel (urdfkin.kernels.ik_loop) does not run yet: backend "auto" picks numpy for
# these, and backend "compiled" is refused with InvalidInputError.
NUMPY_ONLY_KINDS = ("planar_position",)
POSITION_ONLY_KINDS = ("position", "planar_position")  # kinds that fix no rotation (rotation_error NaN)
# At most this many history entries (targets × (max_iterations + 1)) are allocated per chunk.
HISTORY_BUDGET = 4_000_000


def solve(
    chain,
    target,
    *,
    kind: str = "pose",
    method: str = "lm",
    q0=None,
    position_tolerance: float = POSITION_TOLERANCE,
    rotation_tolerance: float = ROTATION_TOLERANCE,
    max_iterations: int | None = None,
    max_restarts: int | None = None,
    seed: int = 0,
    damping: float | None = None,
    damping_up: float = DAMPING_UP,
    damping_down: float = DAMPING_DOWN,
    damping_min: float = DAMPING_MIN,
    damping_max: float = DAMPING_MAX,
    beta: float = BETA,
    q_ref=None,
    step_size: float | None = None,
    stall_window: int | None = None,
    stall_ratio: float = STALL_RATIO,
    backend: str | None = None,
    record_path: bool = False,
    keep_history: bool = True,
    chunk_size: int = CHUNK_SIZE,
    objective=None,
    fixed: dict | None = None,
) -> IKResult:
    """Joint values q with T_base_tip(q) = target, within the joint limits.

    Args:
        chain: a :class:`urdfkin.chain.Chain`.
        target: kind "pose": T_base_tip (4, 4) or (N, 4, 4); "position": p (3,) or (N, 3) [m];
            "planar": (x, y, θ) (3,) or (N, 3) for planar chains; "planar_position": (x, y) (2,) or
            (N, 2) [m] for planar chains (§8.3: a 2-link arm then has the 2×2 Jacobian of Eq. 8.7).
            N targets are solved together.
            A pose's rotation block R is accepted when max |R Rᵀ − I| and |det R − 1| are at most
            targets.RIGID_TOLERANCE = 1e-5 (so poses printed to 6 decimals pass) and is then replaced by
            the nearest rotation (SVD: U Vᵀ). The solve, ``rotation_error`` and ``success`` all refer to
            that projection R̂, not to R itself: R and R̂ may differ by up to ~1e-5 (max |R − R̂|), more than
            the default rotation_tolerance. Give an exactly orthonormal R when that matters.
        kind: "pose" (default), "position", "planar" or "planar_position" (see urdfkin.ik.targets).
        method: one of METHODS (urdfkin.ik.settings explains each): "lm" (default), "dls", "pinv",
            "newton", "transpose", "regularised", "closed_form" (planar 2R / 3R chains, every solution), or
            "analytic": every solution from the Paden–Kahan subproblems on the chain's axes (6R arms with a
            spherical wrist or three parallel axes such as UR, the Pincher's 4R, planar 2R / 3R; a 7R arm
            with ``fixed``), see urdfkin.ik.analytic_solve; an arm of another family is an InvalidInputError.
        q0: first guess (n,) or (N, n); default the middle of the limits (0 where unbounded). Clipped into
            the limits before the first step.
        position_tolerance, rotation_tolerance: success needs ‖p_d − p‖ ≤ 1e-6 m and angle ≤ 1e-6 rad by default
            (the angle of R(q)ᵀ R̂_d, R̂_d the projected target rotation, see ``target``). A target farther
            than the reach bound (urdfkin.ik.reach) plus position_tolerance is reported out of reach.
        max_iterations: per attempt (default per method, settings.MAX_ITERATIONS: lm 100, transpose 5000 ...).
        max_restarts: random restarts after the first attempt (default per method, settings.MAX_RESTARTS:
            lm 100, transpose 5, others 20), drawn uniformly within the limits from ``seed`` (a hash of
            seed, the target's index in the batch and the attempt: deterministic, and independent of
            chunking and threads).
        damping: λ of "dls" (fixed, default 0.01) and the starting λ of "lm" (default 0.3).
        damping_up, damping_down, damping_min, damping_max: "lm"'s λ schedule (×2 on a rejected step,
            ×0.5 on an accepted one, floor 1e-6; above 1e3 the attempt stops).
        beta, q_ref: "regularised": penalty weight β (default 1e-4) toward q_ref (default q0).
        objective: "regularised" only: the tutorial's E_user(q) of §9 as a pair of callables
            ``(value, gradient)``, value(q) → float and gradient(q) → (n,) for one configuration q (n,),
            in place of ½‖β(q − q_ref)‖². The solver then minimises E(q) = ½‖e‖² + E_user(q)
            (urdfkin.ik.iterative explains the steps); success still needs the task error within the
            tolerances, so an objective that pulls away from the target makes success False. numpy
            backend only ("auto" picks it).
        step_size: "transpose": fixed α (Eq. 8.10 with α = λ⁻²); None = line-optimal α.
        stall_window, stall_ratio: an attempt gives up when E has not fallen below 0.9 × its value
            stall_window iterations earlier (default per method, settings.STALL_WINDOW, lm 4; 0: never).
        backend: None (the chain's ``backend``, "auto" by default), "auto" (the compiled kernel when numba is
            installed and the method has one — lm, dls, regularised, transpose — and no path is recorded;
            numpy for kind "planar_position" and a user objective), "numpy" or "compiled"
            (urdfkin.backends; the rule Chain uses too). ``result.backend`` says which ran.
        record_path: keep q after every iteration (result.path; numpy backend).
        keep_history: keep the per-iteration errors (result.history); False saves (N, L) floats.
        chunk_size: targets solved at once (fewer for long attempts: HISTORY_BUDGET); bounds memory.
        fixed: "analytic" only: {joint_name: value} joints held at a value (a 7R arm becomes a 6R one).

    Returns:
        :class:`IKResult`; ``success`` is True only within both tolerances and the joint limits.
        Never raises for an unreachable target: it returns success=False with the reason in ``message``.
        "closed_form" and "analytic" also fill ``solutions``, ``n_solutions`` and ``solutions_within_limits``.

    Raises:
        InvalidInputError (a ValueError): NaN/inf, a rotation that is not orthonormal, wrong shapes,
        unknown method/kind/backend, bad constants.
    """
    check_kind(kind)
    if method not in METHODS:
        raise InvalidInputError(f"method: must be one of {', '.join(METHODS)}, got {method!r}")
    backends.check(chain.backend if backend is None else backend)
    T_d, single = check_targets(chain, target, kind, backend)
    N = len(T_d)
    if fixed is not None and method != "analytic":
        raise InvalidInputError(f"fixed: only method 'analytic' holds joints fixed, not {method!r}")
    if method == "analytic":
        return _solve_analytic(chain, kind, T_d, single, q0, position_tolerance, rotation_tolerance, fixed, backend)
    Q0 = check_q0(chain, q0, N)
    if method == "closed_form":
        out = closed_form.solve_chain(chain, kind, T_d, Q0, position_tolerance, rotation_tolerance)
        return _assemble(chain, kind, method, out, single, np.zeros(N, dtype=bool), None, backends.NUMPY)
    s = Settings.for_method(
        method,
        position_tolerance=position_tolerance,
        rotation_tolerance=rotation_tolerance,
        max_iterations=max_iterations,
        max_restarts=max_restarts,
        seed=seed,
        damping=damping,
        damping_up=damping_up,
        damping_down=damping_down,
        damping_min=damping_min,
        damping_max=damping_max,
        beta=beta,
        step_size=step_size,
        stall_window=stall_window,
        stall_ratio=stall_ratio,
    )
    iterative.check_method_fits(chain, kind, method)
    _check_objective(objective, method)
    Qref = check_q0(chain, q_ref, N, "q_ref") if q_ref is not None else Q0
    numpy_only = kind in NUMPY_ONLY_KINDS or objective is not None
    requested = chain.backend if backend is None else backend
    if requested == backends.COMPILED and numpy_only:
        what = f"kind {kind!r}" if kind in NUMPY_ONLY_KINDS else "a user objective"
        raise InvalidInputError(f"backend 'compiled': the compiled kernel does not run {what} yet; "
                                "use backend 'numpy' or 'auto'")
    if requested == backends.COMPILED and method not in compiled.COMPILED_METHODS:
        raise InvalidInputError(f"backend 'compiled': method {method!r} has no kernel "
                                f"(compiled: {', '.join(compiled.COMPILED_METHODS)})")
    chosen = backends.resolve(backend, chain.backend, compiled_pays=not record_path and not numpy_only,
                              compiled_exists=method in compiled.COMPILED_METHODS)
    use_compiled = chosen == backends.COMPILED
    if use_compiled and record_path:
        raise InvalidInputError("record_path needs backend 'numpy' (the compiled kernel keeps no path)")
    if int(chunk_size) < 1:
        raise InvalidInputError(f"chunk_size: must be a positive integer, got {chunk_size!r}")

    unreachable, dist, radius = out_of_reach(chain, kind, T_d, s.position_tolerance)
    todo = np.flatnonzero(~unreachable)
    out = _empty(chain, kind, T_d, Q0, unreachable)
    # each chunk's history (and path) is cut to the iterations it used before it is kept
    chunk = max(1, min(int(chunk_size), HISTORY_BUDGET // (s.max_iterations + 1)))
    pieces = []
    for c in range(0, todo.size, chunk):
        idx = todo[c : c + chunk]
        if use_compiled:
            part = compiled.solve_batch(chain, kind, T_d[idx], Q0[idx], Qref[idx], s, index=idx)
        else:
            part = iterative.solve_batch(chain, kind, T_d[idx], Q0[idx], Qref[idx], s, idx, record_path, objective)
        for key in ("q", "position_error", "rotation_error", "iterations", "attempts", "converged"):
            out[key][idx] = part[key]
        if keep_history:
            used = int(np.max(np.sum(np.isfinite(part["history"]), axis=1)))
            path = part["path"][:, :used] if record_path else None
            pieces.append((idx, part["history"][:, :used], path))
    L = max((h.shape[1] for _, h, _ in pieces), default=0)
    out["history"] = np.full((N, L), np.nan)
    out["path"] = np.full((N, L, chain.n), np.nan) if record_path else None
    for idx, h, path in pieces:
        out["history"][idx, : h.shape[1]] = h
        if record_path:
            out["path"][idx, : h.shape[1]] = path
    reason = (dist, radius)
    return _assemble(chain, kind, s.method, out, single, unreachable, reason, chosen)


def _solve_analytic(chain, kind, T_d, single, q0, position_tolerance, rotation_tolerance, fixed, backend):
    """solve(method="analytic") on checked targets T_d (N, 4, 4): one pose on the compiled one-target
    kernel (urdfkin.ik.analytic_one, which checks q0 itself: the default q0 is packed in once), else the
    batch route."""
    from urdfkin.ik import analytic_solve  # the subproblems and decompositions load on first use

    _check_tolerances(position_tolerance, rotation_tolerance)
    use = backends.resolve(backend, chain.backend, compiled_pays=True,
                           compiled_exists=analytic_solve.compiled_available())
    if single and kind == "pose" and use == backends.COMPILED:
        from urdfkin.ik import analytic_one

        one = analytic_one.solve(chain, T_d[0], q0, position_tolerance, rotation_tolerance, fixed)
        if one is not None:
            return one
    N = len(T_d)
    Q0 = check_q0(chain, q0, N)
    out = analytic_solve.solve_chain(chain, kind, T_d, Q0, position_tolerance, rotation_tolerance, fixed, use)
    return _assemble(chain, kind, "analytic", out, single, np.zeros(N, dtype=bool), None, use)


def _check_objective(objective, method: str) -> None:
    """InvalidInputError unless ``objective`` is None or a (value, gradient) pair of callables for "regularised"."""
    if objective is None:
        return
    if method != "regularised":
        raise InvalidInputError(f"objective: only method 'regularised' takes a user objective (§9), not {method!r}")
    if not (isinstance(objective, (tuple, list)) and len(objective) == 2 and all(callable(f) for f in objective)):
        raise InvalidInputError("objective: must be a pair (value, gradient) of callables of q (n,)")


def _check_tolerances(position_tolerance, rotation_tolerance) -> None:
    """InvalidInputError unless both tolerances are positive finite numbers (as Settings.validate says)."""
    if type(position_tolerance) is float and type(rotation_tolerance) is float \
            and 0 < position_tolerance < math.inf and 0 < rotation_tolerance < math.inf:
        return  # the common case, without the isinstance checks below
    for name, v in (("position_tolerance", position_tolerance), ("rotation_tolerance", rotation_tolerance)):
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)) \
                or not 0 < v < float("inf"):
            raise InvalidInputError(f"{name}: must be a positive finite number, got {v!r}")


def _empty(chain, kind, T_d, Q0, unreachable) -> dict:
    """Results before solving: q0 projected, no iterations; the errors at q0 for out-of-reach targets."""
    q = iterative.project(chain, Q0)
    N = len(q)
    pe, re = np.full(N, np.nan), np.full(N, np.nan)
    if np.any(unreachable):
        _, _, pe[unreachable], re[unreachable] = iterative.evaluate(chain, kind, T_d[unreachable], q[unreachable])
    return {
        "q": q,
        "position_error": pe,
        "rotation_error": re,
        "iterations": np.zeros(N, dtype=int),
        "attempts": np.zeros(N, dtype=int),
        "converged": np.zeros(N, dtype=bool),
    }


def _messages(kind, out, success, unreachable, reach) -> list:
    """The iterative methods' message per target: converged, out of reach, or the best errors."""
    messages = []
    for i in range(len(success)):
        if success[i]:
            messages.append("converged")
        elif unreachable[i]:
            dist, radius = reach[0][i], reach[1]
            messages.append(
                f"out of reach: the target is {dist:.6g} m from the point o_1 on the first joint axis, and every tip position "
                f"lies within {radius:.6g} m of it"
            )
        elif out["converged"][i]:
            messages.append("converged outside the joint limits")
        else:
            messages.append(
                f"no solution within tolerance after {counted(int(out['attempts'][i]), 'attempt')} "
                f"({counted(int(out['iterations'][i]), 'iteration')}); best position error {out['position_error'][i]:.3g} m"
                + ("" if kind in POSITION_ONLY_KINDS else f", rotation error {out['rotation_error'][i]:.3g} rad")
            )
    return messages


def _assemble(chain, kind, method, out, single, unreachable, reach, backend: str) -> IKResult:
    if single:
        return _assemble_one(chain, kind, method, out, unreachable, reach, backend)
    q = out["q"]
    within = np.all((q >= chain.lower) & (q <= chain.upper), axis=-1)  # q is the solver's: no check_q
    success = out["converged"] & within & ~unreachable
    rot = np.where(kind in POSITION_ONLY_KINDS, np.nan, out["rotation_error"]).astype(float)
    # object arrays of str: a str array pads every message to the longest (4 bytes a character)
    messages = np.asarray(out["reason"] if "reason" in out else _messages(kind, out, success, unreachable, reach),
                          dtype=object)
    hist = out["history"]
    path = out.get("path")
    sols = out.get("solutions")
    count = within_sols = None
    if sols is not None and "n_solutions" in out:  # solutions first: the first n_solutions rows are valid
        count, within_sols = out["n_solutions"], out["solutions_within_limits"]
        valid = np.arange(sols.shape[1]) < count[:, None]
    elif sols is not None:
        valid = np.all(np.isfinite(sols), axis=-1)
        count = np.sum(valid, axis=1)
        within_sols = valid & np.all((sols >= chain.lower) & (sols <= chain.upper), axis=-1)
    return IKResult(
        q=q, success=success, position_error=out["position_error"], rotation_error=rot,
        iterations=out["iterations"], attempts=out["attempts"], within_limits=within, method=method, kind=kind,
        history=hist, message=messages, solutions=sols, path=path, n_solutions=count,
        solutions_within_limits=within_sols, backend=backend,
    )


def _assemble_one(chain, kind, method, out, unreachable, reach, backend: str) -> IKResult:
    """:func:`_assemble` for one target (the rows 0 of ``out``), on Python scalars: on arrays of one row
    the batch form's ~25 numpy calls cost more than the compiled solve."""
    q = out["q"][0]
    within = bool(((q >= chain.lower) & (q <= chain.upper)).all())  # q is the solver's: no check_q
    success = bool(out["converged"][0]) and within and not unreachable[0]
    if "reason" in out:
        message = str(out["reason"][0])
    else:
        message = _messages(kind, out, np.array([success]), unreachable, reach)[0]
    h = out["history"][0]
    k = int(np.isfinite(h).sum())
    path = out.get("path")
    sols = out.get("solutions")
    count = within_sols = None
    if sols is not None:
        sols = sols[0]
        if "n_solutions" in out:  # solutions first: the first n_solutions rows are valid
            count = int(out["n_solutions"][0])
            sols, within_sols = sols[:count], out["solutions_within_limits"][0][:count]
        else:
            valid = np.isfinite(sols).all(axis=-1)
            sols = sols[valid]
            count = len(sols)
            within_sols = ((sols >= chain.lower) & (sols <= chain.upper)).all(axis=-1)
    return IKResult(
        q=q, success=success, position_error=float(out["position_error"][0]),
        rotation_error=math.nan if kind in POSITION_ONLY_KINDS else float(out["rotation_error"][0]),
        iterations=int(out["iterations"][0]), attempts=int(out["attempts"][0]), within_limits=within,
        method=method, kind=kind, history=h[:k], message=message, solutions=sols, n_solutions=count,
        solutions_within_limits=within_sols, path=None if path is None else path[0][:k], backend=backend,
    )
