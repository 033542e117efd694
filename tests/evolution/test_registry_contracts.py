"""Contract tests over every entry of every registry in evolution/ and genomes/.

A new entry needs nothing here to be tested, except an optimiser, which needs a small factory in
``OPTIMISER_CASES`` (the test fails until it has one). Each entry must be deterministic given its
seed and keep its outputs in range; every optimiser must survive an ask/tell/state_dict round
trip through JSON + NPZ (no pickle) and resume bit-identically.
"""

from __future__ import annotations

import importlib
import io
import json
import pkgutil
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

import evosub.evolution
import evosub.genomes
from evosub.evolution import (
    AGGREGATIONS,
    BIT_GENERATORS,
    ESP,
    OPTIMISERS,
    SELECTIONS,
    AskTellOptimiser,
    BestEver,
    GeneticAlgorithm,
    lookup,
    rng_from_state,
    rng_state,
)
from evosub.genomes import CROSSOVERS, MUTATIONS, GenomeLayout, Segment
from evosub.registry import Registry, UnknownNameError

REGISTRIES: dict[str, Registry[Any]] = {
    "CROSSOVERS": CROSSOVERS,
    "MUTATIONS": MUTATIONS,
    "SELECTIONS": SELECTIONS,
    "AGGREGATIONS": AGGREGATIONS,
    "OPTIMISERS": OPTIMISERS,
    "BIT_GENERATORS": BIT_GENERATORS,
}

LAYOUT = GenomeLayout(
    (
        Segment("act", "gray", 4, bits=4, low=-1, high=1),
        Segment("old", "binary", 3, bits=3, frozen=True),
        Segment("w", "real", 6, low=-2, high=3),
    )
)


def _rng(seed: int = 0) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(seed))


def _population(n: int, seed: int) -> np.ndarray:
    return LAYOUT.random(_rng(seed), n)


def test_every_registry_of_the_two_packages_is_covered() -> None:
    found = set()
    for package in (evosub.evolution, evosub.genomes):
        for info in pkgutil.iter_modules(package.__path__, package.__name__ + "."):
            module = importlib.import_module(info.name)
            found |= {id(v) for v in vars(module).values() if isinstance(v, Registry)}
    assert found == {id(r) for r in REGISTRIES.values()}


@pytest.mark.parametrize("name", sorted(REGISTRIES))
def test_unknown_names_list_the_known_ones_and_suggest_the_closest(name: str) -> None:
    registry = REGISTRIES[name]
    first = sorted(registry)[0]
    with pytest.raises(UnknownNameError) as info:
        registry.resolve(first[:-1] + "_")
    assert f"did you mean {first!r}" in str(info.value)
    assert all(known in str(info.value) for known in registry)
    with pytest.raises(ValueError, match="expected one of"):
        lookup(registry, "no_such_thing")
    with pytest.raises(TypeError):  # read-only
        registry._entries["x"] = None  # type: ignore[index]


# ----------------------------------------------------------------------- variation operators


@pytest.mark.parametrize("name", sorted(CROSSOVERS))
def test_crossover_is_seeded_exchanges_genes_and_keeps_frozen_ones(name: str) -> None:
    a, b = _population(9, 1), _population(9, 2)
    c, d = CROSSOVERS.resolve(name)(a, b, LAYOUT, _rng(3), prob=1.0)
    c2, d2 = CROSSOVERS.resolve(name)(a, b, LAYOUT, _rng(3), prob=1.0)
    assert c.tobytes() == c2.tobytes() and d.tobytes() == d2.tobytes()
    LAYOUT.validate(c)
    LAYOUT.validate(d)
    assert np.array_equal(np.minimum(c, d), np.minimum(a, b))  # each position: the same pair
    assert np.array_equal(np.maximum(c, d), np.maximum(a, b))
    frozen = ~LAYOUT.mask
    assert np.array_equal(c[:, frozen], a[:, frozen]) and np.array_equal(d[:, frozen], b[:, frozen])
    assert not np.array_equal(c, a)  # something was exchanged
    same = CROSSOVERS.resolve(name)(a, b, LAYOUT, _rng(3), prob=0.0)
    assert np.array_equal(same[0], a) and np.array_equal(same[1], b)


