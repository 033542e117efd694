"""JSON description of a built controller: save, load with numpy alone, same behaviour."""

from __future__ import annotations

import json

import numpy as np
import pytest
from arb_stock import random_obs, run, stock_controller

from evosub.arbitration import SCHEMA, Controller
from evosub.behaviours import WANDER, FunctionGenerator, Module, PerceptronGenerator


def test_round_trip_through_json_keeps_behaviour():
    ctl = stock_controller(avoid={"learning": "auto"})
    avoid = ctl.modules[ctl.names.index("avoid")]
    ctl.reset(2, [np.random.default_rng(0), np.random.default_rng(1)])
    pretrained = np.random.default_rng(3).normal(size=(4, 9))
    avoid.generator.import_state({"weights": pretrained})
    params = np.tile(avoid.network.params, (2, 1))
    params[1] += 1.0
    ctl.set_parameters({"avoid": params})
    data = json.loads(json.dumps(ctl.to_dict(entry=0)))
    assert data["schema"] == SCHEMA
    spec = data["modules"][ctl.names.index("avoid")]
    assert spec["class"] == "avoid" and spec["config"]["learning"] == "auto"
    assert np.allclose(spec["generator_state"]["weights"], pretrained)
    loaded = Controller.from_dict(data)
    assert loaded.names == ctl.names
    assert set(loaded.graph().edges) == set(ctl.graph().edges)
    rng = np.random.default_rng(7)
    seq = [random_obs(rng, 2) for _ in range(60)]
    a = run(ctl, seq, [np.random.default_rng(5), np.random.default_rng(6)])
    b = run(loaded, [{k: v[:1] for k, v in o.items()} for o in seq], [np.random.default_rng(5)])
    for x, y in zip(a, b, strict=True):
        assert np.array_equal(x["wheels"][:1], y["wheels"])
        assert np.array_equal(x["winners"][:1], y["winners"])


def test_generic_module_with_evolved_perceptron_round_trips():
    gen = PerceptronGenerator(inputs=["ir"], drives=["wheels"])
    mod = Module(generator=gen, name="brain", activation_inputs=[], activation_params=[0, 3])
    ctl = Controller([mod, WANDER()], [("brain", "wander")], sensors=["ir"],
                     resources=["wheels"], weighted=False)
    genes = np.random.default_rng(0).normal(size=gen.n_params)
    ctl.set_parameters(generator_params={"brain": genes})
    assert ctl.generator_parameter_sizes() == {"brain": 18}
    loaded = Controller.from_dict(json.loads(json.dumps(ctl.to_dict())))
    obs = {"ir": np.random.default_rng(1).random((1, 8))}
    ctl.reset(1)
    loaded.reset(1)
    assert np.array_equal(ctl.step(obs)["wheels"], loaded.step(obs)["wheels"])


def test_weighted_links_round_trip():
    mods = [WANDER(name="w1"), WANDER(name="w2")]
    ctl = Controller(mods, [("w1", "w2", -2.5), ("w2", "w1", 1.5)], sensors=["ir"],
                     resources=["wheels"], weighted=True)
    data = ctl.to_dict()
    assert sorted(data["links"]) == [["w1", "w2", -2.5], ["w2", "w1", 1.5]]
    assert np.array_equal(Controller.from_dict(data).links, ctl.links)


def test_code_is_not_serialisable_and_schema_is_checked():
    fn = FunctionGenerator(fn=lambda inp: {}, inputs=[], drives={"wheels": 2})
    ctl = Controller([Module(generator=fn, activation_inputs=[])], sensors={},
                     resources=["wheels"])
    with pytest.raises(TypeError, match="fn"):
        ctl.to_dict()
    with pytest.raises(ValueError, match="schema"):
        Controller.from_dict({"schema": "other/9"})
