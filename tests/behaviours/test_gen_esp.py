"""ESP network generator: the ESP robots paper's sizes, argmax heads, capped memory, half-way
motors."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.behaviours.gen_esp import ESPGenerator


def test_seed000_network_sizes():
    gen = ESPGenerator(inputs=["sensors"], channel_widths={"sensors": 24})
    assert gen.n_x == 26 and gen.n_out == 10  # 24 sensors + 2 memory; 5 + 3 + 2 outputs
    assert gen.esp_segments() == [37] * 6 + [10]
    assert gen.n_params == 6 * 37 + 10
    assert sum(b.count for b in gen.gene_spec()) == gen.n_params
    assert all(b.low == -1.0 and b.high == 1.0 for b in gen.gene_spec())


def one_hidden(out_weights: list[float], bias: list[float], **kw) -> ESPGenerator:
    """A 1-hidden linear network on one input channel ``s`` (width 1)."""
    gen = ESPGenerator(inputs=["s"], channel_widths={"s": 1}, n_hidden=1, **kw)
    n_in = gen.n_x + 1
    params = np.zeros(gen.n_params)
    params[0] = 1.0  # hidden = s (plus memory weights 0, input bias 0)
    params[n_in : n_in + gen.n_out] = out_weights
    params[gen.neuron_size :] = bias
    gen.set_params(params)
    return gen


def test_argmax_heads_memory_cap_and_half_way_motors():
    # units: steer ×5, speed ×3, memory ×2. hidden h = s.
    gen = one_hidden([0, 0, 0, 0, 1,  0, 1, 0,  100, -0.5],
                     [0, 0, 0.5, 0, 0,  0.2, 0, 0,  0, 0])
    gen.reset(2)
    s = np.array([[1.0], [0.0]])
    out = gen({"s": s}, np.ones(2, bool))
    # entry 0: steer unit 4 wins (15°), speed unit 1 (0.1); entry 1: bias picks 0° and 0.02
    assert np.allclose(out.signals["steer"][:, 0], [7.5, 0.0])  # half-way from 0
    assert np.allclose(out.signals["speed"][:, 0], [0.05, 0.01])
    assert np.allclose(gen.memory, [[10.0, -0.5], [0.0, 0.0]])  # 100 capped to 10
    out = gen({"s": s}, np.ones(2, bool))
    assert np.allclose(out.signals["steer"][:, 0], [11.25, 0.0])
    v, st = 0.075 / 0.5, 11.25 / 15
    assert np.allclose(out.commands["wheels"][0], [v * (1 - 0.5 * st), v * (1 + 0.5 * st)])


def test_memory_is_fed_back_as_input():
    gen = ESPGenerator(inputs=["s"], channel_widths={"s": 1}, n_hidden=1,
                       heads=[{"name": "y", "size": 1}], n_memory=1, wheels=None,
                       motor_response=1.0)
    #  w_in: s, memory, input bias | w_out: y, memory | bias: y, memory
    gen.set_params([1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0])
    gen.reset(1)
    ys = [gen({"s": np.ones((1, 1))}, np.ones(1, bool)).signals["y"][0, 0] for _ in range(12)]
    assert ys[:4] == [1.0, 2.0, 3.0, 4.0]  # h = s + memory, memory = h
    assert ys[-1] == 11.0  # memory capped at 10: h = 1 + 10
    gen.reset(1)
    assert gen({"s": np.ones((1, 1))}, np.ones(1, bool)).signals["y"][0, 0] == 1.0


def test_continuous_mode_for_pole_balancing():
    gen = ESPGenerator(inputs=["pole"], channel_widths={"pole": 4}, n_hidden=3,
                       heads=[{"name": "force", "size": 1}], n_memory=0,
                       hidden_activation="tanh", output_activation="tanh", wheels=None,
                       motor_response=1.0)
    assert gen.drives == {} and gen.signals == {"force": 1}
    assert gen.esp_segments() == [4 + 1 + 1] * 3 + [1]
    gen.set_params(np.random.default_rng(0).uniform(-1, 1, gen.n_params))
    gen.reset(3)
    f = gen({"pole": np.random.default_rng(1).normal(size=(3, 4))}, np.ones(3, bool))
    assert f.signals["force"].shape == (3, 1) and (np.abs(f.signals["force"]) < 1).all()


def test_bad_configurations_are_named():
    with pytest.raises(ValueError, match="steer"):
        ESPGenerator(heads=[{"name": "a", "choices": [1, 2]}])
    with pytest.raises(ValueError, match="choices or size"):
        ESPGenerator(heads=[{"name": "a"}], wheels=None)
    with pytest.raises(ValueError, match="2 values"):
        ESPGenerator(heads=[{"name": "a", "size": 3}], wheels="direct")
