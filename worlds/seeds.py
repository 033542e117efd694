"""An episode's streams without ``SeedSequence.spawn``'s cost: the same children, made directly.

``seed.spawn(n)`` makes ``SeedSequence(seed.entropy, spawn_key=seed.spawn_key + (i,),
pool_size=seed.pool_size)`` for the next ``n`` children, and numpy turns the entropy into
``uint32`` words again for each child — a list of ints costs a small array per int and a
concatenation, and a generation's episodes make hundreds of children (:func:`~evosub.worlds.
episode.play`: three per episode). Here the words are made once per seed, with numpy's own rule
(an int: its 32-bit words, least significant first, ``0`` one word; a sequence: its elements'
words one after the other), and each child is given them as a ``uint32`` array, which numpy
takes as it is: the same pools, the same streams (``tests/worlds/test_seeds.py`` holds them to
``spawn``'s).

Unlike ``spawn``, :func:`children` leaves ``seed`` as it was (``n_children_spawned`` does not
move), so that an episode played twice from the same seed object plays the same episode — as a
meeting's seeds already do (:mod:`evosub.worlds.meeting`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

_MASK32 = 0xFFFFFFFF


def _int_words(n: int, out: list[int]) -> bool:
    if n < 0:
        return False
    if n == 0:
        out.append(0)
    while n > 0:
        out.append(n & _MASK32)
        n >>= 32
    return True


def entropy_words(entropy: object) -> np.ndarray | None:
    """numpy's ``uint32`` words of a ``SeedSequence``'s entropy (an int or a sequence of ints),
    or ``None`` for anything else (left to numpy)."""
    if type(entropy) is list or type(entropy) is tuple:  # an episode's: a few small ints
        if all(type(v) is int for v in entropy) and (
                not entropy or (min(entropy) >= 0 and max(entropy) <= _MASK32)):
            return np.array(entropy, dtype=np.uint32)  # one word each, as numpy's rule
    words: list[int] = []
    if isinstance(entropy, int | np.integer):
        ok = _int_words(int(entropy), words)
    elif isinstance(entropy, list | tuple):
        ok = all(isinstance(v, int | np.integer) and _int_words(int(v), words) for v in entropy)
    elif isinstance(entropy, np.ndarray) and entropy.dtype == np.uint32 and entropy.ndim == 1:
        return entropy
    else:
        return None
    return np.array(words, dtype=np.uint32) if ok else None


def children(seed: np.random.SeedSequence, n: int) -> list[np.random.SeedSequence]:
    """What ``seed.spawn(n)`` would return now, leaving ``seed`` unchanged."""
    words = entropy_words(seed.entropy)
    if words is None:  # numpy's own coercion, on a copy that may spawn
        fresh = np.random.SeedSequence(seed.entropy, spawn_key=seed.spawn_key,
                                       pool_size=seed.pool_size,
                                       n_children_spawned=seed.n_children_spawned)
        return fresh.spawn(n)
    start, key = seed.n_children_spawned, tuple(seed.spawn_key)
    return [np.random.SeedSequence(words, spawn_key=(*key, start + i), pool_size=seed.pool_size)
            for i in range(n)]


def as_sequences(seeds: Sequence[int | np.random.SeedSequence]) -> list[np.random.SeedSequence]:
    """Each seed as a ``SeedSequence`` (an int becomes ``SeedSequence(int)``)."""
    return [s if isinstance(s, np.random.SeedSequence) else np.random.SeedSequence(s)
            for s in seeds]
