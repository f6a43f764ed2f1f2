"""IK benchmark: urdfkin's solver side by side with a Pinocchio CLIK loop, in one run.

    from urdfkin.ik.bench import bench_ik, format_bench
    print(format_bench(bench_ik(chain)))          # what `urdfkin bench ik ROBOT` prints

Targets are the FK of configurations drawn uniformly within the limits (every target is reachable),
6-D poses. Measured: batched throughput (targets/s) and success within limits; single-target median
latency; the first call's time in this process (numba compile or cache load); the same targets'
success and time for Pinocchio's documented CLIK loop (examples/inverse-kinematics.py: log6 error,
Jlog6, damped pseudo-inverse, DT = 0.1, from the neutral configuration, no limits, no restarts).
Where the chain has an analytic decomposition, method "analytic" is measured too, beside EAIK when it is
installed (:mod:`urdfkin.ik.bench_analytic`).
``compile_times()`` measures the numba compile with and without the on-disk cache in fresh processes.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from urdfkin.ik.solve import solve
from urdfkin.wording import counted

GOALS = {"success_within_limits": 0.999, "targets_per_s": 20000.0, "single_median_ms": 0.5}
CLIK_DT = 1e-1  # Pinocchio example constants
CLIK_DAMP = 1e-12
CLIK_IT_MAX = 1000


def pinocchio_model_from_chain(chain):
    """A Pinocchio model with the chain's kinematics: (model, tip frame id).

    At q = 0 every joint frame is aligned with the base and sits on its joint axis (the axis point of
    the screw), so each joint is an unaligned revolute (or prismatic) joint about ω (along v) of its
    screw axis; the tip frame is the home pose M relative to the last joint frame. Mimic couplings are
    not supported here (pass a model loaded from the URDF instead).
    """
    import pinocchio as pin

    from urdfkin.lie.screws import axis_point

    c = chain.coupling
    if chain.m != chain.n or not np.array_equal(c.variable_index, np.arange(chain.n)) or np.any(c.multiplier != 1):
        raise ValueError(f"{chain.name}: mimic joints: give bench_ik a Pinocchio model built from the URDF")
    model = pin.Model()
    parent, origin = 0, np.zeros(3)
    for i, xi in enumerate(chain.screw_axes):
        w, v = xi[:3], xi[3:]
        if np.linalg.norm(w) > 0.5:
            point, joint = axis_point(xi), pin.JointModelRevoluteUnaligned(*w)
        else:
            point, joint = origin, pin.JointModelPrismaticUnaligned(*v)
        placement = pin.SE3(np.eye(3), point - origin)
        lo = chain.lower[i] if np.isfinite(chain.lower[i]) else -1e10
        hi = chain.upper[i] if np.isfinite(chain.upper[i]) else 1e10
        parent = model.addJoint(parent, joint, placement, chain.joint_names[i],
                                np.array([1e3]), np.array([1e3]), np.array([lo]), np.array([hi]))
        origin = point
    tip = pin.SE3(chain.home[:3, :3], chain.home[:3, 3] - origin)
    fid = model.addFrame(pin.Frame(chain.tip, parent, 0, tip, pin.FrameType.OP_FRAME))
    return model, fid


def clik(model, frame_id, T_d, tol: float = 1e-6, q0=None, dt: float = CLIK_DT, damp: float = CLIK_DAMP,
         it_max: int = CLIK_IT_MAX):
    """Pinocchio's CLIK loop for one target T_d (4, 4) at frame ``frame_id``: (q, iterations, stopped early)."""
    import pinocchio as pin

    data = model.createData()
    oMdes = pin.SE3(T_d[:3, :3], T_d[:3, 3])
    q = pin.neutral(model) if q0 is None else np.array(q0, dtype=float)
    for i in range(it_max + 1):
        pin.framesForwardKinematics(model, data, q)
        iMd = data.oMf[frame_id].actInv(oMdes)
        err = pin.log(iMd).vector
        if np.linalg.norm(err) < tol:
            return q, i, True
        if i == it_max:
            break
        J = pin.computeFrameJacobian(model, data, q, frame_id, pin.LOCAL)
        J = -np.dot(pin.Jlog6(iMd.inverse()), J)
        v = -J.T.dot(np.linalg.solve(J.dot(J.T) + damp * np.eye(6), err))
        q = pin.integrate(model, q, v * dt)
    return q, it_max, False


