"""``worlds.seed_batch``: a batch's children, states and key draws are numpy's, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evosub.behaviours.streams import draw_keys
from evosub.run.setup import episode_seed, episode_seeds
from evosub.worlds.episode import RewardSchedule, TrialPlan, _play_streams, episode_streams
from evosub.worlds.kinematic.rng import state_of
from evosub.worlds.seed_batch import GeneratorBatch, SeedBatch
from evosub.worlds.seeds import children

WORD = st.one_of(st.just(0), st.integers(0, 2**32 - 1), st.integers(2**32, 2**70))


def _seeds(entropy: list[int], n: int, key: tuple[int, ...], done: int,
           pool: int) -> list[np.random.SeedSequence]:
    """``n`` seeds of one shape: entropy words of equal count (each entry its own last word)."""
    return [np.random.SeedSequence([*entropy, i], spawn_key=key, pool_size=pool,
                                   n_children_spawned=done) for i in range(n)]


@settings(max_examples=60, deadline=None)
@given(entropy=st.lists(WORD, max_size=5), key=st.lists(st.integers(0, 2**32 - 1), max_size=3),
       done=st.integers(0, 3), n=st.integers(1, 6), pool=st.sampled_from([4, 5, 8]),
       j=st.integers(0, 3))
def test_children_pools_and_states_are_spawn_s(entropy, key, done, n, pool, j) -> None:
    seeds = _seeds(entropy, n, tuple(key), done, pool)
    batch = SeedBatch.of(seeds)
    assert batch is not None and len(batch) == n
    want = [np.random.SeedSequence(s.entropy, spawn_key=s.spawn_key, pool_size=pool,
                                   n_children_spawned=done).spawn(j + 1)[j] for s in seeds]
    child = batch.child(j)
    assert np.array_equal(child.pools(), np.array([w.pool for w in want]))
    assert np.array_equal(child.pcg64_states(),
                          np.array([state_of(np.random.default_rng(w)) for w in want]))
    for got, w in zip(child, want, strict=True):  # the objects handed out are spawn's children
        assert np.array_equal(got.pool, w.pool) and got.spawn_key == w.spawn_key
        assert got.pool_size == w.pool_size and got.n_children_spawned == 0
    grand = child.child(1)  # and their children in turn
    assert np.array_equal(grand.pools(), np.array([w.spawn(2)[1].pool for w in want]))
    assert [s.n_children_spawned for s in seeds] == [done] * n  # nothing spawned


def test_an_entropy_of_zero_and_no_spawn_key_are_numpy_s() -> None:
    for seeds in ([np.random.SeedSequence(0)], [np.random.SeedSequence([0, 0, 0, 0])],
                  [0, 7], [np.random.SeedSequence(2**40 + 3, spawn_key=(5,))]):
        batch = SeedBatch.of(seeds)
        assert batch is not None
        want = [np.random.SeedSequence(s) if isinstance(s, int) else s for s in seeds]
        assert np.array_equal(batch.pools(), np.array([w.pool for w in want]))
        assert np.array_equal(batch.child(0).pools(), np.array([w.spawn(1)[0].pool for w in want]))


def test_what_it_cannot_hold_is_left_to_the_one_by_one_path() -> None:
    ss = np.random.SeedSequence
    assert SeedBatch.of([]) is None
    assert SeedBatch.of([ss([1, 2]), ss([1, 2, 3])]) is None  # entropy words of two lengths
    assert SeedBatch.of([ss(1), ss(2**40)]) is None  # one word and two
    assert SeedBatch.of([ss(1, spawn_key=(1,)), ss(1)]) is None  # keys of two lengths
    assert SeedBatch.of([ss(1, spawn_key=(2**33,))]) is None  # a key word that is two words
    assert SeedBatch.of([ss(1), ss(1, pool_size=8)]) is None
    assert SeedBatch.of([ss(np.arange(3))]) is None  # an int64 array: numpy's coercion alone


def test_an_entry_s_streams_do_not_depend_on_its_batch() -> None:
    seeds = [np.random.SeedSequence([3, 1, i, 2]) for i in range(5)]
    alone = [SeedBatch.of([s]) for s in seeds]
    together = SeedBatch.of(seeds)
    assert together is not None and all(a is not None for a in alone)
    got = together.child(1).generators().next_uint64(np.arange(5))
    want = [a.child(1).generators().next_uint64(np.array([0]))[0] for a in alone if a]
    assert got.tolist() == want


def test_integers_of_the_whole_range_is_the_raw_output() -> None:
    """What lets the batch draw the controller's keys as PCG64's raw outputs."""
    a, b = np.random.default_rng(11), np.random.default_rng(11)
    for _ in range(20):
        assert a.integers(0, 2**64, dtype=np.uint64) == b.bit_generator.random_raw()


@pytest.mark.parametrize("seed", [0, 1, 12345, 2**63 + 5])
def test_the_generators_draw_as_default_rng_s(seed) -> None:
    seeds = [np.random.SeedSequence([seed, i]) for i in range(4)]
    batch = SeedBatch.of(seeds)
    assert batch is not None
    gens = batch.generators()
    want = [np.random.default_rng(s) for s in seeds]
    for _ in range(3):  # several keys per entry (one per stochastic module)
        got = gens.next_uint64(np.array([0, 2, 3]))
        assert got.tolist() == [int(want[i].integers(0, 2**64, dtype=np.uint64))
                                for i in (0, 2, 3)]
    # an entry handed out is at its current state, and stays the entry's one generator
    g = gens[2]
    assert gens[2] is g and gens[-2] is g
    assert g.random() == want[2].random()
    both = gens.next_uint64(np.array([1, 2]))
    assert both.tolist() == [int(want[1].integers(0, 2**64, dtype=np.uint64)),
                             int(want[2].integers(0, 2**64, dtype=np.uint64))]
    assert g.integers(5, size=4).tolist() == want[2].integers(5, size=4).tolist()
    assert gens[0].normal() == want[0].normal()
    with pytest.raises(IndexError):
        gens[4]
    with pytest.raises(IndexError):
        gens.next_uint64(np.array([4]))


def test_draw_keys_reads_a_generator_batch_as_the_generators_it_stands_for() -> None:
    seeds = [np.random.SeedSequence([9, i]) for i in range(6)]
    mask = np.array([True, False, True, True, False, True])
    batch = SeedBatch.of(seeds)
    assert batch is not None
    got = draw_keys(mask, batch.generators())
    want = draw_keys(mask, [np.random.default_rng(s) for s in seeds])
    assert got.dtype == np.uint64 and got.tolist() == want.tolist()
    with pytest.raises(ValueError, match="6 generators for a batch of 5"):
        draw_keys(mask[:5], batch.generators())


@pytest.mark.parametrize("first", ["random", "by_epoch"])
def test_play_s_streams_are_episode_streams(first) -> None:
    plan = TrialPlan((5, 5, 5), reward=RewardSchedule(("a", "b"), first=first))
    seeds = [np.random.SeedSequence([2026, 4, i, 1]) for i in range(4)]
    worlds, rngs, schedules, later = _play_streams(seeds, plan)
    assert isinstance(worlds, SeedBatch) and isinstance(rngs, GeneratorBatch)
    w_want, r_want, s_want = episode_streams(seeds, schedules=plan.draws_sides)
    assert np.array_equal(worlds.pcg64_states(),
                          np.array([state_of(np.random.default_rng(s)) for s in w_want]))
    assert [g.random() for g in rngs] == [g.random() for g in r_want]
    assert [g.integers(2) for g in schedules] == [g.integers(2) for g in s_want]
    for k in range(2):
        assert np.array_equal(later(k).pools(),
                              np.array([children(s, 2)[k].pool for s in w_want]))


@pytest.mark.parametrize("run_seed", [0, 7, 2**32 - 1, 2**32, 2**40 + 1])
def test_episode_seeds_are_episode_seed_s(run_seed) -> None:

    individuals, generations = [4, 0, 9], [3, 3, 2**32 - 1]
    got = episode_seeds([run_seed] * 3, generations, individuals, rows=2)
    want = [episode_seed(run_seed, g, i, r) for i, g in zip(individuals, generations, strict=True)
            for r in range(2)]
    assert isinstance(got, SeedBatch) == (run_seed < 2**32)
    assert len(got) == len(want)
    for a, b in zip(got, want, strict=True):  # the objects themselves, entropy and all
        assert a.entropy == b.entropy and a.spawn_key == b.spawn_key
        assert np.array_equal(a.pool, b.pool)
    if isinstance(got, SeedBatch):
        assert np.array_equal(got.pools(), np.array([w.pool for w in want]))
        part = got.take([5, 0, 0])
        assert np.array_equal(part.pools(), np.array([want[k].pool for k in (5, 0, 0)]))
        assert [s.entropy for s in part] == [want[k].entropy for k in (5, 0, 0)]
        assert np.array_equal(part.child(1).pcg64_states(), np.array(
            [state_of(np.random.default_rng(children(want[k], 2)[1])) for k in (5, 0, 0)]))


def test_from_ints_leaves_what_is_not_one_word_to_numpy() -> None:
    assert SeedBatch.from_ints(np.array([[1, -1]])) is None
    assert SeedBatch.from_ints(np.array([[1, 2**32]])) is None
    assert SeedBatch.from_ints(np.array([[1.0, 2.0]])) is None
    assert SeedBatch.from_ints(np.zeros((0, 4), dtype=np.int64)) is None
