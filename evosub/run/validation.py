"""Re-scoring each generation's best on fixed episodes (``evolution.validation``).

Training fitness is one evaluation on the generation's own episodes: a lucky draw can top a
generation (the CTRNN paper's "clock" champions do). The :class:`Validator` evaluates the
generation's
best ``top`` again on ``episodes`` fixed validation episodes — seeded by
``SeedSequence([run_seed, VALIDATION_TAG, stage, row])``, so every generation meets the same
ones and none of them is a training episode — on the validation engine, in the calling process
(a few dozen episodes a generation). :class:`ValidatedChampion` keeps the best by that score;
it is what the run writes as its champion.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from evosub.evolution import aggregate_fitness
from evosub.run.evaluate import ChunkEvaluator
from evosub.run.setup import EvalSetup
from evosub.spec.evolution import ValidationSpec

VALIDATION_TAG = 2**32 - 2


@dataclass
class ValidatedChampion:
    """The best individual of a stage by validation score."""

    genes: np.ndarray
    validation: float
    fitness: float  # its training fitness in the generation it was found
    generation: int

    def to_state(self) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
        """JSON fields and arrays for a checkpoint."""
        meta = {"validation": self.validation, "fitness": self.fitness,
                "generation": self.generation}
        return meta, {"validated/genes": self.genes.copy()}

    @classmethod
    def from_state(cls, meta: dict[str, Any], arrays: dict[str, np.ndarray]) -> ValidatedChampion:
        return cls(np.asarray(arrays["validated/genes"], dtype=np.float64),
                   float(meta["validation"]), float(meta["fitness"]), int(meta["generation"]))


class Validator:
    """Scores genomes on a stage's fixed validation episodes."""

    def __init__(self, setup: EvalSetup, spec: ValidationSpec, aggregate: str, stage: int) -> None:
        self.spec = spec
        self.aggregate = aggregate
        self.setup = replace(setup, engine=spec.engine or setup.engine, trials=spec.episodes)
        rows = self.setup.episodes_per_genome
        epochs = self.setup.plan.epochs
        # entropy, not SeedSequence objects: spawning children from a SeedSequence changes it,
        # so every episode gets a fresh one (as every training episode does)
        self._entropy = [[setup.run_seed, VALIDATION_TAG, stage, r] for r in range(rows)]
        self._epochs = [r % epochs for r in range(rows)]
        self._evaluator = ChunkEvaluator(self.setup)
        # the same episodes on the training engine, when it is another: the transfer gap
        self._training = (
            None if self.setup.engine == setup.engine
            else ChunkEvaluator(replace(self.setup, engine=setup.engine))
        )

    def score(self, genes: np.ndarray, evaluator: ChunkEvaluator | None = None
              ) -> tuple[np.ndarray, list[str]]:
        """``(K,)`` validation scores of genomes ``(K, L)`` and any evaluation errors."""
        k, rows = genes.shape[0], len(self._entropy)
        repeated = np.repeat(np.asarray(genes, dtype=np.float64), rows, axis=0)
        parts, errors = [], []
        # every training world (under ``random`` too: a champion is judged on all of them)
        for world in range(len(self.setup.training_worlds)):
            seeds = [np.random.SeedSequence(e) for _ in range(k) for e in self._entropy]
            raw, more = (evaluator or self._evaluator).fitness_for_seeds(
                repeated, seeds, self._epochs * k, world=world)
            parts.append(raw.reshape(k, 1, rows))
            errors += more
        fitness = aggregate_fitness(np.concatenate(parts, axis=1),
                                    environments=self.setup.world_reduction(),
                                    trials=self.aggregate)
        return fitness, errors

    def validate(
        self, genes: np.ndarray, fitness: np.ndarray, generation: int,
        best: ValidatedChampion | None,
    ) -> tuple[dict[str, float], ValidatedChampion | None, list[str]]:
        """Score the generation's ``top`` by ``fitness``; the metrics and the new best.

        Returns ``({"validation": score of the generation's best, "transfer_gap": the mean over
        the top of their score on the training engine minus their score on the validation
        engine, the same validation episodes on both (training fitness minus validation score
        when the engines are the same: what luck gave them)}, the best so far, errors)``.
        """
        ranked = np.where(np.isfinite(fitness), fitness, -np.inf)
        top = np.argsort(-ranked, kind="stable")[: self.spec.top]
        scores, errors = self.score(genes[top])
        if self._training is None:
            reference = ranked[top]
        else:
            reference, more = self.score(genes[top], self._training)
            errors += more
        finite = np.isfinite(scores) & np.isfinite(reference)
        gap = float(np.mean(reference[finite] - scores[finite])) if finite.any() else np.nan
        metrics = {"validation": float(scores[0]), "transfer_gap": gap}
        candidates = np.where(np.isfinite(scores), scores, -np.inf)
        j = int(np.argmax(candidates))
        if np.isfinite(candidates[j]) and (best is None or candidates[j] > best.validation):
            best = ValidatedChampion(genes[top[j]].copy(), float(candidates[j]),
                                     float(ranked[top[j]]), generation)
        return metrics, best, errors

    def close(self) -> None:
        self._evaluator.close()
        if self._training is not None:
            self._training.close()
