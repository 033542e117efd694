"""The cart-pole as a world: the same evaluator as every robot world gives the bare cart-pole's
numbers, keeps the chunk contract, and bad pole files are one-line errors."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from pole_helpers import evaluate_generator

from evosub.behaviours.gen_esp import ESPGenerator
from evosub.cli import main
from evosub.commands.runs import prepare_experiment
from evosub.errors import SpecError
from evosub.run.backends import InProcessBackend, ProcessPoolBackend
from evosub.run.evaluate import Chunk, ChunkEvaluator, Evaluator
from evosub.run.optimisers import make_optimiser
from evosub.run.setup import EvalSetup, stage_setup
from evosub.worlds.pole import PoleConfig, PoleWorld

STOCK = Path(__file__).parents[2] / "experiments" / "esp_double_pole.yaml"


def setup_and_genes(steps: int = 300, **params) -> tuple[EvalSetup, np.ndarray, object]:
    sets = [f"task.params.max_steps={steps}", *(f"task.params.{k}={v}" for k, v in params.items())]
    experiment = prepare_experiment(str(STOCK), sets)
    assert isinstance(experiment.world, PoleConfig)
    setup = replace(stage_setup(experiment, 0, trials=1, batch=64), run_seed=7)
    genes = make_optimiser(experiment, setup.gmap, 0, None).ask()
    return setup, genes, setup.gmap


def test_the_architecture_balances_exactly_as_the_bare_network_does():
    setup, genes, gmap = setup_and_genes()
    fit = ChunkEvaluator(setup).evaluate(Chunk(0, np.arange(len(genes)), genes)).fitness
    cfg = setup.world
    gen = ESPGenerator(inputs=["pole"], channel_widths={"pole": 6}, n_hidden=5,
                       heads=[{"name": "force", "size": 1}], n_memory=0,
                       hidden_activation="tanh", output_activation="tanh", wheels=None,
                       motor_response=1.0, weight_range=(-10, 10))
    direct = evaluate_generator(cfg, gen, gmap.decode(genes).generators["brain"], 300)
    np.testing.assert_array_equal(fit[:, 0], direct)
    assert fit.max() > fit.min()  # the test sees different networks doing differently


def test_a_chunk_is_idempotent_and_independent_of_batch_and_split():
    setup, genes, _ = setup_and_genes(initial_angle_spread_deg=2.0)
    setup = replace(setup, trials=2)
    idx = np.arange(len(genes))
    whole = ChunkEvaluator(setup).evaluate(Chunk(3, idx, genes)).fitness
    evaluator = ChunkEvaluator(replace(setup, batch=7))
    again = evaluator.evaluate(Chunk(3, idx, genes)).fitness
    np.testing.assert_array_equal(whole, again)
    np.testing.assert_array_equal(whole, evaluator.evaluate(Chunk(3, idx, genes)).fitness)
    part = evaluator.evaluate(Chunk(3, idx[50:90], genes[50:90])).fitness
    np.testing.assert_array_equal(part, whole[50:90])
    assert (whole[:, 0] != whole[:, 1]).any()  # the two trials start at different angles
    other = ChunkEvaluator(setup).evaluate(Chunk(4, idx, genes)).fitness
    assert (other != whole).any()  # another generation, other seeds


def test_seeded_start_angles_stay_within_the_spread():
    setup, _, _ = setup_and_genes(initial_angle_spread_deg=1.5)
    seeds = [np.random.SeedSequence([1, 2, 3, k]) for k in range(50)]
    states = PoleWorld(setup.world, len(seeds)).initial_states(seeds)
    deg = np.degrees(states[:, 2])
    assert np.all(np.abs(deg - 4.5) <= 1.5) and deg.std() > 0.3
    np.testing.assert_array_equal(states, PoleWorld(setup.world, 1).initial_states(seeds))
    assert not states[:, [0, 1, 3, 4, 5]].any()


def test_in_process_and_two_worker_backends_agree():
    setup, genes, _ = setup_and_genes(steps=200)
    results = []
    for backend in (InProcessBackend(), ProcessPoolBackend(2)):
        evaluator = Evaluator(backend)
        try:
            evaluator.configure(setup)
            results.append(evaluator.evaluate(genes, 5))
        finally:
            evaluator.close()
    np.testing.assert_array_equal(results[0], results[1])


TASK = """\
task:
  name: double_pole
  params:
    velocities: true       # x, x', theta1, theta1', theta2, theta2' (scaled) on channel `pole`
    max_steps: 100000      # fitness = actions balanced, at most this
    signal: force          # the module signal that pushes the cart, in [-1, 1] x 10 N
"""


@pytest.mark.parametrize(
    ("old", "new", "key", "message"),
    [
        ("world: pole ", "world: cluttered ", "world", "set world: pole"),
        (TASK, "task: {name: collect}\n", "world",
         "comes with the task(s) single_pole, double_pole"),
        ("signal: force", "signal: thrust", "task.params.signal", "signal 'thrust' names 0"),
        ("max_steps: 100000", "steps: 100000", "task.params", "has no parameter(s) steps"),
    ],
)
def test_bad_pole_experiments_are_one_line_errors(tmp_path, capsys, old, new, key, message):
    text = STOCK.read_text()
    assert old in text
    path = tmp_path / "pole.yaml"
    path.write_text(text.replace(old, new))
    with pytest.raises(SpecError) as info:
        prepare_experiment(str(path))
    assert info.value.key == key and message in info.value.message
    assert main(["evolve", str(path), "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{path}:") and "Traceback" not in err


@pytest.mark.parametrize(("name", "velocities", "width"),
                         [("esp_double_pole", True, 6), ("esp_double_pole_nv", False, 3)])
def test_the_stock_pole_experiments_load_with_their_networks(name, velocities, width):
    experiment = prepare_experiment(name)
    spec = experiment.spec
    assert spec.task.params["velocities"] is velocities and spec.evolution.target == 100_000
    setup = stage_setup(experiment, 0)
    assert setup.world.n_obs == width and setup.signals == {"force": "brain.force"}
    assert setup.controller().sensors == {"pole": width}
