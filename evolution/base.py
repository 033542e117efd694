"""The ask/tell optimiser base: call order, best-ever, non-finite fitness and state, in one place.

In the style of pyribs and evosax, an optimiser hands out genomes with ``ask()`` and learns their
fitness with ``tell(fitness, info)``; evaluation happens outside, however the caller likes. What
every optimiser shares lives here, so a new one only says how it proposes (``_ask``), how it
learns (``_learn``) and what else its state holds:

* the order — ``ask`` twice, or ``tell`` without an ``ask``, raises :class:`RuntimeError`;
* the told fitness — checked for shape, non-finite values replaced by the worst fitness of the
  generation, counted and logged (:func:`~evosub.evolution.stats.sanitise_fitness`) before any
  subclass sees them, so a failed evaluation never reaches selection (docs/architecture.md, "Files
  and reliability");
* the best individual ever told, :class:`BestEver` (not :class:`evosub.champion.Champion`,
  which is a run folder's champion with its experiment and controller);
* ``state_dict()`` / ``load_state_dict()`` — JSON-able values plus float64 arrays for an NPZ
  file, never a pickle, including the RNG state, so a resumed run is bit-identical.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from .rng import SeedLike, make_rng, rng_from_state, rng_state
from .stats import GenerationStats, SanitisedFitness, sanitise_fitness, summarise

#: Keys every optimiser state has (subclasses add their own).
STATE_KEYS = frozenset({
    "schema_version", "kind", "config", "generation", "pending", "total_evaluations",
    "champion_fitness", "rng", "arrays",
})


@dataclass(frozen=True, eq=False)
class BestEver:
    """The best genome an optimiser was ever told about, and its (finite) fitness."""

    genes: np.ndarray
    fitness: float

    def copy(self) -> BestEver:
        """A copy whose genes the caller may change."""
        return BestEver(self.genes.copy(), self.fitness)


class AskTellOptimiser(ABC):
    """Base of the ask/tell optimisers; fitness is maximised.

    Subclasses set ``STATE_KIND`` (the ``kind`` of their state dict), ``STATE_LABEL`` (how
    messages name them) and ``STATE_SCHEMA_VERSION``, and implement :meth:`_ask`,
    :meth:`_learn`, :meth:`_genes_of`, :meth:`config` and the ``_state_*`` hooks.

    Args:
        rng: A Generator (the optimiser takes it over), a SeedSequence or an int seed.
    """

    STATE_KIND: ClassVar[str]
    STATE_LABEL: ClassVar[str]
    STATE_SCHEMA_VERSION: ClassVar[int] = 1

    def __init__(self, rng: SeedLike) -> None:
        self.rng = make_rng(rng)
        self._generation = 0
        self._pending = False
        self._total_evaluations = 0
        self._best: BestEver | None = None

    # ------------------------------------------------------------------------ properties

    @property
    def generation(self) -> int:
        """Generations told so far (the index of the generation the next ``ask`` returns)."""
        return self._generation

    @property
    def pending(self) -> bool:
        """True between an ``ask`` and its ``tell``."""
        return self._pending

    @property
    def total_evaluations(self) -> int:
        """Fitness values told since the start of the run (including resumed history)."""
        return self._total_evaluations

    @property
    def champion(self) -> BestEver | None:
        """Best genes ever told with a finite fitness (first found wins ties), or None."""
        return None if self._best is None else self._best.copy()

    @property
    @abstractmethod
    def n_asked(self) -> int:
        """How many genomes each ``ask`` returns (and each ``tell`` expects)."""

    # ------------------------------------------------------------------------ ask / tell

    def ask(self) -> np.ndarray:
        """The genomes to evaluate next, ``(n_asked, genome length)``.

        Raises:
            RuntimeError: if the previous ask has not been told yet.
        """
        if self._pending:
            raise RuntimeError(
                f"ask() called twice without tell(): generation {self._generation} is still "
                "waiting for its fitness"
            )
        genomes = self._ask()
        self._pending = True
        return genomes

    def tell(self, fitness: np.ndarray | Sequence[float], info: Any = None) -> GenerationStats:
        """Report the fitness of the asked genomes and move on to the next generation.

        Args:
            fitness: ``(n_asked,)`` values, higher is better; NaN/inf mark failures.
            info: Optional evaluation details, passed to :meth:`_learn`; the stock optimisers
                ignore them (the argument exists so every optimiser shares one signature).

        Returns:
            The statistics of the generation just evaluated.

        Raises:
            RuntimeError: if there was no ``ask`` to answer.
            ValueError: if ``fitness`` has the wrong shape or is not numeric.
        """
        sane, stats = self._receive(fitness)
        self._learn(sane, info)
        self._advance()
        return stats

    def _receive(
        self, fitness: np.ndarray | Sequence[float]
    ) -> tuple[SanitisedFitness, GenerationStats]:
        """Check and sanitise told fitness, count it and update the best ever: the one place.

        Subclasses that learn in two phases (ESP in a group) call this, then :meth:`_advance`.
        """
        if not self._pending:
            raise RuntimeError("tell() called before ask(): there is no population to score")
        try:
            f = np.asarray(fitness, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"fitness must be numeric: {exc}") from None
        if f.shape != (self.n_asked,):
            raise ValueError(f"fitness must have shape ({self.n_asked},), got {np.shape(fitness)}")
        sane = sanitise_fitness(f, self._generation)
        self._total_evaluations += f.size
        if sane.finite.any():
            cand = np.flatnonzero(sane.finite)
            best = int(cand[np.argmax(sane.values[cand])])
            best_f = float(sane.values[best])
            if self._best is None or best_f > self._best.fitness:
                self._best = BestEver(self._genes_of(best), best_f)
        stats = summarise(
            sane, self._generation, self._total_evaluations,
            None if self._best is None else self._best.fitness,
        )
        return sane, stats

    def _advance(self) -> None:
        """Close the generation: the next ``ask`` may come."""
        self._generation += 1
        self._pending = False

    @abstractmethod
    def _ask(self) -> np.ndarray:
        """This generation's genomes (order and RNG draws are the subclass's)."""

    @abstractmethod
    def _learn(self, fitness: SanitisedFitness, info: Any) -> None:
        """Use the sanitised fitness (all finite) to make the next generation."""

    @abstractmethod
    def _genes_of(self, index: int) -> np.ndarray:
        """A copy of the genes of asked genome ``index`` (for the best ever)."""

    # ------------------------------------------------------------------------ state

    @abstractmethod
    def config(self) -> dict[str, Any]:
        """The constructor settings as JSON-able values."""

    def _config_keys_to_compare(self) -> list[str]:
        """The settings a loaded state must agree on (all, unless a subclass vouches)."""
        return list(self.config())

    @abstractmethod
    def _state_values(self) -> dict[str, Any]:
        """The subclass's JSON-able state beyond the common keys."""

    @abstractmethod
    def _state_arrays(self) -> dict[str, np.ndarray]:
        """The subclass's arrays (float64, for an NPZ file)."""

    @abstractmethod
    def _load_state(self, state: Mapping[str, Any], arrays: Mapping[str, Any]) -> None:
        """Check the subclass's part of ``state`` fully, then install it."""

    def _checked_best_genes(self, genes: Any) -> np.ndarray:
        """The saved best-ever genes, checked; subclasses add their own checks."""
        return np.array(genes, dtype=np.float64)

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume bit-identically.

        Returns:
            JSON-able values, except under ``"arrays"``: float64 numpy arrays meant for an NPZ
            file (``allow_pickle=False``). No pickle anywhere.
        """
        best = self._best
        arrays = self._state_arrays()
        arrays["champion_genes"] = (
            np.zeros(0, dtype=np.float64) if best is None else best.genes.copy()
        )
        return {
            "schema_version": self.STATE_SCHEMA_VERSION,
            "kind": self.STATE_KIND,
            "config": self.config(),
            "generation": self._generation,
            "pending": self._pending,
            "total_evaluations": self._total_evaluations,
            "champion_fitness": None if best is None else best.fitness,
            **self._state_values(),
            "rng": rng_state(self.rng),
            "arrays": arrays,
        }

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore a :meth:`state_dict` into this optimiser, whose configuration must match it.

        Nothing changes unless the whole state is good.

        Raises:
            ValueError: naming the other kind, the unknown version, the missing key or the
                first setting that differs.
        """
        self.check_state(state)
        mine, theirs = self.config(), state["config"]
        for key in self._config_keys_to_compare():
            if key not in theirs or theirs[key] != mine[key]:
                raise ValueError(
                    f"{self.STATE_LABEL} state was saved with a different {key!r}: "
                    f"{theirs.get(key)!r} != {mine[key]!r}"
                )
        arrays = state["arrays"]
        fitness = state["champion_fitness"]
        best = None
        if fitness is not None:
            best = BestEver(self._checked_best_genes(arrays["champion_genes"]), float(fitness))
        rng = rng_from_state(state["rng"])
        self._load_state(state, arrays)
        self._generation = int(state["generation"])
        self._pending = bool(state["pending"])
        self._total_evaluations = int(state["total_evaluations"])
        self._best = best
        self.rng = rng

    @classmethod
    def check_state(cls, state: Any) -> None:
        """Reject what is not a state of this class and version, or lacks a key.

        Raises:
            ValueError: saying which.
        """
        label = cls.STATE_LABEL
        if not isinstance(state, Mapping):
            raise ValueError(f"{label} state must be a mapping, got {type(state).__name__}")
        if state.get("kind") != cls.STATE_KIND:
            raise ValueError(f"not a {label} state: kind is {state.get('kind')!r}")
        if state.get("schema_version") != cls.STATE_SCHEMA_VERSION:
            raise ValueError(
                f"unknown {label} state schema_version {state.get('schema_version')!r}; "
                f"this evosub reads {cls.STATE_SCHEMA_VERSION}"
            )
        missing = (STATE_KEYS | cls._extra_state_keys()) - set(state)
        if missing:
            raise ValueError(f"{label} state: missing key(s) {sorted(missing)}")
        if not isinstance(state["config"], Mapping) or not isinstance(state["arrays"], Mapping):
            raise ValueError(f"{label} state: 'config' and 'arrays' must be mappings")
        if "champion_genes" not in state["arrays"]:
            raise ValueError(f"{label} state: 'arrays' needs 'champion_genes'")

    @classmethod
    def _extra_state_keys(cls) -> frozenset[str]:
        """Top-level keys a subclass's state has beyond :data:`STATE_KEYS`."""
        return frozenset()
