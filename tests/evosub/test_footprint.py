"""The genome-size bound (evosub.spec.footprint): the stock experiments are far inside it, and
what it estimates is what it refuses. The refusals through the real CLI are in
test_fuzz_evolve_found.py."""

from __future__ import annotations

from pathlib import Path

import pytest

import evosub.errors
from evosub.commands.prepare import prepare_experiment
from evosub.run.checks import check_runnable
from evosub.spec import footprint
from evosub.spec.fleet_experiment import load_fleet_experiment
from evosub.spec.roles import load_roles_experiment

EXPERIMENTS = sorted((Path(__file__).resolve().parents[2] / "experiments").glob("*.yaml"))
MARGIN = 50
"""How far inside both limits every stock experiment is (footprint's docstring says ~80×)."""


def _check(path: Path) -> None:
    """The checks ``validate`` makes of this experiment that the bound is part of."""
    text = path.read_text()
    if "\nfleet:" in text:
        load_fleet_experiment(path)
    elif "\nroles:" in text:
        for role in load_roles_experiment(path).roles.values():
            check_runnable(role)
    elif "\narchitecture:" in text:
        check_runnable(prepare_experiment(str(path)))


def test_every_stock_experiment_is_far_inside_the_bound(monkeypatch):
    """With both limits cut by MARGIN, every shipped experiment still passes: the bound is no
    nearer than that to anything the package ships."""
    monkeypatch.setattr(footprint, "MEMORY_LIMIT", footprint.MEMORY_LIMIT // MARGIN)
    monkeypatch.setattr(footprint, "MAX_GENES", evosub.errors.MAX_GENES // MARGIN)
    monkeypatch.setattr(evosub.errors, "MAX_GENES", evosub.errors.MAX_GENES // MARGIN)
    checked = 0
    for path in EXPERIMENTS:
        _check(path)
        checked += "\nexperiment:" not in path.read_text()  # a study names an experiment
    assert checked >= 25


def test_the_estimate_is_the_population_side_plus_the_batch_side():
    """Genes × (asked × (2 + episodes)) and genes × 2 × batch, 8 bytes each: the arithmetic
    the docstring states (a CTRNN of 200 hidden neurons on ctrnn_line, 210,045 genes: 1.72 GiB
    estimated, 1.80 GiB peak RSS measured for its whole smoke run)."""
    population, batch = footprint.gene_memory(genes=1000, asked=100, episodes=3, batch=40)
    assert population == 8 * 1000 * 100 * 5
    assert batch == 8 * 1000 * 2 * 40


@pytest.mark.parametrize("limit_side", ["population", "batch"])
def test_the_refusal_names_the_larger_side(limit_side):
    source = evosub.errors.Source("x.yaml", {("p",): 3, ("b",): 7})
    asked, batch = (10**6, 1) if limit_side == "population" else (1, 10**6)
    with pytest.raises(evosub.errors.SpecError) as err:
        footprint.check_memory(source, 1000, asked, 1, batch, (("p",), ("b",)))
    assert str(err.value).startswith("x.yaml:3: p: bad value: " if limit_side == "population"
                                     else "x.yaml:7: b: bad value: ")
    footprint.check_memory(source, 1000, 10, 1, 10, (("p",), ("b",)))  # small: no error
