"""The compiled control step is the numpy ``Controller.step``, bit for bit, and the evaluator
uses it exactly where every module is one it knows.

The property test steps two copies of one random architecture of the stock locomotion modules
(random settings, links per entry, activation genes, pretrained learner weights) on the same
random readings — one with the numpy step, one with the compiled one — and compares everything
after every step: commands, activations, active, suppressed and winning modules, signals, each
module's level, control, lock and non-finite count, the time slices, and the avoid learner's
weights, policy, action, window, switch and random stream. The readings are drawn so that the
branches all occur: walls in reach (avoid acts and learns), a charger under a low battery (the
recharge latch holds and locks), light and none, a NaN now and then.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evosub.accel import CompiledController, accelerate, unsupported
from evosub.accel.exact import light_math, pairwise_rows, uniform
from evosub.arbitration import Controller
from evosub.behaviours import EntryRandom, build_module
from evosub.commands.runs import prepare_experiment
from evosub.run.evaluate import Chunk, ChunkEvaluator
from evosub.run.optimisers import make_optimiser
from evosub.run.setup import stage_setup

SENSORS = {"ir": 8, "light": 8, "floor": 1, "battery": 1}
INFO = ("activations", "active", "suppressed", "arbitrated", "winners")
MODULE_STATE = ("level", "in_control", "locked", "nonfinite")
AVOID_STATE = ("weights", "action", "reinforcement", "_x", "_pi", "_prox", "_pending")


@st.composite
def setups(draw):
    """``(module configs, resources, batch, seed)`` of a random stock architecture."""
    kinds = draw(st.lists(st.sampled_from(["wander", "follow_light", "recharge", "avoid"]),
                          min_size=2, max_size=5))
    if kinds.count("avoid") > 1:  # the kernels serve one learner
        first = kinds.index("avoid")
        kinds = [k for i, k in enumerate(kinds) if k != "avoid" or i == first]
    configs = []
    for i, kind in enumerate(kinds):
        config: dict = {"name": f"{kind}{i}", "time_slice": draw(st.integers(1, 3)),
                        "recurrent": draw(st.booleans())}
        if kind == "wander":
            config["speed"] = draw(st.sampled_from([0.3, 0.8, 1.5]))
            if "avoid" in kinds and draw(st.booleans()):  # a signal as an input
                signal = f"avoid{kinds.index('avoid')}.performance"
                config.update(activation_inputs=("ir[2:6]", signal, "light"),
                              channel_widths={signal: 1})
        elif kind == "follow_light":
            config.update(speed=draw(st.sampled_from([0.2, 0.6])),
                          gain=draw(st.sampled_from([0.5, 1.5])))
        elif kind == "recharge":
            config.update(full=draw(st.sampled_from([0.6, 0.99])), latch=draw(st.booleans()),
                          exclusive=draw(st.booleans()))
        else:
            config.update(learning=draw(st.sampled_from(["on", "off", "auto"])),
                          proximity=draw(st.sampled_from(["max", "sum"])),
                          beta=draw(st.sampled_from([1.0, 2.5])), window=draw(st.integers(1, 12)),
                          resume_below=0.3, pause_above=draw(st.sampled_from([None, 0.5])))
        configs.append((kind, config))
    resources = draw(st.sampled_from([("wheels",), ("wheels", "gripper")]))
    shared = draw(st.booleans())  # one set of genes and links for the whole batch
    return configs, resources, draw(st.integers(1, 12)), draw(st.integers(0, 2**32 - 1)), shared


def _controller(configs, resources, p: int, seed: int, shared: bool = False) -> Controller:
    rng = np.random.default_rng(seed)
    modules = []
    for kind, config in configs:
        config = dict(config)
        if kind == "recharge" and resources == ("wheels",):
            config["drives"] = ("wheels",)
        module = build_module(kind, **config)
        if kind == "avoid":
            module.generator.import_state({"weights": rng.normal(0.0, 2.0, (4, 9))})
        modules.append(module)
    n = len(modules)
    rows = 1 if shared else p
    links = rng.random((rows, n, n)) < 0.5  # cycles and all
    ctl = Controller(modules, links[0] if shared else links, sensors=SENSORS,
                     resources=resources)
    ctl.set_parameters({m.name: rng.normal(0.0, 4.0, (rows, m.n_params)) for m in modules})
    return ctl


def _readings(rng: np.random.Generator, p: int) -> dict[str, np.ndarray]:
    ir = rng.random((p, 8)) * (rng.random((p, 1)) < 0.6)  # some entries see no wall at all
    light = rng.random((p, 8)) * (rng.random((p, 1)) < 0.7)
    floor = (rng.random((p, 1)) < 0.4).astype(float)
    battery = rng.random((p, 1))
    if rng.random() < 0.1:  # a broken reading now and then
        ir[rng.integers(p), rng.integers(8)] = np.nan
    if rng.random() < 0.05:
        light[rng.integers(p), rng.integers(8)] = np.nan
    return {"ir": ir, "light": light, "floor": floor, "battery": battery}


def assert_same_state(a: Controller, b: Controller) -> None:
    """Everything a step leaves behind, in two controllers of one architecture."""
    for k in INFO:
        np.testing.assert_array_equal(getattr(a.info, k), getattr(b.info, k), err_msg=k)
    assert a.info.signals.keys() == b.info.signals.keys()
    for s in a.info.signals:
        np.testing.assert_array_equal(a.info.signals[s], b.info.signals[s], err_msg=s)
    for r in a.resources:
        np.testing.assert_array_equal(a._last[r], b._last[r], err_msg=r)
    np.testing.assert_array_equal(a._slices.holder, b._slices.holder)
    np.testing.assert_array_equal(a._slices.held, b._slices.held)
    for ma, mb in zip(a.modules, b.modules, strict=True):
        for k in MODULE_STATE:
            np.testing.assert_array_equal(getattr(ma, k), getattr(mb, k), err_msg=ma.name + k)
        ga, gb = ma.generator, mb.generator
        if hasattr(ga, "window"):
            for k in AVOID_STATE:
                np.testing.assert_array_equal(getattr(ga, k), getattr(gb, k), err_msg=k)
            for k in ("buf", "pos", "count"):
                np.testing.assert_array_equal(getattr(ga.window, k), getattr(gb.window, k))
            np.testing.assert_array_equal(ga.switch.learning, gb.switch.learning)
            np.testing.assert_array_equal(ga.random.counter, gb.random.counter)


@settings(max_examples=25, deadline=None)
@given(setups())
def test_the_compiled_step_is_the_numpy_step(case) -> None:
    configs, resources, p, seed, shared = case
    numpy_ctl = _controller(configs, resources, p, seed, shared)
    ctl = _controller(configs, resources, p, seed, shared)
    fast = CompiledController(ctl)
    rng = np.random.default_rng(seed)
    streams = [np.random.default_rng([seed, i]) for i in range(p)]
    numpy_ctl.reset(p, streams, scope="epoch")
    fast.reset(p, [np.random.default_rng([seed, i]) for i in range(p)], scope="epoch")
    for t in range(40):
        if t == 25:  # a new trial for some entries, in the middle of the batch's episode
            mask = rng.random(p) < 0.5
            numpy_ctl.reset(mask, scope="episode")
            fast.reset(mask, scope="episode")
        obs = _readings(rng, p)
        expected = numpy_ctl.step(obs)
        got = fast.step(obs)
        assert got.keys() == expected.keys()
        for r in expected:
            np.testing.assert_array_equal(got[r], expected[r], err_msg=f"step {t} {r}")
        assert_same_state(numpy_ctl, ctl)
    np.testing.assert_array_equal(fast.nonfinite(), numpy_ctl.nonfinite())


def _recharge(batch: int = 12) -> tuple[Controller, Controller, np.ndarray]:
    setup = stage_setup(prepare_experiment("recharge", ["episode.engine=kinematic"]), 0)
    genes = make_optimiser(prepare_experiment("recharge", []), setup.gmap, 3, None).ask()
    params = setup.gmap.decode(genes[:batch])
    ctls = []
    for _ in range(2):
        ctl = setup.controller()
        ctl.set_parameters(params.activation, params.links)
        ctls.append(ctl)
    return ctls[0], ctls[1], genes[:batch]


def test_the_numpy_step_may_take_over_at_any_step_and_hand_back() -> None:
    """The compiled step keeps its state in the controller's own objects: a numpy step in
    between, a reset to another batch size, new genes — and the two still agree."""
    reference, ctl, genes = _recharge()
    fast = CompiledController(ctl)
    rng = np.random.default_rng(5)
    gmap = stage_setup(prepare_experiment("recharge", []), 0).gmap
    for p in (12, 5):
        params = gmap.decode(genes[:p])
        links = params.links if p == 12 else params.links[0]  # shared: valid for any batch
        for c in (reference, ctl):
            c.set_parameters(params.activation, links)
        reference.reset(p, [np.random.default_rng(i) for i in range(p)], scope="epoch")
        fast.reset(p, [np.random.default_rng(i) for i in range(p)], scope="epoch")
        for t in range(30):
            if t == 12 and p == 5:
                new = rng.normal(0.0, 3.0, (p, reference.modules[0].n_params))
                reference.set_parameters({"wander": new})
                fast.set_parameters({"wander": new})
            obs = _readings(rng, p)
            expected = reference.step(obs)
            got = ctl.step(obs) if t % 7 == 3 else fast.step(obs)  # the numpy step, sometimes
            np.testing.assert_array_equal(got["wheels"], expected["wheels"], err_msg=str(t))
            assert_same_state(reference, ctl)


def test_resets_behind_the_wrapper_s_back_and_other_readings_are_seen() -> None:
    """The wrapper skips its attribute-by-attribute check only between two of its own steps:
    a reset of the controller itself (to another size and back, so the batch looks the same),
    or readings the kernels do not take (float32, other rows), must still give the numpy
    step's numbers."""
    reference, ctl, genes = _recharge()
    params = stage_setup(prepare_experiment("recharge", []), 0).gmap.decode(genes[:1])
    fast = CompiledController(ctl)
    rng = np.random.default_rng(8)
    for c in (reference, ctl):  # one genome for the batch: valid for any batch size
        c.set_parameters(params.activation, params.links[0])
        c.reset(12, [np.random.default_rng(i) for i in range(12)], scope="epoch")
    for t in range(24):
        if t in (6, 15):  # behind the wrapper: new arrays for every state, same batch size
            for c in (reference, ctl):
                c.reset(3, [np.random.default_rng(i) for i in range(3)], scope="epoch")
                c.reset(12, [np.random.default_rng(i + t) for i in range(12)], scope="epoch")
        obs = _readings(rng, 12)
        if t == 10:  # not what the kernels take: the numpy step, with its own numbers
            obs = {**obs, "ir": obs["ir"].astype(np.float32)}
        expected = reference.step(obs)
        got = fast.step(obs)
        np.testing.assert_array_equal(got["wheels"], expected["wheels"], err_msg=str(t))
        assert_same_state(reference, ctl)
    with pytest.raises(Exception):  # noqa: B017 - whatever the numpy step raises
        reference.step({k: v[:5] for k, v in _readings(rng, 12).items()})
    with pytest.raises(Exception):  # noqa: B017 - and the wrapper hands it on
        fast.step({k: v[:5] for k, v in _readings(rng, 12).items()})


