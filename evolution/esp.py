"""Enforced Sub-Populations (ESP) as an ask/tell optimiser, as the ESP robots paper describes it.

ESP (Gomez & Miikkulainen 1999; the ESP robots paper) does not evolve whole networks: each hidden
neuron's
chromosome (its input weights, input-bias weight and output weights) evolves in its own
sub-population, and so does the hidden-layer bias unit's chromosome. A network is one member
from every sub-population, in order; its flat parameter vector is the concatenation of the
chromosomes, which is exactly :class:`evosub.behaviours.gen_esp.ESPGenerator`'s parameter order
(pass ``ESPGenerator.esp_segments()`` as ``segment_sizes``).

One generation: ``ask()`` assembles ``population_size × trials`` networks so that every member of
every sub-population takes part in exactly ``trials`` of them (the ESP robots paper: 51 × 10 =
510), each
round pairing members by an independent random permutation per sub-population. ``tell(fitness)``
credits each member with the mean fitness of the networks it was in, then each sub-population
breeds: elitism (1), ``n_pairs`` pairs chosen by normalised roulette (24), single-point crossover
with probability 0.75, per-allele mutation with probability 0.01, weights capped to [−1, 1], and
``outsiders`` (2) new members — perturbed copies of the best (every allele moved a little) or, in
an :class:`~evosub.evolution.esp_group.ESPGroup`, the best members of a partner population.
Initial weights are concentrated near 0: ``sign · Exp(init_scale)`` truncated to the cap.

The seed leaves the mutation's size open; it is ``mutation_noise`` (``"gaussian"`` or
``"cauchy"``, as in Gomez & Miikkulainen's ESP) with scale ``mutation_scale``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .base import AskTellOptimiser
from .rng import SeedLike
from .selection import roulette
from .stats import GenerationStats, SanitisedFitness

STATE_KIND = "evosub.ESP"
STATE_SCHEMA_VERSION = 1


class ESP(AskTellOptimiser):
    """ESP optimiser, maximising fitness, driven by ``ask()`` / ``tell(fitness)``.

    Order, best ever (the best evaluated network), non-finite fitness and the common state are
    :class:`~evosub.evolution.base.AskTellOptimiser`'s.

    Args:
        segment_sizes: Chromosome length per sub-population, in network parameter order.
        population_size: Members per sub-population (the ESP robots paper: 51).
        rng: A Generator (taken over), a SeedSequence or an int seed.
        trials: Networks each member takes part in per generation (the ESP robots paper: 10).
        elitism: Best members copied unchanged (the ESP robots paper: 1).
        crossover_prob: Probability that a breeding pair is crossed at one point (0.75).
        mutation_rate: Per-allele mutation probability (0.01).
        mutation_noise: ``"gaussian"`` or ``"cauchy"`` noise added by a mutation.
        mutation_scale: Its standard deviation / scale.
        outsiders: New members per generation (the ESP robots paper: 2).
        outsider_scale: Standard deviation of the perturbation of the best's alleles.
        init_scale: Scale of the initial weights' exponential magnitude.
        weight_cap: Weights are kept in ``[-weight_cap, weight_cap]`` (the ESP robots paper: 1).
    """

    STATE_KIND = STATE_KIND
    STATE_LABEL = "ESP"
    STATE_SCHEMA_VERSION = STATE_SCHEMA_VERSION

    def __init__(
        self,
        segment_sizes: Sequence[int],
        population_size: int = 51,
        rng: SeedLike = 0,
        *,
        trials: int = 10,
        elitism: int = 1,
        crossover_prob: float = 0.75,
        mutation_rate: float = 0.01,
        mutation_noise: str = "gaussian",
        mutation_scale: float = 0.3,
        outsiders: int = 2,
        outsider_scale: float = 0.05,
        init_scale: float = 0.25,
        weight_cap: float = 1.0,
    ) -> None:
        self.segment_sizes = [int(s) for s in segment_sizes]
        if not self.segment_sizes or min(self.segment_sizes) < 1:
            raise ValueError("ESP needs at least one sub-population, each chromosome >= 1 gene")
        self.population_size = int(population_size)
        self.trials = int(trials)
        self.elitism = int(elitism)
        self.outsiders = int(outsiders)
        if self.trials < 1 or self.population_size < 2:
            raise ValueError("ESP needs trials >= 1 and population_size >= 2")
        if not 0 <= self.elitism + self.outsiders < self.population_size:
            raise ValueError("elitism + outsiders must leave room for offspring")
        if mutation_noise not in ("gaussian", "cauchy"):
            raise ValueError(f"mutation_noise must be gaussian or cauchy, not {mutation_noise!r}")
        if not 0.0 <= crossover_prob <= 1.0 or not 0.0 <= mutation_rate <= 1.0:
            raise ValueError("crossover_prob and mutation_rate must be probabilities")
        self.crossover_prob = float(crossover_prob)
        self.mutation_rate = float(mutation_rate)
        self.mutation_noise = mutation_noise
        self.mutation_scale = float(mutation_scale)
        self.outsider_scale = float(outsider_scale)
        self.init_scale = float(init_scale)
        self.weight_cap = float(weight_cap)
        super().__init__(rng)
        self.subpops = [self._initial(size) for size in self.segment_sizes]
        self.member_fitness: list[np.ndarray] | None = None
        self._assignment = np.zeros((0, len(self.segment_sizes)), dtype=np.int64)

    # ------------------------------------------------------------------ properties
    @property
    def n_params(self) -> int:
        """Length of an assembled network's parameter vector."""
        return sum(self.segment_sizes)

    @property
    def n_networks(self) -> int:
        """Networks per generation: ``population_size × trials``."""
        return self.population_size * self.trials

    @property
    def n_asked(self) -> int:
        """Networks per ``ask``: :attr:`n_networks`."""
        return self.n_networks

    @property
    def assignment(self) -> np.ndarray:
        """``(n_networks, S)``: the member of each sub-population in each asked network."""
        return self._assignment.copy()

    # ------------------------------------------------------------------ ask / tell
    def _ask(self) -> np.ndarray:
        """Networks ``(n_networks, n_params)``: per round, a permutation per sub-population."""
        n, s = self.population_size, len(self.segment_sizes)
        assign = np.empty((self.trials, n, s), dtype=np.int64)
        for r in range(self.trials):
            for k in range(s):
                assign[r, :, k] = self.rng.permutation(n)
        self._assignment = assign.reshape(self.n_networks, s)
        return self._assemble(self._assignment)

    def _assemble(self, assignment: np.ndarray) -> np.ndarray:
        parts = [sp[assignment[:, k]] for k, sp in enumerate(self.subpops)]
        return np.concatenate(parts, axis=1)

    def _genes_of(self, index: int) -> np.ndarray:
        return self._assemble(self._assignment[index : index + 1])[0]

    def _learn(self, fitness: SanitisedFitness, info: Any) -> None:
        """Credit every member with the mean fitness of its networks, then breed."""
        del info
        self._credit_members(fitness)
        self._breed(None)

    def _credit(self, fitness: np.ndarray | Sequence[float]) -> GenerationStats:
        """A ``tell`` in two halves for an :class:`ESPGroup`: ``_credit``, exchange outsiders,
        then ``_breed(outsiders)`` and ``_advance()``."""
        sane, stats = self._receive(fitness)
        self._credit_members(sane)
        return stats

    def _credit_members(self, fitness: SanitisedFitness) -> None:
        n = self.population_size
        self.member_fitness = [
            np.bincount(self._assignment[:, k], weights=fitness.values, minlength=n)
            / np.bincount(self._assignment[:, k], minlength=n)
            for k in range(len(self.segment_sizes))
        ]

    def best_members(self, k: int) -> list[np.ndarray]:
        """The ``k`` best members ``(k, L)`` of each sub-population (by credited fitness)."""
        if self.member_fitness is None:
            raise RuntimeError("no generation credited yet")
        return [sp[np.argsort(-f, kind="stable")[:k]].copy()
                for sp, f in zip(self.subpops, self.member_fitness, strict=True)]

    def _breed(self, outsiders: Sequence[np.ndarray] | None) -> None:
        if self.member_fitness is None:
            raise RuntimeError("ESP: breeding needs a credited generation")
        new = []
        for k, (sp, f) in enumerate(zip(self.subpops, self.member_fitness, strict=True)):
            given = None if outsiders is None else np.asarray(outsiders[k], dtype=float)
            new.append(self._breed_one(sp, f, given))
        self.subpops = new

    def _breed_one(self, sp: np.ndarray, f: np.ndarray, given: np.ndarray | None) -> np.ndarray:
        n, length = sp.shape
        order = np.argsort(-f, kind="stable")
        elites = sp[order[: self.elitism]]
        n_child = n - self.elitism - self.outsiders
        n_pairs = (n_child + 1) // 2
        parents = sp[roulette(f, 2 * n_pairs, self.rng)]
        a, b = parents[0::2].copy(), parents[1::2].copy()
        cross = self.rng.random(n_pairs) < self.crossover_prob
        if length > 1:
            cut = self.rng.integers(1, length, size=n_pairs)
            swap = cross[:, None] & (np.arange(length)[None, :] >= cut[:, None])
            a, b = np.where(swap, b, a), np.where(swap, a, b)
        children = np.empty((2 * n_pairs, length))
        children[0::2], children[1::2] = a, b
        children = children[:n_child]
        hit = self.rng.random(children.shape) < self.mutation_rate
        children = children + hit * self._noise(children.shape, self.mutation_scale)
        if given is None:
            best = sp[order[0]]
            given = best + self.rng.normal(0.0, self.outsider_scale, (self.outsiders, length))
        elif given.shape != (self.outsiders, length):
            raise ValueError(f"outsiders must have shape {(self.outsiders, length)}")
        out = np.concatenate([elites, children, given], axis=0)
        return np.clip(out, -self.weight_cap, self.weight_cap)

    def _noise(self, shape: tuple[int, ...], scale: float) -> np.ndarray:
        if self.mutation_noise == "cauchy":
            return scale * self.rng.standard_cauchy(shape)
        return self.rng.normal(0.0, scale, shape)

    def _initial(self, length: int) -> np.ndarray:
        """Magnitudes from Exp(init_scale) truncated to the cap (exact inverse CDF), random sign."""
        u = self.rng.random((self.population_size, length))
        s, cap = self.init_scale, self.weight_cap
        mag = -s * np.log1p(-u * (1.0 - np.exp(-cap / s)))
        sign = np.where(self.rng.random((self.population_size, length)) < 0.5, -1.0, 1.0)
        return sign * mag

    # ------------------------------------------------------------------ state
    def config(self) -> dict[str, Any]:
        """The constructor settings as JSON-able values."""
        return {
            "segment_sizes": list(self.segment_sizes),
            "population_size": self.population_size,
            "trials": self.trials,
            "elitism": self.elitism,
            "crossover_prob": self.crossover_prob,
            "mutation_rate": self.mutation_rate,
            "mutation_noise": self.mutation_noise,
            "mutation_scale": self.mutation_scale,
            "outsiders": self.outsiders,
            "outsider_scale": self.outsider_scale,
            "init_scale": self.init_scale,
            "weight_cap": self.weight_cap,
        }

    def _state_values(self) -> dict[str, Any]:
        return {"has_member_fitness": self.member_fitness is not None}

    @classmethod
    def _extra_state_keys(cls) -> frozenset[str]:
        return frozenset({"has_member_fitness"})

    def _state_arrays(self) -> dict[str, np.ndarray]:
        arrays = {f"subpop.{k}": sp.copy() for k, sp in enumerate(self.subpops)}
        arrays["assignment"] = self._assignment.astype(np.float64)
        for k, f in enumerate(self.member_fitness or []):
            arrays[f"member_fitness.{k}"] = f.copy()
        return arrays

    def _checked_best_genes(self, genes: Any) -> np.ndarray:
        checked = np.array(genes, dtype=np.float64)
        if checked.shape != (self.n_params,):
            raise ValueError(f"ESP state: champion genes have shape {checked.shape}")
        return checked

    def _load_state(self, state: Mapping[str, Any], arrays: Mapping[str, Any]) -> None:
        subpops = []
        for k, size in enumerate(self.segment_sizes):
            sp = np.array(arrays[f"subpop.{k}"], dtype=np.float64)
            if sp.shape != (self.population_size, size):
                raise ValueError(f"ESP state: sub-population {k} has shape {sp.shape}")
            subpops.append(sp)
        assignment = np.asarray(arrays["assignment"]).astype(np.int64).reshape(
            -1, len(self.segment_sizes))
        member_fitness = (
            [np.array(arrays[f"member_fitness.{k}"], dtype=np.float64)
             for k in range(len(self.segment_sizes))]
            if state["has_member_fitness"] else None
        )
        self.subpops = subpops
        self._assignment = assignment
        self.member_fitness = member_fitness

    @classmethod
    def from_state_dict(cls, state: Mapping[str, Any]) -> ESP:
        """Build an ESP from a :meth:`state_dict` alone."""
        cfg = dict(state["config"])
        esp = cls(cfg.pop("segment_sizes"), cfg.pop("population_size"), 0, **cfg)
        esp.load_state_dict(state)
        return esp
