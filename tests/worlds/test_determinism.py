"""Seeds decide everything: batch position, batch size and history do not."""

from __future__ import annotations

import numpy as np

from evosub import load_world
from evosub.worlds.bullet import BulletWorld


def episode(world: BulletWorld, seeds: list[int], steps: int = 120) -> list[tuple[np.ndarray, ...]]:
    obs = world.reset(seeds)
    commands = np.random.default_rng(1234).uniform(-1, 1, (steps, 1, 1, 2))
    out = []
    for t in range(steps):
        wheels = np.broadcast_to(commands[t], (world.batch, world.n_robots, 2))
        obs = world.step({"wheels": wheels})
        out.append((world.poses(), obs["ir"], obs["light"], obs["battery"]))
    return out


def test_same_seeds_give_bit_identical_channels_and_poses():
    with load_world("recharge", batch=2) as world:
        first = episode(world, [3, 4])
        second = episode(world, [3, 4])
    for a, b in zip(first, second, strict=True):
        for x, y in zip(a, b, strict=True):
            assert np.array_equal(x, y)


def test_batch_entry_equals_the_same_seed_alone_whatever_ran_before():
    with load_world("tmaze", batch=1) as alone:  # tmaze has 5 % sensor noise
        reference = episode(alone, [7])
    with load_world("tmaze", batch=8) as batch:
        episode(batch, list(range(100, 108)))  # a different history first
        seeds = [11, 12, 13, 7, 14, 15, 16, 17]
        batched = episode(batch, seeds)
    for a, b in zip(reference, batched, strict=True):
        for x, y in zip(a, b, strict=True):
            assert np.array_equal(x[0], y[3])


def test_different_seeds_differ_and_noise_stays_in_bounds():
    with load_world("tmaze", batch=2) as world:
        obs = world.reset([1, 2])
        assert not np.array_equal(world.poses()[0], world.poses()[1])
        for _ in range(20):
            obs = world.step({"wheels": np.full((2, 1, 2), 0.5)})
            for name in ("ir", "light", "floor"):
                assert obs[name].min() >= 0.0 and obs[name].max() <= 1.0
        assert obs["light"].max() > 0.0  # no lights in the maze: only noise reads above 0
