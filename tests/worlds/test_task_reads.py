"""A task's declared events (``Task.reads``): the world makes those alone, with the same numbers,
and a task that reads another one after all still gets it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest

from evosub.spec.scenes import load_scene
from evosub.worlds.episode import play, single_trial
from evosub.worlds.kinematic import KinematicWorld
from evosub.worlds.tasks.phi import CollectTask, PhiTask

NAMES = [frozenset(), frozenset({"wheels"}), frozenset({"on_charger", "battery_empty"}),
         frozenset({"holding", "contact", "zone", "no_such_event"}),
         frozenset({"collision", "on_reward", "in_poison", "grasped", "released"})]


@pytest.mark.parametrize("scene_name", ["recharge", "collect", "tmaze"])
def test_events_of_is_events_restricted(scene_name) -> None:
    scene, _, _ = load_scene(scene_name)
    world = KinematicWorld(scene, batch=3)
    world.reset([1, 2, 3])
    rng = np.random.default_rng(0)
    for _ in range(15):
        cmd = {a: rng.uniform(-1, 1, (3, world.n_robots, 2)) for a in world.actuators}
        world.step(cmd)
        every = world.events()
        for names in NAMES:
            got = world.events_of(names)
            assert set(got) == set(every) & names
            for k, v in got.items():
                assert v.dtype == every[k].dtype and np.array_equal(v, every[k]), k


@dataclass
class _ReadsTooFew(PhiTask):
    """Φ that declares one event but also reads ``collision`` (a wrong list)."""

    reads: ClassVar[frozenset[str] | None] = frozenset({"wheels"})

    def step(self, obs, commands, events, objects=None) -> None:
        super().step(obs, commands, events, objects)
        self._sum = self._sum - 0.01 * events["collision"]


@dataclass
class _ReadsAll(_ReadsTooFew):
    reads: ClassVar[frozenset[str] | None] = None


def _fitness(task_type, steps: int = 60) -> np.ndarray:
    scene, _, _ = load_scene("recharge")
    world = KinematicWorld(scene, batch=4)

    class Wheels:  # a fixed policy: turning at different rates, into the walls
        def reset(self, mask, rng=None, scope="episode") -> None:
            del mask, rng, scope

        def step(self, obs):
            return {"wheels": np.array([[1.0, 0.2], [1.0, 1.0], [-0.5, 1.0], [0.0, 0.0]])}

    task = task_type(life=steps)
    task.reset(4)
    play(world, Wheels(), [np.random.SeedSequence([5, i]) for i in range(4)],
         single_trial(steps), task=task)
    return task.fitness()


def test_an_event_a_task_did_not_declare_is_fetched_with_the_same_numbers() -> None:
    got = _fitness(_ReadsTooFew)
    assert np.array_equal(got, _fitness(_ReadsAll))
    assert not np.array_equal(got, _fitness(PhiTask))  # a robot did hit a wall: it was read


def test_the_stock_tasks_read_no_event_they_do_not_declare() -> None:
    p = 3
    obs = {"ir": np.full((p, 8), 0.2)}
    commands = {"wheels": np.zeros((p, 2))}
    for task_type in (PhiTask, CollectTask):
        task = task_type(life=10)
        task.reset(p, (-1.0, -1.0, 1.0, 1.0))
        full = {"wheels": np.full((p, 2), 0.5), "battery_empty": np.zeros(p, bool),
                "on_charger": np.zeros(p, bool), "holding": np.full(p, -1)}
        declared = {k: v for k, v in full.items() if k in (task_type.reads or ())}
        task.step(obs, commands, declared, np.zeros((p, 2, 3)))  # a KeyError if it read more
        assert np.all(task.fitness() > 0)
