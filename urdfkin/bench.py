"""``urdfkin bench``: FK, Jacobians (space, body) and IK, single and batched, against Pinocchio in one run.

    from urdfkin.bench import run_bench
    result = run_bench("all", robot="panda")    # {"machine": {...}, "rows": [...]}

Every row compares urdfkin with a Pinocchio loop from Python measured in the same process, interleaved
repeat by repeat (ours, then Pinocchio), so load from other programs hits both alike; times are medians
over :data:`REPEATS` repeats. Row keys:

- what, mode ("single": one configuration per call; "batched": one call on N configurations;
  "chunked": :meth:`Chain.fk_chunks` over N), N, median_s (of one call / one batch), throughput_per_s
  (configurations per second), pinocchio_median_s, pinocchio_throughput_per_s;
- ratio = pinocchio_median_s / median_s: the speed-up over the Pinocchio loop (above 1: urdfkin faster);
- peak_memory_mb: the tracemalloc peak above the starting level during one separate, untimed run of
  the measured call (numpy arrays, results included; numba's few-kB block buffers are not traced);
- max_diff (largest |urdfkin − Pinocchio| entry seen), note.

The Pinocchio side: ``framesForwardKinematics`` + ``oMf[tip].homogeneous`` copied into an output
array; ``computeFrameJacobian(..., WORLD | LOCAL)`` likewise. Its model is the URDF's reduced to the
chain's joints (others locked), so both compute the same joints; for chains with mimic joints it is the
full model. IK rows come from :func:`urdfkin.ik.bench.bench_ik` (its Pinocchio side is a CLIK loop); the
"ik analytic" rows (method "analytic", where the chain has a decomposition) compare with EAIK instead,
whose figures (same targets, same thread count) are in the note.
"""

from __future__ import annotations

import datetime
import os
import platform
import time
import tracemalloc

import numpy as np

from urdfkin.chain import CHUNK_SIZE
from urdfkin.wording import counted

REPEATS = 5
BATCH_N = 100_000
"""Configurations per batch (``urdfkin bench --size``)."""
SINGLE_CALLS = 2000  # calls per single-call repeat (at most the batch size)
CHUNKED_PER_BATCH = 100
"""The chunked FK row runs this many batches' worth of configurations (10,000,000 by default)."""
IK_TARGETS, IK_SINGLE = 1000, 200
"""IK rows: targets of the batched solve and of the single-target latency (at most the batch size)."""
CHECK_TOL = 1e-9  # the reduced Pinocchio model must reproduce the chain's FK to this (m)
JACOBIAN_FRAMES = {"space": "WORLD", "body": "LOCAL"}


BENCH_WHAT = ("all", "fk", "jacobian", "ik", "workspace")


