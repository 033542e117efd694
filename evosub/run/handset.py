"""An experiment's hand-set architecture as a genome, scored like a champion.

Why: before evolving anything, a reproduction must show that the world rewards the behaviour
the paper shows — that a hand-set explore-and-return robot beats one that camps at the charger
and one that never recharges (issue 11). The hand-set genes are encoded exactly as evolution
would encode them (the nearest genome), so what is measured is a genome evolution could find,
and it is scored by the same evaluator, task and behaviour meter as ``evosub assess``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from evosub.run.evaluate import ChunkEvaluator
from evosub.run.genome_map import hand_set_genes
from evosub.run.setup import EvalSetup, stage_setup
from evosub.spec.experiment import Experiment, ExperimentSpec, check_experiment, experiment_path
from evosub.spec.overrides import load_with_overrides
from evosub.worlds.behaviour import Behaviour


@dataclass(frozen=True, eq=False)
class HandSetScore:
    """Fitness ``(episodes,)`` and behaviour of a hand-set architecture on seeded episodes."""

    fitness: np.ndarray
    behaviour: Behaviour | None
    seeds: tuple[int, ...]


def load_hand_set(path: str | Path, overrides: Sequence[str] = ()) -> Experiment:
    """Read an experiment with ``--set``-style overrides (``KEY.PATH=VALUE``) applied."""
    file = experiment_path(path)
    spec, source = load_with_overrides(ExperimentSpec, file, list(overrides))
    return check_experiment(spec, source, file)


def hand_set_genome(setup: EvalSetup) -> np.ndarray:
    """The genome ``(L,)`` nearest the stage's hand-set activation genes and present links."""
    controller = setup.controller()
    params = {m.name: np.asarray(m.network.params[0]) for m in controller.modules}
    genes = hand_set_genes(setup.gmap, setup.architecture, params)
    return np.asarray(genes, dtype=np.float64).reshape(setup.gmap.layout.size)


def score_hand_set(
    experiment: Experiment,
    episodes: int,
    engine: str | None = None,
    first_seed: int = 1000,
    stage: int = 0,
) -> HandSetScore:
    """Play stage ``stage``'s hand-set architecture on episodes seeded ``first_seed …``, all in
    one world batch, epoch ``i mod epochs`` for episode ``i`` (as ``evosub assess`` does)."""
    setup = stage_setup(experiment, stage, trials=1, batch=episodes)
    if engine is not None:
        setup = replace(setup, engine=engine)
    seeds = tuple(range(first_seed, first_seed + episodes))
    epochs = [i % setup.plan.epochs for i in range(episodes)]
    evaluator = ChunkEvaluator(setup)
    try:
        genes = np.tile(hand_set_genome(setup), (episodes, 1))
        fitness, behaviour = evaluator.assess(genes, list(seeds), epochs)
    finally:
        evaluator.close()
    return HandSetScore(fitness, behaviour, seeds)
