"""Seeded, chunked sampling of the joint space: the unit of work, of seeding and of resuming.

N samples are split into ``ceil(N / chunk_samples)`` chunks; chunk c holds samples
[c · chunk_samples, min(N, (c + 1) · chunk_samples)) and draws them from its own stream, uniformly in
the joint box [lo, hi] (the limits; ±π where unbounded, as :meth:`Chain.sample`): row i of the chunk
is q = lo + (hi − lo) · u with u values i · n … i · n + n − 1 of the counter-based generator
:mod:`urdfkin.kernels.counter_rng` keyed by ``SeedSequence(seed, spawn_key=(c,))`` (one uint64).
A chunk's configurations therefore depend only on (seed, c, chunk_samples, box) — not on which
process, worker, thread or run computes them, nor on the backend (the compiled generator and its
numpy reference give the same bits) — so maps made by any number of workers are bit-identical.
Within a chunk configurations come in blocks of ``block`` rows (memory: one block at a time).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from urdfkin.errors import InvalidInputError

CHUNK_SAMPLES = 1 << 20
"""Samples per chunk (seeds, Dask tasks, checkpoints): ~0.1 s of work for one core at 10⁷ samples/s."""
BLOCK_SAMPLES = 1 << 16
"""Samples per block: the compiled path keeps 8 bytes per sample (24 with Jacobians) of a block, ~0.5 MB
(:mod:`urdfkin.workspace.fused`); the numpy reference 65536 × (n + 16 + 6n + 36) doubles, ~30 MB for 7 joints."""


@dataclass(frozen=True)
class ChunkPlan:
    """N ``samples`` cut into chunks of ``chunk_samples`` (the last one shorter), drawn with ``seed``."""

    samples: int
    chunk_samples: int = CHUNK_SAMPLES
    seed: int = 0

    def __post_init__(self):
        for name in ("samples", "chunk_samples", "seed"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise InvalidInputError(f"{name}: expected an integer, got {value!r}")
        if self.samples <= 0:
            raise InvalidInputError(f"samples: must be a positive number of configurations, got {self.samples}")
        if self.chunk_samples <= 0:
            raise InvalidInputError(f"chunk_samples: must be positive, got {self.chunk_samples}")
        if self.seed < 0:
            raise InvalidInputError(f"seed: must be non-negative, got {self.seed}")

    @property
    def chunks(self) -> int:
        return -(-int(self.samples) // int(self.chunk_samples))

    def size(self, chunk: int) -> int:
        """Samples in chunk ``chunk``."""
        start = chunk * self.chunk_samples
        return int(min(self.samples, start + self.chunk_samples) - start)


def chunk_generator(seed: int, chunk: int) -> np.random.Generator:
    """A numpy generator for (seed, chunk) (the pilot sample and the singularity search use these)."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(int(seed), spawn_key=(int(chunk),))))


def chunk_key(seed: int, chunk: int) -> int:
    """The 64-bit key of chunk ``chunk``'s stream: SeedSequence's hash of (seed, chunk)."""
    return int(np.random.SeedSequence(int(seed), spawn_key=(int(chunk),)).generate_state(1, np.uint64)[0])


def uniform_reference(key: int, first: int, lo, span, k: int) -> np.ndarray:
    """Numpy reference of :func:`urdfkin.kernels.counter_rng.uniform_box`: rows first … first + k − 1 (k, n)."""
    from urdfkin.kernels.counter_rng import GAMMA, MIX1, MIX2, UNIT

    lo, span = np.asarray(lo, dtype=float), np.asarray(span, dtype=float)
    n = lo.shape[0]
    c = np.arange(first * n, (first + k) * n, dtype=np.uint64)
    with np.errstate(over="ignore"):  # arithmetic mod 2^64 is the point
        z = np.uint64(key) + (c + np.uint64(1)) * np.uint64(GAMMA)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(MIX1)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(MIX2)
    z ^= z >> np.uint64(31)
    u = (z >> np.uint64(11)).astype(float) * UNIT
    return lo + span * u.reshape(k, n)


def chunk_configurations(plan: ChunkPlan, chunk: int, lo, hi, block: int = BLOCK_SAMPLES, compiled: bool = False):
    """Yield the configurations of chunk ``chunk`` as (k, n) blocks of at most ``block`` rows, made by
    the compiled generator (in parallel) or its numpy reference — the same bits either way.

    Compiled, every block is written into the same buffer: use (or copy) it before asking for the next."""
    key = chunk_key(plan.seed, chunk)
    lo = np.asarray(lo, dtype=float)
    span = np.asarray(hi, dtype=float) - lo
    size = plan.size(chunk)
    buffer = np.empty((min(block, size), lo.shape[0])) if compiled else None
    if compiled:
        from urdfkin.kernels.counter_rng import uniform_box
    for first in range(0, size, block):
        k = min(block, size - first)
        if compiled:
            uniform_box(np.uint64(key), first, lo, span, buffer[:k])
            yield buffer[:k]
        else:
            yield uniform_reference(key, first, lo, span, k)
