"""Module protocol: activation network, hooks, sanitising, reset masks, registry."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.behaviours import (
    RECHARGE,
    STOCK_MODULES,
    WANDER,
    ActivationNetwork,
    ConstantGenerator,
    Generator,
    GeneratorOutput,
    Module,
    PerceptronGenerator,
    build_module,
    module_factory,
    parse_channel,
    sigmoid,
)
from evosub.behaviours.codec import config_to_jsonable, module_to_jsonable


def test_parse_channel():
    assert parse_channel("ir") == ("ir", None)
    assert parse_channel("ir[0:6]") == ("ir", slice(0, 6))
    assert parse_channel("ir[3]") == ("ir", slice(3, 4))
    assert parse_channel("identify.object_class[:1]") == ("identify.object_class", slice(None, 1))
    with pytest.raises(ValueError, match="bad channel"):
        parse_channel("ir[0:6")


def test_activation_network_layout_and_recurrence():
    net = ActivationNetwork(2)
    assert net.n_params == 4  # w1, w2, w_self, bias
    net.set_params(np.array([[1.0, -1.0, 2.0, 0.5], [0.0, 0.0, 0.0, 0.0]]))
    x = np.array([[1.0, 0.5], [1.0, 1.0]])
    prev = np.array([0.25, 1.0])
    assert np.allclose(net(x, prev), [sigmoid(np.array(1.5)), 0.5])
    with pytest.raises(ValueError, match=r"\(P, 4\)"):
        net.set_params(np.zeros(3))


def test_unset_module_is_inactive_and_sliced_inputs_count():
    m = RECHARGE()
    assert m.n_params == 6 + 1 + 1 + 1 + 1  # ir[0:6], battery, floor, self, bias
    m.reset(2)
    obs = {"ir": np.ones((2, 8)), "battery": np.zeros((2, 1)), "floor": np.ones((2, 1))}
    level, cmd, _ = m.step(obs)
    assert np.all(level == 0.5) and not m.in_control.any()
    assert m.channels == ("battery", "floor", "ir")


class Hooks(Generator):
    """Records the hook calls it receives."""

    def __init__(self) -> None:
        super().__init__()
        self.drives = {"wheels": 2}
        self.log: list[tuple[str, list[bool]]] = []

    def on_activate(self, mask):
        self.log.append(("activate", mask.tolist()))

    def on_inhibit(self, mask):
        self.log.append(("inhibit", mask.tolist()))

    def __call__(self, inputs, control):
        return GeneratorOutput({"wheels": np.where(control[:, None], 0.5, 0.0) * np.ones((1, 2))})


def test_on_activate_on_inhibit_fire_on_control_changes():
    gen = Hooks()
    m = Module(generator=gen, activation_inputs=["battery"], activation_params=[-10, 0, 5])
    m.reset(2)
    m.step({"battery": np.array([[0.0], [1.0]])})
    m.step({"battery": np.array([[0.0], [1.0]])})
    m.step({"battery": np.array([[1.0], [0.0]])})
    assert gen.log == [
        ("activate", [True, False]),
        ("activate", [False, True]),
        ("inhibit", [True, False]),
    ]
    won = m.act({"battery": np.zeros((2, 1))}, {"wheels": np.array([True, True])})
    assert won.control.tolist() == [True, True]


class Nan(Generator):
    def __init__(self) -> None:
        super().__init__()
        self.drives = {"wheels": 2, "gripper": 2}
        self.signals = {"s": 1}

    def __call__(self, inputs, control):
        p = control.shape[0]
        w = np.full((p, 2), 0.3)
        w[0, 1] = np.inf
        g = np.full((p, 2), 0.8)
        g[1] = np.nan
        s = np.ones((p, 1))
        s[2] = np.nan
        return GeneratorOutput({"wheels": w, "gripper": g}, {"s": s})


def test_non_finite_outputs_replaced_and_counted_standalone():
    m = Module(generator=Nan(), name="nan", activation_inputs=[], activation_params=[0, 5])
    m.reset(3)
    level, cmd, sig = m.step({})
    assert np.isfinite(cmd["wheels"]).all() and np.isfinite(cmd["gripper"]).all()
    assert cmd["wheels"].tolist() == [[0.0, 0.0], [0.3, 0.3], [0.3, 0.3]]
    # gripper default is "hold": the initial command (arm up, open) for entry 1
    assert cmd["gripper"].tolist() == [[0.8, 0.8], [0.0, 0.0], [0.8, 0.8]]
    assert sig["nan.s"][:, 0].tolist() == [1.0, 1.0, 0.0]
    assert m.nonfinite.tolist() == [1, 1, 1]
    m.reset(np.array([True, False, False]))
    assert m.nonfinite.tolist() == [0, 1, 1]


def test_non_finite_activation_is_zero_and_counted():
    m = WANDER(activation_params=[np.nan] * 10)
    m.reset(2)
    level, cmd, _ = m.step({"ir": np.zeros((2, 8))})
    assert level.tolist() == [0.0, 0.0] and m.nonfinite_total == 2
    assert cmd["wheels"].tolist() == [[0.0, 0.0]] * 2


def test_commands_clipped_to_resource_range():
    m = Module(generator=ConstantGenerator(commands={"wheels": [3, -3], "gripper": [2, -1]}),
               activation_inputs=[], activation_params=[0, 5])
    m.reset(1)
    _, cmd, _ = m.step({})
    assert cmd["wheels"].tolist() == [[1.0, -1.0]] and cmd["gripper"].tolist() == [[1.0, 0.0]]


def test_reset_needs_full_mask_for_new_batch_and_matching_params():
    m = WANDER()
    with pytest.raises(RuntimeError, match="reset"):
        m.step({"ir": np.zeros((1, 8))})
    m.reset(3)
    with pytest.raises(ValueError, match="full reset"):
        m.reset(np.array([True, False]))
    m.set_params(np.zeros((4, 10)))
    with pytest.raises(ValueError, match="4 entries"):
        m.reset(3)


def test_perceptron_generator_ranges_and_params():
    gen = PerceptronGenerator(inputs=["ir[0:6]"], drives=["wheels", "gripper"],
                              signals={"flag": 1}, recurrent=True)
    assert gen.n_params == 5 * (6 + 5 + 1)
    gen.set_params(np.random.default_rng(0).normal(size=(3, gen.n_params)) * 5)
    gen.reset(3)
    out = gen({"ir": np.random.default_rng(1).random((3, 8))}, np.ones(3, bool))
    assert (np.abs(out.commands["wheels"]) <= 1).all()
    assert ((out.commands["gripper"] >= 0) & (out.commands["gripper"] <= 1)).all()
    assert out.signals["flag"].shape == (3, 1)


def test_registry_and_class_paths():
    assert set(STOCK_MODULES) >= {"wander", "follow_light", "recharge", "avoid", "identify",
                                  "grasp", "release"}
    assert module_factory("evosub.behaviours.presets:WANDER") is WANDER
    assert module_factory("evosub.behaviours:Module") is Module
    with pytest.raises(LookupError, match="unknown module 'nope'"):
        module_factory("nope")
    with pytest.raises(LookupError, match="did you mean 'wander'"):
        module_factory("wandr")
    with pytest.raises(TypeError, match="neither a Module subclass nor a Preset"):
        module_factory("evosub.behaviours:AvoidLearner")
    with pytest.raises(ImportError):
        module_factory("evosub.behaviours:Nope")
    m = build_module("module", name="p", activation_inputs=[],
                     generator={"class": "perceptron", "config": {"inputs": ["ir"]}})
    assert m.generator.n_params == 18
    assert config_to_jsonable(m)["generator"]["class"] == "perceptron"


@pytest.mark.parametrize("name", ["wander", "follow_light", "recharge", "avoid", "identify",
                                  "grasp", "release"])
def test_every_stock_module_contract(name):
    """Seeded determinism, finite in-range outputs, declared signals, JSON config."""
    cls = STOCK_MODULES[name]
    rng = np.random.default_rng(0)
    obs = [{"ir": rng.random((4, 8)) ** 2, "light": rng.random((4, 8)),
            "floor": rng.integers(0, 2, (4, 1)).astype(float), "battery": rng.random((4, 1)),
            "barrier": rng.integers(0, 2, (4, 1)).astype(float),
            "gripper_state": rng.random((4, 2)),
            "identify.object_class": rng.random((4, 2))} for _ in range(40)]
    runs = []
    for _ in range(2):
        m = cls(activation_params=np.r_[np.zeros(cls().n_params - 1), 3.0])
        m.reset(4, [np.random.default_rng(i) for i in range(4)])
        outs = [m.step({k: o[k] for k in m.channels}) for o in obs]
        runs.append(outs)
        for level, cmd, sig in outs:
            assert ((level >= 0) & (level <= 1)).all()
            for c in cmd.values():
                assert np.isfinite(c).all() and c.shape == (4, 2)
            assert set(sig) == set(m.signals)
        module_to_jsonable(m)
    for (l1, c1, _), (l2, c2, _) in zip(*runs, strict=True):
        assert np.array_equal(l1, l2)
        assert all(np.array_equal(c1[k], c2[k]) for k in c1)