def test_pairwise_is_numpy_s_sum_of_a_row() -> None:
    rng = np.random.default_rng(0)
    for n in range(0, 41):
        x = rng.normal(size=(50, n)) * 10.0 ** rng.integers(-4, 4, (50, n))
        np.testing.assert_array_equal(pairwise_rows(x), x.sum(axis=1), err_msg=str(n))


def test_the_stream_is_entry_random_s() -> None:
    streams = EntryRandom()
    streams.allocate(64)
    streams.seed(np.ones(64, dtype=bool), [np.random.default_rng(i) for i in range(64)])
    for _ in range(3):
        expected = streams.uniform(1)[:, 0]
        np.testing.assert_array_equal(uniform(streams.keys, streams.counter), expected)


def test_numba_s_cos_and_hypot_are_numpy_s() -> None:
    """The kernels compute the light follower's cos and hypot themselves: they must agree
    with numpy's bit for bit (tanh, exp and arctan2 they leave to numpy: on AVX-512 machines
    numpy's own SIMD versions round differently from the C library's)."""
    rng = np.random.default_rng(1)
    bearing = rng.uniform(-np.pi, np.pi, 100_000)
    vx, vy = rng.normal(size=(2, 100_000)) * 10.0 ** rng.integers(-3, 2, (2, 100_000))
    cos, hypot = light_math(bearing, vx, vy)
    np.testing.assert_array_equal(cos, np.cos(bearing))
    np.testing.assert_array_equal(hypot, np.hypot(vx, vy))


