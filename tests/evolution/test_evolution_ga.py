"""The generational GA: ask/tell protocol, toy problems, elitism, non-finite fitness, masks."""

from __future__ import annotations

import logging

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evosub.evolution import GeneticAlgorithm
from evosub.genomes import GenomeLayout, Segment, extend_population

ONE_MAX = GenomeLayout((Segment("x", "binary", 64, bits=1, low=0, high=1),))
SPHERE = GenomeLayout((Segment("x", "real", 10, low=-5.12, high=5.12),))


def _distinct_reals(n: int) -> GenomeLayout:
    return GenomeLayout((Segment("x", "real", 3, low=0.0, high=float(n)),))


def test_tell_before_ask_and_double_ask_raise() -> None:
    ga = GeneticAlgorithm(ONE_MAX, 10, 0)
    with pytest.raises(RuntimeError, match="tell\\(\\) called before ask\\(\\)"):
        ga.tell(np.zeros(10))
    ga.ask()
    with pytest.raises(RuntimeError, match="ask\\(\\) called twice"):
        ga.ask()
    with pytest.raises(ValueError, match=r"shape \(10,\)"):
        ga.tell(np.zeros(9))
    assert ga.pending  # a rejected tell leaves the ask outstanding
    ga.tell(np.zeros(10))
    with pytest.raises(RuntimeError, match="before ask"):
        ga.tell(np.zeros(10))


@pytest.mark.parametrize("seed", range(5))
def test_one_max_64_bits_solved_within_60_generations(seed: int) -> None:
    # Budget: 60 generations x 100 = 6,000 evaluations; 100 local seeds needed at most 24.
    ga = GeneticAlgorithm(
        ONE_MAX, 100, seed, crossover="single_point", crossover_prob=0.7,
        mutations=[{"kind": "bit_flip", "rate": 1 / 64}],
    )  # truncation, best 20 x 5 copies, elitism 1 (the CTRNN paper defaults)
    for _ in range(60):
        stats = ga.tell(ga.ask().sum(axis=1))
        if stats.best_ever == 64:
            break
    assert ga.champion is not None and ga.champion.fitness == 64
    assert ga.champion.genes.sum() == 64


@pytest.mark.parametrize(
    ("selection", "params", "crossover"),
    [("roulette", {}, "uniform"), ("rank", {"pressure": 2.0}, "multipoint")],
)
def test_one_max_with_other_schemes_within_120_generations(
    selection: str, params: dict, crossover: str
) -> None:
    # Local runs over 20 seeds needed at most 51 generations.
    for seed in range(3):
        ga = GeneticAlgorithm(
            ONE_MAX, 100, seed, selection=selection, selection_params=params, elitism=2,
            crossover=crossover, crossover_prob=0.7,
            mutations=[{"kind": "bit_flip", "rate": 1 / 64}],
        )
        for _ in range(120):
            if ga.tell(ga.ask().sum(axis=1)).best_ever == 64:
                break
        assert ga.champion is not None and ga.champion.fitness == 64, seed


@pytest.mark.parametrize("seed", range(5))
def test_sphere_10d_below_0_01_within_150_generations(seed: int) -> None:
    # Budget: 150 generations x 60 = 9,000 evaluations; 100 local seeds needed at most 79.
    ga = GeneticAlgorithm(
        SPHERE, 60, seed, selection="tournament", selection_params={"size": 3}, elitism=2,
        crossover="uniform", crossover_prob=0.7,
        mutations=[{"kind": "gaussian", "rate": 0.2, "sigma": 0.02}],
    )
    first = ga.tell(-(ga.ask() ** 2).sum(axis=1)).best
    for _ in range(149):
        if ga.tell(-(ga.ask() ** 2).sum(axis=1)).best_ever > -1e-2:
            break
    assert ga.champion is not None and ga.champion.fitness > -1e-2
    assert first < -1.0  # the start was far from the optimum: the GA did the work


def test_stats_describe_the_told_generation() -> None:
    ga = GeneticAlgorithm(ONE_MAX, 4, 0)
    ga.ask()
    stats = ga.tell([1.0, 4.0, 2.0, 3.0])
    assert (stats.generation, stats.best, stats.mean, stats.median) == (0, 4.0, 2.5, 2.5)
    assert stats.std == pytest.approx(np.std([1, 2, 3, 4]))
    assert (stats.evaluations, stats.total_evaluations, stats.n_nonfinite) == (4, 4, 0)
    ga.ask()
    stats = ga.tell([0.0, 0.0, 0.0, 1.0])
    assert stats.generation == 1 and stats.total_evaluations == 8 and stats.best_ever == 4.0
    assert set(stats.to_dict()) >= {"best", "mean", "median", "std", "evaluations"}


