"""Plastic network: Hebb rules, weight bounds, seeded initial weights, noise, two components."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.behaviours.gen_plastic import HEBB_RULES, PlasticGenerator, hebb_delta

GRID = np.linspace(0.0, 1.0, 6)
W, X, Y = (a.ravel() for a in np.meshgrid(GRID, GRID, GRID, indexing="ij"))


def formula(rule: str, w: float, x: float, y: float) -> float:
    """Floreano and Urzelai's four Hebbian rules, written out once more, scalar by scalar."""
    if rule == "plain":
        return (1 - w) * x * y
    if rule == "postsynaptic":
        return w * (-1 + x) * y + (1 - w) * x * y
    if rule == "presynaptic":
        return w * x * (-1 + y) + (1 - w) * x * y
    f = np.tanh(4 * (1 - abs(x - y)) - 2)
    return (1 - w) * f if f > 0 else w * f


@pytest.mark.parametrize("index", range(4))
def test_each_rule_matches_its_formula_and_keeps_w_in_unit_interval(index):
    rule = HEBB_RULES[index]
    got = hebb_delta(np.full(W.shape, index), W, X, Y)
    want = np.array([formula(rule, w, x, y) for w, x, y in zip(W, X, Y, strict=True)])
    assert np.allclose(got, want, atol=1e-15)
    for eta in (0.3, 0.7, 1.0):
        assert ((W + eta * got) >= -1e-12).all() and ((W + eta * got) <= 1 + 1e-12).all()


def genes(gen: PlasticGenerator, rng: np.random.Generator, p: int) -> np.ndarray:
    hi = np.array([b.high for b in gen.gene_spec()])
    return np.rint(rng.random((p, gen.n_params)) * hi)


def run(gen: PlasticGenerator, p: int, steps: int, seed: int = 1,
        rows: slice = slice(None)) -> list[np.ndarray]:
    """Steps with inputs that depend on the entry's row (``rows`` picks them for a sub-batch)."""
    ir = np.random.default_rng(seed).random((steps, 8, 8))[:, rows]
    return [gen({"ir": ir[t, :p]}, np.ones(p, bool)).commands["wheels"] for t in range(steps)]


def test_network_update_follows_the_rules_and_stays_bounded():
    gen = PlasticGenerator()
    assert gen.n_syn == 27 and gen.n_params == 27 * 4
    gen.set_params(genes(gen, np.random.default_rng(0), 5))
    gen.reset(5, [np.random.default_rng(i) for i in range(5)])
    w0 = gen.weights.copy()
    assert (w0 >= 0).all() and (w0 <= 0.1).all() and np.unique(w0).size == w0.size
    ir = np.random.default_rng(2).random((5, 8))
    gen({"ir": ir}, np.ones(5, bool))
    h, motors = gen.outputs[:, :1], gen.outputs[:, 1:]
    pre = np.concatenate([np.repeat(np.c_[ir, np.full((5, 1), 0.5)][:, None], 1, 1),
                          np.repeat(np.c_[ir, h][:, None], 2, 1)], axis=1).reshape(5, 27)
    post = np.repeat(np.c_[h, motors], 9, axis=1)
    want = np.clip(w0 + gen.rate * hebb_delta(gen.rule, w0, pre, post), 0, 1)
    assert np.allclose(gen.weights, want, atol=1e-15)
    run(gen, 5, 300)
    assert (gen.weights >= 0).all() and (gen.weights <= 1).all()


def test_initial_weights_seeded_and_batch_invariant():
    gen = PlasticGenerator()
    g = genes(gen, np.random.default_rng(0), 3)
    gen.set_params(g)
    gen.reset(3, [np.random.default_rng(10 + i) for i in range(3)])
    batch = run(gen, 3, 20)
    for i in range(3):
        one = PlasticGenerator()
        one.set_params(g[i])
        one.reset(1, [np.random.default_rng(10 + i)])
        alone = run(one, 1, 20, rows=slice(i, i + 1))
        rows = [b[i : i + 1] for b in batch]
        assert all(np.array_equal(a, b) for a, b in zip(alone, rows, strict=True))


def test_adaptive_noise_within_bounds_fresh_seeded():
    gen = PlasticGenerator(synapse="noise", two_component=False, n_hidden=0,
                           recurrent_outputs=True)
    assert gen.n_params == 2 * 10 * 3  # sign, strength (2 bits), noise (2 bits): 5 bits
    g = genes(gen, np.random.default_rng(4), 4)
    gen.set_params(g)
    gen.reset(4, [np.random.default_rng(i) for i in range(4)])
    seen = []
    for _ in range(50):
        run(gen, 4, 1)
        eff = gen.effective
        lo = np.clip(gen.strength - gen.noise, 0, 1)
        hi = np.clip(gen.strength + gen.noise, 0, 1)
        assert (eff >= lo - 1e-12).all() and (eff <= hi + 1e-12).all()
        seen.append(eff.copy())
    noisy = gen.noise[0] > 0
    assert np.std(np.stack(seen)[:, 0, noisy], axis=0).min() > 0  # fresh noise every step
    assert np.array_equal(np.stack(seen)[:, 0, ~noisy & (gen.strength[0] > 0)].std(axis=0),
                          np.zeros(int((~noisy & (gen.strength[0] > 0)).sum())))
    again = PlasticGenerator(synapse="noise", two_component=False, n_hidden=0,
                             recurrent_outputs=True)
    again.set_params(g[2])
    again.reset(1, [np.random.default_rng(2)])
    for t in range(50):
        run(again, 1, 1)
        assert np.array_equal(again.effective[0], seen[t][2])


