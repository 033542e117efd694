"""Pinned GA and ESP runs: the same seed gives the same genomes and fitness as before the base.

The expected digests were recorded by running :func:`record` on the code *before*
``evolution/base.py`` existed (commit a888b80, where ``GeneticAlgorithm`` and ``ESP`` each had
their own ask/tell/state code): ``python tests/evolution/test_evolution_pinned.py`` prints them.
Each generation is pinned by a SHA-256 prefix of the asked genomes' bytes, of the fitness told,
and of the generation's statistics as JSON (floats by ``repr``, so exact); the final champion by
its fitness and its genes' digest. A change in any drawn number, in the order of the draws or in
the non-finite handling shows up here. The ESP cases' fitness functions use numpy's
transcendental functions, whose last bits depend on the CPU kind: on a machine with a digest
file for its kind (``fixtures/pinned.<fingerprint>.json``, :mod:`numerics`; written by running
this file there with the code above) that file's digests are the pins.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numerics import recording_for_here, unknown_machine

from evosub.evolution import ESP, ESPGroup, GeneticAlgorithm
from evosub.genomes import GenomeLayout, Segment

GENERATIONS = 4

MIXED = GenomeLayout(
    (
        Segment("act", "gray", 6, bits=5, low=-1, high=1),
        Segment("old", "binary", 4, bits=3, frozen=True),
        Segment("w", "real", 8, low=-5, high=5),
    )
)
BITS = GenomeLayout((Segment("tau", "binary", 5, bits=5, low=1, high=70),
                     Segment("w", "binary", 10, bits=5, low=-5, high=5)))


def _digest(value: Any) -> str:
    raw = value.tobytes() if isinstance(value, np.ndarray) else json.dumps(value).encode()
    return hashlib.sha256(raw).hexdigest()[:16]


def _mixed_fitness(pop: np.ndarray) -> np.ndarray:
    params = MIXED.decode(pop)
    f = params["act"].sum(axis=1) - (params["w"] ** 2).sum(axis=1) / 10
    f[(pop[:, 0] == 1) & (pop[:, 1] == 1)] = np.nan  # the failure path, now and then
    f[(pop[:, 2] == 1) & (pop[:, 3] == 0) & (pop[:, 4] == 1)] = np.inf
    return f


def _bits_fitness(pop: np.ndarray) -> np.ndarray:
    params = BITS.decode(pop)
    return np.abs(params["w"]).sum(axis=1) + params["tau"].mean(axis=1) / 70  # non-negative


def _net_fitness(nets: np.ndarray) -> np.ndarray:
    f = -((nets - 0.3) ** 2).sum(axis=1)
    f[nets[:, 0] > 0.6] = np.nan
    return f


def _ga_mixed() -> GeneticAlgorithm:
    return GeneticAlgorithm(
        MIXED, 24, 42, selection="tournament", selection_params={"size": 3}, elitism=2,
        crossover="multipoint", crossover_prob=0.8, crossover_params={"k": 2},
        mutations=[
            {"kind": "bit_flip", "rate": 0.05},
            {"kind": "gaussian", "rate": 0.3, "sigma": 0.1},
            {"kind": "uniform_replacement", "rate": 0.1, "per": "individual"},
        ],
    )


def _ga_defaults() -> GeneticAlgorithm:
    return GeneticAlgorithm(BITS, 30, 7, selection_params={"k": 6, "copies": 5})


def _ga_roulette() -> GeneticAlgorithm:
    return GeneticAlgorithm(
        BITS, 20, np.random.SeedSequence(11), selection="proportional", elitism=0,
        crossover="uniform", crossover_prob=0.5, crossover_params={"swap_prob": 0.3},
        mutations=[{"kind": "uniform_replacement", "rate": 0.05}],
    )


def _ga_rank() -> GeneticAlgorithm:
    return GeneticAlgorithm(
        MIXED, 16, 5, selection="rank", selection_params={"pressure": 1.8},
        crossover="single_point", crossover_prob=0.9,
    )


def _state(opt: GeneticAlgorithm | ESP) -> list[str]:
    """The checkpoint format too: the JSON part (sorted keys) and every array, by name."""
    state = opt.state_dict()
    arrays = state.pop("arrays")
    return [_digest(json.dumps(state, sort_keys=True)),
            *(f"{k}:{_digest(np.ascontiguousarray(arrays[k]))}" for k in sorted(arrays))]


def _run_ga(make: Callable[[], GeneticAlgorithm], fitness: Callable) -> dict[str, Any]:
    ga = make()
    gens = []
    for _ in range(GENERATIONS):
        pop = ga.ask()
        f = fitness(pop)
        stats = ga.tell(f).to_dict()
        gens.append([_digest(pop), _digest(f), _digest(stats)])
    champ = ga.champion
    assert champ is not None
    return {"generations": gens, "champion": [repr(champ.fitness), _digest(champ.genes)],
            "next": _digest(ga.ask()), "state": _state(ga)}


def _run_esp(esp: ESP) -> dict[str, Any]:
    gens = []
    for _ in range(GENERATIONS):
        nets = esp.ask()
        f = _net_fitness(nets)
        stats = esp.tell(f).to_dict()
        gens.append([_digest(nets), _digest(f), _digest(stats)])
    champ = esp.champion
    assert champ is not None
    return {"generations": gens, "champion": [repr(champ.fitness), _digest(champ.genes)],
            "next": _digest(esp.ask()), "state": _state(esp)}


def _run_group() -> dict[str, Any]:
    group = ESPGroup([ESP([4, 4, 3], 10, s, trials=3) for s in (1, 2, 3)], [None, 0, 1])
    gens = []
    for _ in range(GENERATIONS):
        nets = group.ask()
        f = _net_fitness(nets)
        stats = [s.to_dict() for s in group.tell(f)]
        gens.append([_digest(nets), _digest(f), _digest(stats)])
    return {"generations": gens, "next": _digest(group.ask())}


RUNS: dict[str, Callable[[], dict[str, Any]]] = {
    "ga_mixed": lambda: _run_ga(_ga_mixed, _mixed_fitness),
    "ga_defaults": lambda: _run_ga(_ga_defaults, _bits_fitness),
    "ga_roulette": lambda: _run_ga(_ga_roulette, _bits_fitness),
    "ga_rank": lambda: _run_ga(_ga_rank, _mixed_fitness),
    "esp": lambda: _run_esp(ESP([5, 5, 5, 2], 12, 1, trials=4)),
    "esp_cauchy": lambda: _run_esp(ESP([6, 3], 9, 4, trials=2, mutation_noise="cauchy",
                                       mutation_rate=0.2, elitism=2, outsiders=1)),
    "esp_group": _run_group,
}


def record() -> dict[str, dict[str, Any]]:
    """The values this file pins, from the code as it is now."""
    return {name: run() for name, run in RUNS.items()}


PINNED: dict[str, dict[str, Any]] = {
    "ga_mixed": {
        "generations": [
            ["60adaffba124ab9b", "b2e207d2773271a8", "b9c64cb8c9d6d40b"],
            ["7379f731aadc47b1", "7fe8a65c82a00a47", "4d49d19bab4b6087"],
            ["1d48a220c862bfcd", "352f746e96957c28", "ac7a272c75013688"],
            ["c9d8cd8f00660c05", "29539662830b1f55", "6cd3a0ad799ff4b4"],
        ],
        "champion": ["1.1974843039057674", "ee53ab25976d6f6e"],
        "next": "548ec7599c150228",
        "state": [
            "7d3aa4156035e063",
            "champion_genes:ee53ab25976d6f6e",
            "population:548ec7599c150228",
        ],
    },
    "ga_defaults": {
        "generations": [
            ["e1e18f0ed9757709", "78ccfd372b31c097", "277fa75cde91ed4f"],
            ["f26cd89a3c28ba1b", "48b163dbcbfde3b8", "6c4b92021d0bad17"],
            ["ce89ad839d201cd1", "e7cd09006007a296", "5437b64484da8778"],
            ["781d792f6a6f6c7a", "49d6215b94c764c7", "bcbd668b32cd7d45"],
        ],
        "champion": ["40.06055299539171", "6b42336a27899b9f"],
        "next": "e72357b8f8da428d",
        "state": [
            "2ff14f0be31e6826",
            "champion_genes:6b42336a27899b9f",
            "population:e72357b8f8da428d",
        ],
    },
    "ga_roulette": {
        "generations": [
            ["cefd5233f3e07c2c", "7f98c6315748c080", "9e7c8b3cdcdaee01"],
            ["015c740fd689c1c7", "63b9f5551ba7e507", "bdba957ee7ba534f"],
            ["2d6dace4c21958ca", "3063cbc991c18a96", "1df6c451312a2976"],
            ["3e4ed5452f09766e", "00b782a2ab2ad95e", "d5053e05a0f5926a"],
        ],
        "champion": ["35.40626728110599", "92977b008bb4a16b"],
        "next": "0aa37dc48d2486c0",
        "state": [
            "b88abca459d50ec5",
            "champion_genes:92977b008bb4a16b",
            "population:0aa37dc48d2486c0",
        ],
    },
    "ga_rank": {
        "generations": [
            ["98764c92f3bcbf39", "3109f72b51e21c61", "3a4285c13d486c35"],
            ["d91a1459d1139c5c", "fa68dfb2dda93888", "9d3a959fe107aaaf"],
            ["17e794cdcb177c7e", "dd03223dd8195e10", "c0097552eeb99c12"],
            ["b4ef052cd5844bd5", "3889ae6405fbee1e", "e04a4ae37150bd76"],
        ],
        "champion": ["-0.48610481965358554", "90bb519eea324a2f"],
        "next": "afbaea1df7169c4c",
        "state": [
            "4b51d4afe661485e",
            "champion_genes:90bb519eea324a2f",
            "population:afbaea1df7169c4c",
        ],
    },
    "esp": {
        "generations": [
            ["ef34bcc077e4053c", "ec978a36974e285f", "e32ecf856da8527c"],
            ["637e86221bf9c324", "ba7c6d225d406c76", "0eaed5386e4eedac"],
            ["4bf07f3f3e23f3e1", "522fb2a327014907", "a64bb158ed6d6670"],
            ["fc9acb6b2d0fe8c2", "f9beb400abbd56bf", "ecc04428d7ff426c"],
        ],
        "champion": ["-1.7377506093881376", "67edaed178ac7321"],
        "next": "59964efcd4142dca",
        "state": [
            "69ec5b42119b3720",
            "assignment:b13424f055e332c2",
            "champion_genes:67edaed178ac7321",
            "member_fitness.0:994c6b84a2c997d0",
            "member_fitness.1:24c724d8ab84dbb1",
            "member_fitness.2:a7f4c5ec2f0b2468",
            "member_fitness.3:94e85b5fb1a8f740",
            "subpop.0:f8f755196b834038",
            "subpop.1:1eaa784a986dfdee",
            "subpop.2:10f54d0896244a50",
            "subpop.3:ba3610e8bc0af145",
        ],
    },
    "esp_cauchy": {
        "generations": [
            ["47edea3951bfe8a4", "fa195b6217e0df2f", "906e3dec45332a5e"],
            ["b1f08aaf4207efea", "6f7f38e5ec378e2f", "2cabbf2f9726781d"],
            ["4852bb9d8935d0b3", "4df18288508f48b6", "01a78a538a6154ab"],
            ["c92b4482561e7487", "3cf56657f55a4401", "319c30b47337e187"],
        ],
        "champion": ["-0.46847381204894156", "c72a88bd4d4bd640"],
        "next": "9b3c2436fc2e09b6",
        "state": [
            "8ffd39f000044562",
            "assignment:dbe2718b5759b456",
            "champion_genes:c72a88bd4d4bd640",
            "member_fitness.0:319ae7c88998efea",
            "member_fitness.1:b84668b1c7ae0fc2",
            "subpop.0:f7b8b328b233326a",
            "subpop.1:5ae81161ca23cd99",
        ],
    },
    "esp_group": {
        "generations": [
            ["4d1cbf67ab750f3d", "2759a7411581a425", "ef7fe02def2cce97"],
            ["acf109671e865acf", "519587ac4d386bb5", "0c4f479fd5cbd7fd"],
            ["177cd119770966bf", "ae4e4112d9eed6d3", "e96160c3ea2a2f00"],
            ["8ced726db0412f57", "1b0459299dc42478", "a61d5071a2eafb61"],
        ],
        "next": "8cc230286efec0d0",
    },
}


RECORDING = Path(__file__).parent / "fixtures" / "pinned.json"  # the originals are PINNED above
HERE_PINS = recording_for_here(RECORDING)
EXPECTED = json.loads(HERE_PINS.read_text()) if HERE_PINS.is_file() else PINNED


@pytest.mark.parametrize("name", sorted(RUNS))
def test_run_is_bit_identical_to_the_recorded_one(name: str) -> None:
    assert RUNS[name]() == EXPECTED[name], f"{name} differs{unknown_machine(RECORDING)}"


if __name__ == "__main__":
    print(json.dumps(record(), indent=1))