def run_bench(what: str = "all", robot: str = "panda", progress=None, tip: str | None = None,
              size: int = BATCH_N, samples: int | None = None, repeats: int | None = None) -> dict:
    """Measure ``what`` ("all", "fk", "jacobian", "ik", or "workspace" — not part of "all": its runs
    take minutes) on ``robot``; returns {"machine": ..., "rows": [...]}.

    tip: the chain's tip; when None and the robot has several leaves, the first leaf is used
    (machine["chain"] says which). progress: optional callable taking a one-line message.
    size: configurations per batched call (the chunked row runs CHUNKED_PER_BATCH · size, the single
    calls and IK targets are capped by it).
    samples: N of the workspace rows (default urdfkin.workspace.bench.DEFAULT_SAMPLES); repeats: their
    pairs of runs, single process then cluster (default urdfkin.workspace.bench.DEFAULT_REPEATS).
    """
    from urdfkin import backends
    from urdfkin.errors import AmbiguousTipError, InvalidInputError
    from urdfkin.model.loading import load_robot

    if what not in BENCH_WHAT:
        raise InvalidInputError(f"bench: what must be one of {', '.join(BENCH_WHAT)}, got {what!r}")
    if isinstance(size, bool) or not isinstance(size, (int, np.integer)) or size < 1:
        raise InvalidInputError(f"bench: size must be a positive integer, got {size!r}")
    size = int(size)
    say = progress or (lambda message: None)
    try:
        loaded = load_robot(robot, tip)
    except AmbiguousTipError as err:
        say(f"no tip given: measuring the first leaf, {err.candidates[0]} (others: {', '.join(err.candidates[1:])})")
        loaded = load_robot(robot, err.candidates[0])
    chain = loaded.chain
    say(f"bench {what}: {chain.name} {chain.base} -> {chain.tip} ({counted(chain.n, 'joint')})")
    machine = machine_info()
    machine["chain"] = f"{chain.name}: {chain.base} -> {chain.tip}, {counted(chain.n, 'joint')} {chain.joint_types}"
    t = time.perf_counter()
    compiled = backends.numba_installed()
    chain.backend = backends.COMPILED if compiled else backends.NUMPY  # measured: the chosen backend, named
    if compiled:  # each kernel compiles, or loads from numba's cache, on its first call
        from urdfkin.kernels.fk import PARALLEL_MIN

        chain.fk(chain.sample(1, 0))
        chain.jacobian(chain.sample(1, 0), "body")
        chain.fk(chain.sample(PARALLEL_MIN, 0))
        chain.jacobian(chain.sample(PARALLEL_MIN, 0), "body")
    machine["kernels_first_call_s"] = round(time.perf_counter() - t, 3)
    machine["backend"] = f"{chain.backend} ({'numba kernels' if compiled else 'numpy only: numba is not installed'})"
    if what == "workspace":
        from urdfkin.workspace.bench import DEFAULT_REPEATS, DEFAULT_SAMPLES, bench_workspace

        rows = bench_workspace(chain, samples or DEFAULT_SAMPLES, repeats=repeats or DEFAULT_REPEATS, progress=say)
        return {"machine": machine, "rows": rows}
    pin_side = PinocchioSide(loaded)
    machine["pinocchio_model"] = pin_side.description
    rows = []
    if what in ("all", "fk"):
        say("fk single / batched / chunked")
        rows += _fk_rows(chain, pin_side, size)
    if what in ("all", "jacobian"):
        for frame in JACOBIAN_FRAMES:
            say(f"jacobian {frame} single / batched")
            rows += _jacobian_rows(chain, pin_side, frame, size)
    if what in ("all", "ik"):
        say("ik (urdfkin.ik.bench.bench_ik)")
        rows += _ik_rows(chain, pin_side, size)
    units = {"median_s": "s", "pinocchio_median_s": "s", "throughput_per_s": "configurations (IK: targets) per s",
             "peak_memory_mb": "MB (10^6 bytes)", "max_diff": "m (FK), m or unitless (Jacobian entries)"}
    return {"machine": machine, "rows": rows, "units": units}


def machine_info() -> dict:
    """CPU model, cores, load, library versions and the date (UTC) of this run."""
    import pinocchio

    info = {"cpu": _cpu_model(), "cores": os.cpu_count(), "load_average_1min": round(os.getloadavg()[0], 2),
            "python": platform.python_version(), "numpy": np.__version__, "pinocchio": pinocchio.__version__}
    try:
        import numba

        info["numba"] = numba.__version__
        info["numba_threads"] = numba.get_num_threads()
    except ImportError:
        info["numba"] = "not installed"
    info["date"] = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    info["memory"] = "tracemalloc peak above start, separate untimed run"
    return info


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            names = [line.split(":", 1)[1].strip() for line in f if line.startswith("model name")]
    except OSError:  # not Linux
        names = []
    return names[0] if names else (platform.processor() or platform.machine())


