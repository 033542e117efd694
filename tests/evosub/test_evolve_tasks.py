"""The evolution-and-learning chapter's fitness: Φ per action, and the collect bonuses (numpy only,
synthetic inputs)."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.robots.model import BatterySpec
from evosub.spec.experiment import load_experiment
from evosub.worlds.tasks import (
    CollectTask,
    PhiTask,
    TaskError,
    arena_bounds,
    phi_ceiling_without_recharge,
    task_params,
)


def _obs(ir):
    return {"ir": np.asarray(ir, dtype=float)}


def _events(wheels, empty=None, charger=None, holding=None):
    p = len(wheels)
    out = {
        "wheels": np.asarray(wheels, dtype=float),
        "battery_empty": np.zeros(p, bool) if empty is None else np.asarray(empty),
        "on_charger": np.zeros(p, bool) if charger is None else np.asarray(charger),
    }
    if holding is not None:
        out["holding"] = np.asarray(holding)
    return out


def test_phi_is_one_only_for_full_speed_straight_and_far_from_walls():
    task = PhiTask(life=1)
    task.reset(5)
    ir = np.zeros((5, 8))
    ir[3, 2] = 0.5  # half-way to a wall
    ir[4] = 1.0  # touching
    wheels = [[1, 1], [-1, -1], [1, -1], [0.5, 0.5], [1, 1]]
    task.step(_obs(ir), {}, _events(wheels))
    # straight ahead or back: V=1, Δv=0 -> 1; spinning on the spot: Δv=1 -> 0;
    # half speed half-way to a wall: 0.5 * 1 * 0.5; touching: 0
    np.testing.assert_allclose(task.fitness(), [1.0, 1.0, 0.0, 0.25, 0.0])


def test_phi_uses_square_root_of_the_wheel_difference():
    task = PhiTask(life=1)
    task.reset(1)
    task.step(_obs(np.zeros((1, 8))), {}, _events([[1.0, 0.5]]))  # V=0.75, Δv=0.25
    assert task.fitness()[0] == pytest.approx(0.75 * (1 - 0.5))


def test_phi_accumulates_and_is_normalised_by_the_life_limit():
    task = PhiTask(life=200)
    task.reset(1)
    for _ in range(100):
        task.step(_obs(np.zeros((1, 8))), {}, _events([[1, 1]]))
    # half a life at the best possible Φ, then nothing (e.g. the battery ran out)
    assert task.fitness()[0] == pytest.approx(0.5)


def test_an_empty_battery_off_the_charger_ends_the_episode_but_not_on_it():
    task = PhiTask(life=10)
    task.reset(3)
    task.step(_obs(np.zeros((3, 8))), {},
              _events([[0, 0]] * 3, empty=[True, True, False], charger=[False, True, False]))
    np.testing.assert_array_equal(task.done(), [True, False, False])


def test_collect_counts_each_grasped_object_once_and_releases_outside_only():
    bounds = arena_bounds([((-0.3, -0.2), (0.3, -0.2)), ((0.3, -0.2), (0.3, 0.2)),
                           ((0.3, 0.2), (-0.3, 0.2)), ((-0.3, 0.2), (-0.3, -0.2))])
    assert bounds == (-0.3, -0.2, 0.3, 0.2)
    task = CollectTask(life=10)
    task.reset(2, bounds)
    zero = _obs(np.zeros((2, 8)))
    inside = np.zeros((2, 3, 3))
    outside_0 = inside.copy()
    outside_0[:, 0, 0] = 0.35  # object 0 beyond the east wall
    outside_2 = inside.copy()
    outside_2[:, 2, 1] = -0.25  # object 2 beyond the south wall
    stop = [[0, 0], [0, 0]]
    # entry 0 grasps object 0 (for three steps), entry 1 never grasps anything
    for _ in range(3):
        task.step(zero, {}, _events(stop, holding=[0, -1]), inside)
    # held over the wall: not released yet
    task.step(zero, {}, _events(stop, holding=[0, -1]), outside_0)
    assert task.fitness()[0] == pytest.approx(0.5)
    # dropped outside: +0.5 once, however long it lies there
    for _ in range(4):
        task.step(zero, {}, _events(stop, holding=[-1, -1]), outside_0 + outside_2 - inside)
    f = task.fitness()
    assert f[0] == pytest.approx(1.0)
    # entry 1 saw objects 0 and 2 outside the arena but never grasped them: no bonus
    assert f[1] == pytest.approx(0.0)


def test_task_parameters_are_checked_and_completed():
    assert task_params("collect", {}) == {"grasp_bonus": 0.5, "release_bonus": 0.5, "settle": 10}
    assert task_params("phi", {}) == {}
    with pytest.raises(TaskError, match="no parameter"):
        task_params("phi", {"grasp_bonus": 1})
    with pytest.raises(TaskError, match="unknown task"):
        task_params("nope", {})


def test_no_recharge_ceiling_is_full_speed_until_the_battery_is_empty():
    battery = BatterySpec(life_idle=60.0, life_active=40.0)
    # 40 s at full speed: 80 actions of 0.5 s out of 200; 133 of 0.3 s
    assert phi_ceiling_without_recharge(battery, 0.5, 200) == pytest.approx(0.40)
    assert phi_ceiling_without_recharge(battery, 0.3, 200) == pytest.approx(133 / 200)
    # a battery that outlives the episode at full speed: every action can score 1
    assert phi_ceiling_without_recharge(battery, 0.1, 200) == pytest.approx(1.0)


def test_the_world_battery_lasts_what_the_ceiling_assumes():
    experiment = load_experiment("recharge")
    with experiment.make_world(2) as world:
        world.reset([0, 1])
        battery = world.models[0].battery
        expected = battery.seconds_of_life(1.0) / world.scene.control_dt
        spin = {"wheels": np.array([[[1.0, -1.0]], [[1.0, -1.0]]])}  # full speed, in place
        alive = 0
        while world.step(spin)["battery"][0, 0, 0] > 0 and alive < 1000:
            alive += 1
    assert abs(alive - expected) <= 1, (alive, expected)