@pytest.mark.parametrize("name", sorted(MUTATIONS))
def test_mutation_is_seeded_in_range_and_keeps_frozen_genes(name: str) -> None:
    genes = _population(40, 4)
    out = MUTATIONS.resolve(name)(genes, LAYOUT, _rng(5), rate=0.5)
    again = MUTATIONS.resolve(name)(genes, LAYOUT, _rng(5), rate=0.5)
    assert out.tobytes() == again.tobytes()
    LAYOUT.validate(out)
    assert np.array_equal(out[:, ~LAYOUT.mask], genes[:, ~LAYOUT.mask])
    assert not np.array_equal(out, genes)
    assert np.array_equal(MUTATIONS.resolve(name)(genes, LAYOUT, _rng(5), rate=0.0), genes)


# ----------------------------------------------------------------------- selection, aggregation


@pytest.mark.parametrize("name", sorted(SELECTIONS))
def test_selection_is_seeded_and_returns_indices_in_range(name: str) -> None:
    fitness = _rng(6).random(15) * 3
    picks = SELECTIONS.resolve(name)(fitness, 23, _rng(7))
    again = SELECTIONS.resolve(name)(fitness, 23, _rng(7))
    assert picks.tobytes() == again.tobytes()
    assert picks.shape == (23,) and np.issubdtype(picks.dtype, np.integer)
    assert picks.min() >= 0 and picks.max() < fitness.size


@pytest.mark.parametrize("name", sorted(AGGREGATIONS))
def test_aggregation_reduces_within_range_and_propagates_failures(name: str) -> None:
    values = _rng(8).random((5, 4)) + 0.5
    out = np.asarray(AGGREGATIONS.resolve(name)(values, axis=1))
    assert out.tobytes() == np.asarray(AGGREGATIONS.resolve(name)(values, axis=1)).tobytes()
    assert out.shape == (5,)
    assert np.all(values.min(axis=1) <= out) and np.all(out <= values.sum(axis=1))
    values[2, 1] = np.nan
    assert np.isnan(np.asarray(AGGREGATIONS.resolve(name)(values, axis=1))[2])


@pytest.mark.parametrize("name", sorted(BIT_GENERATORS))
def test_bit_generator_state_round_trips_through_json(name: str) -> None:
    rng = np.random.Generator(BIT_GENERATORS[name](11))
    rng.random(3)
    clone = rng_from_state(json.loads(json.dumps(rng_state(rng))))
    assert clone.random(20).tobytes() == rng.random(20).tobytes()


# ----------------------------------------------------------------------- optimisers


@dataclass(frozen=True)
class Case:
    """How to build a small instance of a registered optimiser, and what "in range" means."""

    make: Callable[[int], AskTellOptimiser]
    in_range: Callable[[np.ndarray], bool]


OPTIMISER_CASES: dict[str, Case] = {
    "ga": Case(
        lambda seed: GeneticAlgorithm(LAYOUT, 12, seed, selection="tournament", elitism=2,
                                      crossover_prob=0.7),
        lambda genes: bool(np.array_equal(LAYOUT.validate(genes), genes)),
    ),
    "esp": Case(
        lambda seed: ESP([3, 3, 2], 8, seed, trials=2, weight_cap=0.8),
        lambda genes: bool(np.abs(genes).max() <= 0.8),
    ),
}


def _fitness(genes: np.ndarray) -> np.ndarray:
    f = -((genes - 0.25) ** 2).sum(axis=1)
    f[genes[:, -1] > 0.5] = np.nan  # failures, now and then
    f[0] = np.inf
    return f


def _round_trip(opt: AskTellOptimiser) -> dict[str, Any]:
    state = opt.state_dict()
    arrays = state.pop("arrays")
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    loaded = json.loads(json.dumps(state, allow_nan=False))
    with np.load(io.BytesIO(buf.getvalue()), allow_pickle=False) as npz:
        loaded["arrays"] = {k: npz[k] for k in npz.files}
    return loaded


