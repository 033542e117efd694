"""The stacked activation networks (``NetworkStack``) give each module's own network output,
bit for bit, and a controller that stacks them steps exactly as one that does not."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evosub.arbitration import Controller
from evosub.arbitration.stack import NetworkStack
from evosub.behaviours import Module, build_module
from evosub.behaviours.channels import gather
from evosub.behaviours.gen_motion import StraightGenerator
from tests.arbitration.arb_helpers import Scripted

# activation inputs of 7 to 17 values: across numpy's blocks of 8 in a pairwise sum
INPUTS = [("ir[0:7]",), ("ir",), ("light", "battery"), ("ir[0:6]", "battery", "floor"),
          ("light", "floor", "battery"), ("ir", "light"), ("ir", "light", "floor")]
SENSORS = {"ir": 8, "light": 8, "floor": 1, "battery": 1}


def _module(k: int, inputs: tuple[str, ...], recurrent: bool, params: np.ndarray) -> Module:
    module = Module(generator=StraightGenerator(speed=0.1 * (k + 1)), name=f"m{k}",
                    activation_inputs=inputs, recurrent=recurrent)
    module.set_params(params[: module.n_params] if params.ndim == 1
                      else params[:, : module.n_params])
    return module


def _readings(rng: np.random.Generator, p: int) -> dict[str, np.ndarray]:
    # wide magnitudes, so that any change of summation order would show in the last bits
    return {k: rng.random((p, w)) * 10.0 ** rng.integers(-3, 3, (p, w)) for k, w in
            SENSORS.items()}


@st.composite
def architectures(draw):
    m = draw(st.integers(2, 5))
    picks = [draw(st.integers(0, len(INPUTS) - 1)) for _ in range(m)]
    recurrent = [draw(st.booleans()) for _ in range(m)]
    p = draw(st.integers(1, 7))
    shared = [draw(st.booleans()) for _ in range(m)]
    seed = draw(st.integers(0, 2**32 - 1))
    return picks, recurrent, p, shared, seed


def _build(picks, recurrent, p, shared, seed) -> list[Module]:
    rng = np.random.default_rng(seed)
    mods = []
    for k, (i, rec, sh) in enumerate(zip(picks, recurrent, shared, strict=True)):
        params = rng.normal(0.0, 3.0, 20 if sh else (p, 20)) * 10.0 ** rng.integers(-2, 2, 20)
        mods.append(_module(k, INPUTS[i], rec, params))
    return mods


@settings(max_examples=40, deadline=None)
@given(architectures())
def test_stack_gives_each_module_its_own_network_output(arch) -> None:
    picks, recurrent, p, shared, seed = arch
    mods = _build(picks, recurrent, p, shared, seed)
    stack = NetworkStack(mods)
    rng = np.random.default_rng(seed + 1)
    for mod in mods:
        mod.reset(p)
    for _ in range(3):
        obs = _readings(rng, p)
        for mod in mods:
            mod.level = rng.random(p)  # the previous activation the recurrent term reads
        if stack:
            out = stack(obs, p)
            for f, i in enumerate(stack.members):
                mod = mods[i]
                expected = mod.network(gather(obs, mod._parsed, p), mod.level)
                assert np.array_equal(out[f], expected), (i, INPUTS[picks[i]])


def test_stack_holds_one_class_of_modules() -> None:
    """Padding must keep the number of whole blocks of 8 and the recurrent term: 7 and 8
    inputs, or a recurrent and a plain network, are not stacked together; nor a module with
    its own activation hook."""
    params = np.ones(20)
    short, eight, nine = (_module(k, INPUTS[i], True, params) for k, i in enumerate((0, 1, 2)))
    plain = _module(3, INPUTS[1], False, params)
    own = Scripted(name="own")
    stack = NetworkStack([short, eight, plain, own, nine])
    assert stack.members == (1, 4)
    assert not NetworkStack([short, eight])  # one module of each class: nothing to stack


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_controller_steps_the_same_with_and_without_the_stack(seed) -> None:
    rng = np.random.default_rng(seed)
    p = 9

    def controller() -> Controller:
        mods = [build_module(name) for name in ("wander", "follow_light", "recharge", "avoid")]
        ctl = Controller(mods, links=rng.random((p, 4, 4)) < 0.5)
        for mod in mods:
            mod.set_params(rng.normal(0.0, 4.0, (p, mod.n_params)))
        return ctl

    state = rng.bit_generator.state
    stacked = controller()
    rng.bit_generator.state = state
    plain = controller()
    plain._stack = NetworkStack([])
    assert stacked._stack.members == (0, 1, 2, 3) and not plain._stack
    for ctl in (stacked, plain):
        ctl.reset(p, [np.random.default_rng(i) for i in range(p)], scope="epoch")
    obs_rng = np.random.default_rng(seed + 10)
    for _ in range(40):
        obs = {k: obs_rng.random((p, w)) ** 2 for k, w in
               {**SENSORS, "barrier": 1, "gripper_state": 2}.items()}
        a, b = stacked.step(obs), plain.step(obs)
        assert np.array_equal(a["wheels"], b["wheels"])
        assert np.array_equal(stacked.info.activations, plain.info.activations)
        assert np.array_equal(stacked.info.winners, plain.info.winners)