class PinocchioSide:
    """The Pinocchio model the loops run on, its tip frame and the map of chain q (N, n) to its q."""

    def __init__(self, loaded):
        import pinocchio as pin

        from urdfkin.model.convert import link_frame_id

        chain = loaded.chain
        self.loaded = loaded
        full = loaded.model
        self.model, self.frame_id, self.reduced = full, loaded.tip_frame_id, False
        self.description = f"full URDF model ({full.nv} dof)"
        c = chain.coupling
        if chain.m == chain.n and np.array_equal(c.variable_index, np.arange(chain.n)) and np.all(c.multiplier == 1):
            keep = set(loaded.plan.variables)
            lock = [j for j in range(1, full.njoints) if full.names[j] not in keep]
            reduced = pin.buildReducedModel(full, lock, loaded.pinocchio_q(np.zeros(chain.n)))
            fid = link_frame_id(reduced, chain.name, loaded.plan.tip_link)
            self.model, self.frame_id, self.reduced = reduced, fid, True
            if self._fk_error(chain) <= CHECK_TOL:
                self.description = f"URDF model reduced to the chain's {counted(reduced.nv, 'joint')}"
            else:  # should not happen; compare against the model as loaded
                self.model, self.frame_id, self.reduced = full, loaded.tip_frame_id, False
                self.description += " (the reduced model disagreed with the chain)"
        self.data = self.model.createData()
        self.base_is_world = bool(np.allclose(self._world_base(), np.eye(4), atol=CHECK_TOL))

    def q(self, Q) -> np.ndarray:
        """Pinocchio configurations (N, nq) of chain configurations Q (N, n)."""
        if not self.reduced:
            return self.loaded.pinocchio_q(Q)
        import pinocchio as pin

        m = self.model
        out = np.tile(pin.neutral(m), (len(Q), 1))
        for k, name in enumerate(self.loaded.plan.variables):
            jm = m.joints[m.getJointId(name)]
            if jm.nq == 1:
                out[:, jm.idx_q] = Q[:, k]
            else:  # continuous: (cos, sin)
                out[:, jm.idx_q], out[:, jm.idx_q + 1] = np.cos(Q[:, k]), np.sin(Q[:, k])
        return out

    def _frame_pose(self, data, link: str) -> np.ndarray:
        from urdfkin.model.convert import link_frame_id

        return data.oMf[link_frame_id(self.model, self.loaded.chain.name, link)].homogeneous

    def _world_base(self) -> np.ndarray:
        """T_world_base with the model at neutral (the base sits above every chain joint)."""
        import pinocchio as pin

        data = self.model.createData()
        pin.framesForwardKinematics(self.model, data, pin.neutral(self.model))
        return self._frame_pose(data, self.loaded.plan.base)

    def _fk_error(self, chain) -> float:
        """Largest |T_base_tip| difference between this model and the chain's reference, 5 configurations."""
        import pinocchio as pin

        data = self.model.createData()
        Q = chain.sample(5, 1)
        worst = 0.0
        for q, qp in zip(Q, self.q(Q)):
            pin.framesForwardKinematics(self.model, data, qp)
            T = np.linalg.inv(self._frame_pose(data, self.loaded.plan.base)) @ data.oMf[self.frame_id].homogeneous
            worst = max(worst, float(np.abs(T - chain.fk_reference(q)).max()))
        return worst

    def fk_loop(self, Qp, out) -> None:
        """out[i] ← oMf[tip] of Qp[i], one framesForwardKinematics per configuration."""
        import pinocchio as pin

        model, data, fid, fk = self.model, self.data, self.frame_id, pin.framesForwardKinematics
        oMf = data.oMf
        for i, qp in enumerate(Qp):
            fk(model, data, qp)
            out[i] = oMf[fid].homogeneous

    def jacobian_loop(self, Qp, frame: str, out) -> None:
        """out[i] ← computeFrameJacobian(Qp[i], tip, WORLD | LOCAL), rows (v; ω)."""
        import pinocchio as pin

        model, data, fid, jac = self.model, self.data, self.frame_id, pin.computeFrameJacobian
        ref = getattr(pin.ReferenceFrame, JACOBIAN_FRAMES[frame])
        for i, qp in enumerate(Qp):
            out[i] = jac(model, data, qp, fid, ref)

    def fk_calls(self, Qp) -> None:
        """One framesForwardKinematics and a copied-out 4×4 per configuration (the single-call figure)."""
        import pinocchio as pin

        model, data, fid, fk = self.model, self.data, self.frame_id, pin.framesForwardKinematics
        oMf = data.oMf
        for qp in Qp:
            fk(model, data, qp)
            oMf[fid].homogeneous


