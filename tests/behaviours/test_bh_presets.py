"""Stock modules are presets: data over the generic Module, same parameters as before."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from bh_pinning import WIDTHS, input_stream

from evosub.behaviours import (
    GRASP,
    IDENTIFY,
    RECHARGE,
    STOCK_MODULES,
    WANDER,
    AdaptiveWanderGenerator,
    Latch,
    StraightGenerator,
    build_module,
)
from evosub.behaviours.codec import module_from_jsonable, module_to_jsonable

MODULE = ["name", "activation_inputs", "time_slice", "recurrent", "activation_params"]
# The keywords of the forwarding classes the presets replaced (commit a888b80).
OLD_PARAMETERS = {
    "wander": ["speed", "adaptive", "learning", "learning_rate", "noise"],
    "follow_light": ["speed", "gain"],
    "recharge": ["drives", "full", "latch", "latch_level"],
    "avoid": ["learning", "learning_rate", "penalty", "beta", "proximity", "low",
              "resume_below", "pause_above", "window", "speed", "turn"],
    "identify": ["learning_rate", "learning", "resume_below", "pause_above", "window", "detect",
                 "near", "approach_steps", "lower_steps", "probe_steps", "retract_steps",
                 "speed", "back_speed", "idle_when_done", "latch", "latch_level"],
    "grasp": ["class_channel", "threshold", "near", "approach_steps", "move_steps",
              "back_steps", "speed", "back_speed", "latch", "latch_level"],
    "release": ["class_channel", "threshold", "near", "approach_steps", "move_steps",
                "retreat_steps", "speed", "back_speed", "latch", "latch_level"],
}


@pytest.mark.parametrize("name", list(OLD_PARAMETERS))
def test_every_parameter_of_the_old_classes_is_still_accepted(name: str):
    preset = STOCK_MODULES[name]
    assert set(OLD_PARAMETERS[name] + MODULE) <= set(preset.parameters())


def test_unknown_parameter_is_named_with_a_suggestion():
    with pytest.raises(TypeError, match="identify has no parameter 'probe_step'.*'probe_steps'"):
        IDENTIFY(probe_step=3)


def test_wander_variant_swaps_the_generator_and_ignores_the_other_ones_keywords():
    assert isinstance(WANDER().generator, StraightGenerator)
    assert WANDER(speed=0.7).generator.speed == 0.7
    adaptive = WANDER(adaptive=True, noise=0.1, speed=0.5)
    assert isinstance(adaptive.generator, AdaptiveWanderGenerator)
    assert adaptive.generator.sigma == 0.1
    name, config = module_to_jsonable(WANDER(learning_rate=0.2))
    assert name == "wander" and config["adaptive"] is False and "learning_rate" not in config


def test_preset_config_is_flat_json_that_rebuilds_the_module():
    module = IDENTIFY(near=0.8, probe_steps=6, idle_when_done=False, time_slice=2)
    name, config = module_to_jsonable(module)
    assert name == "identify"
    assert config["near"] == 0.8 and config["probe_steps"] == 6 and config["time_slice"] == 2
    assert config["idle_when_done"] is False and config["latch"] is True
    again = module_from_jsonable(name, config)
    assert module_to_jsonable(again) == (name, config)
    assert again.latch == module.latch == Latch("busy", idle_when_done=False)
    assert module_to_jsonable(RECHARGE(drives=["wheels"]))[1]["drives"] == ["wheels"]


def steps(module, seed=0):
    module.set_params(np.random.default_rng(seed).normal(size=(3, module.n_params)) * 3)
    module.reset(3, [np.random.default_rng(s) for s in range(3)])
    return [module.step({k: o[k] for k in module.channels}) for o in input_stream(1, WIDTHS)]


def test_a_preset_is_only_data_over_the_generic_module():
    generic = build_module(
        "module",
        name="grasp",
        generator={"class": GRASP.generator, "config": {}},
        activation_inputs=list(GRASP.activation_inputs),
        latch=dataclasses.asdict(GRASP.latch),
    )
    for (l1, c1, _), (l2, c2, _) in zip(steps(GRASP()), steps(generic), strict=True):
        assert np.array_equal(l1, l2)
        assert all(np.array_equal(c1[r], c2[r]) for r in c1)


def test_an_unregistered_preset_is_saved_as_the_generic_module():
    mine = dataclasses.replace(GRASP, name="my_grasp")
    module = mine(threshold=0.3)
    name, config = module_to_jsonable(module)
    assert name == "module" and config["generator"]["class"] == "grasp_fsm"
    assert config["latch"] == dataclasses.asdict(module.latch)
    again = module_from_jsonable(name, config)
    again.set_params(module.network.params)
    for (l1, c1, _), (l2, c2, _) in zip(steps(module), steps(again), strict=True):
        assert np.array_equal(l1, l2)
        assert all(np.array_equal(c1[r], c2[r]) for r in c1)


def test_latch_is_validated():
    with pytest.raises(ValueError, match="hold"):
        Latch("sometimes")  # type: ignore[arg-type]
