"""Batch invariance, masked resets and the in-kernel noise generator of the kinematic engine."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.robots.sensors import add_noise
from evosub.spec.scenes import load_scene
from evosub.worlds.kinematic import KinematicWorld
from evosub.worlds.kinematic.rng import next_double, noisy, state_of
from evosub.worlds.placement import scatter, start_poses


def episode(world: KinematicWorld, seeds: list[int], steps: int = 40):
    """Readings, poses and events of a run whose commands depend on each entry's seed."""
    rngs = [np.random.default_rng(10_000 + s) for s in seeds]
    out = [world.reset(seeds)]
    poses, events = [], []
    for _ in range(steps):
        cmd = {a: np.stack([r.uniform(-1, 1, (world.n_robots, 2)) for r in rngs])
               for a in world.actuators}
        if "gripper" in cmd:
            cmd["gripper"] = (cmd["gripper"] > 0).astype(float)
        out.append(world.step(cmd))
        poses.append(world.poses())
        events.append(world.events())
    return out, poses, events


@pytest.mark.parametrize("name", ["tmaze", "line", "collect", "cluttered"])
def test_entry_of_a_batch_equals_the_same_seed_alone(name):
    scene, _, _ = load_scene(name)
    seeds = [7, 3, 99, 3]
    with KinematicWorld(scene, len(seeds)) as world:
        batch = episode(world, seeds)
    with KinematicWorld(scene, 1) as world:
        alone = episode(world, [99])
    for t in range(len(alone[0])):
        for key, value in alone[0][t].items():
            np.testing.assert_array_equal(batch[0][t][key][2:3], value, err_msg=key)
    for t in range(len(alone[1])):
        np.testing.assert_array_equal(batch[1][t][2:3], alone[1][t])
        for key, value in alone[2][t].items():
            np.testing.assert_array_equal(batch[2][t][key][2:3], value, err_msg=key)
    # two entries with the same seed are identical too, whatever their place
    np.testing.assert_array_equal(batch[1][-1][1], batch[1][-1][3])


def test_reset_with_a_mask_restarts_only_those_entries():
    scene, _, _ = load_scene("tmaze")
    with KinematicWorld(scene, 3) as world:
        world.reset([1, 2, 3])
        for _ in range(10):
            world.step({"wheels": np.full((3, 1, 2), 0.8)})
        before = world.poses()
        world.set_battery(0.5)
        obs = world.reset([0, 42, 0], mask=np.array([False, True, False]))
        after = world.poses()
        np.testing.assert_array_equal(after[[0, 2]], before[[0, 2]])
        assert obs["battery"][1, 0, 0] == 1.0 and obs["battery"][0, 0, 0] == 0.5
        assert world.steps == 10
    with KinematicWorld(scene, 1) as fresh:
        fresh.reset([42])
        np.testing.assert_array_equal(fresh.poses()[0], after[1])


@pytest.mark.parametrize("name", ["collect", "cluttered", "tmaze", "line", "discrim"])
def test_starts_are_worlds_placement_exactly(name):
    """The compiled placement draws what ``start_poses`` and ``scatter`` draw, bit for bit."""
    scene, models, _ = load_scene(name)
    seeds = list(range(20))
    with KinematicWorld(scene, len(seeds)) as world:
        world.reset(seeds)
        poses, objects = world._pose.copy(), world.object_positions()
    for i, seed in enumerate(seeds):
        rng = np.random.default_rng(seed)
        np.testing.assert_array_equal(poses[i], start_poses(scene, models, rng))
        for j, spec in enumerate(scene.objects):
            xy = scatter(scene, spec.position, spec.scatter, spec.diameter / 2, rng)
            np.testing.assert_array_equal(objects[i, j], (*xy, spec.height / 2))


def test_handed_out_readings_never_change():
    scene, _, _ = load_scene("recharge")
    with KinematicWorld(scene, 2) as world:
        first = world.reset([0, 1])
        kept = {k: v.copy() for k, v in first.items()}
        world.step({"wheels": np.ones((2, 1, 2))})
        world.set_battery(0.3)
        for key in kept:
            np.testing.assert_array_equal(first[key], kept[key])


@pytest.mark.parametrize("seed", [0, 1, 2**40 + 3])
def test_in_kernel_generator_is_numpys_pcg64(seed):
    rng = np.random.default_rng(seed)
    words = state_of(rng)
    np.testing.assert_array_equal([next_double(words) for _ in range(500)], rng.random(500))
    values = np.linspace(-0.2, 1.2, 300)
    words = state_of(rng)
    mine = [noisy(v, 0.05, words) for v in values]
    np.testing.assert_array_equal(mine, add_noise(values, 0.05, rng))


def test_memory_stays_flat_over_many_episodes():
    import tracemalloc

    scene, _, _ = load_scene("discrim")
    with KinematicWorld(scene, 8) as world:
        cmd = {"wheels": np.full((8, 1, 2), 0.7)}
        world.reset(list(range(8)))
        world.step(cmd)
        tracemalloc.start()
        for episode_ in range(200):
            world.reset([episode_ * 8 + i for i in range(8)])
            for _ in range(5):
                world.step(cmd)
        size, _ = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    assert size < 200_000  # bytes still held after 200 episodes: nothing accumulates
