"""The recurrent perceptron of the evolution-and-learning chapter §1.4 in Table 1.1's three
conditions: hand-built 5-bit genes decode to the strengths, noise levels, rules and rates the
table gives, and the network computes what the chapter's perceptron computes."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.behaviours.activation import sigmoid
from evosub.behaviours.gen_plastic import hebb_delta
from evosub.behaviours.gen_recurrent import RecurrentPerceptron
from evosub.behaviours.genes import gene_segments, join_gene_values
from evosub.behaviours.registry import STOCK_GENERATORS
from evosub.genomes import GenomeLayout

PREFIX = "predator.generator"


def predator(synapses: str) -> RecurrentPerceptron:
    return RecurrentPerceptron(inputs=["camera", "ir"], synapses=synapses, invert=["camera"],
                               channel_widths={"camera": 5})


def decode(gen: RecurrentPerceptron, bits: np.ndarray, encoding: str = "binary") -> np.ndarray:
    """A chromosome ``(n_syn * 5,)`` of bits through the genome layer into decoded genes."""
    spec = gen.gene_spec()
    layout = GenomeLayout(tuple(gene_segments(spec, PREFIX, encoding, 8, -1.0, 1.0)))
    assert layout.size == bits.size
    return join_gene_values(layout.decode(bits[None].astype(float)), PREFIX, spec)


def chromosome(fields: list[list[int]], n_syn: int) -> np.ndarray:
    """Synapse ``k`` gets the 5 bits ``fields[k % len(fields)]``."""
    return np.concatenate([fields[k % len(fields)] for k in range(n_syn)]).astype(np.int64)


def test_registered_and_five_bits_per_synapse_in_every_condition():
    assert STOCK_GENERATORS["recurrent_perceptron"] is RecurrentPerceptron
    for synapses in ("genetic", "noise", "hebb"):
        gen = predator(synapses)
        # 2 outputs x (5 visual + 8 IR + bias + 2 previous outputs)
        assert gen.n_syn == 2 * 16
        layout = GenomeLayout(tuple(gene_segments(gen.gene_spec(), PREFIX, "binary", 8, -1, 1)))
        assert layout.size == 5 * gen.n_syn  # "each synapse ... is coded by five bits"
        first = [s for s in layout if s.name.startswith(f"{PREFIX}.s00.")]
        assert first[0].name.endswith(".sign") and first[0].bits == 1
        assert sum(s.bits for s in first) == 5
    prey = RecurrentPerceptron(inputs=["ir"], synapses="hebb")
    assert prey.n_syn == 2 * 11


def test_genetic_sign_and_four_bit_strength():
    gen = predator("genetic")
    fields = [[1, 1, 1, 1, 1], [0, 0, 1, 0, 1], [1, 0, 0, 0, 0], [0, 1, 0, 0, 0]]
    gen.set_params(decode(gen, chromosome(fields, gen.n_syn)))
    np.testing.assert_array_equal(gen.sign[0, :4], [1, -1, 1, -1])
    np.testing.assert_allclose(gen.strength[0, :4], [1.0, 5 / 15, 0.0, 8 / 15])
    assert gen.n_params == gen.n_syn * 2  # sign, strength: nothing else to decode


def test_noise_two_bit_strength_and_noise_level():
    gen = predator("noise")
    fields = [[1, 1, 1, 0, 0], [1, 0, 1, 0, 1], [0, 1, 0, 1, 0], [1, 0, 0, 1, 1]]
    gen.set_params(decode(gen, chromosome(fields, gen.n_syn)))
    np.testing.assert_array_equal(gen.sign[0, :4], [1, 1, -1, 1])
    np.testing.assert_allclose(gen.strength[0, :4], [1.0, 1 / 3, 2 / 3, 0.0])
    np.testing.assert_allclose(gen.noise[0, :4], [0.0, 0.337, 0.667, 1.0])


def test_hebb_two_bit_rule_and_rate():
    gen = predator("hebb")
    fields = [[1, 0, 0, 1, 1], [0, 0, 1, 1, 0], [1, 1, 0, 0, 1], [0, 1, 1, 0, 0]]
    gen.set_params(decode(gen, chromosome(fields, gen.n_syn)))
    np.testing.assert_array_equal(gen.sign[0, :4], [1, -1, 1, -1])
    np.testing.assert_array_equal(gen.rule[0, :4], [0, 1, 2, 3])  # plain, post, pre, covariance
    np.testing.assert_allclose(gen.rate[0, :4], [1.0, 0.667, 0.337, 0.0])


def test_gray_coded_genome_decodes_the_same_fields():
    gen = predator("hebb")
    # Gray 11 is binary 10: rule 2 (presynaptic); Gray 01 is binary 01: rate 0.337
    gen.set_params(decode(gen, chromosome([[1, 1, 1, 0, 1]], gen.n_syn), encoding="gray"))
    assert (gen.rule == 2).all() and np.allclose(gen.rate, 0.337)


def inputs(p: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    return {"camera": rng.random((p, 5)), "ir": rng.random((p, 8)) ** 2}


def presynaptic(obs: dict[str, np.ndarray], previous: np.ndarray) -> np.ndarray:
    """``(P, 16)``: 1 − camera, IR, the bias, the previous outputs."""
    p = previous.shape[0]
    return np.concatenate([1 - obs["camera"], obs["ir"], np.ones((p, 1)), previous], axis=1)


def test_genetic_network_is_a_sigmoid_perceptron_with_recurrent_outputs_and_bias():
    rng = np.random.default_rng(0)
    gen = predator("genetic")
    sign = rng.integers(0, 2, size=(3, gen.n_syn))
    strength = rng.integers(0, 16, size=(3, gen.n_syn)) / 15
    params = np.stack([sign, strength], axis=2).reshape(3, -1)
    gen.set_params(params)
    gen.reset(3, [np.random.default_rng(i) for i in range(3)])
    w = (gen.sign * gen.strength).reshape(3, 2, 16)
    previous = np.full((3, 2), 0.5)  # outputs at rest at birth
    for _ in range(5):
        obs = inputs(3, rng)
        wheels = gen(obs, np.ones(3, bool)).commands["wheels"]
        y = sigmoid(np.einsum("pok,pk->po", w, presynaptic(obs, previous)))
        np.testing.assert_allclose(wheels, 2 * y - 1, atol=1e-12)
        previous = y


def test_noise_is_drawn_per_synapse_and_step_within_the_level_and_clipped():
    gen = predator("noise")
    # half the synapses at strength 2/3 with noise +-0.337, half at 1/3 with no noise
    gen.set_params(decode(gen, chromosome([[1, 1, 0, 0, 1], [1, 0, 1, 0, 0]], gen.n_syn)))
    gen.reset(2, [np.random.default_rng(1), np.random.default_rng(2)])
    rng = np.random.default_rng(3)
    seen = []
    for _ in range(50):
        gen(inputs(2, rng), np.ones(2, bool))
        seen.append(gen.effective.copy())
    eff = np.stack(seen)  # (steps, P, n_syn)
    noisy, quiet = eff[..., 0::2], eff[..., 1::2]
    np.testing.assert_allclose(quiet, 1 / 3)
    assert (np.abs(noisy - 2 / 3) <= 0.337 + 1e-12).all()
    assert noisy.std(axis=0).min() > 0.1  # fresh draws every step, every synapse and entry
    assert not np.allclose(noisy[:, 0], noisy[:, 1])
    gen.set_params(decode(gen, chromosome([[1, 1, 1, 1, 1]], gen.n_syn)))  # 1 +- 1.0
    gen.reset(1, [np.random.default_rng(4)])
    gen(inputs(1, rng), np.ones(1, bool))
    assert gen.effective.max() <= 1.0 and gen.effective.min() >= 0.0
    assert (gen.effective == 1.0).any()  # "a final check to level out sums above 1.0"


def test_hebb_strengths_start_small_and_follow_the_rules_with_invert_and_bias():
    gen = predator("hebb")
    rng = np.random.default_rng(5)
    rule_rate = rng.integers(0, 4, size=(4, gen.n_syn, 2))
    sign = rng.integers(0, 2, size=(4, gen.n_syn, 1))
    gen.set_params(np.concatenate([sign, rule_rate], axis=2).reshape(4, -1).astype(float))
    gen.reset(4, [np.random.default_rng(10 + i) for i in range(4)])
    w = gen.weights.copy()
    assert (w >= 0).all() and (w <= 0.1).all()
    previous = np.full((4, 2), 0.5)
    for _ in range(10):
        obs = inputs(4, rng)
        gen(obs, np.ones(4, bool))
        x = presynaptic(obs, previous)
        y = sigmoid(np.einsum("pok,pk->po", (gen.sign * w).reshape(4, 2, 16), x))
        np.testing.assert_allclose(gen.outputs, y, atol=1e-12)
        pre = np.tile(x, 2)  # synapse k: output k // 16, presynaptic unit k % 16
        post = np.repeat(y, 16, axis=1)
        w = np.clip(w + gen.rate * hebb_delta(gen.rule, w, pre, post), 0.0, 1.0)
        np.testing.assert_allclose(gen.weights, w, atol=1e-12)
        previous = y
    rates = np.array([0.0, 0.337, 0.667, 1.0])
    np.testing.assert_array_equal(gen.rate, rates[rule_rate[..., 1]])


def test_camera_read_as_darkness_and_bad_options_rejected():
    gen = predator("genetic")
    gen.set_params(np.tile([1.0, 1.0], gen.n_syn))  # every synapse excitatory, strength 1
    gen.reset(1)
    white = {"camera": np.ones((1, 5)), "ir": np.zeros((1, 8))}
    gen(white, np.ones(1, bool))
    # walls only: the visual units are silent; the bias and the resting outputs drive
    np.testing.assert_allclose(gen.outputs, sigmoid(np.full((1, 2), 1 + 0.5 + 0.5)))
    with pytest.raises(ValueError, match="synapses must be one of"):
        RecurrentPerceptron(synapses="plastic")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="not inputs"):
        RecurrentPerceptron(inputs=["ir"], invert=["camera"])