# ---------------------------------------------------------------------------------------------- measuring
def _interleaved(ours, theirs, repeats: int = REPEATS) -> tuple[float, float | None]:
    """Median seconds of ours() and theirs() (None: not measured), run alternately ``repeats`` times."""
    a, b = [], []
    for _ in range(repeats):
        t = time.perf_counter()
        ours()
        a.append(time.perf_counter() - t)
        if theirs is not None:
            t = time.perf_counter()
            theirs()
            b.append(time.perf_counter() - t)
    return float(np.median(a)), (float(np.median(b)) if b else None)


def _peak_mb(fn) -> float:
    """tracemalloc peak (MB) above the level at the start, during one call of fn()."""
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        start = tracemalloc.get_traced_memory()[0]
        fn()
        return (tracemalloc.get_traced_memory()[1] - start) / 1e6
    finally:
        tracemalloc.stop()


def _sig(x, digits: int = 4):
    return None if x is None else float(f"{x:.{digits}g}")


def _row(what, mode, N, median_s, pin_median_s, peak_mb, max_diff=None, note="") -> dict:
    """One row; median times are per call (single: per configuration; batched: per batch of N)."""
    per = 1 if mode == "single" else N
    return {
        "what": what,
        "mode": mode,
        "N": N,
        "median_s": _sig(median_s),
        "throughput_per_s": _sig(per / median_s, 3) if median_s else None,
        "pinocchio_median_s": _sig(pin_median_s),
        "pinocchio_throughput_per_s": _sig(per / pin_median_s, 3) if pin_median_s else None,
        "ratio": _sig(pin_median_s / median_s, 3) if (median_s and pin_median_s) else None,
        "peak_memory_mb": _sig(peak_mb, 3),
        "max_diff": _sig(max_diff, 2),
        "note": note,
    }


def _fk_rows(chain, side, size: int = BATCH_N) -> list[dict]:
    Q = chain.sample(size, 0)
    Qp = side.q(Q)
    qs, qps = list(Q[:SINGLE_CALLS]), list(Qp[:SINGLE_CALLS])
    fk = chain.fk

    def ours_single():
        for q in qs:
            fk(q)

    t_ours, t_pin = _interleaved(ours_single, lambda: side.fk_calls(qps))
    rows = [_row("fk", "single", 1, t_ours / len(qs), t_pin / len(qs), _peak_mb(lambda: fk(qs[0])),
                 note=f"mean of {len(qs)} calls per repeat")]

    out = np.empty((len(Qp), 4, 4))
    t_ours, t_pin = _interleaved(lambda: fk(Q), lambda: side.fk_loop(Qp, out))
    diff = float(np.abs(fk(Q) - out).max()) if side.base_is_world else None
    rows.append(_row("fk", "batched", len(Q), t_ours, t_pin, _peak_mb(lambda: fk(Q)), diff,
                     note="a new (N, 4, 4) result per call"))
    buf = np.empty_like(out)
    t_ours, t_pin = _interleaved(lambda: fk(Q, out=buf), lambda: side.fk_loop(Qp, out))
    rows.append(_row("fk", "batched out=", len(Q), t_ours, t_pin, _peak_mb(lambda: fk(Q, out=buf)),
                     note="out= a preallocated array"))

    chunked_n = CHUNKED_PER_BATCH * size
    big = chain.sample(chunked_n, 1)  # the caller's input (560 MB for 7 joints by default): not counted in the peak

    def consume():
        for _ in chain.fk_chunks(big):
            pass

    t_chunks, _ = _interleaved(consume, None, repeats=3)
    pin_rate = rows[-1]["pinocchio_throughput_per_s"]
    rows.append(_row("fk", "chunked", chunked_n, t_chunks, chunked_n / pin_rate if pin_rate else None,
                     _peak_mb(consume), note=f"fk_chunks, {CHUNK_SIZE} per chunk, poses dropped chunk by "
                     "chunk; Pinocchio figure extrapolated from the batched loop"))
    return rows  # frees the chunked input


