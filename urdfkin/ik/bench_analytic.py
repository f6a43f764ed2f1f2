"""Analytic IK benchmark: urdfkin's method="analytic" and EAIK (when ``eaik`` is importable) on the same
chain, the same targets and the same thread count, in one run.

    from urdfkin.ik.bench_analytic import bench_analytic, format_analytic
    print(format_analytic(bench_analytic(chain)))

EAIK's robot is built from urdfkin's axes (:func:`eaik_robot`): H = the axis directions, P = the offsets
between the points of consecutive axes (the base origin to axis 1, ..., the last axis to the tool), and
the target rotation is taken relative to the home rotation (EAIK's tool frame is aligned with the base at
θ = 0). Targets are the FK of configurations drawn within the limits (the ``fixed`` joints held).
Measured: batched throughput (targets/s, median of ``repeats`` runs, urdfkin's and EAIK's interleaved so that
both see the same machine; ``ratio_median`` the median over those pairs of EAIK's time / urdfkin's), the
single-target median latency (urdfkin: :class:`urdfkin.ik.AnalyticIK` and :func:`urdfkin.ik.solve`; EAIK:
``IK``; ``AnalyticIK.solutions`` and EAIK's ``IK`` called alternately on the same targets, with the median
of their per-call ratio, ``single_ratio_median``), the mean number
of solutions, and on how many targets the two solution sets agree (:func:`same_solutions`).
"""

from __future__ import annotations

import time

import numpy as np

from urdfkin.lie.screws import axis_point

MATCH_TOLERANCE = 1e-7
"""Two solutions agree when every joint differs by at most this (rad, modulo 2π)."""


def eaik_available() -> bool:
    try:
        import eaik.IK_HP  # noqa: F401
    except ImportError:
        return False
    return True


def eaik_robot(chain, fixed: dict | None = None):
    """EAIK's HPRobot for ``chain`` (revolute joints, no mimic): H (n, 3) axis directions, P (n + 1, 3)
    offsets between points of consecutive axes, ``fixed`` {name: value} as EAIK's fixed_axes."""
    from eaik.IK_HP import HPRobot

    S = chain.screw_axes
    points = axis_point(S)
    P = np.vstack([points[0], np.diff(points, axis=0), chain.home[:3, 3] - points[-1]])
    held = [(chain.joint_names.index(k), float(v)) for k, v in (fixed or {}).items()]
    return HPRobot(np.array(S[:, :3]), P, held)


def eaik_poses(chain, T):
    """The targets T (N, 4, 4) as EAIK's poses: the rotation relative to the home rotation."""
    E = np.array(T, dtype=float)
    E[:, :3, :3] = E[:, :3, :3] @ chain.home[:3, :3].T
    return E


def eaik_exact(solution, n: int) -> np.ndarray:
    """The exact (not least-squares) solutions (K, n) of one EAIK IKSolution."""
    if not solution.num_solutions():
        return np.zeros((0, n))
    return np.asarray(solution.Q)[~np.asarray(solution.is_LS, dtype=bool)]


def same_solutions(a, b, tol: float = MATCH_TOLERANCE) -> bool:
    """Whether every row of a (K, n) has a row of b within ``tol`` (max over joints, modulo 2π) and back."""
    a, b = np.asarray(a), np.asarray(b)
    if len(a) == 0 or len(b) == 0:
        return len(a) == len(b)
    d = np.max(np.abs((a[:, None, :] - b[None, :, :] + np.pi) % (2 * np.pi) - np.pi), axis=-1)
    return bool(np.all(d.min(axis=1) <= tol) and np.all(d.min(axis=0) <= tol))


def threads() -> int:
    """The thread count both sides use: numba's (NUMBA_NUM_THREADS, default the cores)."""
    try:
        import numba

        return int(numba.config.NUMBA_NUM_THREADS)
    except ImportError:
        import os

        return os.cpu_count() or 1


def bench_fixed(chain) -> dict | None:
    """The ``fixed`` joints the benchmark holds: none when the chain decomposes as it is; for a 7R arm the
    last joint that decomposes at generic values (urdfkin.ik.decompose.GENERIC_VALUES), held at the first
    of them. InvalidInputError (from decompose) when there is no decomposition."""
    from urdfkin.errors import InvalidInputError
    from urdfkin.ik.decompose import GENERIC_VALUES, decompose

    try:
        decompose(chain)
        return None
    except InvalidInputError:
        if chain.n != 7:
            raise
    for name in reversed(chain.joint_names):
        try:
            for v in GENERIC_VALUES:
                decompose(chain, {name: v})
            return {name: GENERIC_VALUES[0]}
        except InvalidInputError:
            continue
    decompose(chain)  # raises with the family in the message
    return None


