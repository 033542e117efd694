"""A generational genetic algorithm as an ask/tell object.

Ask/tell (as in pyribs and evosax) keeps evaluation outside the optimiser: the caller asks for a
population, evaluates it however it likes (in process, a pool, Ray), and tells the fitness back.
The GA holds its own ``numpy.random.Generator`` and never touches the global RNG, and its whole
state — population, generation, pending ask, RNG state, champion — is exported as JSON-able values
plus numpy arrays, so a run resumed from a checkpoint is bit-identical to one never stopped.

One generation (in ``tell``): non-finite fitness is recorded as the worst and excluded from
selection; the ``elitism`` best are copied unchanged; the remaining places are filled by selected
parents, shuffled, paired for crossover, then mutated. Frozen genes are never changed: every
operator honours the layout's mask.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from evosub.genomes import GenomeLayout

from .base import AskTellOptimiser
from .rng import SeedLike
from .selection import Selection, make_selection
from .stats import SanitisedFitness
from .variation import check_crossover, check_mutations, default_mutations, vary

#: Version of the dict written by :meth:`GeneticAlgorithm.state_dict`.
STATE_SCHEMA_VERSION = 1
STATE_KIND = "evosub.GeneticAlgorithm"


class GeneticAlgorithm(AskTellOptimiser):
    """Generational GA, maximising fitness, driven by ``ask()`` / ``tell(fitness)``.

    Defaults follow the CTRNN paper §3 (truncation: best 20 make 5 copies; elitism 1; single-point
    crossover with probability 0.04; bit mutation 0.02 per bit), with Gaussian mutation (rate 0.1,
    sigma 0.1 of the range) added for real genes when ``mutations`` is not given.

    Order, best ever (:class:`~evosub.evolution.base.BestEver`), non-finite fitness and the
    common state are :class:`~evosub.evolution.base.AskTellOptimiser`'s.

    Args:
        layout: The genome layout; its mask decides which genes may vary.
        population_size: Individuals per generation.
        rng: A Generator (the GA takes it over), a SeedSequence or an int seed.
        selection: A name in ``SELECTIONS`` or a callable ``(fitness, n, rng) -> indices``.
        selection_params: Keyword parameters of a named scheme, e.g. ``{"k": 20, "copies": 5}``.
        elitism: How many of the best are copied unchanged into the next generation.
        crossover: A name in ``CROSSOVERS`` or ``None`` for no crossover.
        crossover_prob: Probability that a pair of parents is crossed.
        crossover_params: Extra operator parameters (``k`` for multipoint, ``swap_prob``).
        mutations: Applied in order, e.g. ``[{"kind": "bit_flip", "rate": 0.02}]``.
        initial_population: ``(population_size, layout.size)`` to start from, e.g. a previous
            stage's population carried over with ``extend_population``; random if omitted.
    """

    STATE_KIND = STATE_KIND
    STATE_LABEL = "GA"
    STATE_SCHEMA_VERSION = STATE_SCHEMA_VERSION

    def __init__(
        self,
        layout: GenomeLayout,
        population_size: int,
        rng: SeedLike,
        *,
        selection: str | Selection = "truncation",
        selection_params: Mapping[str, Any] | None = None,
        elitism: int = 1,
        crossover: str | None = "single_point",
        crossover_prob: float = 0.04,
        crossover_params: Mapping[str, Any] | None = None,
        mutations: Sequence[Mapping[str, Any]] | None = None,
        initial_population: np.ndarray | None = None,
    ) -> None:
        if not isinstance(layout, GenomeLayout):
            raise TypeError(f"layout must be a GenomeLayout, got {type(layout).__name__}")
        if isinstance(population_size, bool) or int(population_size) != population_size:
            raise ValueError(f"population_size must be an int, got {population_size!r}")
        if population_size < 1:
            raise ValueError(f"population_size must be >= 1, got {population_size}")
        if not 0 <= int(elitism) <= int(population_size):
            raise ValueError(f"elitism must be in [0, population_size], got {elitism}")
        self.layout = layout
        self.population_size = int(population_size)
        self.elitism = int(elitism)
        self.crossover = crossover
        self.crossover_prob, self.crossover_params = check_crossover(
            crossover, crossover_prob, crossover_params
        )
        self.mutations = check_mutations(
            default_mutations(layout) if mutations is None else mutations
        )
        if callable(selection):
            self._selection_name: str | None = None
            self.selection_params: dict[str, Any] = dict(selection_params or {})
            self._select: Selection = selection
        else:
            self._selection_name = selection
            self.selection_params = dict(selection_params or {})
            self._select = make_selection(selection, self.selection_params)
        super().__init__(rng)
        if initial_population is None:
            self._population = layout.random(self.rng, self.population_size)
        else:
            self._population = self._checked_population(initial_population)

    # ------------------------------------------------------------------------ ask / tell

    @property
    def n_asked(self) -> int:
        """Individuals per generation."""
        return self.population_size

    @property
    def population(self) -> np.ndarray:
        """A copy of the current population (the one ``ask`` returns or returned)."""
        return self._population.copy()

    def _ask(self) -> np.ndarray:
        return self._population.copy()

    def _genes_of(self, index: int) -> np.ndarray:
        return self._population[index].copy()

    def _learn(self, fitness: SanitisedFitness, info: Any) -> None:
        """One generation: elites, selection among the finite, crossover, mutation."""
        del info
        self._population = self._breed(fitness.values, fitness.finite)

    def _breed(self, values: np.ndarray, finite: np.ndarray) -> np.ndarray:
        size = self.population_size
        if finite.any():
            cand = np.flatnonzero(finite)
            n_elite = min(self.elitism, cand.size)
        else:  # every evaluation failed: no information, so all are equally (un)fit
            cand = np.arange(size)
            n_elite = 0
        cand_f = values[cand]
        elites = cand[np.argsort(-cand_f, kind="stable")[:n_elite]]
        n_off = size - n_elite
        chosen = np.asarray(self._select(cand_f, n_off, self.rng), dtype=np.int64)
        if chosen.shape != (n_off,):
            raise RuntimeError(f"selection returned shape {chosen.shape}, expected ({n_off},)")
        parents = self.rng.permutation(cand[chosen])
        offspring = vary(
            self._population[parents],
            self.layout,
            self.rng,
            crossover=self.crossover,
            crossover_prob=self.crossover_prob,
            crossover_params=self.crossover_params,
            mutations=self.mutations,
        )
        return np.concatenate([self._population[elites], offspring], axis=0)

    # ------------------------------------------------------------------------ state

    def config(self) -> dict[str, Any]:
        """The constructor settings as JSON-able values (the selection name is None if custom)."""
        return {
            "layout": self.layout.to_dict(),
            "population_size": self.population_size,
            "selection": self._selection_name,
            "selection_params": dict(self.selection_params),
            "elitism": self.elitism,
            "crossover": self.crossover,
            "crossover_prob": self.crossover_prob,
            "crossover_params": dict(self.crossover_params),
            "mutations": [dict(m) for m in self.mutations],
        }

    def _config_keys_to_compare(self) -> list[str]:
        # A custom selection callable has no name to compare: the caller vouches for it.
        keys = list(self.config())
        return [k for k in keys if not (k == "selection" and self._selection_name is None)]

    def _state_values(self) -> dict[str, Any]:
        return {}

    def _state_arrays(self) -> dict[str, np.ndarray]:
        return {"population": self._population.copy()}

    def _checked_best_genes(self, genes: Any) -> np.ndarray:
        checked = self.layout.validate(np.asarray(genes), "champion genes")
        if checked.shape != (self.layout.size,):
            raise ValueError(f"champion genes have shape {checked.shape}")
        return np.array(checked, dtype=np.float64, copy=True)

    def _load_state(self, state: Mapping[str, Any], arrays: Mapping[str, Any]) -> None:
        self._population = self._checked_population(arrays["population"], "saved population")

    @classmethod
    def check_state(cls, state: Any) -> None:
        """As the base, and the population must be there."""
        super().check_state(state)
        if "population" not in state["arrays"]:
            raise ValueError("GA state: 'arrays' needs 'population' and 'champion_genes'")

    @classmethod
    def from_state_dict(
        cls, state: Mapping[str, Any], selection: Selection | None = None
    ) -> GeneticAlgorithm:
        """Build a GA from a :meth:`state_dict` alone.

        Args:
            state: The saved state.
            selection: Required only when the state was saved with a custom selection callable.
        """
        cls.check_state(state)
        cfg = state["config"]
        missing = {
            "layout", "population_size", "selection", "selection_params", "elitism", "crossover",
            "crossover_prob", "crossover_params", "mutations",
        } - set(cfg)
        if missing:
            raise ValueError(f"GA state config: missing key(s) {sorted(missing)}")
        chosen: str | Selection | None = cfg["selection"]
        if chosen is None:
            if selection is None:
                raise ValueError("the state used a custom selection callable; pass selection=")
            chosen = selection
        ga = cls(
            GenomeLayout.from_dict(cfg["layout"]),
            cfg["population_size"],
            0,  # replaced by the saved RNG state below
            selection=chosen,
            selection_params=cfg["selection_params"],
            elitism=cfg["elitism"],
            crossover=cfg["crossover"],
            crossover_prob=cfg["crossover_prob"],
            crossover_params=cfg["crossover_params"],
            mutations=cfg["mutations"],
            initial_population=np.asarray(state["arrays"]["population"]),
        )
        ga.load_state_dict(state)
        return ga

    def _checked_population(
        self, population: np.ndarray, what: str = "initial population"
    ) -> np.ndarray:
        pop = np.array(population, dtype=np.float64, copy=True)
        if pop.shape != (self.population_size, self.layout.size):
            raise ValueError(
                f"{what} must have shape ({self.population_size}, {self.layout.size}), "
                f"got {pop.shape}"
            )
        return self.layout.validate(pop, what=what)