def test_truncation_in_the_ga_gives_exact_copy_counts_and_one_elite() -> None:
    # the CTRNN paper: pop 100, best 20 make 5 copies, one copy of the best unchanged.
    layout = _distinct_reals(100)
    pop = np.repeat(np.arange(100.0)[:, None], 3, axis=1)  # row i is (i, i, i)
    ga = GeneticAlgorithm(layout, 100, 0, crossover=None, mutations=[], initial_population=pop)
    ga.ask()
    fitness = np.random.default_rng(5).permutation(100).astype(float)
    ga.tell(fitness)
    nxt = ga.ask()
    best = int(np.argmax(fitness))
    np.testing.assert_array_equal(nxt[0], pop[best])  # the elite comes first
    counts = np.bincount(nxt[:, 0].astype(int), minlength=100)
    best20 = np.argsort(-fitness)[:20]
    assert np.all(counts[best20] == 5) and counts.sum() == 100


def test_elites_survive_heavy_mutation_unchanged() -> None:
    ga = GeneticAlgorithm(
        SPHERE, 20, 3, selection="roulette", elitism=3, crossover="uniform", crossover_prob=1.0,
        mutations=[{"kind": "uniform_replacement", "rate": 1.0}],
    )
    pop = ga.ask()
    fitness = -(pop**2).sum(axis=1)
    ga.tell(fitness)
    nxt = ga.ask()
    top3 = np.argsort(-fitness)[:3]
    np.testing.assert_array_equal(nxt[:3], pop[top3])
    assert not any((nxt[3:] == pop[i]).all(axis=1).any() for i in range(20))  # others all new


@pytest.mark.parametrize("selection", ["roulette", "rank", "truncation", "tournament"])
def test_non_finite_fitness_is_never_elite_nor_parent(
    selection: str, caplog: pytest.LogCaptureFixture
) -> None:
    layout = _distinct_reals(12)
    pop = np.repeat(np.arange(12.0)[:, None], 3, axis=1)
    ga = GeneticAlgorithm(
        layout, 12, 1, selection=selection, elitism=4, crossover=None, mutations=[],
        initial_population=pop,
    )
    ga.ask()
    fitness = np.array([np.nan, np.inf, -np.inf, 1, 2, 3, 4, 5, 6, 7, 8, np.nan])
    with caplog.at_level(logging.WARNING, logger="evosub.evolution"):
        stats = ga.tell(fitness)
    assert stats.n_nonfinite == 4
    assert stats.best == 8.0 and stats.mean == pytest.approx(4.5)
    assert any("4 non-finite" in r.getMessage() for r in caplog.records)
    assert ga.champion is not None and ga.champion.fitness == 8.0  # not the +inf
    nxt = ga.ask()[:, 0]
    assert not set(nxt.tolist()) & {0.0, 1.0, 2.0, 11.0}
    np.testing.assert_array_equal(nxt[:4], [10.0, 9.0, 8.0, 7.0])


def test_all_fitness_non_finite_keeps_running_without_a_champion() -> None:
    ga = GeneticAlgorithm(ONE_MAX, 6, 0)
    ga.ask()
    stats = ga.tell(np.full(6, np.nan))
    assert np.isnan(stats.best) and stats.n_nonfinite == 6
    assert ga.champion is None
    ga.ask()  # the GA bred a next generation anyway


def _staged_ga(seed: int, selection: str, crossover: str, from_champion: bool):  # noqa: ANN202
    stage1 = GenomeLayout(
        (Segment("wander", "binary", 3, bits=5), Segment("avoid", "real", 4, low=-1, high=1))
    )
    stage2 = stage1.grow(
        [Segment("grasp", "gray", 3, bits=5), Segment("links", "real", 4, low=0, high=1)]
    )
    rng = np.random.default_rng(seed)
    old = stage1.random(rng, 1 if from_champion else 20)
    pop = extend_population(stage1, stage2, old, rng, n=20)
    ga = GeneticAlgorithm(
        stage2, 20, seed, selection=selection, elitism=1, crossover=crossover, crossover_prob=1.0,
        mutations=[
            {"kind": "bit_flip", "rate": 0.3},
            {"kind": "uniform_replacement", "rate": 0.3},
            {"kind": "gaussian", "rate": 0.5, "sigma": 0.5},
        ],
        initial_population=pop,
    )
    return stage1, stage2, old, ga