def _jacobian_rows(chain, side, frame: str, size: int = BATCH_N) -> list[dict]:
    from urdfkin.lie.screws import pin_jacobian_to_ours

    Q = chain.sample(size, 2)
    Qp = side.q(Q)
    qs, qps = list(Q[:SINGLE_CALLS]), list(Qp[:SINGLE_CALLS])
    jac = chain.jacobian
    nv = side.model.nv
    one = np.empty((1, 6, nv))

    def ours_single():
        for q in qs:
            jac(q, frame)

    def pin_single():
        for qp in qps:
            side.jacobian_loop((qp,), frame, one)

    t_ours, t_pin = _interleaved(ours_single, pin_single)
    name = f"jacobian {frame}"
    rows = [_row(name, "single", 1, t_ours / len(qs), t_pin / len(qs), _peak_mb(lambda: jac(qs[0], frame)),
                 note=f"mean of {len(qs)} calls per repeat")]
    out = np.empty((len(Qp), 6, nv))
    t_ours, t_pin = _interleaved(lambda: jac(Q, frame), lambda: side.jacobian_loop(Qp, frame, out))
    comparable = side.base_is_world and side.reduced
    diff = float(np.abs(jac(Q, frame) - pin_jacobian_to_ours(out)).max()) if comparable else None
    rows.append(_row(name, "batched", len(Q), t_ours, t_pin, _peak_mb(lambda: jac(Q, frame)), diff))
    return rows


def _ik_rows(chain, side, size: int = BATCH_N) -> list[dict]:
    """Rows from urdfkin.ik.bench.bench_ik (its own timings), or 'not available' rows."""
    from urdfkin.errors import UrdfkinError

    try:
        from urdfkin.ik import solve
        from urdfkin.ik.bench import bench_ik
    except ImportError as err:
        return [_row("ik", mode, None, None, None, None, note=f"not available ({err})") for mode in ("single", "batched")]
    kwargs = {"pin_model": side.model, "pin_frame": side.frame_id} if side.reduced else {}
    try:
        n_single = min(IK_SINGLE, size)
        b = bench_ik(chain, n_targets=min(IK_TARGETS, size), n_single=n_single, n_clik=n_single, **kwargs)
    except (ValueError, UrdfkinError) as err:
        return [_row("ik", mode, None, None, None, None, note=f"not available ({err})") for mode in ("single", "batched")]
    try:
        bt, si, ck, method = b["batched"], b["single"], b["clik"], b["method"]
        clik_s = ck["median_ms"] / 1e3
        note = (f"method {method}, success {bt['success_rate']:.2%} (single {si['success_rate']:.2%}); Pinocchio: "
                f"CLIK loop, success {ck['success_rate']:.1%} on {ck['targets']} targets, batch extrapolated")
    except KeyError as err:
        return [_row("ik", mode, None, None, None, None, note=f"not available (bench_ik gave no {err})")
                for mode in ("single", "batched")]
    T = chain.fk(chain.sample(bt["targets"], np.random.default_rng(0)))
    tol = 1e-6
    peak = _peak_mb(lambda: solve(chain, T, method=method, position_tolerance=tol, rotation_tolerance=tol))
    return [
        _row("ik", "single", 1, si["median_ms"] / 1e3, clik_s, None, note=note),
        _row("ik", "batched", bt["targets"], bt["seconds"], clik_s * bt["targets"], peak, note=note + "; one run"),
    ] + _analytic_rows(b.get("analytic"))


