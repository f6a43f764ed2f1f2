"""A counter-based uniform generator (SplitMix64 in counter mode), compiled and parallel.

Value number c (c = 0, 1, …) of the stream with 64-bit ``key`` is

    z = key + (c + 1) · γ  (mod 2⁶⁴),   γ = 0x9E3779B97F4A7C15
    z = (z ⊕ (z ≫ 30)) · 0xBF58476D1CE4E5B9;  z = (z ⊕ (z ≫ 27)) · 0x94D049BB133111EB;  z = z ⊕ (z ≫ 31)
    u = (z ≫ 11) · 2⁻⁵³ ∈ [0, 1)

(Steele, Lea & Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014; the generator of
Java's SplittableRandom). Every value depends on (key, c) alone, so any block of the stream can be
made by any thread or process, in any order, with the same bits — what a chunked, distributed map
needs. Only integer arithmetic and one exact float product: the numpy reference
(:func:`urdfkin.workspace.sampling.uniform_reference`) gives the same bits.
"""

from __future__ import annotations

import numpy as np

from urdfkin.kernels.jit import AVAILABLE, njit, prange

__all__ = ["AVAILABLE", "GAMMA", "MIX1", "MIX2", "uniform_box", "uniform_rows", "uniform_rows_of"]

GAMMA = 0x9E3779B97F4A7C15
MIX1 = 0xBF58476D1CE4E5B9
MIX2 = 0x94D049BB133111EB
UNIT = 2.0 ** -53


@njit(cache=True)
def _value(key, counter) -> float:
    return _mixed(key + (counter + np.uint64(1)) * np.uint64(GAMMA))


@njit(cache=True)
def _mixed(z) -> float:
    """u from z = key + (c + 1) · γ (the module docstring's last three lines)."""
    z = (z ^ (z >> np.uint64(30))) * np.uint64(MIX1)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(MIX2)
    z = z ^ (z >> np.uint64(31))
    return float(z >> np.uint64(11)) * UNIT


@njit(cache=True, parallel=True)
def uniform_box(key, first, lo, span, out) -> None:
    """out[i, j] = lo[j] + span[j] · u(key, (first + i) · n + j) for the (k, n) array ``out``: rows first …
    first + k − 1 of the stream read as configurations in the box [lo, lo + span]. key: uint64."""
    k, n = out.shape
    key = np.uint64(key)
    for i in prange(k):
        base = np.uint64(first + i) * np.uint64(n)
        for j in range(n):
            out[i, j] = lo[j] + span[j] * _value(key, base + np.uint64(j))


@njit(cache=True, inline="always")
def _draw_row(key, first, n, j, a, s, row, cnt) -> None:
    """row[b] ← lo + span · value j of row first + b (of n values each) for b < cnt: z advances by n · γ
    from row to row (mod 2⁶⁴: the same z as :func:`_value`'s, one multiplication fewer a value)."""
    z = key + (np.uint64(first) * np.uint64(n) + np.uint64(j + 1)) * np.uint64(GAMMA)
    step = np.uint64(n) * np.uint64(GAMMA)
    for b in range(cnt):
        row[b] = a + s * _mixed(z)
        z += step


@njit(cache=True)
def uniform_rows(key, first, lo, span, out, cnt) -> None:
    """out[j, b] ← value j of row first + b of :func:`uniform_box`'s stream (the same bits) for b < cnt:
    the fused workspace pipeline's draw of one FK block, transposed (out (n, ≥ cnt): one row per joint,
    so that the loop runs across configurations), on the calling thread."""
    n = lo.shape[0]
    key = np.uint64(key)
    for j in range(n):
        _draw_row(key, first, n, j, lo[j], span[j], out[j], cnt)


@njit(cache=True)
def uniform_rows_of(key, first, lo, span, joints, out, cnt) -> None:
    """:func:`uniform_rows` for the rows ``joints`` (int64) only; the others of out are left as they
    were (each value depends on its own (row, joint): the drawn ones keep their bits)."""
    n = lo.shape[0]
    key = np.uint64(key)
    for j in joints:
        _draw_row(key, first, n, j, lo[j], span[j], out[j], cnt)