def test_a_controller_with_any_other_module_keeps_the_numpy_step() -> None:
    ctl, _, _ = _recharge()
    assert unsupported(ctl) is None
    assert isinstance(accelerate(ctl), CompiledController)
    identify = build_module("identify")
    other = Controller([*_recharge()[0].modules, identify],
                       sensors={**SENSORS, "barrier": 1, "gripper_state": 2})
    assert "generator IdentifyLearner" in (unsupported(other) or "")
    assert accelerate(other) is other
    adaptive = Controller([build_module("wander", adaptive=True), build_module("avoid")],
                          sensors=SENSORS, resources=("wheels",))
    assert accelerate(adaptive) is adaptive
    weighted = Controller([build_module("wander"), build_module("avoid")], sensors=SENSORS,
                          resources=("wheels",), weighted=True)
    assert unsupported(weighted) == "weighted links"
    with pytest.raises(ValueError, match="weighted links"):
        CompiledController(weighted)


def test_the_evaluator_steps_recharge_compiled_and_collect_with_numpy() -> None:
    for name, expected in (("recharge", CompiledController), ("collect", Controller)):
        experiment = prepare_experiment(name, ["episode.engine=kinematic"])
        setup = stage_setup(experiment, len(experiment.spec.stages) - 1)  # collect: gripper
        evaluator = ChunkEvaluator(setup)
        ctl = setup.controller()
        assert type(evaluator.policy(ctl)) is expected


def test_an_evaluated_generation_scores_the_same_with_either_step(monkeypatch) -> None:
    """Closed loop — the kinematic world, the task, early stops — whole episodes of recharge."""
    experiment = prepare_experiment("recharge", ["episode.engine=kinematic",
                                                 "evolution.population=6"])
    setup = stage_setup(experiment, 0)
    genes = make_optimiser(experiment, setup.gmap, 0, None).ask()
    compiled = ChunkEvaluator(setup).evaluate(Chunk(2, np.arange(len(genes)), genes))
    monkeypatch.setattr("evosub.accel.accelerate", lambda controller: controller)
    numpy_ = ChunkEvaluator(setup).evaluate(Chunk(2, np.arange(len(genes)), genes))
    assert not compiled.errors and not numpy_.errors
    assert np.isfinite(compiled.fitness).all() and compiled.fitness.any()
    np.testing.assert_array_equal(compiled.fitness, numpy_.fitness)
