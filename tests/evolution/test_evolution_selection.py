"""Selection schemes: exact truncation counts, biased tournaments, fair wheels."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.evolution import (
    SELECTIONS,
    make_selection,
    proportional,
    rank,
    roulette,
    tournament,
    truncation,
)


def _rng(seed: int = 0) -> np.random.Generator:
    return np.random.default_rng(seed)


def test_truncation_best_20_make_5_copies_each() -> None:
    fitness = _rng(1).permutation(100).astype(float)
    picks = truncation(fitness, 100, _rng(), k=20, copies=5)
    counts = np.bincount(picks, minlength=100)
    best20 = np.argsort(-fitness)[:20]
    assert np.all(counts[best20] == 5)
    assert counts.sum() == 100 and np.count_nonzero(counts) == 20


def test_truncation_adjusts_copies_best_first() -> None:
    fitness = np.arange(30, dtype=float)  # index 29 is best
    # One elite takes a place: the best keeps 4 mutated copies (the CTRNN paper's elitism of 1).
    counts = np.bincount(truncation(fitness, 99, _rng()), minlength=30)
    assert counts[29] == 4 and np.all(counts[10:29] == 5) and counts[:10].sum() == 0
    # Five elites (the CTRNN paper §4: 40 parents x 5, elite 5) each give up one copy.
    counts = np.bincount(truncation(fitness, 45, _rng(), k=10, copies=5), minlength=30)
    assert np.all(counts[25:] == 4) and np.all(counts[20:25] == 5)
    # More places than k * copies: the best get the extra copies.
    counts = np.bincount(truncation(fitness, 22, _rng(), k=4, copies=5), minlength=30)
    assert counts[29] == 6 and counts[28] == 6 and counts[27] == 5 and counts[26] == 5


def test_truncation_caps_k_at_the_number_of_candidates() -> None:
    picks = truncation(np.array([1.0, 3.0, 2.0]), 10, _rng(), k=20, copies=5)
    # k becomes 3 (15 copies); the 5 missing places are taken from the best first.
    assert np.bincount(picks).tolist() == [4, 3, 3]


def test_tournament_prefers_better_individuals() -> None:
    fitness = np.arange(10, dtype=float)
    picks = tournament(fitness, 50_000, _rng(), size=2)
    freq = np.bincount(picks, minlength=10) / picks.size
    # With replacement, P(pick i) = ((i + 1)^2 - i^2) / 100 for a binary tournament.
    expected = (2 * np.arange(10) + 1) / 100
    np.testing.assert_allclose(freq, expected, atol=0.006)
    assert np.all(np.diff(freq) > 0)
    bigger = np.bincount(tournament(fitness, 50_000, _rng(), size=5), minlength=10)
    assert bigger[9] > np.bincount(picks, minlength=10)[9]


def test_roulette_is_uniform_when_all_fitness_is_equal() -> None:
    picks = roulette(np.full(8, 3.5), 40_000, _rng())
    freq = np.bincount(picks, minlength=8) / picks.size
    np.testing.assert_allclose(freq, 1 / 8, atol=0.01)


def test_roulette_is_proportional_after_shifting_the_minimum_to_zero() -> None:
    picks = roulette(np.array([-2.0, -1.0, 1.0]), 40_000, _rng())
    counts = np.bincount(picks, minlength=3)
    assert counts[0] == 0  # the worst has weight 0 after the shift
    assert counts[2] / counts[1] == pytest.approx(3.0, rel=0.05)


def test_plain_proportional_follows_seed002_equation_3() -> None:
    picks = proportional(np.array([1.0, 3.0, 0.0]), 40_000, _rng())
    freq = np.bincount(picks, minlength=3) / picks.size
    np.testing.assert_allclose(freq, [0.25, 0.75, 0.0], atol=0.01)
    with pytest.raises(ValueError, match="non-negative"):
        proportional(np.array([-1.0, 1.0]), 3, _rng())


def test_rank_pressure_and_ties() -> None:
    fitness = np.array([5.0, 1.0, 1.0, 9.0])
    picks = rank(fitness, 60_000, _rng(), pressure=2.0)
    freq = np.bincount(picks, minlength=4) / picks.size
    assert freq[1] == pytest.approx(freq[2], abs=0.01)  # tied fitness, equal chance
    assert freq[3] > freq[0] > freq[1]
    flat = np.bincount(rank(fitness, 40_000, _rng(), pressure=1.0), minlength=4) / 40_000
    np.testing.assert_allclose(flat, 0.25, atol=0.01)
    worst = rank(np.arange(5.0), 10_000, _rng(), pressure=2.0)
    assert 0 not in worst  # pressure 2 gives the worst rank probability zero
    with pytest.raises(ValueError, match=r"\[1, 2\]"):
        rank(fitness, 1, _rng(), pressure=3.0)


@pytest.mark.parametrize("name", sorted(SELECTIONS))
def test_every_scheme_returns_n_valid_indices_and_rejects_non_finite(name: str) -> None:
    select = make_selection(name)
    fitness = np.array([0.5, 2.0, 1.0, 0.0, 3.0])
    picks = select(fitness, 17, _rng())
    assert picks.shape == (17,) and picks.min() >= 0 and picks.max() < 5
    again = make_selection(name)(fitness, 17, _rng())
    np.testing.assert_array_equal(picks, again)  # seeded, hence reproducible
    with pytest.raises(ValueError, match="finite"):
        select(np.array([1.0, np.nan]), 2, _rng())


def test_make_selection_rejects_unknown_names_and_parameters() -> None:
    with pytest.raises(ValueError, match="unknown selection scheme 'lottery'"):
        make_selection("lottery")
    with pytest.raises(ValueError, match=r"unknown parameter\(s\) \['size'\]"):
        make_selection("truncation", {"size": 3})
    picks = make_selection("truncation", {"k": 2, "copies": 3})(np.arange(5.0), 6, _rng())
    assert sorted(picks.tolist()) == [3, 3, 3, 4, 4, 4]
