"""The behaviour-switching paper's fitness functions against hand-made episodes."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.worlds.tasks import GoalsTask, StraightAvoidTask, TaskError, task_params


def _goal_events(reached, left, collision):
    return {"goals_reached": np.array(reached), "goals_left": np.array(left),
            "collision": np.array(collision, dtype=bool)}


def test_goals_scores_full_only_for_every_goal_and_zero_on_a_collision_or_deadlock():
    task = GoalsTask(life=50, full=2000.0, deadlock_steps=5, deadlock_distance=0.01)
    task.reset(4)
    x = np.zeros(4)
    task.see_poses(np.stack([x, x, x], axis=1))
    for t in range(10):
        x = x + np.array([0.02, 0.02, 0.02, 0.0])  # entry 3 never moves: deadlock
        task.see_poses(np.stack([x, np.zeros(4), np.zeros(4)], axis=1))
        reached = [1 if t < 10 else 0, 1 if t < 4 else 0, 1 if t < 2 else 0, 0]
        left = [9 - t, max(6 - t, 6), max(8 - t, 8), 10]
        collision = [False, False, t == 5, False]
        task.step({}, {}, _goal_events(reached, left, collision))
    assert task.done().tolist() == [True, False, True, True]
    # entry 0: all ten; 1: four of ten; 2: collided after two; 3: deadlocked after 5 steps
    np.testing.assert_allclose(task.fitness(), [2000.0, 800.0, 0.0, 0.0])
    assert task.deadlocked.tolist() == [False, False, False, True]


def test_goals_after_the_end_nothing_counts():
    task = GoalsTask(life=10, deadlock_steps=100)
    task.reset(1)
    task.see_poses(np.zeros((1, 3)))
    task.step({}, {}, _goal_events([1], [1], [True]))
    task.step({}, {}, _goal_events([1], [0], [False]))
    assert task.reached.tolist() == [1] and task.fitness().tolist() == [0.0]


def test_goals_needs_a_scene_with_goals():
    task = GoalsTask(life=10)
    task.reset(1)
    with pytest.raises(TaskError, match="scene with goals"):
        task.step({}, {}, {"collision": np.zeros(1, bool)})


def test_straight_avoid_rewards_full_speed_straight_and_costs_tenfold_per_collision():
    task = StraightAvoidTask(life=4)
    task.reset(4)
    wheels = np.array([[1.0, 1.0], [1.0, 0.5], [-1.0, -1.0], [1.0, 1.0]])
    for t in range(4):
        hit = np.array([False, False, False, t == 0])
        task.step({}, {}, {"wheels": wheels, "collision": hit})
    straight_turning = 0.75 * (1 - np.sqrt(0.25))
    np.testing.assert_allclose(task.fitness(), [1.0, straight_turning, 0.0, (4 - 10) / 4])
    assert task.collisions.tolist() == [0, 0, 0, 1]


@pytest.mark.parametrize(("task", "params", "expected"), [
    ("goals", {"full": 0.0}, "goals.full: got 0.0 (expected > 0)"),
    ("goals", {"deadlock_steps": 0}, "goals.deadlock_steps: got 0 (expected an integer >= 1)"),
    ("goals", {"deadlock_distance": -1.0}, "(expected a distance >= 0)"),
    ("straight_avoid", {"penalty": -1.0}, "straight_avoid.penalty: got -1.0 (expected >= 0)"),
    ("pursuit", {"predator": -1}, "pursuit.predator: got -1 (expected a robot index >= 0)"),
    ("fleet_avoid", {"distance": 0.0}, "(expected all > 0)"),
    ("fleet_avoid", {"cell": 0.0}, "(expected all > 0)"),
])
def test_an_out_of_range_task_parameter_says_what_was_expected(task, params, expected):
    """The fuzz sweep found three of these refused without saying what was expected."""
    with pytest.raises(TaskError) as caught:
        task_params(task, params)
    assert expected in str(caught.value)
