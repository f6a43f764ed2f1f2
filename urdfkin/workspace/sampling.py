"""Seeded, chunked sampling of the joint space: the unit of work, of seeding and of resuming.

N samples are split into ``ceil(N / chunk_samples)`` chunks; chunk c holds samples
[c · chunk_samples, min(N, (c + 1) · chunk_samples)) and draws them from its own generator,
``PCG64(SeedSequence(seed, spawn_key=(c,)))``, uniformly in the joint box [lo, hi] (the limits; ±π
where unbounded, as :meth:`Chain.sample`): q = lo + (hi − lo) · u with u = ``Generator.random``.
A chunk's configurations therefore depend only on (seed, c, chunk_samples, box) — not on which
process, worker or run computes it — so maps made by any number of workers are bit-identical.
Within a chunk configurations come in blocks of ``block`` rows (memory: one block at a time).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from urdfkin.errors import InvalidInputError

CHUNK_SAMPLES = 1 << 20
"""Samples per chunk (seeds, Dask tasks, checkpoints): ~0.1 s of work for one core at 10⁷ samples/s."""
BLOCK_SAMPLES = 1 << 16
"""Configurations in memory at once: 65536 × (n + 16 + 6n + 36) doubles, ~30 MB for 7 joints."""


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
    """The generator of chunk ``chunk``: independent streams for every (seed, chunk)."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(int(seed), spawn_key=(int(chunk),))))


def chunk_configurations(plan: ChunkPlan, chunk: int, lo, hi, block: int = BLOCK_SAMPLES):
    """Yield the configurations of chunk ``chunk`` as (k, n) blocks of at most ``block`` rows.

    Every block is written into the same buffer: use (or copy) it before asking for the next."""
    rng = chunk_generator(plan.seed, chunk)
    lo = np.asarray(lo, dtype=float)
    span = np.asarray(hi, dtype=float) - lo
    left = plan.size(chunk)
    buffer = np.empty((min(block, left), lo.shape[0]))
    while left > 0:
        k = min(block, left)
        Q = buffer[:k]
        rng.random(out=Q)  # the same stream as rng.random((k, n)): row by row
        Q *= span
        Q += lo
        yield Q
        left -= k
