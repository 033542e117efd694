"""The stock optimisers by name: ``evolution.optimiser: ga`` or ``esp`` in an experiment file.

A new optimiser is a subclass of :class:`~evosub.evolution.base.AskTellOptimiser` and one entry
here (and its entry in the contract test); a user's own is named ``"package.module:Class"``.
"""

from __future__ import annotations

from evosub.registry import Registry

from .base import AskTellOptimiser
from .esp import ESP
from .ga import GeneticAlgorithm

#: Optimiser classes by name (read-only).
OPTIMISERS: Registry[type[AskTellOptimiser]] = Registry(
    "optimiser", {"ga": GeneticAlgorithm, "esp": ESP}, base=AskTellOptimiser
)
