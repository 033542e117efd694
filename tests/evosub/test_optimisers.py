"""ESP behind the GA's interface: genome layout, fixed genes, resume, load-time errors."""

from __future__ import annotations

import io
import json
import textwrap

import numpy as np
import pytest

from evosub.cli import main
from evosub.run.esp import ESPOptimiser
from evosub.run.optimisers import make_optimiser
from evosub.run.setup import genome_maps
from evosub.spec.experiment import load_experiment

ESP_MODULE = """\
    - type: module
      name: brain
      config:
        generator:
          class: esp
          config: {inputs: [ir], n_hidden: 3, n_memory: 1, weight_range: [-1, 1]}
      activation: {inputs: [], recurrent: false}
"""


def write(tmp_path, modules: str = ESP_MODULE, evolution: str = "", extra: str = ""):
    path = tmp_path / "exp.yaml"
    path.write_text(
        "name: tiny\nworld: cluttered\narchitecture:\n  modules:\n" + modules
        + extra
        + "evolution:\n  optimiser: esp\n  genome: {encoding: real}\n"
        + "  esp: {population: 6, trials: 2, outsiders: 1}\n" + textwrap.dedent(evolution))
    return path


def optimiser(path) -> tuple[ESPOptimiser, object]:
    experiment = load_experiment(path)
    gmap = genome_maps(experiment.spec)[0]
    opt = make_optimiser(experiment, gmap, 0, None)
    assert isinstance(opt, ESPOptimiser)
    return opt, gmap


def test_esp_networks_become_the_generator_genes_and_the_module_is_always_active(tmp_path):
    opt, gmap = optimiser(write(tmp_path))
    genes = opt.ask()
    assert genes.shape == (12, gmap.layout.size)  # population 6 x trials 2
    params = gmap.decode(genes)
    member = opt.members[0]
    nets = member._assemble(member.assignment)  # what ESP assembled, row by row
    np.testing.assert_array_equal(params.generators["brain"], nets)
    # one activation gene (the bias, no inputs): fixed at the top of the range, always active
    np.testing.assert_array_equal(params.activation["brain"], np.full((12, 1), 10.0))
    assert np.abs(nets).max() <= 1.0  # capped by the generator's weight range


def test_other_modules_keep_their_hand_set_genes(tmp_path):
    modules = ESP_MODULE + """\
    - type: wander
      activation: {params: [0, 0, 0, 0, 0, 0, 0, 0, 0, -3]}
"""
    extra = "  links:\n    - {from: brain, to: wander}\n"
    opt, gmap = optimiser(write(tmp_path, modules, extra=extra))
    params = gmap.decode(opt.ask())
    np.testing.assert_array_equal(params.activation["wander"][0], [0] * 9 + [-3])
    assert params.links[:, 0, 1].all() and not params.links[:, 1, 0].any()


def test_tell_credits_the_members_and_the_champion_is_a_genome(tmp_path):
    opt, gmap = optimiser(write(tmp_path))
    genes = opt.ask()
    with pytest.raises(RuntimeError, match="ask"):
        opt.ask()
    fit = np.arange(12.0)
    stats = opt.tell(fit)
    assert (stats.best, stats.evaluations, opt.generation, opt.total_evaluations) == (11, 12, 1, 12)
    assert opt.champion is not None and opt.champion.fitness == 11
    np.testing.assert_array_equal(opt.champion.genes, genes[11])
    with pytest.raises(RuntimeError, match="before ask"):
        opt.tell(fit)


def test_two_esp_modules_evolve_as_a_group_sharing_each_genome(tmp_path):
    second = ESP_MODULE.replace("name: brain", "name: other").replace("n_hidden: 3",
                                                                      "n_hidden: 2")
    opt, gmap = optimiser(write(tmp_path, ESP_MODULE + second))
    assert len(opt.members) == 2
    params = gmap.decode(opt.ask())
    for member, name in zip(opt.members, ("brain", "other"), strict=True):
        np.testing.assert_array_equal(params.generators[name],
                                      member._assemble(member.assignment))
    opt.tell(np.arange(12.0))
    for member in opt.members:  # both credited with the genomes' fitness
        assert member.champion is not None and member.champion.fitness == 11