def _eaik_side(chain, fixed, T):
    """(EAIK's robot, the targets T (N, 4, 4) as its poses, None), or (None, None, EAIK's family name) when
    EAIK knows no decomposition for the chain (its IK would abort the process: a C++ exception), or
    (None, None, None) without eaik."""
    if not eaik_available():
        return None, None, None
    bot = eaik_robot(chain, fixed)
    if not bot.hasKnownDecomposition():
        return None, None, bot.getKinematicFamily()
    return bot, eaik_poses(chain, T), None


def _median(fn, calls: int) -> float:
    times = []
    for i in range(calls):
        t = time.perf_counter()
        fn(i)
        times.append(time.perf_counter() - t)
    return float(np.median(times))


def _paired_medians(ours, theirs, calls: int) -> tuple[float, float, float]:
    """(median s of ``ours(i)``, median s of ``theirs(i)``, median of their ratio theirs / ours), the two
    called alternately on the same i, so that both see the same phase of the machine call by call."""
    a, b = np.empty(calls), np.empty(calls)
    for i in range(calls):
        t = time.perf_counter()
        ours(i)
        a[i] = time.perf_counter() - t
        t = time.perf_counter()
        theirs(i)
        b[i] = time.perf_counter() - t
    return float(np.median(a)), float(np.median(b)), float(np.median(b / a))


def bench_analytic(chain, *, n_targets: int = 10000, n_single: int = 1000, n_check: int = 1000, seed: int = 0,
                   fixed: dict | None = None, repeats: int = 9, tolerance: float = 1e-9) -> dict:
    """Measure urdfkin's analytic solver and EAIK (if importable) on the same reachable pose targets.

    Returns a dict: robot, tip, joints, fixed, family, threads, urdfkin {batched_targets_per_s,
    batched_us_per_target, single_us (AnalyticIK.solutions), solve_single_us (ik.solve), mean_solutions,
    success_rate, first_call_s}, eaik (None when not importable; {refused: True, family} when EAIK knows
    no decomposition) {batched_targets_per_s, batched_us_per_target, single_us, mean_solutions, family,
    ratio_median, single_ratio_median (EAIK's single call / urdfkin's, median over calls made alternately)},
    agreement {targets, same} (when EAIK solved them too).
    ``tolerance`` (m and rad) decides which urdfkin branches are solutions (EAIK flags its own).
    """
    from urdfkin.ik.analytic_solve import AnalyticIK
    from urdfkin.ik.decompose import decompose
    from urdfkin.ik.solve import solve

    dec = decompose(chain, fixed)
    Q = chain.sample(n_targets, np.random.default_rng(seed))
    for name, v in (fixed or {}).items():
        Q[:, chain.joint_names.index(name)] = v
    T = chain.fk(Q)
    kw = {"method": "analytic", "fixed": fixed, "position_tolerance": tolerance, "rotation_tolerance": tolerance}
    t = time.perf_counter()
    solve(chain, T[:300], **kw)  # compile or load the kernels
    first = time.perf_counter() - t
    bot, E, refused = _eaik_side(chain, fixed, T)
    if bot is not None:
        bot.IK_batched(E[:10], threads())
    runs, eruns, res = [], [], None
    for _ in range(max(1, int(repeats))):  # interleaved, so that both sides see the same machine
        t = time.perf_counter()
        r = solve(chain, T, **kw)
        runs.append(time.perf_counter() - t)
        if bot is not None:
            t = time.perf_counter()
            res = bot.IK_batched(E, threads())
            eruns.append(time.perf_counter() - t)
    batch_s = float(np.median(runs))
    fast = AnalyticIK(chain, fixed=fixed, position_tolerance=tolerance, rotation_tolerance=tolerance)
    m = min(n_single, n_targets)
    for i in range(min(m, 100)):  # warm: first calls fill caches and branch predictors
        fast.solutions(T[i])
        if bot is not None:
            bot.IK(E[i])
    single, e_single, single_ratio = _paired_medians(lambda i: fast.solutions(T[i % m]),
                                                     (lambda i: bot.IK(E[i % m])) if bot is not None
                                                     else (lambda i: None), m)
    ours = {
        "targets": n_targets,
        "batched_targets_per_s": n_targets / batch_s,
        "batched_us_per_target": batch_s / n_targets * 1e6,
        "single_us": single * 1e6,
        "solve_single_us": _median(lambda i: solve(chain, T[i % m], **kw), min(m, 200)) * 1e6,
        "mean_solutions": float(np.mean(r.n_solutions)),
        "success_rate": float(np.mean(r.success)),
        "first_call_s": first,
        "backend": fast.backend,
    }
    out = {"robot": chain.name, "tip": chain.tip, "joints": chain.n, "fixed": dict(fixed or {}),
           "family": dec.description, "threads": threads(), "urdfkin": ours, "eaik": None, "agreement": None}
    if not eaik_available():
        return out
    if bot is None:
        out["eaik"] = {"refused": True, "family": refused}
        return out
    e_s = float(np.median(eruns))
    exact = [eaik_exact(s, chain.n) for s in res]
    out["eaik"] = {
        "batched_targets_per_s": n_targets / e_s,
        "batched_us_per_target": e_s / n_targets * 1e6,
        "single_us": e_single * 1e6,
        "single_ratio_median": single_ratio,
        "mean_solutions": float(np.mean([len(x) for x in exact])),
        "family": bot.getKinematicFamily(),
        "ratio_median": float(np.median(np.array(eruns) / np.array(runs))),
    }
    k = min(n_check, n_targets)
    same = sum(same_solutions(r.solutions[i][:r.n_solutions[i]], exact[i]) for i in range(k))
    out["agreement"] = {"targets": k, "same": int(same)}
    return out