def bench_ik(chain, *, n_targets: int = 1000, n_single: int = 200, n_clik: int = 200, seed: int = 0,
             method: str = "lm", pin_model=None, pin_frame=None, tolerance: float = 1e-6,
             repeats: int = 3) -> dict:
    """Measure urdfkin.ik.solve and a Pinocchio CLIK loop on the same reachable 6-D targets.

    ``pin_model``/``pin_frame``: the robot's Pinocchio model and tip frame id for the CLIK side (its
    joints in the chain's order); default a model built from the chain (pinocchio_model_from_chain).
    The batched solve is timed ``repeats`` times (the machine is shared: median and best are kept).
    Returns a dict: robot, joints, goals, first_call_s, batched {targets, seconds, targets_per_s,
    best_targets_per_s, success_rate, mean_iterations, mean_attempts}, single {targets, median_ms, p90_ms,
    success_rate},
    clik {targets, success_rate, converged_rate, median_ms, targets_per_s, mean_iterations},
    analytic: urdfkin.ik.bench_analytic.bench_analytic on the same sizes (method "analytic" beside EAIK;
    a 7R arm with one joint held, bench_fixed), or {"unavailable": why} for chains without a decomposition.
    """
    Q = chain.sample(n_targets, np.random.default_rng(seed))
    T = chain.fk(Q)
    t = time.perf_counter()  # the first call compiles the kernel (or loads it from numba's cache)
    solve(chain, T[0], method=method, position_tolerance=tolerance, rotation_tolerance=tolerance)
    first = time.perf_counter() - t
    batch_times = []
    for _ in range(max(1, int(repeats))):
        t = time.perf_counter()
        r = solve(chain, T, method=method, position_tolerance=tolerance, rotation_tolerance=tolerance)
        batch_times.append(time.perf_counter() - t)
    batch_s = float(np.median(batch_times))
    times, ok = [], []
    for i in range(min(n_single, n_targets)):
        t = time.perf_counter()
        ri = solve(chain, T[i], method=method, position_tolerance=tolerance, rotation_tolerance=tolerance)
        times.append(time.perf_counter() - t)
        ok.append(ri.success)
    out = {
        "robot": chain.name,
        "tip": chain.tip,
        "joints": chain.n,
        "method": method,
        "goals": dict(GOALS),
        "first_call_s": first,
        "batched": {
            "targets": n_targets,
            "seconds": batch_s,
            "targets_per_s": n_targets / batch_s,
            "best_targets_per_s": n_targets / min(batch_times),
            "success_rate": float(np.mean(r.success)),
            "mean_iterations": float(np.mean(r.iterations)),
            "mean_attempts": float(np.mean(r.attempts)),
        },
        "single": {
            "targets": len(times),
            "median_ms": float(np.median(times) * 1e3),
            "p90_ms": float(np.percentile(times, 90) * 1e3),
            "success_rate": float(np.mean(ok)),
        },
    }
    out["clik"] = _bench_clik(chain, T[: min(n_clik, n_targets)], pin_model, pin_frame, tolerance)
    out["analytic"] = _bench_analytic(chain, n_targets, n_single, seed)
    return out


def _bench_analytic(chain, n_targets: int, n_single: int, seed: int):
    """urdfkin.ik.bench_analytic.bench_analytic (method "analytic" beside EAIK), or {"unavailable": why}."""
    from urdfkin.errors import InvalidInputError
    from urdfkin.ik.bench_analytic import bench_analytic, bench_fixed

    try:
        fixed = bench_fixed(chain)
    except InvalidInputError as err:
        return {"unavailable": str(err)}
    return bench_analytic(chain, n_targets=10 * n_targets, n_single=n_single, n_check=min(1000, n_targets), seed=seed,
                          fixed=fixed)


