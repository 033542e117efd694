"""Episodes made of epochs × trials (the CTRNN paper): zones, resets, fitness, seeding."""

from __future__ import annotations

import csv
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from evosub import load_world
from evosub.arbitration import Controller
from evosub.behaviours import Module
from evosub.behaviours.gen_ctrnn import CTRNNGenerator
from evosub.behaviours.generators import ConstantGenerator
from evosub.behaviours.genes import gene_ranges
from evosub.cli import main
from evosub.errors import SpecError
from evosub.run.evaluate import ChunkEvaluator
from evosub.run.setup import EvalSetup, stage_setup
from evosub.spec.experiment import load_experiment
from evosub.worlds.episode import PoisonSchedule, RewardSchedule, TrialPlan, play
from evosub.worlds.tasks import RewardEndTask, RewardTimeTask

LINE_REWARD = RewardSchedule(("reward_left", "reward_right"), "random", switch_after=3)


def _drive(speed: float) -> Module:
    """An always-active module driving both wheels at ``speed``."""
    return Module(generator=ConstantGenerator(commands={"wheels": [speed, speed]}),
                  name="drive", activation_inputs=[], recurrent=False, activation_params=[10.0])


def test_sides_start_random_or_by_epoch_and_switch_after_k_trials():
    plan = TrialPlan((10,) * 6, epochs=4, reward=LINE_REWARD)
    rngs = [np.random.default_rng(s) for s in range(64)]
    first = plan.first_sides(np.zeros(64, dtype=int), rngs)
    assert set(first.tolist()) == {0, 1}  # both sides drawn
    assert np.array_equal(plan.side(first, 2), first)
    assert np.array_equal(plan.side(first, 3), 1 - first)  # switched after 3 trials
    by_epoch = TrialPlan((10,) * 5, epochs=4,
                         reward=RewardSchedule(("reward_left", "reward_right"), "by_epoch"))
    sides = by_epoch.first_sides(np.arange(4), rngs[:4])
    assert sides.tolist() == [0, 0, 1, 1]  # two epochs per arm
    assert np.array_equal(by_epoch.side(sides, 4), sides)  # never switches


def test_the_world_enables_the_reward_side_and_poison_from_the_second_trial():
    plan = TrialPlan((3, 2, 2), epochs=2,
                     reward=RewardSchedule(("reward_left", "reward_right"), "by_epoch"),
                     poison=PoisonSchedule(("poison_right", "poison_left"), from_trial=2))
    seen = []
    with load_world("tmaze", 2) as world:
        controller = Controller([_drive(0.0)], [], sensors=world.channels,
                                resources=world.actuators)

        def on_trial(trial: int, side: np.ndarray) -> None:
            names = world.zones.names
            enabled = world._zone_enabled  # noqa: SLF001 - what the world will answer with
            seen.append((trial, side.tolist(),
                         {n: enabled[:, names.index(n)].tolist() for n in names}))

        play(world, controller, [5, 6], plan, epochs=[0, 1], on_trial=on_trial)
    trial0, trial1 = seen[0][2], seen[1][2]
    assert seen[0][1] == [0, 1]
    assert trial0["reward_left"] == [True, False] and trial0["reward_right"] == [False, True]
    assert trial0["poison_left"] == [False, False] and trial0["poison_right"] == [False, False]
    assert trial1["poison_right"] == [True, False] and trial1["poison_left"] == [False, True]


def test_ctrnn_state_survives_trials_but_not_epochs():
    plan = TrialPlan((20, 20, 20), epochs=1)
    with load_world("line", 1) as world:
        ctrnn = CTRNNGenerator(inputs=["light[6:8]", "camera", "floor"],
                               channel_widths={"camera": 3}, shared_motor=True)
        ranges = gene_ranges(ctrnn.gene_spec(), (-1.0, 1.0))
        ranges[ranges[:, 1] == 70.0, 1] = 5.0  # fast neurons: the state moves within 20 steps
        ctrnn.set_params(np.random.default_rng(1).uniform(ranges[:, 0], ranges[:, 1])[None])
        brain = Module(generator=ctrnn, name="brain", activation_inputs=[], recurrent=False,
                       activation_params=[10.0])
        controller = Controller([brain], [], sensors=world.channels, resources=world.actuators)
        at_start = []
        play(world, controller, [3], plan,
             on_trial=lambda trial, side: at_start.append(ctrnn.state.copy()))
        end_of_epoch = ctrnn.state.copy()
        play(world, controller, [3], plan,
             on_trial=lambda trial, side: at_start.append(ctrnn.state.copy()))
    assert np.all(at_start[0] == 0.0)  # an epoch starts from γ = 0 (the CTRNN paper)
    assert np.abs(at_start[1]).max() > 1e-3  # trial 2 continues where trial 1 ended
    assert np.abs(end_of_epoch).max() > 1e-3
    assert np.all(at_start[3] == 0.0)  # the next epoch starts afresh


