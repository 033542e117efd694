"""The stock modules and the shipped architectures in the pybullet world."""

from __future__ import annotations

import numpy as np

from evosub import load_world
from evosub.arbitration import Controller
from evosub.behaviours import build_module
from evosub.commands.episode import run_episode
from evosub.commands.pretrain import pretrain
from evosub.spec.experiment import load_experiment


def test_recharge_keeps_the_battery_from_running_out_over_three_battery_lives():
    experiment = load_experiment("recharge")
    batch, steps = 8, 300  # 150 s of 0.5 s actions; a battery lasts 40-60 s
    with experiment.make_world(batch) as world:
        controller = experiment.make_controller()
        lowest, previous = np.ones(batch), np.ones(batch)
        recharged = np.zeros(batch, dtype=bool)

        def watch(t: int, obs: dict, commands: dict) -> None:
            battery = obs["battery"][:, 0, 0]
            lowest[:] = np.minimum(lowest, battery)
            recharged[:] |= battery > previous  # the battery only rises on the charger
            previous[:] = battery

        run_episode(world, controller, list(range(batch)), steps, on_step=watch)
    assert lowest.min() > 0.0, lowest  # never empty
    assert recharged.all(), recharged  # every robot went back to the charger


def test_avoid_learns_during_life_in_a_cluttered_arena():
    batch = 8
    with load_world("cluttered", batch) as world:
        wander, avoid = build_module("wander"), build_module("avoid")
        for module in (wander, avoid):
            module.set_params(module.suggested_activation_params())
        controller = Controller(
            [wander, avoid],
            [("avoid", "wander")],
            sensors=world.channels,
            resources=world.actuators,
        )
        indicator = []

        def watch(t: int, obs: dict, commands: dict) -> None:
            world.set_battery(1.0)  # learning, not energy, is under test
            indicator.append(avoid.generator.window.mean.mean())

        run_episode(world, controller, list(range(batch)), 900, on_step=watch)
    # the evolution-and-learning chapter fig. 1.17: the reinforcement average climbs above zero
    # within minutes
    assert abs(indicator[30]) < 0.3  # an untrained policy: as often right as wrong
    assert np.mean(indicator[-100:]) > 0.6  # 4.5 simulated minutes later


def test_identify_learns_to_tell_objects_from_walls(tmp_path):
    experiment = load_experiment("pretrain_identify")
    (result,) = pretrain(experiment, tmp_path, steps=1500, batch=4, modules=["identify"])
    assert result.accuracy is not None and result.accuracy > 0.85  # held-out probes
    assert result.curve[-1] > result.curve[1]  # the online indicator rose too
    assert (tmp_path / "identify.json").stat().st_size > 0


def test_the_hand_set_collect_architecture_collects_objects():
    experiment = load_experiment("collect")
    batch = 4
    with experiment.make_world(batch) as world:
        controller = experiment.make_controller()
        grasps = np.zeros(batch)

        def watch(t: int, obs: dict, commands: dict) -> None:
            grasps[:] += world.events()["grasped"][:, 0]

        run_episode(world, controller, [1, 2, 3, 4], 200, on_step=watch)
        xy = world.object_positions()[:, :, :2]
    outside = ((np.abs(xy[..., 0]) > 0.3) | (np.abs(xy[..., 1]) > 0.225)).sum(axis=1)
    assert grasps.sum() >= 3 and outside.sum() >= 2, (grasps, outside)


def late_identify_indicator(path) -> float:
    """identify's performance indicator, averaged over the second half of 1500 steps."""
    experiment = load_experiment(path)
    with experiment.make_world(8) as world:
        controller = experiment.make_controller()
        learner = controller.modules[2].generator
        indicator = []

        def watch(t: int, obs: dict, commands: dict) -> None:
            world.set_battery(1.0)
            indicator.append(learner.window.mean.mean())

        run_episode(world, controller, list(range(8)), 1500, on_step=watch)
    return float(np.mean(indicator[800:]))


def test_identify_readapts_when_the_objects_become_bigger(tmp_path):
    """The evolution-and-learning chapter fig. 1.21: trained on 10 mm objects, identify meets 25 mm
    ones."""
    import yaml

    base = yaml.safe_load(load_experiment("readapt_identify").path.read_text())
    late = {}
    for learning in ("off", "on"):
        base["architecture"]["modules"][2]["config"]["learning"] = learning
        path = tmp_path / f"readapt_{learning}.yaml"
        path.write_text(yaml.safe_dump(base))
        late[learning] = late_identify_indicator(path)
    # frozen at what it learned on small objects it keeps mistaking big ones
    # for walls; learning during life brings its performance back up
    assert late["on"] > 0.8 and late["on"] > late["off"] + 0.1, late
