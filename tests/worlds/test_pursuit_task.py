"""The pursuit task of the evolution-and-learning chapter §1.4 on hand-made contact histories."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.worlds.tasks import TASKS, PursuitTask, Task, TaskError, make_task, task_params


def play(task: PursuitTask, contacts: list[list[list[bool]]]) -> list[np.ndarray]:
    """Feed ``contacts[t]`` ``(P, robots)`` step by step; ``done()`` after each step."""
    task.reset(len(contacts[0]))
    task.start_trial(0, np.zeros(len(contacts[0]), dtype=np.int64))
    done = []
    for c in contacts:
        c = np.asarray(c, dtype=bool)
        task.step({"ir": np.zeros((*c.shape, 8))}, {"wheels": np.zeros((*c.shape, 2))},
                  {"contact": c, "collision": c})
        done.append(task.done())
    task.end_trial(0)
    return done


def test_time_to_contact_scores_predator_and_prey_the_meaningful_way_round():
    task = make_task("pursuit", task_params("pursuit", {}), life=10)
    assert isinstance(task, PursuitTask) and task.predator == 0
    no, yes = [False, False], [True, True]
    history = [
        # entry 0 caught at step 3; entry 1 never; entry 2 at step 1, apart and back again later
        [no, no, yes],
        [no, no, no],
        [yes, no, no],
        [no, no, yes],
        [yes, no, no],
    ]
    done = play(task, history)
    np.testing.assert_array_equal(np.stack(done), [[0, 0, 1], [0, 0, 1], [1, 0, 1],
                                                   [1, 0, 1], [1, 0, 1]])
    np.testing.assert_array_equal(task.time_to_contact(), [3, 10, 1])
    # predator 1 - TtC/life, prey TtC/life; an escape for the whole life is the predator's 0
    np.testing.assert_allclose(task.fitness(), [[0.7, 0.3], [0.0, 1.0], [0.9, 0.1]])
    assert np.allclose(task.fitness().sum(axis=1), 1.0)  # zero-sum


def test_predator_index_and_several_prey():
    task = PursuitTask(life=4, predator=1)
    off = [False, False, False]
    done = play(task, [[off], [[True, True, False]]])
    assert done[-1].tolist() == [True]
    np.testing.assert_allclose(task.fitness(), [[0.5, 0.5, 0.5]])


def test_declares_per_robot_and_multi_robot_and_the_base_does_not():
    assert TASKS["pursuit"] is PursuitTask
    assert PursuitTask.per_robot and PursuitTask.multi_robot
    assert not Task.per_robot and not Task.multi_robot
    # the single-robot tasks score robot 0 alone (the fleet tasks score every robot, too)
    single = [n for n in TASKS if n != "pursuit" and not n.startswith("fleet")]
    assert single and not any(TASKS[n].per_robot or TASKS[n].multi_robot for n in single)


def test_refuses_one_robot_events_and_trials_within_an_episode():
    task = PursuitTask(life=5)
    task.reset(2)
    with pytest.raises(TaskError, match="every robot's events"):
        task.step({}, {}, {"contact": np.zeros(2, dtype=bool)})
    with pytest.raises(TaskError, match="one tournament per episode"):
        task.start_trial(1, np.zeros(2, dtype=np.int64))
    with pytest.raises(TaskError, match="predator"):
        task_params("pursuit", {"predator": -1})
