"""The six scenarios' fitness, robot by robot: each pays the behaviour it is meant to select."""

from __future__ import annotations

import numpy as np
import pytest
from fleet_helpers import ROOT, commands, fleet, walled

from evosub.spec.fleets import load_fleet
from evosub.worlds.kinematic.fleet_world import FleetWorld
from evosub.worlds.tasks import make_task, task_params

FLEETS = ROOT / "worlds" / "fleets"


def _episode(task, world, drive, steps):
    task.reset(world.batch, world.scene.grid.grid.bounds)
    obs = world.reset(list(range(world.batch)))
    task.see_poses(world.poses())
    for _ in range(steps):
        obs = world.step(drive)
        task.step(obs, drive, world.events())
        task.see_poses(world.poses())
    return task.fitness()


def test_avoidance_pays_new_ground_not_speed(tmp_path):
    # robot 0 drives straight at full speed, robot 1 circles at 0.1 m/s (last session's
    # degenerate champion), robot 2 circles at full speed, robot 3 drives into a wall
    scene = fleet(tmp_path, walled(320, 160), 0.25,
                  "teams:\n  red:\n    robots: [[5, 5, 0], [30, 30, 0], [60, 30, 0], "
                  "[78.5, 8, 0]]\n")
    task = make_task("fleet_avoid", task_params("fleet_avoid", {}), life=100)
    drive = commands(1, 4, steer=2, throttle=2)
    drive["steering"][0, 1:3] = [0, 0, 0, 0, 1]
    drive["throttle"][0, 1] = [0, 1, 0]
    with FleetWorld(scene, 1) as world:
        score = _episode(task, world, drive, 100)[0]
        assert world.events()["alive"][0].tolist() == [True, True, True, False]
    assert score.shape == (4,)
    assert score[0] > 0.8  # about one new 1 m cell per 2 steps, all trial
    assert score[1] < 0.1  # alive all trial, yet it went nowhere
    assert score[1] < score[2] < 0.3 < score[0]  # a wide circle is still the same ground
    assert score[3] == pytest.approx(task.explored()[0, 3] - task.crash)  # the crash costs
    assert score[3] < score[1]  # dying in the first steps is worse than circling


TASKS = ["fleet_avoid", "fleet_waypoints", "fleet_team_waypoints", "fleet_predator_prey",
         "fleet_mutualism", "fleet_parasitism"]


@pytest.mark.parametrize("name", TASKS)
def test_a_robot_circling_in_place_scores_below_one_that_travels(tmp_path, name):
    # per team, robot 0 of the pair travels straight at full speed, robot 1 circles at
    # 0.1 m/s; no waypoint is in reach and no opponent comes within 2 m
    body = """teams:
  red:
    robots: [[5, 5, 0], [60, 30, 0]]
  green:
    robots: [[5, 20, 0], [60, 10, 0]]
waypoints:
  - {team: red, position: [75, 35], radius: 1.0}
  - {team: green, position: [75, 35], radius: 1.0}
"""
    scene = fleet(tmp_path, walled(320, 160), 0.25, body)
    task = make_task(name, task_params(name, {}), life=60)
    drive = commands(1, 4, steer=2, throttle=2)
    drive["steering"][0, [1, 3]] = [0, 0, 0, 0, 1]
    drive["throttle"][0, [1, 3]] = [0, 1, 0]
    with FleetWorld(scene, 1) as world:
        score = _episode(task, world, drive, 60)[0]
        assert world.events()["alive"].all()
    # circling in place (4 cells) earns a small fraction of what travelling does (about 30)
    assert score[0] > 4 * score[1] and score[0] > score[1] + 0.1  # red
    assert score[2] > 4 * score[3] and score[2] > score[3] + 0.1  # green


def test_team_waypoints_pay_arriving_together_more_than_alone(tmp_path):
    body = """teams:
  red:
    robots: [[4, 5, 0], [2, 5, 0], [4, 8, 0]]
waypoints:
  - {team: green, position: [8, 5], radius: 1.0, needs: 2}
  - {team: green, position: [8, 8], radius: 1.0, needs: 2}
"""
    scene = fleet(tmp_path, walled(80, 40), 0.25, body)
    task = make_task("fleet_team_waypoints", task_params("fleet_team_waypoints", {}), life=12)
    drive = commands(1, 3, throttle=2)
    with FleetWorld(scene, 1) as world:
        score = _episode(task, world, drive, 12)[0]
        assert world.waypoints()["active"][0].tolist() == [False, True]
    # robots 0 and 1 completed the first goal together; robot 2 visited the second alone
    assert score[0] == pytest.approx(score[1], abs=0.01)
    assert score[0] - score[2] == pytest.approx(1.0, abs=0.01)


