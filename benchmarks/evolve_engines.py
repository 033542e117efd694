"""End to end: evaluations per second of one generation of an experiment, on each engine.

What ``evosub evolve`` spends its time on — the whole controller (modules, arbitration), the
task and the world — for the same genomes, seeds and episodes on the pybullet and the kinematic
engine, side by side in one process, one core. Usage::

    python benchmarks/evolve_engines.py [EXPERIMENT ...] [--generations N]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from evosub.commands.runs import prepare_experiment
from evosub.run.evaluate import Chunk, ChunkEvaluator, ChunkResult
from evosub.run.optimisers import make_optimiser
from evosub.run.setup import stage_setup


def rate(name: str, engine: str, generations: int) -> tuple[float, float]:
    """``(evaluations/s, robot control steps/s)`` over ``generations`` after a warm-up one."""
    batch = 1000 if engine == "kinematic" else 40  # what each engine's memory allows
    experiment = prepare_experiment(name, [f"episode.engine={engine}", f"evolution.batch={batch}"])
    setup = stage_setup(experiment, 0)
    genes = make_optimiser(experiment, setup.gmap, 0, None).ask()
    evaluator = ChunkEvaluator(setup)
    try:
        _checked(evaluator.evaluate(Chunk(0, np.arange(len(genes)), genes)))  # compile, build
        start = time.process_time()
        results = [evaluator.evaluate(Chunk(1 + g, np.arange(len(genes)), genes))
                   for g in range(generations)]
        seconds = time.process_time() - start
        for result in results:
            _checked(result)
    finally:
        evaluator.close()
    evaluations = generations * len(genes) * setup.episodes_per_genome
    return evaluations / seconds, evaluations * setup.plan.steps / seconds


def _checked(result: ChunkResult) -> None:
    """A failed evaluation is NaN and fast: a rate measured over failures would be nonsense
    (an editable install that predates a new package once gave "261x"), so stop instead."""
    if result.errors or not np.isfinite(result.fitness).all():
        raise SystemExit("evolve_engines: an evaluation failed, no rate measured:\n"
                         + (result.errors[0] if result.errors else "non-finite fitness"))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("experiments", nargs="*", default=["recharge"])
    parser.add_argument("--generations", type=int, default=2)
    args = parser.parse_args(argv)
    print("evosub bench: one generation of an experiment on each engine (CPU time, one core)")
    for name in args.experiments:
        fast, fast_steps = rate(name, "kinematic", args.generations)
        slow, slow_steps = rate(name, "pybullet", max(1, args.generations // 2))
        print(f"  {name:10s} kinematic {fast:8.1f} evals/s ({fast_steps:9.0f} steps/s)   "
              f"pybullet {slow:6.1f} evals/s ({slow_steps:7.0f} steps/s)   "
              f"ratio {fast / slow:5.1f}x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