def test_state_dict_through_json_and_npz_resumes_bit_identically(tmp_path):
    path = write(tmp_path)
    opt, _ = optimiser(path)
    for _ in range(2):
        opt.ask()
        opt.tell(np.linspace(0, 1, 12) ** 2)
    state = opt.state_dict()
    arrays = state.pop("arrays")
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    restored, _ = optimiser(path)
    with np.load(io.BytesIO(buf.getvalue()), allow_pickle=False) as npz:
        restored.load_state_dict({**json.loads(json.dumps(state)),
                                  "arrays": {k: npz[k] for k in npz.files}})
    np.testing.assert_array_equal(restored.ask(), opt.ask())
    assert restored.champion is not None and opt.champion is not None
    np.testing.assert_array_equal(restored.champion.genes, opt.champion.genes)
    bad = {**opt.state_dict()}
    bad["arrays"] = {**bad["arrays"], "fixed": bad["arrays"]["fixed"] + 1}
    with pytest.raises(ValueError, match="fixed genes"):
        restored.load_state_dict(bad)


@pytest.mark.parametrize(
    ("modules", "evolution", "extra", "where", "message"),
    [
        ("    - type: wander\n", "", "", "evolution.optimiser",
         "optimiser esp needs a module whose generator is esp"),
        (ESP_MODULE, "", "stages:\n  - {name: a, modules: [brain]}\n  - {name: b, modules: "
         "[wander]}\n", "stages", "optimiser esp evolves one architecture in one stage"),
        (ESP_MODULE.replace("[-1, 1]", "[0, 1]"), "", "", "architecture.modules[0].config",
         "ESP caps weights to [-c, c]"),
        (ESP_MODULE, "  genome: {encoding: binary}\n", "", "evolution.optimiser",
         "esp evolves real-valued weights"),
    ],
)
def test_esp_that_cannot_work_is_a_load_time_error(tmp_path, capsys, modules, evolution,
                                                    extra, where, message):
    if "stages" in extra:
        modules = modules + "    - type: wander\n"
    if "binary" in evolution:
        path = tmp_path / "exp.yaml"
        path.write_text("name: tiny\nworld: cluttered\narchitecture:\n  modules:\n" + modules
                        + "evolution:\n  optimiser: esp\n  genome: {encoding: binary}\n")
    else:
        path = write(tmp_path, modules, evolution, extra=extra)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    lines = path.read_text().splitlines()
    file, line, key = err.split(":", 3)[:3]
    assert file == str(path) and key.strip() == where and message in err
    assert where.split(".")[-1].split("[")[0] in lines[int(line) - 1]
    assert "Traceback" not in err


def test_the_stock_esp_avoid_experiment_is_seed_000s_setting():
    experiment = load_experiment("esp_avoid")
    esp = experiment.spec.evolution.esp
    assert (esp.population, esp.trials, esp.elitism, esp.crossover_prob, esp.mutation_rate,
            esp.outsiders) == (51, 10, 1, 0.75, 0.01, 2)
    opt = make_optimiser(experiment, genome_maps(experiment.spec)[0], 0, None)
    assert isinstance(opt, ESPOptimiser)
    member = opt.members[0]
    # 6 hidden neurons of 8 IR + 2 memory inputs, bias, 5 + 3 + 2 outputs; a bias chromosome
    assert member.segment_sizes == [21] * 6 + [10] and member.weight_cap == 1.0
    assert opt.ask().shape[0] == 510
    assert 24 == (51 - 1 - 2 + 1) // 2  # breeding pairs per sub-population, as the seed says
