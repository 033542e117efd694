"""R1 and R2 (docs/architecture.md, "Reference experiments"): the evolution-and-learning chapter
§1.5.1, evolved with the full budgets of the experiment files.

Slow (minutes): run by ``make reference``, never by ``make test``. Each run goes to
``runs/reference/<id>-seed<S>/`` and the report (best and mean per generation, wall time,
evaluations per second, how many seeds reach the seed's threshold, and the champion re-scored on
fresh episodes) is printed.

Thresholds (the evolution-and-learning chapter figs. 1.18 and 1.20): R1 — best fitness above the
maximum without
recharging (the seed's is about 0.55; ours, `phi_ceiling_without_recharge` for the experiment's
battery and 200 actions of 0.5 s, is 0.40) within 20 generations, with a champion that returns to
the charger; R2 —
stage-2 best fitness above 1.5 (at least one object grasped and released outside the arena).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from evosub.commands.runs import prepare_experiment
from evosub.genomes import load_genome
from evosub.run.evaluate import ChunkEvaluator
from evosub.run.evolve import evolve
from evosub.run.setup import stage_setup
from evosub.worlds.tasks import phi_ceiling_without_recharge

pytestmark = pytest.mark.slow

ROOT = Path(os.environ.get("EVOSUB_REFERENCE_DIR", "runs/reference"))
WORKERS = int(os.environ.get("EVOSUB_WORKERS", "2"))
SEEDS = (0, 1, 2)
FRESH = list(range(1000, 1020))  # episode seeds never used by evolution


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


def _no_recharge_ceiling(experiment) -> float:
    scene = experiment.stage_worlds[0]
    battery = scene.robots[0].model.battery
    return phi_ceiling_without_recharge(battery, scene.control_dt, experiment.spec.episode.steps)


def test_r1_recharge_beats_the_no_recharge_maximum():
    reached = []
    for seed in SEEDS:
        experiment, summary = _evolve("recharge", seed)
        rescored = _rescore(experiment, summary.folder)
        _report(f"R1 seed {seed}", summary, rescored)
        ceiling = _no_recharge_ceiling(experiment)
        reached.append(max(r["best"] for r in summary.metrics) > ceiling)
    print(f"\nR1: {sum(reached)} of {len(SEEDS)} seeds above {ceiling:.3f} (no-recharge maximum) "
          "within 20 generations")
    assert sum(reached) >= 2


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
