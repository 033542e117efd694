"""A batch's seeds and generators as arrays: an episode's streams without an object per entry.

:func:`evosub.worlds.episode.play` gives every entry the first children of its seed (the world's,
the controller's, the schedule's; the world's own children for later trials) and a generator
for the controller. Made one by one, that is two or three ``SeedSequence`` objects, a
``Generator`` and numpy's entropy coercion per entry — at a generation's batch size an eighth of
the kinematic engine's episode. Yet each of them is a function of a few ``uint32`` words: a
child's pool is numpy's ``mix_entropy`` of its parent's entropy words and its spawn key, a
generator's PCG64 state is ``generate_state`` of that pool, and the controller reads one raw
64-bit output per stochastic module at reset. :class:`SeedBatch` holds a batch's seeds as those
words and makes the pools and states for the whole batch at once (numpy's algorithms written
out on arrays: :mod:`evosub.worlds.seed_words`); :class:`GeneratorBatch` holds PCG64 states
and draws the raw outputs of many entries in one call.

Both are ``Sequence`` s of the real objects: ``batch[i]`` is the ``SeedSequence`` (or
``Generator``) the one-by-one path would have made, so any consumer that indexes them — the
pybullet engine, the cart-pole, a random first side — reads the same streams
(``tests/worlds/test_seed_batch.py`` holds them to numpy's). Each entry's numbers depend on its
own words alone, never on the batch.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, overload

import numpy as np

from evosub.worlds.seed_words import next_raw, pcg64_states, pools
from evosub.worlds.seeds import as_sequences, entropy_words

_MASK32 = 0xFFFFFFFF
_MAX_START = 2**31  # children's spawn-key words stay one uint32 each (numpy: < 2**32)


class SeedBatch(Sequence[np.random.SeedSequence]):
    """``len(run)`` seeds: entry ``p`` is ``SeedSequence(run[p], spawn_key=key[p], pool_size)``.

    Only seeds whose entropy words and spawn keys have the same length across the batch, every
    spawn-key element one ``uint32`` word, are held this way (:meth:`of` says ``None``
    otherwise); that makes a child's assembled entropy one column more, for the whole batch.

    Args:
        run: ``(N, L)`` ``uint32``: each seed's run-entropy words (numpy's coercion).
        key: ``(N, K)`` integers below ``2**32``: each seed's spawn key.
        pool_size: The seeds' pool size.
        start: ``(N,)`` each seed's ``n_children_spawned`` (its first child's key element).
        items: The seed objects themselves, handed out by ``batch[i]`` when given.
        ints: ``batch[i]`` is ``SeedSequence(list of run[i]'s ints, ...)``, as a seed made
            from a list of small ints is (:meth:`from_ints`), rather than from the words.
    """

    def __init__(self, run: np.ndarray, key: np.ndarray, pool_size: int,
                 start: np.ndarray | None = None,
                 items: Sequence[np.random.SeedSequence] | None = None,
                 ints: bool = False) -> None:
        self._run = run
        self._key = key
        self.pool_size = pool_size
        self._start = np.zeros(len(run), dtype=np.int64) if start is None else start
        self._items = items
        self._ints = ints
        self._pools: np.ndarray | None = None

    @classmethod
    def from_ints(cls, entropy: np.ndarray) -> SeedBatch | None:
        """``SeedSequence(list(entropy[p]))`` for every row ``p`` of an ``(N, L)`` integer
        array (an episode's ``[run seed, generation, individual, trial]``), or ``None`` when
        an entry is negative or not below ``2**32`` (then not one word: left to numpy)."""
        entropy = np.asarray(entropy)
        if entropy.ndim != 2 or not len(entropy) or entropy.dtype.kind not in "iu":
            return None
        if entropy.size and (entropy.min() < 0 or entropy.max() > _MASK32):
            return None
        return cls(entropy.astype(np.uint32), np.zeros((len(entropy), 0), dtype=np.int64),
                   4, ints=True)

    def take(self, rows: Sequence[int] | np.ndarray) -> SeedBatch:
        """The seeds of ``rows``, in that order (a row may come twice), as a batch."""
        idx = np.asarray(rows, dtype=np.int64)
        items = None if self._items is None else [self._items[int(i)] for i in idx]
        return SeedBatch(self._run[idx], self._key[idx], self.pool_size, self._start[idx],
                         items, self._ints)

    @classmethod
    def of(cls, seeds: Sequence[Any]) -> SeedBatch | None:
        """``seeds`` (ints or ``SeedSequence`` s) as a batch, or ``None`` when they are not
        all of one shape (the caller then makes their children one by one)."""
        if isinstance(seeds, SeedBatch):
            return seeds
        seqs = as_sequences(seeds)
        if not seqs:
            return None
        words = [entropy_words(s.entropy) for s in seqs]
        keys = [s.spawn_key for s in seqs]
        first = words[0]
        if first is None:
            return None
        n_words, n_key, pool = len(first), len(keys[0]), seqs[0].pool_size
        if any(w is None or len(w) != n_words for w in words):
            return None
        if any(len(k) != n_key or s.pool_size != pool for k, s in zip(keys, seqs, strict=True)):
            return None
        if n_key and not all(0 <= v <= _MASK32 for k in keys for v in k):
            return None
        start = np.array([s.n_children_spawned for s in seqs], dtype=np.int64)
        if start.max() >= _MAX_START:
            return None
        run = np.array(words, dtype=np.uint32).reshape(len(seqs), n_words)
        key = np.array(keys, dtype=np.int64).reshape(len(seqs), n_key)
        return cls(run, key, pool, start, seqs)

    def __len__(self) -> int:
        return len(self._run)

    @overload
    def __getitem__(self, i: int) -> np.random.SeedSequence: ...

    @overload
    def __getitem__(self, i: slice) -> list[np.random.SeedSequence]: ...

    def __getitem__(self, i: int | slice) -> Any:
        """The ``SeedSequence`` of entry ``i`` (the one given, or a child as ``spawn`` makes
        it: the parent's entropy words, its key extended)."""
        if isinstance(i, slice):
            return [self[k] for k in range(*i.indices(len(self)))]
        if self._items is not None:
            return self._items[i]
        row = range(len(self))[i]  # IndexError as a list's
        return np.random.SeedSequence(self._run[row].tolist() if self._ints
                                      else self._run[row].copy(),
                                      spawn_key=tuple(self._key[row].tolist()),
                                      pool_size=self.pool_size)

    def child(self, j: int) -> SeedBatch:
        """Each seed's ``j``-th child from now (``spawn(j + 1)[j]``), without spawning."""
        index = self._start + j
        if j < 0 or index.max() > _MASK32:
            raise ValueError(f"child {j} of a seed batch: its spawn key must fit in 32 bits")
        return SeedBatch(self._run, np.concatenate([self._key, index[:, None]], axis=1),
                         self.pool_size)

    def pools(self) -> np.ndarray:
        """``(N, pool_size)`` ``uint32``: each seed's ``SeedSequence.pool``."""
        if self._pools is None:
            run, key = self._run, self._key.astype(np.uint32)
            if key.shape[1] and run.shape[1] < self.pool_size:  # numpy's padding (gh-16539)
                pad = np.zeros((len(run), self.pool_size - run.shape[1]), dtype=np.uint32)
                run = np.concatenate([run, pad], axis=1)
            self._pools = pools(np.concatenate([run, key], axis=1), self.pool_size)
        return self._pools

    def pcg64_states(self) -> np.ndarray:
        """``(N, 4)`` ``uint64``: ``PCG64(seed)``'s state of each seed (state high, low,
        increment high, low: :mod:`evosub.worlds.kinematic.rng`)."""
        return pcg64_states(self.pools())

    def generators(self) -> GeneratorBatch:
        """``default_rng(seed)`` of every seed, as one :class:`GeneratorBatch`."""
        return GeneratorBatch(self.pcg64_states())


class GeneratorBatch(Sequence[np.random.Generator]):
    """Per-entry PCG64 generators held as states ``(N, 4)``, one real ``Generator`` each on
    demand.

    ``batch[i]`` is a ``numpy.random.Generator`` at entry ``i``'s current state, made once:
    from then on that entry's numbers come from it, so it is the entry's one generator, as the
    list it replaces held. :meth:`next_uint64` draws what ``batch[i].integers(0, 2**64,
    dtype=np.uint64)`` would for many entries at once (the controller's per-module keys,
    :func:`evosub.behaviours.streams.draw_keys`), on arrays for the entries not handed out.
    """

    def __init__(self, states: np.ndarray) -> None:
        self._states = np.array(states, dtype=np.uint64).reshape(-1, 4)
        self._made: dict[int, np.random.Generator] = {}

    def __len__(self) -> int:
        return len(self._states)

    @overload
    def __getitem__(self, i: int) -> np.random.Generator: ...

    @overload
    def __getitem__(self, i: slice) -> list[np.random.Generator]: ...

    def __getitem__(self, i: int | slice) -> Any:
        if isinstance(i, slice):
            return [self[k] for k in range(*i.indices(len(self)))]
        row = range(len(self))[i]  # IndexError as a list's
        made = self._made.get(row)
        if made is None:
            hi, lo, ihi, ilo = (int(w) for w in self._states[row])
            bits = np.random.PCG64(0)
            bits.state = {"bit_generator": "PCG64",
                          "state": {"state": (hi << 64) | lo, "inc": (ihi << 64) | ilo},
                          "has_uint32": 0, "uinteger": 0}
            made = self._made[row] = np.random.Generator(bits)
        return made

    def next_uint64(self, rows: np.ndarray) -> np.ndarray:
        """``(len(rows),)`` ``uint64``: the next raw output of each entry of ``rows``, in order
        (an entry listed twice draws twice)."""
        rows = np.asarray(rows, dtype=np.int64).reshape(-1)
        if rows.size and (rows.min() < 0 or rows.max() >= len(self)):
            raise IndexError(f"rows out of range for a batch of {len(self)}")
        if not self._made and np.unique(rows).size == rows.size:
            picked = self._states[rows]
            out = next_raw(picked)
            self._states[rows] = picked
            return out
        out = np.empty(rows.size, dtype=np.uint64)
        for k, r in enumerate(rows.tolist()):  # one at a time: an entry handed out, or twice
            made = self._made.get(r)
            if made is not None:
                out[k] = made.integers(0, 2**64, dtype=np.uint64)
            else:
                picked = self._states[r:r + 1]
                out[k] = next_raw(picked)[0]
                self._states[r:r + 1] = picked
        return out
