"""``evolution.worlds``: every individual evaluated in several worlds, by mean, worst or random."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from evosub.commands.prepare import prepare_experiment
from evosub.evolution import aggregate_fitness
from evosub.run.backends import make_backend
from evosub.run.evaluate import Chunk, ChunkEvaluator, Evaluator
from evosub.run.evolve import evolve
from evosub.run.folder import RunFolder
from evosub.run.optimisers import make_optimiser
from evosub.run.setup import genome_maps, stage_setup

EXPERIMENT = Path(__file__).resolve().parents[2] / "experiments" / "coverage.yaml"
TINY = ["evolution.population=5", "episode.steps=30", "evolution.generations=2"]
WORLDS = ("coverage_a", "coverage_d", "coverage_g")


def _worlds(how: str, names: tuple[str, ...] = WORLDS) -> str:
    return f"evolution.worlds={{names: [{', '.join(names)}], aggregate: {how}}}"


def _experiment(*sets: str):
    return prepare_experiment(str(EXPERIMENT), [*TINY, *sets])


def _genes(n: int, seed: int = 1) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-1, 1, (n, 18))


def _alone(world: str, genes: np.ndarray, generation: int = 0) -> np.ndarray:
    """``(n,)`` fitness in one world, from a plain one-world experiment."""
    ev = ChunkEvaluator(stage_setup(_experiment(f"world={world}"), 0))
    try:
        return ev.evaluate(Chunk(generation, np.arange(len(genes)), genes)).fitness[:, 0]
    finally:
        ev.close()


def _table(genes: np.ndarray) -> np.ndarray:
    """``(individuals, worlds)`` fitness, each world from its own one-world experiment."""
    return np.stack([_alone(w, genes) for w in WORLDS], axis=1)


def test_a_chunk_plays_every_world_in_turn_as_one_world_runs_would() -> None:
    genes = _genes(4)
    table = _table(genes)
    assert np.ptp(table, axis=1).max() > 0  # the worlds do score differently
    setup = stage_setup(_experiment(_worlds("mean")), 0)
    assert len(setup.training_worlds) == 3 and setup.generation_worlds(7) == (0, 1, 2)
    ev = ChunkEvaluator(setup)
    try:
        whole = ev.evaluate(Chunk(0, np.arange(4), genes)).fitness
        parts = [ev.evaluate(Chunk(0, np.array([0]), genes[:1])).fitness,
                 ev.evaluate(Chunk(0, np.array([1, 2, 3]), genes[1:])).fitness]
    finally:
        ev.close()
    np.testing.assert_array_equal(whole, table)
    np.testing.assert_array_equal(np.concatenate(parts), table)  # batch-invariant
    pool = Evaluator(make_backend(2))
    try:
        pool.configure(setup)
        np.testing.assert_array_equal(pool.evaluate(genes, 0), table)  # worker-invariant
    finally:
        pool.close()


@pytest.mark.parametrize("how", ["mean", "worst"])
def test_a_generation_is_ranked_by_the_mean_or_the_worst_world(how: str, tmp_path: Path) -> None:
    experiment = _experiment(_worlds(how), "evolution.generations=1")
    population = make_optimiser(experiment, genome_maps(experiment.spec)[0], 0, None).ask()
    table = _table(population)
    expected = table.mean(axis=1) if how == "mean" else table.min(axis=1)
    summary = evolve(experiment, tmp_path / how)
    row = summary.metrics[0]
    assert row["best"] == pytest.approx(expected.max())
    assert row["mean"] == pytest.approx(expected.mean())
    assert row["evaluations"] == 3 * len(population)
    np.testing.assert_allclose(aggregate_fitness(table[:, :, None], environments=how), expected)


def test_one_world_alone_is_the_plain_run(tmp_path: Path) -> None:
    plain = evolve(_experiment(), tmp_path / "plain")
    listed = evolve(_experiment(_worlds("worst", ("coverage_a",))), tmp_path / "listed")
    drop = ("seconds",)
    assert ([{k: v for k, v in r.items() if k not in drop} for r in plain.metrics]
            == [{k: v for k, v in r.items() if k not in drop} for r in listed.metrics])


def test_random_draws_one_world_a_generation_from_the_generation_alone(tmp_path: Path) -> None:
    experiment = _experiment(_worlds("random"), "evolution.generations=3")
    setup = stage_setup(experiment, 0)
    draws = [setup.generation_worlds(g) for g in range(40)]
    assert all(len(d) == 1 and 0 <= d[0] < 3 for d in draws)
    assert {d[0] for d in draws} == {0, 1, 2}
    assert draws == [stage_setup(experiment, 0).generation_worlds(g) for g in range(40)]
    summary = evolve(experiment, tmp_path / "random")
    rows = RunFolder(tmp_path / "random").read_metrics()
    assert [int(r["world"]) for r in rows] == [draws[g][0] for g in range(3)]
    assert all(r["evaluations"] == 5 for r in summary.metrics)


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "evosub.cli", *args], capture_output=True,
                          text=True, timeout=120)


@pytest.mark.parametrize(("worlds", "key", "message"), [
    ("{names: [coverage_a, nowhere]}", "evolution.worlds.names[1]", "no stock scene 'nowhere'"),
    ("{names: []}", "evolution.worlds.names", "needs at least one world"),
    ("{names: [coverage_a], aggregate: median}", "evolution.worlds.aggregate",
     "'median' is not allowed"),
    ("{names: [coverage_a, coverage_a]}", "evolution.worlds.names", "listed twice"),
])
def test_a_bad_world_list_is_one_line_naming_its_line(
    worlds: str, key: str, message: str, tmp_path: Path
) -> None:
    lines = EXPERIMENT.read_text().splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("  batch:"))
    lines.insert(at + 1, f"  worlds: {worlds}")
    bad = tmp_path / "bad.yaml"
    bad.write_text("\n".join(lines) + "\n")
    result = _cli("validate", str(bad))
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    assert result.stderr.startswith(f"{bad}:{at + 2}: {key}: ")
    assert message in result.stderr
