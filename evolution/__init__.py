"""Ask/tell optimisers, selection schemes and fitness aggregation.

Every optimiser derives from :class:`AskTellOptimiser` (``evolution/base.py``) and is found by
name in :data:`OPTIMISERS`; selection schemes in :data:`SELECTIONS`, fitness reductions in
:data:`AGGREGATIONS` (variation operators: :data:`evosub.genomes.CROSSOVERS`, ``MUTATIONS``).

Imports numpy, the standard library, :mod:`evosub.genomes` and the stdlib-only leaf
:mod:`evosub.registry` only, so the evolution loop can be driven by any simulator or evaluation
backend (docs/architecture.md, "Folders").
"""

from .aggregate import AGGREGATIONS, aggregate_fitness, reduce_fitness
from .base import AskTellOptimiser, BestEver
from .catalogue import OPTIMISERS
from .esp import ESP
from .esp_group import ESPGroup
from .ga import STATE_SCHEMA_VERSION, GeneticAlgorithm
from .lookup import lookup
from .rng import BIT_GENERATORS, make_rng, rng_from_state, rng_state
from .selection import (
    SELECTIONS,
    make_selection,
    proportional,
    rank,
    roulette,
    tournament,
    truncation,
)
from .stats import GenerationStats, SanitisedFitness, sanitise_fitness

__all__ = [
    "AGGREGATIONS",
    "BIT_GENERATORS",
    "OPTIMISERS",
    "SELECTIONS",
    "STATE_SCHEMA_VERSION",
    "AskTellOptimiser",
    "BestEver",
    "ESP",
    "ESPGroup",
    "GenerationStats",
    "GeneticAlgorithm",
    "SanitisedFitness",
    "aggregate_fitness",
    "lookup",
    "make_rng",
    "make_selection",
    "proportional",
    "rank",
    "reduce_fitness",
    "rng_from_state",
    "rng_state",
    "roulette",
    "sanitise_fitness",
    "tournament",
    "truncation",
]
