"""Fitness aggregation over trials and environments (the generality paper §4).

The generality paper trains one controller in eight environments and compares two fitness
definitions: the
mean over environments, which lets evolution sacrifice one environment for the others, and the
worst case, which yields more generic controllers. Trials (repeated episodes with different seeds)
are reduced first, then environments.

A non-finite value anywhere in an individual's results propagates to its aggregate (both ``mean``
and ``min`` return NaN), so one failed episode marks the whole individual as failed and the GA
records it as the worst — a crash must not be averaged away.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from evosub.registry import Registry

from .lookup import lookup

#: Reductions by name. "worst" is the minimum because fitness is maximised; "sum" adds episodes
#: up where the seed's fitness is a count over all of them (the CTRNN paper §4: trials ended on the
#: reward, out of 20 over 4 epochs).
AGGREGATIONS: Registry[Callable[..., np.ndarray]] = Registry("fitness aggregation", {
    "mean": np.mean,
    "worst": np.min,
    "sum": np.sum,
})


def reduce_fitness(values: np.ndarray, how: str, axis: int) -> np.ndarray:
    """Reduce one axis by ``"mean"``, ``"worst"`` or ``"sum"``; an unknown name is a clear error."""
    reduce = lookup(AGGREGATIONS, how)
    # inf - inf inside a mean is a failed individual, not a reason to warn.
    with np.errstate(invalid="ignore", over="ignore"):
        return np.asarray(reduce(values, axis=axis), dtype=np.float64)


def aggregate_fitness(
    values: np.ndarray, environments: str = "mean", trials: str = "mean"
) -> np.ndarray:
    """Aggregate raw results into one fitness per individual.

    Args:
        values: ``(individuals, environments, trials)`` results.
        environments: ``"mean"`` or ``"worst"``, applied across environments.
        trials: ``"mean"`` or ``"worst"``, applied across the trials of each environment first.

    Returns:
        ``(individuals,)`` float64.
    """
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim != 3:
        raise ValueError(
            f"fitness values must be (individuals, environments, trials), got shape {arr.shape}"
        )
    if arr.shape[1] == 0 or arr.shape[2] == 0:
        raise ValueError(f"need at least one environment and one trial, got shape {arr.shape}")
    per_env = reduce_fitness(arr, trials, axis=2)
    return reduce_fitness(per_env, environments, axis=1)
