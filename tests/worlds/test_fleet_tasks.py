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
    task.reset(world.batch)
    obs = world.reset(list(range(world.batch)))
    for _ in range(steps):
        obs = world.step(drive)
        task.step(obs, drive, world.events())
    return task.fitness()


def test_avoidance_pays_moving_fast_and_alive(tmp_path):
    # robot 0 circles safely at full speed, robot 1 creeps, robot 2 drives into a wall
    scene = fleet(tmp_path, walled(80, 40), 0.25,
                  "teams:\n  red:\n    robots: [[5, 5, 0], [12, 5, 0], [18, 8, 0]]\n")
    task = make_task("fleet_avoid", task_params("fleet_avoid", {}), life=50)
    drive = commands(1, 3, steer=4, throttle=2)
    drive["throttle"][0, 1] = [1, 0, 0]
    drive["steering"][0, 2] = [0, 0, 1, 0, 0]
    with FleetWorld(scene, 1) as world:
        score = _episode(task, world, drive, 50)[0]
        assert world.events()["alive"][0].tolist() == [True, True, False]
    assert score.shape == (3,)
    assert score[0] > 0.8  # most of the trial at 0.5 m/s
    assert 0.0 < score[1] < 0.05  # alive but slow
    assert score[2] < 0.0  # a few steps of motion, then the crash's 0.5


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
        task.reset(2)
        task.step(obs, {}, events)
        scores[name] = task.fitness()
    np.testing.assert_allclose(scores["fleet_predator_prey"], [[1, 0], [0, 1]])  # hunt/evade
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