@settings(max_examples=15, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    selection=st.sampled_from(["roulette", "rank", "truncation", "tournament"]),
    crossover=st.sampled_from(["single_point", "multipoint", "uniform"]),
)
def test_frozen_genes_unchanged_over_many_generations(
    seed: int, selection: str, crossover: str
) -> None:
    stage1, stage2, champion, ga = _staged_ga(seed, selection, crossover, from_champion=True)
    frozen = ~stage2.mask
    assert frozen.sum() == stage1.size
    fit_rng = np.random.default_rng(seed)
    first = ga.ask()
    ga.tell(fit_rng.normal(size=20))
    for _ in range(24):
        pop = ga.ask()
        np.testing.assert_array_equal(pop[:, frozen], np.broadcast_to(champion, (20, stage1.size)))
        stage2.validate(pop)
        ga.tell(fit_rng.normal(size=20))
    assert not np.array_equal(ga.ask()[:, ~frozen], first[:, ~frozen])  # the rest did evolve


def test_frozen_blocks_are_inherited_whole_from_a_carried_population() -> None:
    # Seeded from a final population, individuals differ in their frozen part: each child must
    # carry the frozen block of one earlier individual, never a splice of two.
    stage1, stage2, old, ga = _staged_ga(7, "tournament", "uniform", from_champion=False)
    allowed = {tuple(row) for row in old}
    rng = np.random.default_rng(0)
    for _ in range(15):
        pop = ga.ask()
        assert {tuple(row) for row in pop[:, : stage1.size]} <= allowed
        ga.tell(rng.normal(size=20))


def test_same_seed_same_run_different_seed_different_run() -> None:
    def run(seed: int) -> list[np.ndarray]:
        ga = GeneticAlgorithm(ONE_MAX, 30, seed, crossover_prob=0.5)
        out = []
        for _ in range(5):
            pop = ga.ask()
            out.append(pop)
            ga.tell(pop.sum(axis=1))
        return out

    a, b, c = run(11), run(11), run(12)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[-1], c[-1])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"selection": "lottery"}, "unknown selection scheme"),
        ({"selection_params": {"size": 2}}, "unknown parameter"),
        ({"elitism": 11}, "elitism"),
        ({"crossover": "two_point"}, "unknown crossover"),
        ({"crossover_prob": 1.5}, "crossover_prob"),
        ({"crossover": "uniform", "crossover_params": {"k": 2}}, "unknown parameter"),
        ({"mutations": [{"kind": "swap", "rate": 0.1}]}, "unknown mutation 'swap'"),
        ({"mutations": [{"kind": "gaussian", "rate": 0.1, "scale": 1}]}, "'scale'"),
        ({"mutations": [{"kind": "bit_flip"}]}, "missing 'rate'"),
        ({"initial_population": np.zeros((9, 64))}, r"shape \(10, 64\)"),
        ({"initial_population": np.full((10, 64), 0.5)}, "not in"),
    ],
)
def test_bad_configuration_is_refused_at_construction(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        GeneticAlgorithm(ONE_MAX, 10, 0, **kwargs)


def test_no_seed_is_refused() -> None:
    with pytest.raises(TypeError, match="rng must be"):
        GeneticAlgorithm(ONE_MAX, 10, None)  # type: ignore[arg-type]


def _seed002_ga(seed: int) -> GeneticAlgorithm:
    """The generality paper's GA (§2.4), as experiments/coverage.yaml configures it."""
    layout = GenomeLayout((Segment("w", "real", 18, low=-1.0, high=1.0),))
    return GeneticAlgorithm(layout, 100, seed, selection="proportional", elitism=0,
                            crossover="uniform", crossover_prob=1.0,
                            crossover_params={"swap_prob": 0.5},
                            mutations=[{"kind": "uniform_replacement", "rate": 0.1,
                                        "per": "individual"}])


@pytest.mark.parametrize("seed", range(3))
def test_seed002_children_are_gene_wise_mixes_with_one_fresh_gene_in_about_a_tenth(
    seed: int,
) -> None:
    ga = _seed002_ga(seed)
    parents = ga.ask()
    fitness = np.random.default_rng(seed).uniform(0.0, 1.0, 100)
    fitness[:50] = 0.0  # the roulette never picks a parent of fitness 0 (eq. 3)
    ga.tell(fitness)
    children = ga.ask()
    allowed = parents[50:]
    # a gene is inherited if some selectable parent has that value at that position
    inherited = (children[:, None, :] == allowed[None, :, :]).any(axis=1)
    fresh = (~inherited).sum(axis=1)
    assert fresh.max() <= 1  # at most one gene replaced, the rest from the parents
    assert 3 <= int((fresh == 1).sum()) <= 20  # Bernoulli(0.1) over 100 children
    assert np.all(np.abs(children) <= 1.0)
    # each child mixes two parents gene by gene: it rarely equals either parent whole
    whole = (children[:, None, :] == allowed[None, :, :]).all(axis=2).any(axis=1)
    assert whole.sum() < 10
