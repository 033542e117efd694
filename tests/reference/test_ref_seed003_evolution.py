"""R1 and R2 (docs/architecture.md, "Reference experiments"): the evolution-and-learning chapter
§1.5.1, evolved with the full budgets of the experiment files.

Slow (minutes): run by ``make reference``, never by ``make test``. Each run goes to
``runs/reference/<id>-seed<S>/`` and the report (best and mean per generation, wall time,
evaluations per second, how many seeds reach the paper's threshold, and the champion re-scored on
fresh episodes) is printed.

Thresholds (the evolution-and-learning chapter figs. 1.18 and 1.20): R1 — the behaviour, not only
the number: each
champion on 20 fresh episodes (pybullet) beats the best robot that never recharges (the same
architecture evolved with follow_light and recharge held off, the same budget:
``benchmarks/seed003_strategies.py``'s NO_RECHARGE), recharges fully at least once per life and
visits at least half of the arena's 0.1 m cells (explore-and-return, fig. 1.18) — in 2 of 3
seeds; R2 —
stage-2 best fitness above 1.5 (at least one object grasped and released outside the arena).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from script_loader import load_script

from evosub.commands.assess import assess_run
from evosub.commands.runs import prepare_experiment
from evosub.genomes import load_genome
from evosub.run.evaluate import ChunkEvaluator
from evosub.run.evolve import evolve
from evosub.run.setup import stage_setup

pytestmark = pytest.mark.slow

ROOT = Path(os.environ.get("EVOSUB_REFERENCE_DIR", "runs/reference"))
WORKERS = int(os.environ.get("EVOSUB_WORKERS", "2"))
SEEDS = (0, 1, 2)
FRESH = list(range(1000, 1020))  # episode seeds never used by evolution

strategies = load_script("benchmarks/seed003_strategies.py")


def _rescore(experiment, folder: Path) -> np.ndarray:
    """The champion's fitness on fresh episodes: what it does, not its luckiest trial."""
    spec = experiment.spec
    stage = len(spec.stages) - 1
    setup = stage_setup(experiment, stage, trials=1, batch=20)
    genes = load_genome(folder / "champion.genome.json", expected_layout=setup.gmap.layout).genes
    evaluator = ChunkEvaluator(setup)
    try:
        fitness, errors = evaluator.fitness_for_seeds(np.tile(genes, (len(FRESH), 1)), FRESH)
    finally:
        evaluator.close()
    assert not errors
    return fitness


def _report(name: str, summary, rescored: np.ndarray) -> None:
    print(f"\n{name}: {summary.folder}")
    print(f"  {'stage':>9} {'gen':>4} {'best':>7} {'mean':>7} {'evals/s':>8}")
    for row in summary.metrics:
        rate = row["evaluations"] / row["seconds"]
        print(f"  {row['stage']:>9} {row['generation']:>4} {row['best']:7.4f} {row['mean']:7.4f}"
              f" {rate:8.1f}")
    evals = sum(r["evaluations"] for r in summary.metrics)
    print(f"  wall {summary.seconds:.1f} s, {evals} episodes, {evals / summary.seconds:.1f} "
          f"episodes/s; champion {summary.champion_fitness:.4f}, on {len(rescored)} fresh "
          f"episodes {rescored.mean():.4f} ± {rescored.std():.4f}")


def _evolve(experiment_name: str, seed: int):
    experiment = prepare_experiment(experiment_name, seed=seed)
    folder = ROOT / f"{experiment_name}-seed{seed}"
    summary = evolve(experiment, folder, workers=WORKERS, force=True)
    return experiment, summary


def _assess(folder: Path):
    """The champion on the 20 fresh pybullet episodes ``evosub assess`` plays."""
    result = assess_run(folder, episodes=len(FRESH), first_seed=FRESH[0])
    assert result.behaviour is not None
    return result


def test_r1_explores_returns_and_beats_the_best_robot_that_never_recharges():
    experiment = prepare_experiment("recharge", list(strategies.NO_RECHARGE), seed=0)
    folder = ROOT / "recharge-norecharge-seed0"
    ceiling = _assess(evolve(experiment, folder, workers=WORKERS, force=True).folder)
    bar = float(ceiling.fitness.mean())
    print(f"\nR1 no-recharge ceiling (evolved, seed 0): {bar:.4f} on {len(FRESH)} fresh episodes")
    passed = []
    for seed in SEEDS:
        _, summary = _evolve("recharge", seed)
        got = _assess(summary.folder)
        table = got.behaviour.table()
        row = (float(got.fitness.mean()), float(table["coverage"].mean()),
               float(table["full_recharges"].mean()))
        print(f"R1 seed {seed}: champion {row[0]:.4f} ± {got.fitness.std():.4f}, coverage "
              f"{row[1]:.2f}, full recharges {row[2]:.2f} per life")
        passed.append(row[0] > bar and row[1] >= 0.5 and row[2] >= 1.0)
    print(f"R1: {sum(passed)} of {len(SEEDS)} seeds explore, return and beat {bar:.4f}")
    assert sum(passed) >= 2


def test_r2_collect_collects_and_releases_after_a_few_stage_two_generations():
    reached = []
    for seed in SEEDS:
        experiment, summary = _evolve("collect", seed)
        rescored = _rescore(experiment, summary.folder)
        _report(f"R2 seed {seed}", summary, rescored)
        stage_two = [r for r in summary.metrics if r["stage"] == "collect"]
        reached.append(max(r["best"] for r in stage_two) > 1.5)
    print(f"\nR2: {sum(reached)} of {len(SEEDS)} seeds above 1.5 in stage 2")
    assert sum(reached) >= 2