def _bench_clik(chain, T, model, frame_id, tolerance) -> dict:
    import pinocchio as pin

    if model is None:
        model, frame_id = pinocchio_model_from_chain(chain)
    data = model.createData()
    times, its, conv, success = [], [], [], []
    for Td in T:
        t = time.perf_counter()
        q, it, stopped = clik(model, frame_id, Td, tol=tolerance)
        times.append(time.perf_counter() - t)
        pin.framesForwardKinematics(model, data, q)
        M = data.oMf[frame_id]
        pe = np.linalg.norm(M.translation - Td[:3, 3])
        re = np.linalg.norm(pin.log3(M.rotation.T @ Td[:3, :3]))
        within = np.all(q >= model.lowerPositionLimit) and np.all(q <= model.upperPositionLimit)
        its.append(it)
        conv.append(pe <= tolerance and re <= tolerance)
        success.append(conv[-1] and within)
    return {
        "targets": len(T),
        "success_rate": float(np.mean(success)),
        "converged_rate": float(np.mean(conv)),
        "median_ms": float(np.median(times) * 1e3),
        "targets_per_s": float(len(T) / np.sum(times)),
        "mean_iterations": float(np.mean(its)),
    }


_COMPILE_SCRIPT = r"""
import json, time
t0 = time.perf_counter()
import numpy as np
from urdfkin.lie import screws
from urdfkin.chain import Chain
from urdfkin.ik import solve
t1 = time.perf_counter()
S = np.array([screws.revolute_twist([0, 0, 1], [0, 0, 0]), screws.revolute_twist([0, 1, 0], [0, 0, 0.3])])
home = np.eye(4)
home[2, 3] = 0.6
chain = Chain(S, home, lower=[-3, -3], upper=[3, 3])
tgt = chain.fk(np.array([0.3, 0.2]))
t2 = time.perf_counter()
solve(chain, tgt, backend="compiled")
t3 = time.perf_counter()
solve(chain, np.repeat(tgt[None], 64, axis=0), backend="compiled")
t4 = time.perf_counter()
print(json.dumps({"import_s": t1 - t0, "first_solve_s": t3 - t2, "second_solve_s": t4 - t3}))
"""


def compile_times() -> dict:
    """First-call times of the compiled backend in fresh processes: with an empty numba cache (compile
    and write it) and then with that cache (load only). Seconds; keys cold / cached, each
    {import_s, first_solve_s (compile or cache load + solve), second_solve_s (a batch of 64, compiled)}."""
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("cold", "cached"):
            res = subprocess.run([sys.executable, "-c", _COMPILE_SCRIPT], env=env, capture_output=True, text=True,
                                 check=True)
            out[label] = json.loads(res.stdout.strip().splitlines()[-1])
    return out


def format_bench(b: dict) -> str:
    """The dict of :func:`bench_ik` as a side-by-side table."""
    bt, si, ck, g = b["batched"], b["single"], b["clik"], b["goals"]
    rows = [
        f"IK benchmark: {b['robot']} ({counted(b['joints'], 'joint')}, tip {b['tip']}), reachable 6-D pose targets, method {b['method']}",
        f"{'':32}{'urdfkin':>14}{'Pinocchio CLIK':>16}{'goal':>10}",
        f"{'success within limits':32}{bt['success_rate'] * 100:>13.2f}%{ck['success_rate'] * 100:>15.1f}%"
        f"{g['success_within_limits'] * 100:>9.1f}%",
        f"{'converged (ignoring limits)':32}{'':>14}{ck['converged_rate'] * 100:>15.1f}%",
        f"{'single target, median':32}{si['median_ms']:>11.3f} ms{ck['median_ms']:>13.3f} ms{g['single_median_ms']:>7.2f} ms",
        f"{'single target, 90th percentile':32}{si['p90_ms']:>11.3f} ms",
        f"{'throughput (CLIK: one by one)':32}{bt['targets_per_s']:>11.0f}/s{ck['targets_per_s']:>14.0f}/s"
        f"{g['targets_per_s']:>8.0f}/s",
        f"{'throughput, best of runs':32}{bt['best_targets_per_s']:>11.0f}/s",
        f"{'targets':32}{bt['targets']:>14}{ck['targets']:>16}",
        f"{'mean iterations (attempts)':32}{bt['mean_iterations']:>8.1f} ({bt['mean_attempts']:.2f}){ck['mean_iterations']:>16.1f}",
        f"first call in this process {b['first_call_s']:.3f} s (numba compile or cache load)",
    ]
    a = b.get("analytic")
    if a is not None:
        from urdfkin.ik.bench_analytic import format_analytic

        rows += ["", f"analytic IK: not available ({a['unavailable']})" if "unavailable" in a else format_analytic(a)]
    return "\n".join(rows)
