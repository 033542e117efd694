"""``worlds.seeds.children`` is ``SeedSequence.spawn`` without spawning: the same children."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evosub.worlds.seeds import children, entropy_words

ENTROPY = st.one_of(
    st.integers(0, 2**130),
    st.lists(st.integers(0, 2**70), max_size=6),
    st.tuples(st.integers(0, 2**31), st.integers(0, 2**40)),
)


def _same(a: np.random.SeedSequence, b: np.random.SeedSequence) -> None:
    assert np.array_equal(a.pool, b.pool) and a.spawn_key == b.spawn_key
    assert a.pool_size == b.pool_size and a.n_children_spawned == b.n_children_spawned
    assert np.random.PCG64(a).state == np.random.PCG64(b).state
    for x, y in zip(a.spawn(2), b.spawn(2), strict=True):  # and their children in turn
        assert np.array_equal(x.pool, y.pool)
    assert a.n_children_spawned == b.n_children_spawned


@settings(max_examples=60, deadline=None)
@given(entropy=ENTROPY, key=st.lists(st.integers(0, 2**33), max_size=3),
       done=st.integers(0, 5), n=st.integers(1, 4), pool=st.sampled_from([4, 8]))
def test_children_are_spawn_s_and_leave_the_seed_as_it_was(entropy, key, done, n, pool) -> None:
    seed = np.random.SeedSequence(entropy, spawn_key=key, pool_size=pool,
                                  n_children_spawned=done)
    got = children(seed, n)
    assert seed.n_children_spawned == done
    want = np.random.SeedSequence(entropy, spawn_key=key, pool_size=pool,
                                  n_children_spawned=done).spawn(n)
    assert len(got) == len(want) == n
    again = children(seed, n)  # the same again: the seed did not move
    for a, b, c in zip(got, want, again, strict=True):
        _same(a, b)
        assert np.array_equal(c.pool, b.pool) and c.spawn_key == b.spawn_key


@pytest.mark.parametrize("entropy", ["abc", 2.5, [1, "x"], [-1], np.arange(3)])
def test_entropy_numpy_alone_reads_is_left_to_numpy(entropy) -> None:
    assert entropy_words(entropy) is None

