"""Randomness comes only from the generators passed in; batch size never matters."""

from __future__ import annotations

import numpy as np
from bh_world import Box2D

from evosub.behaviours import AVOID, WANDER, EntryRandom

ON = [0.0] * 9 + [10.0]


def avoid_run(seeds, obs_seq):
    m = AVOID(activation_params=ON)
    m.reset(len(seeds), [np.random.default_rng(s) for s in seeds])
    return [m.step(o)[1]["wheels"] for o in obs_seq], m.generator.weights.copy()


def test_avoid_batch_of_8_equals_8_batches_of_1():
    world = Box2D(8, np.random.default_rng(0))
    seq = []
    for t in range(100):
        seq.append({"ir": world.ir()})
        world.apply(np.random.default_rng(t).uniform(-1, 1, (8, 2)))
    batch, wb = avoid_run(range(8), seq)
    for p in range(8):
        single, ws = avoid_run([p], [{"ir": o["ir"][p : p + 1]} for o in seq])
        assert all(np.array_equal(b[p : p + 1], s) for b, s in zip(batch, single, strict=True))
        assert np.array_equal(wb[p : p + 1], ws)


def test_same_seed_identical_different_seed_differs():
    seq = [{"ir": np.random.default_rng(t).random((2, 8))} for t in range(50)]
    a, _ = avoid_run([1, 2], seq)
    b, _ = avoid_run([1, 2], seq)
    c, _ = avoid_run([3, 4], seq)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c, strict=True))


def test_global_rng_is_never_used():
    seq = [{"ir": np.zeros((2, 8))} for _ in range(20)]
    np.random.seed(0)  # noqa: NPY002 - deliberately disturbing the legacy global RNG
    a, _ = avoid_run([5, 6], seq)
    np.random.seed(123)  # noqa: NPY002
    b, _ = avoid_run([5, 6], seq)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    state = np.random.get_state()[1].copy()  # noqa: NPY002
    m = WANDER(adaptive=True, activation_params=ON)
    m.reset(2, np.random.default_rng(0))
    m.step({"ir": np.zeros((2, 8))})
    assert np.array_equal(np.random.get_state()[1], state)  # noqa: NPY002


def test_entry_streams_reset_per_mask_and_are_uniform():
    s = EntryRandom()
    s.allocate(3)
    s.seed(np.ones(3, bool), [np.random.default_rng(i) for i in range(3)])
    first = np.concatenate([s.uniform(4) for _ in range(3)], axis=1)
    s.seed(np.array([False, True, False]), [np.random.default_rng(i) for i in range(3)])
    again = s.uniform(4)
    assert np.array_equal(again[1], first[1, :4])
    assert not np.array_equal(again[0], first[0, :4])
    big = EntryRandom()
    big.allocate(1000)
    big.seed(np.ones(1000, bool), np.random.default_rng(0))
    u = big.uniform(50)
    assert 0.0 <= u.min() and u.max() < 1.0 and abs(u.mean() - 0.5) < 0.01
    n = big.normal(20)
    assert abs(n.mean()) < 0.02 and abs(n.std() - 1.0) < 0.02


def test_reset_mask_restores_only_those_entries():
    m = AVOID(activation_params=ON)
    m.reset(3, [np.random.default_rng(i) for i in range(3)])
    for t in range(30):
        m.step({"ir": np.random.default_rng(t).random((3, 8))})
    before = m.generator.weights.copy()
    count = m.generator.window.count.copy()
    m.reset(np.array([False, True, False]), [np.random.default_rng(i) for i in range(3)])
    assert np.array_equal(m.generator.weights[[0, 2]], before[[0, 2]])
    assert not m.generator.weights[1].any()
    assert m.generator.window.count.tolist() == [count[0], 0, count[2]]


def test_entry_streams_for_some_rows_are_those_rows_of_all():
    """``uniform(n, rows)`` gives ``uniform(n)[rows]`` and still advances every stream: avoid
    samples only where its action is executed, and nobody's numbers change with that."""
    every, some = EntryRandom(), EntryRandom()
    for s in (every, some):
        s.allocate(6)
        s.seed(np.ones(6, bool), [np.random.default_rng(i) for i in range(6)])
    picks = [np.array([], dtype=np.int64), np.array([0, 3, 5]), np.arange(6), np.array([4])]
    for t in range(12):
        rows = picks[t % len(picks)]
        for n in (1, 3):
            full = every.uniform(n)
            assert np.array_equal(some.uniform(n, rows=rows), full[rows])
    assert np.array_equal(every.counter, some.counter)
