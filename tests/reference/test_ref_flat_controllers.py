"""R3, R5, R6 (docs/architecture.md, "Reference experiments"): flat controllers evolved from their
experiment files.

Slow: run by ``make reference``, never by ``make test``. R3 runs its full budget (3 runs of 50
generations, a few minutes), and R5 too (10 runs × 100 generations on the kinematic engine:
about 1.5 h here). R6 defaults to a budget that fits a session (1 run × 10 of 200 generations); set
``EVOSUB_R5_RUNS``/``EVOSUB_R5_GENERATIONS`` and ``EVOSUB_R6_RUNS``/``EVOSUB_R6_GENERATIONS`` to
run more or fewer (R6 at the seed's 10 × 200: about 4–5 h of CPU here, from its first
generations). Each run goes to ``runs/reference/<experiment>-seed<S>/``; the report (best and
mean per generation, wall time, the champion re-scored on fresh epochs) is printed, and the
assertions are the seeds' results:

- R3 (the evolution-and-learning chapter §1.3): best Φ 0.23 ± 0.09 — every run's best at least 0.14;
- R5 (the CTRNN paper §3): the evolved robot remembers where the reward was (fig. 6) — at least half
  of the champions score on epochs starting on either side ("memory", not a "clock": the rule
  of ``benchmarks/seed004_r5.py``);
- R6 (the CTRNN paper §4): 6 of 10 runs reach 20 of 20 — at least 60 % of the runs.
"""

from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from script_loader import load_script

from evosub.commands.assess import assess_run
from evosub.commands.runs import prepare_experiment
from evosub.run.champion import load_champion
from evosub.run.evaluate import ChunkEvaluator
from evosub.run.evolve import evolve

pytestmark = pytest.mark.slow

ROOT = Path(os.environ.get("EVOSUB_REFERENCE_DIR", "runs/reference"))
WORKERS = int(os.environ.get("EVOSUB_WORKERS", "2"))
FRESH = list(range(1000, 1020))  # episode seeds never used by evolution
R5 = load_script("benchmarks/seed004_r5.py")  # memory or clock: the report's own rule


def _budget(name: str, runs: int, generations: int) -> tuple[int, int]:
    return (int(os.environ.get(f"EVOSUB_{name}_RUNS", runs)),
            int(os.environ.get(f"EVOSUB_{name}_GENERATIONS", generations)))


def _run(experiment_name: str, seed: int, generations: int | None) -> tuple[list, np.ndarray]:
    """Evolve one run, print its report, return its metrics and the champion's fresh scores."""
    experiment = prepare_experiment(experiment_name, seed=seed, generations=generations)
    folder = ROOT / f"{experiment_name}-seed{seed}"
    summary = evolve(experiment, folder, workers=WORKERS, force=True)
    champion = load_champion(folder)
    epochs = champion.setup.plan.epochs
    evaluator = ChunkEvaluator(replace(champion.setup, batch=20))
    try:
        fresh, errors = evaluator.fitness_for_seeds(np.tile(champion.genes, (len(FRESH), 1)),
                                                    FRESH, [i % epochs for i in range(len(FRESH))])
    finally:
        evaluator.close()
    assert not errors
    print(f"\n{experiment_name} seed {seed}: {folder}")
    for row in summary.metrics:
        print(f"  gen {row['generation']:>3}  best {row['best']:8.4f}  mean {row['mean']:8.4f}"
              f"  {row['evaluations'] / row['seconds']:6.1f} evals/s")
    print(f"  wall {summary.seconds:.0f} s; champion {summary.champion_fitness:.4f}, on "
          f"{len(FRESH)} fresh episodes/epochs {fresh.mean():.4f} ± {fresh.std():.4f}")
    return summary.metrics, fresh


def test_r3_plastic_network_reaches_the_seeds_corridor_fitness():
    bests, coverage = [], []
    for seed in (0, 1, 2):
        rows, _ = _run("plastic_corridor", seed, None)
        bests.append(max(r["best"] for r in rows))
        # The behaviour, not only Φ: a champion that rocks to and fro against a wall scores
        # 0.4 and visits 2–3 of the corridor's cells (docs/results/README.md, R3).
        behaviour = assess_run(ROOT / f"plastic_corridor-seed{seed}").behaviour
        assert behaviour is not None
        coverage.append(float(np.mean(behaviour.cells / behaviour.cells_total)))
        print(f"  champion on 20 fresh pybullet episodes: coverage {coverage[-1]:.2f}, "
              f"winding {np.mean(np.abs(behaviour.winding)):.2f} turns")
    print(f"\nR3: best ever {np.mean(bests):.3f} ± {np.std(bests):.3f} "
          "(the evolution-and-learning chapter: 0.23 ± 0.09)")
    assert min(bests) >= 0.14
    assert min(coverage) >= 0.2  # it travels the corridor (a rocker covers 0.03–0.10)


def test_r5_ctrnn_on_a_line_remembers_the_reward():
    runs, generations = _budget("R5", 10, 100)
    scores, verdicts = [], []
    for seed in range(runs):
        _, fresh = _run("ctrnn_line", seed, generations)
        scores.append(fresh.mean())
        left, right = R5.side_scores(ROOT / f"ctrnn_line-seed{seed}", 10, "pybullet")
        verdicts.append(R5.verdict(left.mean(), right.mean()))
        print(f"  left-first {left.mean():.3f}, right-first {right.mean():.3f}: {verdicts[-1]}")
    print(f"\nR5: champions on fresh epochs {np.round(scores, 3).tolist()} "
          f"({runs} runs × {generations} generations); "
          + ", ".join(f"{verdicts.count(k)} {k}" for k in ("memory", "clock", "neither")))
    # the paper's evolved robot remembers where the reward was (fig. 6); most champions must
    assert verdicts.count("memory") >= 0.5 * runs


def test_r6_ctrnn_t_maze_reaches_twenty():
    runs, generations = _budget("R6", 1, 10)
    solved = []
    for seed in range(runs):
        rows, _ = _run("ctrnn_tmaze", seed, generations)
        solved.append(max(r["best"] for r in rows) >= 20)
    print(f"\nR6: {sum(solved)} of {runs} runs reach 20 ({generations} generations)")
    assert sum(solved) >= 0.6 * runs