def _run(opt: AskTellOptimiser, generations: int) -> list[bytes]:
    out = []
    for _ in range(generations):
        genes = opt.ask()
        stats = opt.tell(_fitness(genes))
        out += [genes.tobytes(), json.dumps(stats.to_dict()).encode()]
    return out


def test_every_optimiser_has_a_case() -> None:
    assert set(OPTIMISER_CASES) == set(OPTIMISERS)


@pytest.mark.parametrize("name", sorted(OPTIMISERS))
def test_optimiser_is_seeded_in_range_and_handles_failures(name: str) -> None:
    case = OPTIMISER_CASES[name]
    opt = case.make(3)
    assert isinstance(opt, OPTIMISERS[name])
    assert _run(opt, 3) == _run(case.make(3), 3)
    assert _run(case.make(3), 1) != _run(case.make(4), 1)
    genes = opt.ask()
    assert case.in_range(genes)
    told = _fitness(genes)
    stats = opt.tell(told)
    assert stats.n_nonfinite == np.count_nonzero(~np.isfinite(told)) >= 1
    champ = opt.champion
    assert isinstance(champ, BestEver) and np.isfinite(champ.fitness)
    assert champ.fitness >= np.max(told[np.isfinite(told)])
    champ.genes[:] = 99.0  # a copy: the optimiser's own is untouched
    assert opt.champion is not None and not np.any(opt.champion.genes == 99.0)


@pytest.mark.parametrize("name", sorted(OPTIMISERS))
def test_optimiser_enforces_the_call_order(name: str) -> None:
    opt = OPTIMISER_CASES[name].make(0)
    with pytest.raises(RuntimeError, match=r"tell\(\) called before ask\(\)"):
        opt.tell(np.zeros(opt.n_asked))
    genes = opt.ask()
    with pytest.raises(RuntimeError, match=r"ask\(\) called twice"):
        opt.ask()
    with pytest.raises(ValueError, match="shape"):
        opt.tell(np.zeros(opt.n_asked + 1))
    opt.tell(_fitness(genes))
    assert opt.generation == 1 and not opt.pending and opt.total_evaluations == genes.shape[0]


@pytest.mark.parametrize("name", sorted(OPTIMISERS))
@pytest.mark.parametrize("pending", [False, True])
def test_optimiser_state_round_trip_resumes_bit_identically(name: str, pending: bool) -> None:
    case = OPTIMISER_CASES[name]
    straight = case.make(9)
    full = _run(straight, 4)

    first = case.make(9)
    head = _run(first, 2)
    asked = first.ask() if pending else None
    state = _round_trip(first)
    resumed = case.make(1234)  # other random state: loading replaces it all
    resumed.load_state_dict(state)
    assert resumed.pending == pending
    if asked is not None:
        stats = resumed.tell(_fitness(asked))
        head += [asked.tobytes(), json.dumps(stats.to_dict()).encode()]
        tail = _run(resumed, 1)
    else:
        tail = _run(resumed, 2)
    assert head + tail == full
    assert resumed.ask().tobytes() == straight.ask().tobytes()
    assert resumed.champion is not None and straight.champion is not None
    assert resumed.champion.genes.tobytes() == straight.champion.genes.tobytes()
    again = type(straight).from_state_dict(_round_trip(straight))  # type: ignore[attr-defined]
    assert again.state_dict()["rng"] == straight.state_dict()["rng"]


@pytest.mark.parametrize("name", sorted(OPTIMISERS))
def test_optimiser_refuses_a_foreign_state_and_changes_nothing(name: str) -> None:
    opt = OPTIMISER_CASES[name].make(2)
    _run(opt, 1)
    before = _round_trip(opt)
    for bad in ({**before, "kind": "other"}, {**before, "schema_version": 99},
                {k: v for k, v in before.items() if k != "rng"}):
        with pytest.raises(ValueError):
            opt.load_state_dict(bad)
    other = OPTIMISERS[sorted(set(OPTIMISERS) - {name})[0]]
    with pytest.raises(ValueError, match="not a"):
        other.check_state(before)
    after = _round_trip(opt)
    assert json.dumps({k: v for k, v in after.items() if k != "arrays"}) == json.dumps(
        {k: v for k, v in before.items() if k != "arrays"})