def test_interactions_pay_each_side_as_the_scenario_says():
    # two entries, two robots (red 0, green 1); entry 0: they see each other at 1.5 m, entry 1:
    # they are 10 m apart. One step.
    obs = {"speed": np.zeros((2, 2, 1)), "opponent_robots": np.full((2, 2, 4), 24.0)}
    obs["opponent_robots"][0, :, 0] = 1.5
    obs["opponent_robots"][1, :, 0] = 10.0
    events = {"alive": np.ones((2, 2), bool), "team": np.array([[0, 1], [0, 1]]),
              "reached": np.zeros((2, 2), bool), "completed": np.zeros((2, 2), bool),
              "collision": np.zeros((2, 2), bool)}
    scores = {}
    for name in ("fleet_predator_prey", "fleet_mutualism", "fleet_parasitism"):
        task = make_task(name, task_params(name, {}), life=1)
        task.reset(2, (0.0, 0.0, 20.0, 20.0))  # no poses shown: no ground covered
        task.step(obs, {}, events)
        scores[name] = task.fitness()
    np.testing.assert_allclose(scores["fleet_predator_prey"], [[1, -1], [0, 0]])  # hunt/evade
    np.testing.assert_allclose(scores["fleet_mutualism"], [[1, 1], [0, 0]])  # both gain
    np.testing.assert_allclose(scores["fleet_parasitism"], [[-0.5, 1], [0, 0]])  # host pays


@pytest.mark.parametrize("name", ["office_avoid", "office_waypoints", "office_team_waypoints",
                                  "office_predator_prey", "office_predator_prey_slower",
                                  "office_mutualism", "office_parasitism"])
def test_every_scenario_scene_loads_with_eight_robots(name):
    scene, _ = load_fleet(FLEETS / f"{name}.yaml")
    assert [t for t, _ in scene.robots] == ["red"] * 4 + ["green"] * 4
    if name.endswith("slower"):
        assert scene.top_speed("red") == 0.4 and scene.top_speed("green") == 0.5


def test_a_hunted_robot_that_dies_pays_as_if_caught_for_the_rest_of_the_trial():
    # one entry, four robots (red 0, 1; green 2, 3), a 10-step trial, nobody near anybody;
    # red 1 and green 3 crash at step 4; then every robot is dead at step 6 and the runner
    # stops the trial there (task.done), so the death term must not wait for steps to come
    life = 10
    obs = {"speed": np.zeros((1, 4, 1)), "opponent_robots": np.full((1, 4, 4), 24.0)}
    team = np.array([[0, 0, 1, 1]])
    none = np.zeros((1, 4), bool)
    scores = {}
    for name in ("fleet_predator_prey", "fleet_parasitism", "fleet_mutualism"):
        task = make_task(name, task_params(name, {}), life=life)
        task.reset(1, (0.0, 0.0, 20.0, 20.0))
        for step in range(1, 7):
            alive = np.array([[step < 6, step < 4, step < 6, step < 4]])
            crashed = np.array([[step == 6, step == 4, step == 6, step == 4]])
            task.step(obs, {}, {"alive": alive, "team": team, "reached": none,
                                "completed": none, "collision": crashed})
        assert task.done().all()
        scores[name] = task.fitness()[0]
    crash = 0.02
    # the prey that died at step 4 pays the 6 steps left, the one that died at 6 the 4 left;
    # predators pay only the crash
    np.testing.assert_allclose(scores["fleet_predator_prey"],
                               [-crash, -crash, -0.4 - crash, -0.6 - crash])
    # hosts (red) pay half a point a step for the steps they were not there; parasites no more
    np.testing.assert_allclose(scores["fleet_parasitism"],
                               [-0.2 - crash, -0.3 - crash, -crash, -crash])
    np.testing.assert_allclose(scores["fleet_mutualism"], [-crash] * 4)  # no hunted side
