"""Eigenvalues of small symmetric matrices by cyclic Jacobi, one matrix at a time or many in lockstep
(the exact inverse condition numbers of :mod:`urdfkin.kernels.workspace_measures`).

A matrix's eigenvalues are the same bits whichever way it is solved and whatever matrices it is solved
with (tests/test_workspace_kernels.py). Work arrays are passed in; nothing is allocated.
"""

from __future__ import annotations

import math

from urdfkin.kernels.jit import FASTMATH, njit

__all__ = ["inverse_condition", "solve_lockstep", "JACOBI_SWEEPS", "JACOBI_TOL"]

JACOBI_SWEEPS = 40
JACOBI_TOL = 1e-30
"""Jacobi stops when Σ off-diagonal² ≤ JACOBI_TOL · Σ diagonal² (relative 1e-15 per entry)."""


@njit(cache=True, fastmath=FASTMATH)
def _eigenvalues(G, s, A, out) -> None:
    """Eigenvalues of the symmetric G[:s, :s] into out[:s], descending: cyclic Jacobi on the copy A
    (rotation formulas of Numerical Recipes §11.1, updating the symmetric entries only)."""
    for a in range(s):
        for b in range(s):
            A[a, b] = G[a, b]
    for _ in range(JACOBI_SWEEPS):
        off = 0.0
        diag = 0.0
        for p in range(s):
            diag += A[p, p] * A[p, p]
            for q in range(p + 1, s):
                off += A[p, q] * A[p, q]
        if off <= JACOBI_TOL * diag:
            break
        for p in range(s - 1):
            for q in range(p + 1, s):
                apq = A[p, q]
                if apq == 0.0:
                    continue
                theta = (A[q, q] - A[p, p]) / (2.0 * apq)
                t = 1.0 / (abs(theta) + math.sqrt(theta * theta + 1.0))
                if theta < 0.0:
                    t = -t
                c = 1.0 / math.sqrt(t * t + 1.0)
                sn = t * c
                tau = sn / (1.0 + c)
                A[p, p] -= t * apq
                A[q, q] += t * apq
                A[p, q] = 0.0
                A[q, p] = 0.0
                for k in range(s):
                    if k == p or k == q:
                        continue
                    g = A[k, p]
                    h = A[k, q]
                    A[k, p] = g - sn * (h + g * tau)
                    A[k, q] = h + sn * (g - h * tau)
                    A[p, k] = A[k, p]
                    A[q, k] = A[k, q]
    for a in range(s):
        out[a] = A[a, a]
    for a in range(1, s):  # insertion sort, descending
        v = out[a]
        b = a - 1
        while b >= 0 and out[b] < v:
            out[b + 1] = out[b]
            b -= 1
        out[b + 1] = v


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def _eigenvalues_soa(A, s, m, active, off, diag, R) -> None:
    """:func:`_eigenvalues` (unsorted: left on the diagonals) of the m symmetric matrices A[:s, :s, b],
    b < m, at once, in loops across the matrices: each goes through exactly the sweeps and rotations
    _eigenvalues makes on it alone (a matrix that has met the tolerance, or whose a_pq is 0, is left
    as it is by selects), so its eigenvalues do not depend on the other matrices of the call.
    active (≥ m,) bool, off, diag (≥ m,), R (≥ 3, ≥ m): work (R: per matrix 1 where it is rotated, else
    0, then the sine and tau of the rotation)."""
    for b in range(m):
        active[b] = True
    for _ in range(JACOBI_SWEEPS):
        for b in range(m):
            off[b] = 0.0
            diag[b] = 0.0
        for p in range(s):
            for b in range(m):
                diag[b] += A[p, p, b] * A[p, p, b]
            for q in range(p + 1, s):
                for b in range(m):
                    off[b] += A[p, q, b] * A[p, q, b]
        more = False
        for b in range(m):
            active[b] = active[b] and not (off[b] <= JACOBI_TOL * diag[b])
            more |= active[b]
        if not more:
            break
        for p in range(s - 1):
            for q in range(p + 1, s):
                for b in range(m):  # the rotation of _eigenvalues where it applies, else the identity
                    apq = A[p, q, b]
                    rot = active[b] and apq != 0.0
                    theta = (A[q, q, b] - A[p, p, b]) / (2.0 * (apq if rot else 1.0))
                    t = 1.0 / (abs(theta) + math.sqrt(theta * theta + 1.0))
                    t = -t if theta < 0.0 else t
                    c = 1.0 / math.sqrt(t * t + 1.0)
                    sn = t * c
                    R[0, b] = 1.0 if rot else 0.0
                    R[1, b] = sn if rot else 0.0
                    R[2, b] = sn / (1.0 + c) if rot else 0.0
                    app, aqq = A[p, p, b], A[q, q, b]
                    A[p, p, b] = app - t * apq if rot else app
                    A[q, q, b] = aqq + t * apq if rot else aqq
                    A[p, q, b] = 0.0 if rot else apq
                    A[q, p, b] = 0.0 if rot else apq
                for k in range(s):
                    if k == p or k == q:
                        continue
                    for b in range(m):
                        g = A[k, p, b]
                        h = A[k, q, b]
                        sn, tau = R[1, b], R[2, b]
                        rot = R[0, b] != 0.0
                        g2 = g - sn * (h + g * tau) if rot else g
                        h2 = h + sn * (g - h * tau) if rot else h
                        A[k, p, b] = g2
                        A[k, q, b] = h2
                        A[p, k, b] = g2
                        A[q, k, b] = h2


@njit(cache=True, fastmath=FASTMATH)
def inverse_condition(G, s, rank, A, ev) -> float:
    """κ⁻¹ = √(λ_rank / λ_1) of the Gram matrix G[:s, :s] (0 at a singularity); A (6, 6), ev (6,) work."""
    _eigenvalues(G, s, A, ev)
    if not ev[0] > 0.0:
        return 0.0
    return math.sqrt(max(ev[rank - 1], 0.0) / ev[0])


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def solve_lockstep(A, s, m, dest, ic, active, off, diag, R) -> None:
    """ic[dest[j]] ← κ⁻¹ = √(λ_min / λ_max) of the Gram matrices A[:s, :s, j], j < m (rank = s), by the
    lockstep Jacobi (:func:`_eigenvalues_soa`, which overwrites A; each matrix's value depends on it
    alone, so any grouping of the matrices gives the same bits). active (≥ m,) bool, off, diag (≥ m,),
    R (≥ 3, ≥ m): work."""
    _eigenvalues_soa(A, s, m, active, off, diag, R)
    for j in range(m):  # the eigenvalues on the diagonal
        top = A[0, 0, j]
        bottom = A[0, 0, j]
        for a in range(1, s):
            top = max(top, A[a, a, j])
            bottom = min(bottom, A[a, a, j])
        ic[dest[j]] = math.sqrt(max(bottom, 0.0) / top) if top > 0.0 else 0.0
