"""Co-evolution's pure parts: the hall of fame, who meets whom, and the relative-performance index.

The evolution-and-learning chapter's §1.4 co-evolves a predator and a prey population: "each
individual was tested against the best competitors of the ten previous generations". This module
holds what that sentence needs and nothing that steps a world (numpy only, like the rest of
:mod:`evosub.evolution`):

- :class:`HallOfFame` keeps every generation's champion of one population (the CIAO plot plays
  each against the other population's) and offers the last ``n`` as opponents;
- :func:`opponents` says which genomes of the other population a generation meets
  (``hall_of_fame``, ``sample`` or ``all``), with the choices the paper leaves open spelled out
  (docs/coevolution.md);
- :func:`relative_performance` is the paper's index r_i^c.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

OPPONENT_MODES = ("hall_of_fame", "sample", "all")


class HallOfFame:
    """Every generation's champion of one population, oldest first; the last ``n`` compete.

    Keeping the whole history (a few hundred genes a generation) costs little and is what a
    master tournament plays; :meth:`members` is the hall of fame proper.
    """

    def __init__(self, n: int, length: int) -> None:
        if n < 1:
            raise ValueError(f"a hall of fame holds n >= 1 champions, got {n}")
        self.n = int(n)
        self.genes = np.zeros((0, int(length)), dtype=np.float64)
        self.fitness = np.zeros(0, dtype=np.float64)
        self.generations = np.zeros(0, dtype=np.int64)

    def __len__(self) -> int:
        return int(self.fitness.size)

    def add(self, genes: np.ndarray, fitness: float, generation: int) -> None:
        """Record ``generation``'s champion (generations must come in order)."""
        genes = np.asarray(genes, dtype=np.float64).reshape(1, -1)
        if genes.shape[1] != self.genes.shape[1]:
            raise ValueError(f"champion of {genes.shape[1]} genes, hall of {self.genes.shape[1]}")
        if len(self) and generation <= int(self.generations[-1]):
            raise ValueError(f"generation {generation} after {int(self.generations[-1])}")
        self.genes = np.concatenate([self.genes, genes])
        self.fitness = np.append(self.fitness, float(fitness))
        self.generations = np.append(self.generations, np.int64(generation))

    def members(self) -> np.ndarray:
        """``(k, L)``: the champions of the last ``n`` generations recorded (k <= n)."""
        return self.genes[-self.n:]

    def state(self) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
        """JSON-able values and float/int arrays for a checkpoint (no pickle)."""
        return {"n": self.n}, {"genes": self.genes.copy(), "fitness": self.fitness.copy(),
                               "generations": self.generations.copy()}

    @classmethod
    def from_state(cls, values: Mapping[str, Any], arrays: Mapping[str, np.ndarray]) -> HallOfFame:
        genes = np.asarray(arrays["genes"], dtype=np.float64)
        hof = cls(int(values["n"]), genes.shape[1])
        fitness = np.asarray(arrays["fitness"], dtype=np.float64)
        generations = np.asarray(arrays["generations"], dtype=np.int64)
        if not (genes.ndim == 2 and fitness.shape == generations.shape == (genes.shape[0],)):
            raise ValueError("hall of fame arrays disagree in length")
        hof.genes, hof.fitness, hof.generations = genes, fitness, generations
        return hof


def opponents(mode: str, n: int, hall: HallOfFame, population: np.ndarray,
              rng: np.random.Generator) -> np.ndarray:
    """``(k, L)`` genomes of the other population that each individual meets this generation.

    - ``hall_of_fame``: the champions of the last ``n`` generations. With fewer than ``n``
      recorded (generations 1 … n−1) the ones there are are cycled to make ``n`` opponents, so
      every generation plays the same number of tournaments; in generation 0, with no champion
      yet, ``n`` members of the other's random initial population (drawn without replacement
      when there are enough).
    - ``sample``: ``n`` members of the other population's current generation, without
      replacement.
    - ``all``: the other population's whole current generation (``n`` is not used).

    Every individual of a role meets the same opponents (the hall of fame is one list; a sample
    is drawn once per generation and role), so their fitness compares like with like.
    """
    if mode not in OPPONENT_MODES:
        raise ValueError(f"unknown opponents {mode!r} (expected one of {OPPONENT_MODES})")
    population = np.asarray(population, dtype=np.float64)
    if mode == "all":
        return population.copy()
    if mode == "hall_of_fame" and len(hall):
        members = hall.members()
        return members[np.arange(n) % len(members)]
    pick = rng.choice(len(population), size=n, replace=n > len(population))
    return population[np.sort(pick)] if mode == "hall_of_fame" else population[pick]


def relative_performance(first: np.ndarray, second: np.ndarray) -> float:
    """The §1.4 index r_i^c of one run: generations where ``first``'s fitness exceeds
    ``second``'s minus those where it is lower, scaled to [−100, 100].

    "−100 means that the prey always outperformed the predators, 0 means that both species
    were equally better or worse than the competitors, and 100 means that the predators always
    outperformed the prey": ties count for neither. The paper's runs last 100 generations, where
    the index is the plain count; other lengths are scaled by 100 / generations.
    """
    a, b = np.asarray(first, dtype=np.float64), np.asarray(second, dtype=np.float64)
    if a.shape != b.shape or a.ndim != 1 or a.size == 0:
        raise ValueError(f"expected two equal 1-D fitness histories, got {a.shape} and {b.shape}")
    return float(100.0 * (np.count_nonzero(a > b) - np.count_nonzero(a < b)) / a.size)
