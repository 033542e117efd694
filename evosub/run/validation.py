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
        scores, errors = score_many([self], [genes], evaluator)
        return scores[0], errors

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
        results, errors = validate_many([self], [genes], [fitness], [generation], [best])
        return (*results[0], errors)

    def close(self) -> None:
        self._evaluator.close()
        if self._training is not None:
            self._training.close()


def score_many(validators: list[Validator], genes: list[np.ndarray],
               evaluator: ChunkEvaluator | None = None) -> tuple[list[np.ndarray], list[str]]:
    """Validation scores of each validator's genomes, all in one batch per world (runs in
    lockstep, :mod:`evosub.run.lockstep`: each validator is one run's, with its run seed's
    episodes; their setups are the same otherwise). ``evaluator`` defaults to the first
    validator's (the validation engine's)."""
    first = validators[0]
    rows = len(first._entropy)
    repeated = np.repeat(np.concatenate([np.asarray(g, dtype=np.float64) for g in genes]),
                         rows, axis=0)
    epochs = [e for v, g in zip(validators, genes, strict=True) for _ in range(len(g))
              for e in v._epochs]
    parts, errors = [], []
    # every training world (under ``random`` too: a champion is judged on all of them)
    for world in range(len(first.setup.training_worlds)):
        seeds = [np.random.SeedSequence(e) for v, g in zip(validators, genes, strict=True)
                 for _ in range(len(g)) for e in v._entropy]
        raw, more = (evaluator or first._evaluator).fitness_for_seeds(
            repeated, seeds, epochs, world=world)
        parts.append(raw.reshape(-1, 1, rows))
        errors += more
    raw = np.concatenate(parts, axis=1)
    sizes = np.cumsum([len(g) for g in genes])[:-1]
    return [aggregate_fitness(piece, environments=first.setup.world_reduction(),
                              trials=first.aggregate)
            for piece in np.split(raw, sizes)], errors


def validate_many(
    validators: list[Validator], genes: list[np.ndarray], fitness: list[np.ndarray],
    generations: list[int], bests: list[ValidatedChampion | None],
) -> tuple[list[tuple[dict[str, float], ValidatedChampion | None]], list[str]]:
    """:meth:`Validator.validate` for several runs' generations at once (one batch per world
    and engine); ``(metrics, best)`` of each, and the errors of all."""
    first = validators[0]
    ranked = [np.where(np.isfinite(f), f, -np.inf) for f in fitness]
    tops = [np.argsort(-r, kind="stable")[: v.spec.top]
            for v, r in zip(validators, ranked, strict=True)]
    chosen = [g[t] for g, t in zip(genes, tops, strict=True)]
    scores, errors = score_many(validators, chosen)
    if first._training is None:
        references = [r[t] for r, t in zip(ranked, tops, strict=True)]
    else:
        references, more = score_many(validators, chosen, first._training)
        errors += more
    out = []
    for k, (top, score, reference) in enumerate(zip(tops, scores, references, strict=True)):
        finite = np.isfinite(score) & np.isfinite(reference)
        gap = float(np.mean(reference[finite] - score[finite])) if finite.any() else np.nan
        metrics = {"validation": float(score[0]), "transfer_gap": gap}
        candidates = np.where(np.isfinite(score), score, -np.inf)
        j = int(np.argmax(candidates))
        best = bests[k]
        if np.isfinite(candidates[j]) and (best is None or candidates[j] > best.validation):
            best = ValidatedChampion(genes[k][top[j]].copy(), float(candidates[j]),
                                     float(ranked[k][top[j]]), generations[k])
        out.append((metrics, best))
    return out, errors