def test_reward_time_is_zero_unless_both_sides_are_found():
    plan = TrialPlan((80,) * 6, epochs=1, reward=LINE_REWARD)  # 8 s: any start reaches its end
    scores = {}
    for speed in (1.0, -1.0):  # always right (the stripe) / always left (the bulb)
        with load_world("line", 4) as world:
            controller = Controller([_drive(speed)], [], sensors=world.channels,
                                    resources=world.actuators)
            task = RewardTimeTask(life=plan.steps)
            task.reset(4)
            play(world, controller, [0, 1, 2, 3], plan, task=task)
            scores[speed] = (task.fitness(), task._time.copy())  # noqa: SLF001
    for speed, (fitness, time) in scores.items():
        side = 1 if speed > 0 else 0
        assert (time[:, side] > 20).all(), time  # it sits on the zone at its end 3 trials of 6
        assert (time[:, 1 - side] == 0).all()
        assert np.all(fitness == 0.0)  # f1 + f2 - |f1 - f2| = 2 min(f1, f2)


def test_reward_end_counts_trials_ended_on_the_reward_and_poison_kills():
    task = RewardEndTask(life=10)
    task.reset(3)
    on = {"on_reward": np.array([True, True, False]), "in_poison": np.array([False] * 3)}
    for trial in range(3):
        task.start_trial(trial, np.zeros(3, dtype=int))
        poison = np.array([False, trial == 1, False])
        task.step({}, {}, {**on, "in_poison": poison})
        task.step({}, {}, on)
        task.end_trial(trial)
    assert task.fitness().tolist() == [3.0, 1.0, 0.0]  # entry 1 died in trial 2, entry 2 never on
    assert task.done().tolist() == [False, True, False]


def _line_setup(tmp_path: Path, batch: int) -> EvalSetup:
    experiment = load_experiment("ctrnn_line")
    setup = stage_setup(experiment, 0, trials=1, batch=batch)
    return replace(setup, run_seed=0, plan=TrialPlan((30,) * 6, 3, LINE_REWARD))


def test_epoch_fitness_does_not_depend_on_the_batch(tmp_path):
    genes = np.random.default_rng(4).integers(0, 2, (2, 325)).astype(float)
    seeds = [np.random.SeedSequence([9, 0, i, r]) for i in range(2) for r in range(3)]
    rows = np.repeat(genes, 3, axis=0)
    epochs = [0, 1, 2] * 2
    together = ChunkEvaluator(_line_setup(tmp_path, 6))
    apart = ChunkEvaluator(_line_setup(tmp_path, 1))
    try:
        a, err_a = together.fitness_for_seeds(rows, seeds, epochs)
        seeds = [np.random.SeedSequence([9, 0, i, r]) for i in range(2) for r in range(3)]
        b, err_b = apart.fitness_for_seeds(rows, seeds, epochs)
    finally:
        together.close()
        apart.close()
    assert not err_a and not err_b
    assert np.array_equal(a, b)


def test_episode_schedule_errors_point_at_the_line(tmp_path):
    text = Path(load_experiment("ctrnn_line").path).read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("zones: [reward_left, reward_right]",
                                "zones: [reward_left, reward_middle]"))
    with pytest.raises(SpecError) as info:
        load_experiment(bad)
    assert "no zone 'reward_middle'" in str(info.value)
    assert info.value.line == text.splitlines().index(
        "    zones: [reward_left, reward_right]") + 1
    bad.write_text(text.replace("  trials: 6\n", "  trials: 6\n  trial_steps: [360, 180]\n"))
    with pytest.raises(SpecError, match="expected one per trial"):
        load_experiment(bad)


def test_replay_plays_every_trial_of_an_epoch_and_says_where_the_reward_was(tmp_path, capsys):
    text = Path(load_experiment("ctrnn_line").path).read_text()
    short = tmp_path / "line.yaml"
    short.write_text(text.replace("  steps: 150\n", "  steps: 15\n"))
    out = tmp_path / "replay"
    assert main(["replay", str(short), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    trial_lines = [line for line in printed.splitlines() if line.startswith("  trial ")]
    assert len(trial_lines) == 6
    sides = [line.split("reward ")[1].split(",")[0] for line in trial_lines]
    assert sides[:3] == [sides[0]] * 3 and sides[3:] == [sides[3]] * 3  # switched after 3
    assert sides[0] != sides[3]
    with open(out / "episode.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 90
    assert [r["trial"] for r in rows[::15]] == ["0", "1", "2", "3", "4", "5"]
    assert (out / "trials.png").read_bytes()[:4] == b"\x89PNG"


def test_switching_a_zone_on_under_the_robot_shows_in_the_floor_reading_at_once(tmp_path):
    scene = tmp_path / "pad.yaml"
    scene.write_text(
        "name: pad\n"
        "arena: {size: [0.4, 0.4]}\n"
        "zones:\n"
        "  - {name: pad, kind: reward, shape: circle, position: [0.0, 0.0], radius: 0.05,"
        " enabled: false}\n"
        "robots:\n"
        "  - {model: khepera, pose: [0.0, 0.0, 0]}\n"
    )
    with load_world(scene, 2) as world:
        assert world.reset([0, 1])["floor"][:, 0, 0].tolist() == [0.0, 0.0]
        world.set_zone_enabled("pad", np.array([True, False]))
        floor = world.observations()["floor"][:, 0, 0]
        assert floor[0] > 0.5 and floor[1] == 0.0
        assert world.events()["on_reward"][:, 0].tolist() == [True, False]