def _analytic_rows(a) -> list[dict]:
    """Rows of method "analytic" from bench_ik's "analytic" entry; EAIK's figures (same targets, same
    threads) in the note, since the Pinocchio columns do not apply."""
    if not a or "unavailable" in a:
        why = a["unavailable"] if a else "not measured"
        return [_row("ik analytic", mode, None, None, None, None, note=f"not available ({why})")
                for mode in ("single", "batched")]
    u, e = a["urdfkin"], a["eaik"]
    fixed = f"; fixed {a['fixed']}" if a["fixed"] else ""
    if e is None:
        eaik = "EAIK not installed"
    elif e.get("refused"):
        eaik = f"EAIK knows no decomposition ({e['family']})"
    else:
        agree = a["agreement"]
        eaik = (f"EAIK {e['batched_targets_per_s']:.3g} targets/s batched ({a['threads']} threads; urdfkin "
                f"{e['ratio_median']:.2f}× EAIK's throughput, median of interleaved runs), single {e['single_us']:.3g} µs "
                f"(urdfkin {e['single_ratio_median']:.2f}× EAIK's speed: EAIK's time / urdfkin's, median of "
                f"alternating calls; above 1: urdfkin is faster); "
                f"same solution sets on {agree['same']}/{agree['targets']} targets")
    note = f"{a['family']}{fixed}; {u['mean_solutions']:.2f} solutions per target; {eaik}"
    batch_s = u["targets"] / u["batched_targets_per_s"]
    return [
        _row("ik analytic", "single", 1, u["single_us"] * 1e-6, None, None,
             note=note + f"; urdfkin.ik.solve on one target {u['solve_single_us']:.3g} µs"),
        _row("ik analytic", "batched", u["targets"], batch_s, None, None, note=note),
    ]


_COMPILE_SCRIPT = r"""
import json, time
t0 = time.perf_counter()
import numpy as np
import urdfkin
chain = urdfkin.load("panda", "panda_hand_tcp", backend="compiled")
t1 = time.perf_counter()
import urdfkin.kernels.fk  # imports numba
t2 = time.perf_counter()
chain.fk(np.zeros(chain.n))
t3 = time.perf_counter()
chain.fk(np.zeros((100_000, chain.n)))
t4 = time.perf_counter()
chain.jacobian(np.zeros(chain.n), "body")
chain.jacobian(np.zeros((100_000, chain.n)), "body")
t5 = time.perf_counter()
print(json.dumps({"import_and_load_s": t1 - t0, "numba_import_s": t2 - t1, "fk_single_first_s": t3 - t2,
                  "fk_batch_first_s": t4 - t3, "jacobian_first_s": t5 - t4}))
"""


def compile_times() -> dict:
    """First-call costs of the compiled kernels in fresh processes: with an empty numba cache (compile,
    write the cache) and again with it (load only). Seconds, keys "cold" and "cached"; each holds
    import_and_load_s, numba_import_s, fk_single_first_s, fk_batch_first_s (serial + parallel kernels
    of fk), jacobian_first_s (single + batched) and total_s (the whole process, interpreter start included)."""
    import json
    import subprocess
    import sys
    import tempfile

    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("cold", "cached"):
            t = time.perf_counter()
            res = subprocess.run([sys.executable, "-c", _COMPILE_SCRIPT], env=env, capture_output=True, text=True,
                                 check=True)
            out[label] = json.loads(res.stdout.strip().splitlines()[-1])
            out[label]["total_s"] = time.perf_counter() - t
    return {k: {kk: round(vv, 3) for kk, vv in v.items()} for k, v in out.items()}


def markdown_table(result: dict) -> str:
    """The rows of :func:`run_bench` as a Markdown table (for the README), machine and date underneath."""
    cols = ["what", "mode", "N", "median_s", "throughput_per_s", "pinocchio_throughput_per_s", "ratio",
            "peak_memory_mb"]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for row in result["rows"]:
        note = f" ({row['note']})" if row.get("note") else ""
        cells = [f"{row[c]:.3g}" if isinstance(row[c], float) else ("" if row[c] is None else str(row[c])) for c in cols]
        cells[1] += note if row["mode"] != "single" else ""
        lines.append("| " + " | ".join(cells) + " |")
    m = result["machine"]
    lines.append("")
    lines.append("Measured " + ", ".join(f"{k} {v}" for k, v in m.items()))
    return "\n".join(lines)
