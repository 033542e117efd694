"""Contract of every entry of STOCK_MODULES and STOCK_GENERATORS (docs/architecture.md,
"Conventions").

Seeded determinism, finite outputs within the resources' ranges, activation in [0, 1],
and the JSON round trip of a controller holding the module: a new registry entry gets
these checks by being registered (and, for a generator that needs arguments, one line in
``GENERATOR_ARGS``).
"""

from __future__ import annotations

import json
from collections.abc import Callable

import numpy as np
import pytest
from bh_pinning import WIDTHS, input_stream

from evosub.arbitration import Controller
from evosub.behaviours import (
    RESOURCES,
    STOCK_GENERATORS,
    STOCK_MODULES,
    Generator,
    Module,
    PerceptronGenerator,
    Preset,
)
from evosub.behaviours.genes import gene_ranges

P = 3
GENERATOR_ARGS: dict[str, dict] = {"constant": {"commands": {"wheels": [0.3, -0.2]}}}
MODULE_ARGS: dict[str, dict] = {"module": {"generator": PerceptronGenerator(inputs=["ir"])}}


def random_genes(gen: Generator, rng: np.random.Generator) -> np.ndarray:
    r = gene_ranges(gen.gene_spec(), (-1.0, 1.0))
    values = r[:, 0] + rng.random((P, gen.n_params)) * (r[:, 1] - r[:, 0])
    ints = np.concatenate([np.full(b.count, b.integer) for b in gen.gene_spec()])
    return np.where(ints, np.rint(values), values)


def stock_module(name: str) -> Module:
    module = STOCK_MODULES[name](**MODULE_ARGS.get(name, {}))
    module.set_params(np.random.default_rng(1).normal(size=(P, module.n_params)) * 3)
    return module


def generator_module(name: str) -> Module:
    gen = STOCK_GENERATORS[name](**GENERATOR_ARGS.get(name, {}))
    if gen.n_params:
        gen.set_params(random_genes(gen, np.random.default_rng(2)))
    return Module(generator=gen, name=name, activation_inputs=[], recurrent=False,
                  activation_params=[10.0])


GOAL_WIDTHS = {"goal": 2, "goal_reached": 1, "touch": 1}
"""The behaviour-switching world's channels, streamed apart so WIDTHS' stream (pinned) is
unchanged."""


def run(module: Module, steps: int = 80) -> list:
    module.reset(P, [np.random.default_rng(s) for s in range(P)])
    out = []
    streams = zip(input_stream(3, WIDTHS, p=P, steps=steps),
                  input_stream(4, GOAL_WIDTHS, p=P, steps=steps), strict=True)
    for base, goal in streams:
        obs = {**base, **{k: np.round(v) for k, v in goal.items()}}  # these are 0 or 1
        level, commands, signals = module.step({k: obs[k] for k in module.channels})
        out.append((level.copy(), {k: v.copy() for k, v in {**commands, **signals}.items()}))
    return out


def check_contract(build: Callable[[], Module]) -> None:
    first, second = run(build()), run(build())
    for (l1, o1), (l2, o2) in zip(first, second, strict=True):
        assert np.array_equal(l1, l2) and o1.keys() == o2.keys()
        assert all(np.array_equal(o1[k], o2[k]) for k in o1), "not deterministic"
        assert ((l1 >= 0) & (l1 <= 1)).all()
        for k, v in o1.items():
            assert np.isfinite(v).all(), k
            if k in RESOURCES:
                assert ((v >= RESOURCES[k].low) & (v <= RESOURCES[k].high)).all(), k
    module = build()
    sensors = {k: w for k, w in {**WIDTHS, **GOAL_WIDTHS}.items() if k in module.channels}
    ctl = Controller([module], sensors=sensors, resources=module.drives or ("wheels",))
    ctl.reset(P, [np.random.default_rng(s) for s in range(P)])
    saved = json.loads(json.dumps(ctl.to_dict(entry=1)))
    loaded = Controller.from_dict(saved)
    loaded.reset(1, [np.random.default_rng(1)])
    assert json.loads(json.dumps(loaded.to_dict())) == saved
    for obs in input_stream(4, sensors, p=P, steps=40):
        a, b = ctl.step(obs), loaded.step({k: v[1:2] for k, v in obs.items()})
        assert all(np.array_equal(a[r][1:2], b[r]) for r in a)


@pytest.mark.parametrize("name", list(STOCK_MODULES))
def test_every_stock_module_keeps_the_contract(name: str):
    check_contract(lambda: stock_module(name))


@pytest.mark.parametrize("name", list(STOCK_GENERATORS))
def test_every_stock_generator_keeps_the_contract(name: str):
    check_contract(lambda: generator_module(name))


def test_every_preset_is_registered_under_its_own_name_and_builds_from_defaults():
    presets = {n: e for n, e in STOCK_MODULES.items() if isinstance(e, Preset)}
    assert set(presets) == {"wander", "follow_light", "recharge", "avoid", "identify",
                            "grasp", "release"}
    for name, preset in presets.items():
        assert preset.name == name
        assert all(g in STOCK_GENERATORS for g in preset.generators)
        module = preset()
        assert module.name == name and module.made_by is not None
        assert module.suggested_activation_params().size == module.n_params
