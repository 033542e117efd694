"""Fitness aggregation over trials, then environments (the generality paper §4)."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.evolution import aggregate_fitness, reduce_fitness


def _values() -> np.ndarray:
    # 2 individuals x 3 environments x 2 trials
    return np.array(
        [
            [[1.0, 3.0], [4.0, 4.0], [0.0, 2.0]],
            [[5.0, 5.0], [0.5, 1.5], [2.0, 2.0]],
        ]
    )


def test_mean_over_trials_then_environments() -> None:
    assert aggregate_fitness(_values()).tolist() == [(2 + 4 + 1) / 3, (5 + 1 + 2) / 3]


def test_worst_environment_of_mean_trials() -> None:
    # The generality paper worst-case fitness: the environment where the individual does worst.
    assert aggregate_fitness(_values(), environments="worst").tolist() == [1.0, 1.0]


def test_worst_trial_then_mean_environment() -> None:
    out = aggregate_fitness(_values(), environments="mean", trials="worst")
    assert out.tolist() == [(1 + 4 + 0) / 3, (5 + 0.5 + 2) / 3]


def test_a_failed_trial_makes_the_individual_non_finite() -> None:
    values = _values()
    values[1, 2, 0] = np.nan
    values[0, 0, 1] = np.inf
    values[0, 0, 0] = -np.inf
    for how in ("mean", "worst"):
        out = aggregate_fitness(values, environments=how, trials=how)
        assert not np.isfinite(out).any()


def test_unknown_aggregation_and_bad_shapes_are_errors() -> None:
    with pytest.raises(ValueError, match="unknown fitness aggregation 'median'"):
        aggregate_fitness(_values(), environments="median")
    with pytest.raises(ValueError, match="unknown fitness aggregation 'best'"):
        reduce_fitness(_values(), "best", axis=2)
    with pytest.raises(ValueError, match=r"\(individuals, environments, trials\)"):
        aggregate_fitness(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="at least one environment"):
        aggregate_fitness(np.zeros((3, 0, 2)))
