"""``kinematic.seeding`` gives each seed's ``PCG64(seed)`` state, bit for bit, all at once."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from evosub.worlds.kinematic.rng import state_of
from evosub.worlds.kinematic.seeding import seed_states

SEED = st.one_of(
    st.integers(0, 2**128),
    st.builds(lambda e, k, n: np.random.SeedSequence(e, spawn_key=k, pool_size=n),
              st.lists(st.integers(0, 2**64), min_size=1, max_size=6),
              st.lists(st.integers(0, 2**40), max_size=3).map(tuple), st.just(4)),
)


@settings(max_examples=40, deadline=None)
@given(seeds=st.lists(SEED, min_size=1, max_size=12), pool=st.sampled_from([4, 5, 8]))
def test_the_states_are_numpy_s(seeds, pool) -> None:
    if pool != 4:  # every seed a SeedSequence of that pool size (an int's pool has 4 words)
        seeds = [np.random.SeedSequence(s.entropy, spawn_key=s.spawn_key, pool_size=pool)
                 if isinstance(s, np.random.SeedSequence)
                 else np.random.SeedSequence(s, pool_size=pool) for s in seeds]
    got = seed_states(seeds)
    want = np.array([state_of(np.random.default_rng(s)) for s in seeds])
    assert got is not None and got.dtype == np.uint64
    assert np.array_equal(got, want)


def test_what_it_cannot_read_is_left_to_the_caller() -> None:
    assert seed_states([np.random.default_rng(1)]) is None
    assert seed_states([np.random.SeedSequence(1), np.random.SeedSequence(1, pool_size=8)]) is None
    assert seed_states([]) is None
