"""A batch's PCG64 states straight from its seeds' pools, in one call.

A reset gives each restarted entry the state of ``numpy.random.PCG64(seed)`` (the generator
``default_rng(seed)`` wraps: :mod:`evosub.worlds.kinematic.rng`). Made one by one, that costs a
bit generator, numpy's ``generate_state`` and the state's dictionary per entry. The state is a
function of the seed's ``SeedSequence`` pool alone, and :func:`evosub.worlds.seed_words.
pcg64_states` computes it for a whole batch of pools (numpy's code written out on arrays,
bit-identical: ``tests/worlds/test_kinematic_seeding.py``, ``tests/worlds/test_seed_batch.py``).
Seeds handed over as a :class:`~evosub.worlds.seed_batch.SeedBatch` already carry their states;
this is the path for a plain list of ints and ``SeedSequence`` objects.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from evosub.worlds.seed_words import pcg64_states


def seed_states(seeds: Sequence[int | np.random.SeedSequence]) -> np.ndarray | None:
    """``(len(seeds), 4)`` ``uint64``: each seed's ``PCG64(seed)`` state, or ``None`` when a
    seed is neither an int nor a ``SeedSequence`` or their pools differ in size (the caller
    then makes the bit generators one by one)."""
    pools = []
    for s in seeds:
        if isinstance(s, int | np.integer) and not isinstance(s, bool):
            s = np.random.SeedSequence(int(s))
        elif not isinstance(s, np.random.SeedSequence):
            return None
        pools.append(s.pool)
    if not pools or len({len(p) for p in pools}) != 1:
        return None
    return pcg64_states(np.array(pools, dtype=np.uint32))
