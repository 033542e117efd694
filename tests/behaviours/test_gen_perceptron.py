"""The generality paper's perceptron: 18 weights, bounded linear transfer, optional recurrent
outputs."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.behaviours import PerceptronGenerator


def test_seed002_bounded_linear_transfer():
    gen = PerceptronGenerator(transfer="linear", weight_range=(-1, 1))
    assert gen.n_params == 18
    assert [(b.count, b.low, b.high) for b in gen.gene_spec()] == [(18, -1.0, 1.0)]
    w = np.zeros((2, 9))
    w[0, 0], w[0, 8] = 1.0, 0.25  # left = c_1 + 0.25 (eq. 2: w_1..w_8, then w_9 the bias)
    w[1, 1], w[1, 8] = -1.0, -0.5  # right = -c_2 - 0.5
    gen.set_params(w.reshape(-1))
    gen.reset(3)
    c = np.zeros((3, 8))
    c[:, 0] = [0.0, 0.5, 1.0]
    c[:, 1] = [0.0, 0.25, 1.0]
    out = gen({"ir": c}, np.ones(3, bool)).commands["wheels"]
    assert np.allclose(out, [[0.25, -0.5], [0.75, -0.75], [1.0, -1.0]])  # saturates at ±1


def test_recurrent_outputs_feed_back():
    gen = PerceptronGenerator(transfer="linear", recurrent=True)
    assert gen.n_params == 2 * (8 + 2 + 1)
    w = np.zeros((2, 11))
    w[0, 10] = 0.1  # left: bias 0.1 plus its own previous output
    w[0, 8] = 1.0
    gen.set_params(w.reshape(-1))
    gen.reset(1)
    lefts = [gen({"ir": np.zeros((1, 8))}, np.ones(1, bool)).commands["wheels"][0, 0]
             for _ in range(12)]
    assert np.allclose(lefts[:3], [0.1, 0.2, 0.3]) and lefts[-1] == 1.0
    gen.reset(1)
    assert gen({"ir": np.zeros((1, 8))}, np.ones(1, bool)).commands["wheels"][0, 0] == 0.1


def test_default_stays_the_sigmoid_and_bad_transfer_is_refused():
    gen = PerceptronGenerator()
    gen.reset(1)
    assert np.allclose(gen({"ir": np.zeros((1, 8))}, np.ones(1, bool)).commands["wheels"], 0.0)
    assert gen.gene_spec()[0].low is None
    with pytest.raises(ValueError, match="transfer"):
        PerceptronGenerator(transfer="relu")  # type: ignore[arg-type]
