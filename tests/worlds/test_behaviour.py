"""The behaviour meter (worlds/behaviour.py) against hand-built trajectories with known answers,
and its batch entries independent of each other and of the batch they are played in."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.spec.experiment import load_experiment
from evosub.spec.scenes import load_scene
from evosub.worlds.behaviour import CELL, FULL_CHARGE, Behaviour, BehaviourMeter
from evosub.worlds.engines import make_world
from evosub.worlds.episode import play, single_trial
from evosub.worlds.tasks import CollectTask, arena_bounds


def scene(name: str):
    return load_scene(name)[0]


def feed(meter: BehaviourMeter, xy, on=None, battery=None, events=None, objects=None,
         active=None, start: bool = True) -> Behaviour:
    """Drive the meter through ``xy (T + 1, P, 2)``: row 0 is where the trial starts, row t
    the position after step t; ``on`` and ``battery`` are ``(T + 1, P)`` too (row 0 unused by
    ``on``), ``events`` ``{name: (T + 1, P)}``, ``objects`` ``(T + 1, P, K, 3)``."""
    xy = np.asarray(xy, dtype=float)
    steps, batch = xy.shape[0] - 1, xy.shape[1]
    on = np.zeros((steps + 1, batch), bool) if on is None else np.asarray(on, bool)
    battery = np.ones((steps + 1, batch)) if battery is None else np.asarray(battery, float)

    def at(t):
        poses = np.concatenate([xy[t], np.zeros((batch, 1))], axis=1)[:, None, :]
        obs = {"battery": battery[t][:, None, None]}
        ev = {"on_charger": on[t][:, None]}
        ev.update({k: np.asarray(v)[t][:, None] for k, v in (events or {}).items()})
        return poses, obs, ev

    if start:
        poses, obs, _ = at(0)
        meter.start_trial(poses, obs)
    for t in range(1, steps + 1):
        poses, obs, ev = at(t)
        meter.step(poses, obs, ev, None if objects is None else objects[t],
                   None if active is None else active[t])
    return meter.result()


def line(a, b, steps: int) -> np.ndarray:
    """``(steps + 1, 2)`` evenly from ``a`` to ``b``."""
    return np.linspace(a, b, steps + 1)


def loop(turns: float, steps_per_turn: int = 120, start: float = -np.pi / 2) -> np.ndarray:
    """Round the corridor's inner block (0.30 x 0.20 at the centre) on a circle of 0.2 m, in
    the corridor all the way (so the polar angle is the parameter): ``turns`` > 0
    counter-clockwise."""
    angle = start + np.linspace(0.0, 2 * np.pi * turns, int(abs(turns) * steps_per_turn) + 1)
    return np.stack([0.2 * np.cos(angle), 0.2 * np.sin(angle)], axis=1)


# -- coverage ---------------------------------------------------------------------------------

def test_a_straight_drive_across_the_arena_visits_the_cells_it_crosses():
    recharge = scene("recharge")
    assert arena_bounds(recharge.arena.segments()) == (-0.3, -0.225, 0.3, 0.225)
    across = line((-0.25, 0.0), (0.25, 0.0), 50)  # 6 cells of row 2 (y in [-0.025, 0.075))
    still = np.repeat([[0.12, 0.12]], 51, axis=0)  # one cell, the start's
    corners = np.array([(-0.29, -0.22), (0.29, -0.22), (0.29, 0.22), (-0.29, 0.22)] * 13)[:51]
    got = feed(BehaviourMeter(recharge, 3), np.stack([across, still, corners], axis=1))
    assert got.cells_total == 6 * 5 and CELL == 0.1  # 0.60 x 0.45 m: the top row is half
    np.testing.assert_array_equal(got.cells, [6, 1, 4])
    np.testing.assert_allclose(got.coverage, [6 / 30, 1 / 30, 4 / 30])
    assert {"coverage", "cells"} <= set(got.table())


def test_cells_are_counted_once_however_often_they_are_crossed():
    recharge = scene("recharge")
    there = line((-0.25, -0.2), (0.25, -0.2), 40)
    back_and_forth = np.concatenate([there, there[::-1][1:], there[1:]])  # 3 passes, row 0
    got = feed(BehaviourMeter(recharge, 1), back_and_forth[:, None, :])
    assert got.cells[0] == 6


# -- the charger ------------------------------------------------------------------------------

def test_entering_the_charger_twice_is_two_visits_and_the_time_on_it_adds_up():
    recharge = scene("recharge")  # control_dt 0.1 s
    xy = np.zeros((8, 2, 2))
    on = np.array([[0, 1], [0, 1], [1, 1], [1, 0], [0, 0], [0, 0], [1, 0], [0, 0]], bool)
    got = feed(BehaviourMeter(recharge, 2, steps=10), xy, on=on)
    # entry 0: on at steps 2-3 and 6; entry 1: on from the very first step (a visit) to 2
    np.testing.assert_array_equal(got.charger_visits, [2, 1])
    np.testing.assert_array_equal(got.charger_steps, [3, 2])
    table = got.table()
    np.testing.assert_allclose(table["charger_seconds"], [0.3, 0.2])
    np.testing.assert_allclose(table["charger_share"], [0.3, 0.2])  # of the 10-step episode


def test_a_battery_that_fills_up_once_is_one_full_recharge():
    recharge = scene("recharge")
    #           start  -- visit 1: 0.5 to full --     off    -- visit 2, full already --
    on = [0, 0, 1, 1, 1, 1, 1, 1, 0, 0, 1, 1, 0]
    battery = [1.0, 0.5, 0.5, 0.7, 0.9, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    # entry 1: charges only to 0.95 and leaves; then dips and refills twice in one visit
    on_1 = [0, 0, 1, 1, 0, 0, 1, 1, 1, 1, 1, 1, 0]
    battery_1 = [1.0, 0.8, 0.9, 0.95, 0.94, 0.93, 0.97, 1.0, 0.98, 1.0, 1.0, 1.0, 1.0]
    # entry 2: the float sum of charging steps that stops a few ulps short of 1.0
    short = 0.5
    for _ in range(5):
        short += 0.1
    assert short < 1.0 <= short + 1e-12 and short >= FULL_CHARGE
    on_2 = [0, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0]
    battery_2 = [1.0, 0.5, 0.6, 0.7, 0.8, 0.9, short, short, short, short, short, short, short]
    got = feed(BehaviourMeter(recharge, 3), np.zeros((13, 3, 2)),
               on=np.array([on, on_1, on_2]).T, battery=np.array([battery, battery_1,
                                                                   battery_2]).T)
    np.testing.assert_array_equal(got.charger_visits, [2, 2, 1])
    np.testing.assert_array_equal(got.full_recharges, [1, 1, 1])


def test_starting_full_on_the_charger_is_a_visit_but_no_recharge():
    got = feed(BehaviourMeter(scene("recharge"), 1), np.zeros((4, 1, 2)),
               on=np.ones((4, 1), bool))
    assert (got.charger_visits[0], got.full_recharges[0]) == (1, 0)


def test_a_scene_without_a_charger_reports_no_charger_metrics():
    got = feed(BehaviourMeter(scene("cluttered"), 1), np.zeros((3, 1, 2)))
    assert not got.has_charger and "charger_visits" not in got.table()


# -- laps of the corridor ---------------------------------------------------------------------

@pytest.mark.parametrize(("turns", "winding", "laps"), [
    (2.0, 2.0, 2), (-1.0, -1.0, 1), (1.7, 1.7, 1), (0.9, 0.9, 0),
])
def test_circling_the_corridor_block_counts_signed_winding_and_whole_laps(turns, winding, laps):
    corridor = scene("corridor")
    got = feed(BehaviourMeter(corridor, 1), loop(turns)[:, None, :])
    assert got.looping
    assert got.winding[0] == pytest.approx(winding, abs=1e-9)
    assert got.laps[0] == laps and got.table()["laps"][0] == laps


def test_half_way_round_and_back_is_no_lap():
    there = loop(0.6)
    got = feed(BehaviourMeter(scene("corridor"), 1), np.concatenate([there, there[::-1]])[:, None])
    assert got.winding[0] == pytest.approx(0.0, abs=1e-9) and got.laps[0] == 0


def test_an_open_arena_is_no_loop_and_reports_no_laps():
    got = feed(BehaviourMeter(scene("recharge"), 1), loop(1.0)[:, None, :] * 0.5)
    assert not got.looping and "laps" not in got.table()


def test_being_re_placed_for_a_new_trial_neither_winds_nor_enters_the_charger():
    corridor = scene("corridor")
    meter = BehaviourMeter(corridor, 1)
    feed(meter, loop(0.45)[:, None, :], on=np.ones((55, 1), bool))
    # the next trial starts on the far side (a jump of half a turn) and goes on a quarter
    after = feed(meter, loop(0.25, start=np.pi / 2)[:, None, :], on=np.ones((31, 1), bool))
    assert after.winding[0] == pytest.approx(0.45 + 0.25, abs=1e-9)
    assert after.charger_visits[0] == 2  # one per trial: the robot was carried, not driven


# -- objects ----------------------------------------------------------------------------------

def test_grasps_and_objects_released_outside_count_as_the_collect_task_pays():
    collect = scene("collect")
    bounds = arena_bounds(collect.arena.segments())
    steps, k = 9, 5
    objects = np.zeros((steps + 1, 2, k, 3))
    holding = np.full((steps + 1, 2), -1)
    grasped = np.zeros((steps + 1, 2), bool)
    # entry 0 grasps object 2 at step 1, carries it, drops it over the east wall at step 5;
    # grasps object 4 at step 7 and drops it inside at step 8
    holding[1:5, 0] = 2
    grasped[1, 0] = True
    objects[5:, 0, 2, 0] = 0.35
    holding[7:8, 0] = 4
    grasped[7, 0] = True
    # entry 1 grasps object 0 twice and never lets it out; object 1 is pushed out ungrasped
    holding[2:4, 1] = 0
    holding[5:7, 1] = 0
    grasped[2, 1] = grasped[5, 1] = True
    objects[3:, 1, 1, 1] = -0.3
    xy = np.zeros((steps + 1, 2, 2))
    got = feed(BehaviourMeter(collect, 2), xy, objects=objects,
               events={"holding": holding, "grasped": grasped})
    np.testing.assert_array_equal(got.grasps, [2, 2])
    np.testing.assert_array_equal(got.objects_grasped, [2, 1])
    np.testing.assert_array_equal(got.objects_outside, [1, 0])
    task = CollectTask(life=steps, grasp_bonus=1.0, release_bonus=100.0)
    task.reset(2, bounds)
    for t in range(1, steps + 1):
        task.step({"ir": np.zeros((2, 8))}, {}, {
            "wheels": np.zeros((2, 2)), "battery_empty": np.zeros(2, bool),
            "on_charger": np.zeros(2, bool), "holding": holding[t]}, objects[t])
    np.testing.assert_allclose(task.fitness(), got.objects_grasped + 100 * got.objects_outside)


def test_a_scene_with_objects_needs_their_positions():
    meter = BehaviourMeter(scene("collect"), 1)
    with pytest.raises(ValueError, match="positions"):
        feed(meter, np.zeros((2, 1, 2)), events={"holding": -np.ones((2, 1), int)})


# -- batches ----------------------------------------------------------------------------------

def _as_arrays(b: Behaviour) -> dict[str, np.ndarray]:
    return {k: np.asarray(v) for k, v in vars(b).items() if isinstance(v, np.ndarray)}


def test_batch_entries_are_independent_of_each_other():
    corridor = scene("corridor")
    a = loop(1.3)
    b = np.concatenate([loop(-0.7), np.repeat(loop(-0.7)[-1:], len(a) - len(loop(-0.7)), 0)])
    on = np.zeros((len(a), 2), bool)
    on[10:20, 0] = on[40:, 1] = True
    battery = np.linspace(1.0, 0.4, len(a))[:, None].repeat(2, 1)
    both = feed(BehaviourMeter(corridor, 2), np.stack([a, b], 1), on=on, battery=battery)
    for k, path in enumerate((a, b)):
        alone = feed(BehaviourMeter(corridor, 1), path[:, None], on=on[:, k:k + 1],
                     battery=battery[:, k:k + 1])
        for name, values in _as_arrays(both).items():
            np.testing.assert_array_equal(values[k:k + 1], _as_arrays(alone)[name], err_msg=name)


def test_inactive_steps_count_for_nothing():
    corridor = scene("corridor")
    path = loop(1.5)[:, None, :]
    on = np.zeros((len(path), 1), bool)
    on[100:] = True
    active = np.ones((len(path), 1), bool)
    active[91:] = False  # the entry's task was done from step 91 on
    masked = feed(BehaviourMeter(corridor, 1, steps=200), path, on=on, active=active)
    cut = feed(BehaviourMeter(corridor, 1, steps=200), path[:91], on=on[:91])
    assert _as_arrays(masked).keys() == _as_arrays(cut).keys()
    for name, values in _as_arrays(masked).items():
        np.testing.assert_array_equal(values, _as_arrays(cut)[name], err_msg=name)


class _DoneAfter:
    """A task done for entry ``p`` once it has played ``limits[p]`` steps of the trial."""

    needs_objects = False

    def __init__(self, limits):
        self.limits = np.asarray(limits)
        self.played = np.zeros(len(limits), dtype=np.int64)

    def start_trial(self, trial, side):
        self.played[:] = 0

    def step(self, obs, commands, events, objects):
        self.played += 1

    def end_trial(self, trial):
        pass

    def done(self):
        return self.played >= self.limits


def test_an_entry_done_early_measures_the_same_alone_or_beside_one_that_plays_on():
    """Alone, the episode stops once its task is done; in a batch it plays on — and the robot
    of ``recharge`` keeps driving. The meter must not count those steps."""
    experiment = load_experiment("recharge")
    plan = single_trial(60)
    results = []
    for seeds, limits in (([7], [15]), ([7, 8], [15, 10**9])):
        with make_world(experiment.world, len(seeds), "kinematic") as world:
            task = _DoneAfter(limits)
            meter = BehaviourMeter(experiment.world, len(seeds), steps=plan.steps)
            on_trial, on_step = meter.hooks(world, task.done)
            play(world, experiment.make_controller(), seeds, plan, task=task,
                 on_trial=on_trial, on_step=on_step)
            results.append(meter.result())
    alone, batch = results
    for name, values in _as_arrays(alone).items():
        np.testing.assert_array_equal(values, _as_arrays(batch)[name][:1], err_msg=name)
    assert batch.cells[1] > 0
