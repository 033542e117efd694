"""Every flat generator: gene_spec, batch invariance, architectures, numpy-only embedding."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Callable

import numpy as np
import pytest

from evosub.arbitration import Controller
from evosub.behaviours import WANDER, Generator, Module, PerceptronGenerator
from evosub.behaviours.gen_ctrnn import CTRNNGenerator
from evosub.behaviours.gen_esp import ESPGenerator
from evosub.behaviours.gen_plastic import PlasticGenerator
from evosub.behaviours.gen_recurrent import RecurrentPerceptron
from evosub.behaviours.genes import (
    check_gene_spec,
    gene_ranges,
    gene_segments,
    join_gene_values,
)
from evosub.behaviours.registry import STOCK_GENERATORS
from evosub.genomes import GenomeLayout

FACTORIES: dict[str, Callable[[], Generator]] = {
    "ctrnn": lambda: CTRNNGenerator(inputs=["ir", "floor"], n_hidden=3, tau_range=(1, 50)),
    "ctrnn_line": lambda: CTRNNGenerator(inputs=["ir[6:8]", "floor"], shared_motor=True,
                                         reset_on="episode"),
    "esp": lambda: ESPGenerator(inputs=["ir", "floor"], n_hidden=4),
    "esp_direct": lambda: ESPGenerator(inputs=["ir"], n_hidden=2, hidden_activation="tanh",
                                       heads=[{"name": "wl", "size": 1}, {"name": "wr", "size": 1}],
                                       output_activation="tanh", wheels="direct"),
    "plastic": lambda: PlasticGenerator(),
    "plastic_noise": lambda: PlasticGenerator(synapse="noise", two_component=False, n_hidden=0,
                                              recurrent_outputs=True),
    "plastic_genetic": lambda: PlasticGenerator(synapse="genetic", gene_order="field"),
    "perceptron": lambda: PerceptronGenerator(transfer="linear", recurrent=True,
                                              weight_range=(-1, 1)),
    "recurrent_hebb": lambda: RecurrentPerceptron(inputs=["ir", "floor"], synapses="hebb",
                                                  invert=["floor"]),
    "recurrent_noise": lambda: RecurrentPerceptron(synapses="noise"),
    "recurrent_genetic": lambda: RecurrentPerceptron(inputs=["ir[0:6]"], bias=False),
}


def sample(gen: Generator, rng: np.random.Generator, p: int) -> np.ndarray:
    """Random decoded genes within each block's range (indices rounded)."""
    spec = gen.gene_spec()
    r = gene_ranges(spec, (-1.0, 1.0))
    values = r[:, 0] + rng.random((p, gen.n_params)) * (r[:, 1] - r[:, 0])
    ints = np.concatenate([np.full(b.count, b.integer) for b in spec])
    return np.where(ints, np.rint(values), values)


def obs(rng: np.random.Generator, p: int) -> dict[str, np.ndarray]:
    return {"ir": rng.random((p, 8)) ** 2, "floor": (rng.random((p, 1)) < 0.3) * 1.0}


def test_every_registered_generator_has_a_consistent_gene_spec():
    for name, cls in STOCK_GENERATORS.items():
        if name in ("constant",):
            continue
        gen = cls()
        check_gene_spec(gen.gene_spec(), gen.n_params, name)


@pytest.mark.parametrize("name", FACTORIES)
def test_gene_spec_round_trips_through_genome_segments(name):
    gen = FACTORIES[name]()
    spec = gen.gene_spec()
    check_gene_spec(spec, gen.n_params, name)
    for encoding in ("binary", "gray", "real"):
        layout = GenomeLayout(tuple(gene_segments(spec, "m.generator", encoding, 6, -2.0, 2.0)))
        genes = layout.random(np.random.default_rng(0), 3)
        params = join_gene_values(layout.decode(genes), "m.generator", spec)
        assert params.shape == (3, gen.n_params)
        gen.set_params(params)  # decoded genes are always installable


