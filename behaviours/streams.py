"""Per-batch-entry random streams, vectorised over the batch.

A batch steps individuals × trials in lockstep, and an individual's episode must be
bit-identical whatever the batch size or its place in the batch (docs/architecture.md,
"Performance"). One
``numpy.random.Generator`` drawing ``(P,)`` values per step would break that: entry ``p``
would see different numbers in a batch of 8 than alone. A Python loop over ``P`` generators
per step would be slow. So each entry gets a 64-bit key drawn *once, at reset,* from the
generator it was given, and per-step numbers come from a counter-based SplitMix64 hash of
(key, draw counter) — vectorised, and dependent only on that entry's generator.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TypeAlias

import numpy as np

RngLike: TypeAlias = np.random.Generator | Sequence[np.random.Generator] | None
"""What ``reset`` accepts: one generator per batch entry (batch-invariant results), a single
generator (keys drawn for the reset entries in index order), or ``None`` (a fixed key 0)."""

_GAMMA = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)


def _mix(z: np.ndarray) -> np.ndarray:
    """SplitMix64 finaliser on a uint64 array (array ops wrap silently, as intended)."""
    z = z ^ (z >> np.uint64(30))  # a fresh array: the rest works in place on it
    z *= _M1
    z ^= z >> np.uint64(27)
    z *= _M2
    z ^= z >> np.uint64(31)
    return z


def draw_keys(mask: np.ndarray, rng: RngLike) -> np.ndarray:
    """Draw one uint64 key per reset entry ``mask`` from ``rng``.

    This loops over the reset entries when given one generator each; reset is not a
    control step, and it is what makes each entry depend on its own generator only. A
    sequence that offers ``next_uint64(rows)`` (each listed entry's next raw 64-bit output,
    what ``integers(0, 2**64, dtype=uint64)`` draws) is asked for all the keys at once.

    Raises:
        ValueError: when a sequence of generators does not have one per batch entry.
    """
    idx = np.flatnonzero(mask)
    if rng is None:
        return np.zeros(idx.size, dtype=np.uint64)
    if isinstance(rng, np.random.Generator):
        return rng.integers(0, 2**64, size=idx.size, dtype=np.uint64, endpoint=False)
    if len(rng) != mask.shape[0]:
        raise ValueError(f"got {len(rng)} generators for a batch of {mask.shape[0]}")
    batched = getattr(rng, "next_uint64", None)  # a batch of generators that draws at once
    if batched is not None:  # (evosub.worlds.seed_batch.GeneratorBatch: the same numbers)
        return np.asarray(batched(idx), dtype=np.uint64)
    return np.array([rng[int(i)].integers(0, 2**64, dtype=np.uint64) for i in idx], dtype=np.uint64)


class EntryRandom:
    """Independent uniform streams, one per batch entry, advanced in lockstep.

    Every call consumes one draw slot for *every* entry, whether or not the entry uses the
    numbers; that keeps an entry's sequence a function of its key and the number of steps
    since its reset only.
    """

    def __init__(self) -> None:
        self.keys = np.zeros(0, dtype=np.uint64)
        self.counter = np.zeros(0, dtype=np.uint64)

    def allocate(self, batch: int) -> None:
        """Size the streams for a new batch (all keys 0 until seeded)."""
        self.keys = np.zeros(batch, dtype=np.uint64)
        self.counter = np.zeros(batch, dtype=np.uint64)

    def seed(self, mask: np.ndarray, rng: RngLike) -> None:
        """Re-key the entries in ``mask`` from ``rng`` and rewind their counters."""
        self.keys[mask] = _mix(draw_keys(mask, rng) ^ _GAMMA)
        self.counter[mask] = 0

    def uniform(self, n: int, rows: np.ndarray | None = None) -> np.ndarray:
        """``(P, n)`` floats in [0, 1), then advance every entry's counter by one.

        With ``rows`` (entry indices), only those entries' numbers are computed, ``(len(rows),
        n)``, the same as ``uniform(n)[rows]``: every counter still advances, so an entry's
        sequence does not depend on whether its numbers were wanted (a learner that only
        samples where its action is executed pays for those entries alone).
        """
        self.counter += np.uint64(1)
        keys, counter = (self.keys, self.counter) if rows is None else (
            self.keys[rows], self.counter[rows])
        base = _mix(keys ^ _mix(counter * _GAMMA))
        if n == 1:  # the same numbers as below, without the broadcast
            x = _mix(base + _GAMMA)[:, None]
        else:
            j = (np.arange(1, n + 1, dtype=np.uint64) * _GAMMA)[None, :]
            x = _mix(base[:, None] + j)
        return (x >> np.uint64(11)).astype(np.float64) * (1.0 / 9007199254740992.0)

    def normal(self, n: int) -> np.ndarray:
        """``(P, n)`` standard normals by Box–Muller from one ``uniform(2n)`` call."""
        u = self.uniform(2 * n)
        r = np.sqrt(-2.0 * np.log(1.0 - u[:, :n]))
        return r * np.cos(2.0 * np.pi * u[:, n:])
