"""The compiled backend: :func:`solve_batch` with the signature and results of
:func:`urdfkin.ik.iterative.solve_batch`, running the numba loop of :mod:`urdfkin.kernels.ik_loop`.

Methods compiled: lm, dls, regularised, transpose (``COMPILED_METHODS``); pinv and newton use numpy only.
"""

from __future__ import annotations

import numpy as np

from urdfkin import backends
from urdfkin.ik.iterative import sample_bounds
from urdfkin.ik.settings import Settings

# The methods urdfkin.kernels.ik_loop compiles (its METHOD_CODES). The kernels, and numba with them, are
# imported only when a compiled solve runs, so `import urdfkin.ik` stays cheap for one-off numpy solves.
COMPILED_METHODS = ("lm", "dls", "regularised", "transpose")


def available(method: str) -> bool:
    """Whether ``method`` can run compiled here (numba installed and the method compiled)."""
    return method in COMPILED_METHODS and backends.numba_installed()


def solve_batch(chain, kind: str, T_d, q0, q_ref, s: Settings, index=None, threads: int | None = None) -> dict:
    """Solve the targets T_d (N, 4, 4) of ``kind`` from q0 (N, n); see urdfkin.ik.iterative.solve_batch.
    ``threads``: how many threads share the batch (default urdfkin.kernels.ik_loop.THREADS)."""
    if not available(s.method):
        raise ValueError(f"method {s.method!r} has no compiled kernel (compiled: {', '.join(COMPILED_METHODS)})")
    from urdfkin.kernels import ik_loop as kernels

    N, n = q0.shape
    index = np.arange(N, dtype=np.int64) if index is None else np.ascontiguousarray(index, dtype=np.int64)
    L = s.max_iterations + 1
    lo, hi = sample_bounds(chain)
    prm = (
        float(s.position_tolerance),
        float(s.rotation_tolerance),
        float(s.damping),
        float(s.damping_up),
        float(s.damping_down),
        float(s.damping_min),
        float(s.damping_max),
        float(s.beta),
        float(s.step_size) if s.step_size is not None else 0.0,
        float(s.stall_ratio),
        float(s.limit_eps),
    )
    # Initialised (the kernel projects q0 into the limits and overwrites every row, but nothing here may
    # ever be uninitialised memory): q0, errors inf.
    out = {
        "q": np.array(q0, dtype=np.float64, order="C"),
        "position_error": np.full(N, np.inf),
        "rotation_error": np.full(N, np.inf),
        "iterations": np.zeros(N, dtype=np.int64),
        "attempts": np.zeros(N, dtype=np.int64),
        "history": np.full((N, L), np.nan),
        "path": None,
    }
    shared = (
        chain.packed,
        np.ascontiguousarray(chain.lower, dtype=np.float64),
        np.ascontiguousarray(chain.upper, dtype=np.float64),
        np.ascontiguousarray(chain.continuous, dtype=np.bool_),
        np.ascontiguousarray(lo, dtype=np.float64),
        np.ascontiguousarray(hi, dtype=np.float64),
        kernels.KIND_CODES[kind],
        kernels.METHOD_CODES[s.method],
        prm,
        int(s.max_iterations),
        int(s.stall_window or 0),
        int(s.max_restarts) + 1,
        np.uint64(s.seed),  # seeds span [0, 2**64): int64 would overflow
    )
    rows = (
        np.ascontiguousarray(T_d, dtype=np.float64),
        np.ascontiguousarray(q0, dtype=np.float64),
        np.ascontiguousarray(q_ref, dtype=np.float64),
        index,
        out["q"],
        out["position_error"],
        out["rotation_error"],
        out["iterations"],
        out["attempts"],
        out["history"],
    )
    kernels.run_rows(kernels._ik_batch, N, rows, shared, threads)
    out["converged"] = (out["position_error"] <= s.position_tolerance) & (out["rotation_error"] <= s.rotation_tolerance)
    return out
