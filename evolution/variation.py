"""Turning selected parents into offspring: the crossover and mutation settings of a GA.

Kept apart from the GA loop so the settings are validated in one place (a typo in an experiment
file fails when the optimiser is built, naming the bad key) and so other optimisers (ESP,
co-evolution) can reuse the same variation step.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from evosub.genomes import CROSSOVERS, MUTATIONS, GenomeLayout, Segment

from .lookup import lookup, number_params


def keyword_params(func: Callable[..., Any]) -> set[str]:
    """An operator's tunable keyword-only parameters (``mask`` is the caller's, not a setting)."""
    return {
        p.name
        for p in inspect.signature(func).parameters.values()
        if p.kind is inspect.Parameter.KEYWORD_ONLY and p.name != "mask"
    }


def default_mutations(layout: GenomeLayout) -> list[dict[str, Any]]:
    """The CTRNN paper's bit mutation (0.02 per bit) for bits, Gaussian (0.1, sigma 0.1) for reals.

    Only the kinds the layout has genes for are included, so an all-real layout is not silently
    left without mutation.
    """
    out: list[dict[str, Any]] = []
    if layout.bit_mask.any():
        out.append({"kind": "bit_flip", "rate": 0.02})
    if (~layout.bit_mask).any():
        out.append({"kind": "gaussian", "rate": 0.1, "sigma": 0.1})
    return out


def check_mutations(mutations: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Validate mutation settings like ``[{"kind": "bit_flip", "rate": 0.02}, …]``.

    Returns:
        Plain JSON-able dicts, in application order.
    """
    out: list[dict[str, Any]] = []
    for i, spec in enumerate(mutations):
        if not isinstance(spec, Mapping) or "kind" not in spec:
            raise ValueError(f"mutation #{i} must be a mapping with a 'kind', got {spec!r} "
                             "(expected {kind: NAME, rate: P, …})")
        kind = spec["kind"]
        operator = lookup(MUTATIONS, kind, f"mutation #{i}: ")
        params = {k: v for k, v in spec.items() if k != "kind"}
        accepted = keyword_params(operator)
        unknown = set(params) - accepted
        if unknown:
            raise ValueError(
                f"mutation #{i} ({kind}): unknown parameter(s) {sorted(unknown)}; "
                f"expected: {sorted(accepted)}"
            )
        if "rate" not in params:
            raise ValueError(f"mutation #{i} ({kind}): missing 'rate' (expected a probability "
                             "in [0, 1])")
        _probe(operator, params, f"mutation #{i} ({kind})", mutation=True)
        out.append({"kind": kind, **params})
    return out


def _probe_layout() -> GenomeLayout:
    return GenomeLayout((Segment("probe.bits", "binary", 2, 2), Segment("probe.reals", "real", 4)))


def _probe(operator: Callable[..., Any], params: Mapping[str, Any], what: str,
           mutation: bool) -> None:
    """Run an operator once on a tiny population with these parameters.

    Each operator checks its own parameters when it runs (a rate in [0, 1], a finite sigma);
    running it here, at load time, makes every one of those checks happen before generation 1
    instead of after the first generation has been evaluated — without a second copy of them.
    Numbers are checked to be numbers first, so ``rate: lots`` says what it should be.
    """
    number_params(operator, params, what)
    layout = _probe_layout()
    genes = np.zeros((2, layout.size))
    rng = np.random.default_rng(0)
    try:
        if mutation:
            operator(genes, layout, rng, **params)
        else:
            operator(genes, genes, layout, rng, **params)
    except (ValueError, TypeError, OverflowError) as exc:
        raise ValueError(f"{what}: {exc}") from None


def check_crossover(
    crossover: str | None, prob: float, params: Mapping[str, Any] | None
) -> tuple[float, dict[str, Any]]:
    """Validate a crossover kind, its per-pair probability and its extra parameters."""
    operator = None if crossover is None else lookup(CROSSOVERS, crossover)
    if not 0.0 <= float(prob) <= 1.0:
        raise ValueError(f"crossover_prob must be in [0, 1], got {prob} (expected a probability)")
    extra = dict(params or {})
    if operator is not None:
        unknown = set(extra) - (keyword_params(operator) - {"prob"})
        if unknown:
            raise ValueError(f"crossover {crossover!r}: unknown parameter(s) {sorted(unknown)} "
                             f"(expected: {sorted(keyword_params(operator) - {'prob'})})")
        _probe(operator, {"prob": float(prob), **extra}, f"crossover {crossover!r}",
               mutation=False)
    return float(prob), extra


def vary(
    parents: np.ndarray,
    layout: GenomeLayout,
    rng: np.random.Generator,
    *,
    crossover: str | None,
    crossover_prob: float,
    crossover_params: Mapping[str, Any],
    mutations: Sequence[Mapping[str, Any]],
) -> np.ndarray:
    """Offspring from parents already in mating order: rows (0, 1), (2, 3), … are pairs.

    An odd last parent has no partner and is only mutated. The layout's mask is honoured by
    every operator, so frozen genes pass through unchanged.
    """
    offspring = np.array(parents, dtype=np.float64, copy=True)
    pairs = offspring.shape[0] // 2
    if crossover is not None and pairs:
        a, b = offspring[0 : 2 * pairs : 2], offspring[1 : 2 * pairs : 2]
        cross = lookup(CROSSOVERS, crossover)
        c, d = cross(a, b, layout, rng, prob=crossover_prob, **crossover_params)
        offspring[0 : 2 * pairs : 2], offspring[1 : 2 * pairs : 2] = c, d
    for spec in mutations:
        params = {k: v for k, v in spec.items() if k != "kind"}
        offspring = lookup(MUTATIONS, spec["kind"])(offspring, layout, rng, **params)
    return offspring