def format_analytic(b: dict) -> str:
    """The dict of :func:`bench_analytic` as a side-by-side table."""
    u = b["urdfkin"]
    e = b["eaik"] if b["eaik"] and not b["eaik"].get("refused") else None
    fixed = f", fixed {b['fixed']}" if b["fixed"] else ""

    def cell(x, fmt):
        return "-" if x is None else format(x, fmt)

    rows = [
        f"Analytic IK: {b['robot']} ({b['joints']} joints, tip {b['tip']}{fixed}): {b['family']}; "
        f"{u['targets']} reachable pose targets, {b['threads']} threads",
        f"{'':34}{'urdfkin':>14}{'EAIK':>14}",
        f"{'batched, targets/s':34}{u['batched_targets_per_s']:>14.0f}{cell(e and e['batched_targets_per_s'], '>14.0f'):>14}",
        f"{'batched, × EAIK (paired runs)':34}{cell(e and e['ratio_median'], '>13.2f'):>13}{'×' if e else ''}",
        f"{'batched, µs per target':34}{u['batched_us_per_target']:>14.2f}{cell(e and e['batched_us_per_target'], '>14.2f'):>14}",
        f"{'single target, median µs':34}{u['single_us']:>14.1f}{cell(e and e['single_us'], '>14.1f'):>14}",
        f"{'single target, × EAIK (paired calls)':34}{cell(e and e['single_ratio_median'], '>13.2f'):>13}{'×' if e else ''}",
        f"{'  (urdfkin.ik.solve, one target)':34}{u['solve_single_us']:>14.1f}",
        f"{'mean solutions per target':34}{u['mean_solutions']:>14.2f}{cell(e and e['mean_solutions'], '>14.2f'):>14}",
        f"{'success within limits':34}{u['success_rate'] * 100:>13.2f}%",
        f"first call in this process {u['first_call_s']:.3f} s (numba compile or cache load); backend {u['backend']}",
    ]
    if b["agreement"]:
        a = b["agreement"]
        rows.append(f"same solution sets as EAIK (within {MATCH_TOLERANCE:g} rad) on {a['same']} of {a['targets']} targets"
                    f"; EAIK's family: {e['family']}")
    elif b["eaik"] is not None:
        rows.append(f"EAIK knows no decomposition for this chain ({b['eaik']['family']}): urdfkin only")
    else:
        rows.append("EAIK: not installed (pip install eaik): urdfkin only")
    return "\n".join(rows)