@pytest.mark.parametrize("name", FACTORIES)
def test_batched_equals_one_by_one(name):
    p, steps = 4, 25
    rng = np.random.default_rng(3)
    params = sample(FACTORIES[name](), rng, p)
    inputs = [obs(rng, p) for _ in range(steps)]
    mid_scope = np.array(["episode", "epoch", "episode", "epoch"])

    def run(gen: Generator, rows: list[int]) -> list[np.ndarray]:
        gen.set_params(params[rows])
        gen.reset(len(rows), [np.random.default_rng(100 + r) for r in rows], scope="epoch")
        out = []
        for t, o in enumerate(inputs):
            if t == 12:  # a trial boundary: some entries start a new epoch
                for scope in ("episode", "epoch"):
                    m = mid_scope[rows] == scope
                    gen.reset(m, [np.random.default_rng(200 + r) for r in rows], scope=scope)
            res = gen({k: v[rows] for k, v in o.items()}, np.ones(len(rows), bool))
            out.append(np.concatenate([*res.commands.values(), *res.signals.values()], axis=1))
        return out

    batch = run(FACTORIES[name](), list(range(p)))
    for i in range(p):
        alone = run(FACTORIES[name](), [i])
        assert all(np.array_equal(a, b[i : i + 1]) for a, b in zip(alone, batch, strict=True))


def architecture(gens: dict[str, Generator], rng: np.random.Generator) -> Controller:
    mods: list[Module] = []
    for k, (name, gen) in enumerate(gens.items()):
        gen.set_params(sample(gen, rng, 1)[0])
        # active while ir[k]² > 1/3: about 40 % of the steps, each module its own sensor (mod 8)
        mods.append(Module(generator=gen, name=name, activation_inputs=[f"ir[{k % 8}]"],
                           activation_params=[6.0, 0.0, -2.0]))
    mods.append(WANDER(activation_params=np.r_[np.zeros(8), 0.0, 3.0]))
    links = [(a, "wander") for a in gens] + [(a, b) for a in gens for b in gens if a < b]
    return Controller(mods, links, sensors={"ir": 8, "floor": 1}, resources=["wheels"])


def run_controller(ctl: Controller, steps: int, seed: int, winners: list | None = None
                   ) -> np.ndarray:
    rng = np.random.default_rng(seed)
    ctl.reset(1, [np.random.default_rng(7)], scope="epoch")
    out = []
    for _ in range(steps):
        out.append(ctl.step(obs(rng, 1))["wheels"][0])
        if winners is not None:
            winners.append(int(ctl.info.winners[0, 0]))  # type: ignore[union-attr]
    return np.stack(out)


@pytest.mark.parametrize("name", FACTORIES)
def test_inside_an_architecture_and_json_round_trip(name):
    rng = np.random.default_rng(11)
    ctl = architecture({name.replace("_", ""): FACTORIES[name]()}, rng)
    winners: list[int] = []
    a = run_controller(ctl, 40, 5, winners)
    assert set(winners) == {0, 1}  # the evolved module and wander both get the wheels
    loaded = Controller.from_dict(json.loads(json.dumps(ctl.to_dict())))
    assert np.array_equal(a, run_controller(loaded, 40, 5))
    assert np.abs(a).max() > 0


EMBED = """
import json, sys
sys.modules['pybullet'] = None
import numpy as np
from evosub.arbitration import Controller
ctl = Controller.from_dict(json.load(open(sys.argv[1])))
rng = np.random.default_rng(5)
ctl.reset(1, [np.random.default_rng(7)], scope="epoch")
out = []
for _ in range(30):
    o = {"ir": rng.random((1, 8)) ** 2, "floor": (rng.random((1, 1)) < 0.3) * 1.0}
    out.append(ctl.step(o)["wheels"][0].tolist())
heavy = [m for m in ('pybullet', 'matplotlib', 'yaml') if sys.modules.get(m) is not None]
assert not heavy, heavy
print(json.dumps(out))
"""


def test_all_generators_embed_with_numpy_alone(tmp_path):
    rng = np.random.default_rng(21)
    ctl = architecture({n.replace("_", ""): f() for n, f in FACTORIES.items()}, rng)
    path = tmp_path / "controller.json"
    path.write_text(json.dumps(ctl.to_dict()))
    res = subprocess.run([sys.executable, "-c", EMBED, str(path)], capture_output=True,
                         text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    assert np.array_equal(np.array(json.loads(res.stdout)), run_controller(ctl, 30, 5))


def test_segment_names_one_block_keeps_the_plain_generator_name():
    one = gene_segments(PerceptronGenerator().gene_spec(), "brain.generator", "binary", 8, -1, 1)
    assert [s.name for s in one] == ["brain.generator"]
    many = gene_segments(ESPGenerator(n_hidden=2).gene_spec(), "brain.generator", "real", 0,
                         -1, 1)
    assert [s.name for s in many] == ["brain.generator.h0", "brain.generator.h1",
                                      "brain.generator.bias"]
    plastic = gene_segments(PlasticGenerator().gene_spec(), "p", "real", 0, -1, 1)
    assert {(s.encoding, s.bits) for s in plastic} == {("binary", 1), ("binary", 2)}