def test_genetic_strengths_do_not_change():
    gen = PlasticGenerator(synapse="genetic")
    gen.set_params(genes(gen, np.random.default_rng(5), 2))
    gen.reset(2)
    run(gen, 2, 30)
    assert np.array_equal(gen.weights, np.broadcast_to(gen.strength, gen.weights.shape))


def test_modulatory_input_scales_speed_never_direction():
    gen = PlasticGenerator(n_hidden=0, synapse="genetic")
    g = np.zeros((4, gen.n_params)).reshape(4, 16, 3)  # mode, sign, strength per synapse
    g[:, :, 2] = 1.0
    g[:, 0, 0] = 0  # synapse 0 of the left motor: driving, excitatory (sign below)
    g[:, 0, 1] = [1, 1, 0, 0]
    g[:, 1, 0] = 1  # synapse 1: modulatory, with either sign
    g[:, 1, 1] = [1, 0, 1, 0]
    gen.set_params(g.reshape(4, -1))
    gen.reset(4)
    ir = np.zeros((4, 8))
    ir[:, 0], ir[:, 1] = 0.8, 0.9
    left = gen({"ir": ir}, np.ones(4, bool)).commands["wheels"][:, 0]
    assert (left[:2] > 0).all() and (left[2:] < 0).all()  # the driving sign decides
    assert left[0] > left[1] > 0 and left[3] < left[2] < 0  # modulation only scales
    no_mod = np.tanh(0.5 * 0.8)  # y = σ(D) → 2y − 1 = tanh(D / 2)
    assert left[1] < no_mod < left[0]


def test_gene_orders_decode_the_same_synapses():
    by_syn = PlasticGenerator()
    by_field = PlasticGenerator(gene_order="field")
    g = genes(by_syn, np.random.default_rng(7), 1).reshape(27, 4)
    by_syn.set_params(g.reshape(-1))
    by_field.set_params(g.T.reshape(-1))
    assert np.array_equal(by_syn.rule, by_field.rule)
    assert np.array_equal(by_syn.sign, by_field.sign)
    assert np.array_equal(by_syn.modulatory, by_field.modulatory)
    assert len(by_syn.gene_spec()) == 108 and len(by_field.gene_spec()) == 4


def test_strengths_reborn_per_episode_or_kept_per_epoch():
    for reset_on, kept in (("episode", False), ("epoch", True)):
        gen = PlasticGenerator(reset_on=reset_on)
        gen.set_params(genes(gen, np.random.default_rng(8), 2))
        gen.reset(2, [np.random.default_rng(0), np.random.default_rng(1)], scope="epoch")
        run(gen, 2, 40)
        learned = gen.weights.copy()
        assert learned.max() > 0.1  # the synapses did change
        gen.reset(2, [np.random.default_rng(2), np.random.default_rng(3)], scope="episode")
        assert np.array_equal(gen.weights, learned) == kept
        gen.reset(2, [np.random.default_rng(2), np.random.default_rng(3)], scope="epoch")
        assert gen.weights.max() <= 0.1


@pytest.mark.parametrize("gain", [1.0, 2.0, 3.0])
def test_gain_is_the_sigmoid_slope_and_sets_the_top_wheel_speed(gain):
    """One driving synapse at full strength from a fully active input: the wheel turns at
    2σ(gain) − 1 = tanh(gain / 2) of full speed — 0.46 at slope 1, the cap R3's docs explain."""
    gen = PlasticGenerator(n_hidden=0, synapse="genetic", gain=gain)
    g = np.zeros((1, gen.n_params)).reshape(1, 16, 3)  # mode, sign, strength per synapse
    g[0, 0] = [0, 1, 1.0]  # left motor, IR 0: driving, excitatory, strength 1
    g[0, 8] = [0, 0, 1.0]  # right motor, IR 0: driving, inhibitory, strength 1
    gen.set_params(g.reshape(1, -1))
    gen.reset(1)
    ir = np.zeros((1, 8))
    ir[0, 0] = 1.0
    wheels = gen({"ir": ir}, np.ones(1, bool)).commands["wheels"][0]
    assert wheels == pytest.approx([np.tanh(gain / 2), -np.tanh(gain / 2)], abs=1e-12)


@pytest.mark.parametrize("gain", [0.0, -1.0, float("nan")])
def test_gain_must_be_positive(gain):
    with pytest.raises(ValueError, match="gain"):
        PlasticGenerator(gain=gain)
