"""Each stage's optimiser, in genome space, picked by ``evolution.optimiser``.

The name is looked up in :data:`evosub.evolution.OPTIMISERS`; what the class is decides how a
run builds it: a :class:`~evosub.evolution.GeneticAlgorithm` (or subclass) works on the stage's
genomes directly, and a later stage's GA starts from the previous stage's champion or final
population, the new genes random; an :class:`~evosub.evolution.ESP` (or subclass) evolves the
ESP modules' networks, which :mod:`evosub.run.esp` writes into genomes.

Seeds: each stage's optimiser and its new random genes draw from
``SeedSequence([run_seed, 2**32 - 1, stage])``, apart from every episode seed.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from evosub.evolution import ESP, OPTIMISERS, GeneticAlgorithm
from evosub.genomes import extend_population
from evosub.run.esp import make_esp
from evosub.run.genome_map import GenomeMap
from evosub.spec.experiment import Experiment

STAGE_TAG = 2**32 - 1


class Optimiser(Protocol):
    """What a run needs of its optimiser (ask/tell, its best, its state)."""

    @property
    def generation(self) -> int: ...

    @property
    def champion(self) -> Any: ...

    def ask(self) -> np.ndarray: ...

    def tell(self, fitness: np.ndarray, info: Any = None) -> Any: ...

    def state_dict(self) -> dict[str, Any]: ...

    def load_state_dict(self, state: Any) -> None: ...


def make_ga(
    cls: type[GeneticAlgorithm],
    experiment: Experiment,
    gmap: GenomeMap,
    stage: int,
    previous: Optimiser | None,
    seeds: tuple[np.random.SeedSequence, np.random.SeedSequence],
) -> Optimiser:
    """The GA of ``stage``; a later stage starts from the previous stage's GA."""
    spec = experiment.spec
    ev = spec.evolution
    ga_seed, genes_seed = seeds
    initial = None
    if isinstance(previous, GeneticAlgorithm):
        champion = previous.champion
        if spec.stages[stage].start == "champion" and champion is not None:
            old = champion.genes
        else:
            old = previous.population
        initial = extend_population(
            previous.layout, gmap.layout, old, np.random.default_rng(genes_seed), n=ev.population
        )
    return cls(
        gmap.layout,
        ev.population,
        np.random.default_rng(ga_seed),
        selection=ev.selection,
        selection_params=ev.selection_params,
        elitism=ev.elitism,
        crossover=ev.crossover,
        crossover_prob=ev.crossover_prob,
        crossover_params=ev.crossover_params,
        mutations=list(ev.mutations or ()),
        initial_population=initial,
    )


def make_optimiser(
    experiment: Experiment, gmap: GenomeMap, stage: int, previous: Optimiser | None
) -> Optimiser:
    """The optimiser of ``stage`` (``evolution.optimiser``), seeded for that stage."""
    ev = experiment.spec.evolution
    ga_seed, genes_seed = np.random.SeedSequence([ev.seed, STAGE_TAG, stage]).spawn(2)
    cls = OPTIMISERS.resolve(ev.optimiser)
    if issubclass(cls, ESP):
        spec = experiment.spec
        return make_esp(spec.architecture, ev.esp, gmap, experiment.source, ga_seed, cls)
    if issubclass(cls, GeneticAlgorithm):
        return make_ga(cls, experiment, gmap, stage, previous, (ga_seed, genes_seed))
    raise TypeError(f"optimiser {ev.optimiser!r}: a run builds a GA or an ESP, not {cls}")
