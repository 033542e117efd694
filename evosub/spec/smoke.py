"""``EVOSUB_SMOKE=1``: every experiment a command loads runs on a smoke-test budget.

What it is for: checking that a sequence of commands works — the README's, a script's, a new
experiment's — in seconds rather than hours, with nothing but an environment variable changed
(tests/test_readme.py runs the README this way). The numbers it produces mean nothing.

The budget: one generation per stage, trials of at most :data:`SMOKE_STEPS` control steps,
ESP members in at most two networks per generation, and the champion re-checked on one
validation episode. Population sizes, the world and the architecture are left as written, so
every code path the real run takes is still taken (the kinematic engine evaluates a whole
population in one batch, so a large population costs little). The shrunk spec is what the run
folder's ``spec.yaml`` records, so ``resume`` and ``replay`` of a smoke run stay small too.
"""

from __future__ import annotations

import os
from dataclasses import replace
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from evosub.spec.experiment import ExperimentSpec

SMOKE_ENV = "EVOSUB_SMOKE"
SMOKE_STEPS = 20
"""The longest trial under a smoke budget, in control steps."""


def smoke_enabled() -> bool:
    """Whether ``EVOSUB_SMOKE`` is set to anything but empty or ``0``."""
    return os.environ.get(SMOKE_ENV, "") not in ("", "0")


def smoke_budget(spec: ExperimentSpec) -> ExperimentSpec:
    """``spec`` on the smoke-test budget when ``EVOSUB_SMOKE`` is set, else ``spec`` itself."""
    if not smoke_enabled():
        return spec
    episode = spec.episode
    episode = replace(
        episode,
        steps=min(episode.steps, SMOKE_STEPS),
        trial_steps=None if episode.trial_steps is None
        else tuple(min(s, SMOKE_STEPS) for s in episode.trial_steps),
    )
    evolution = spec.evolution
    validation = evolution.validation
    evolution = replace(
        evolution,
        generations=min(evolution.generations, 1),
        esp=replace(evolution.esp, trials=min(evolution.esp.trials, 2)),
        validation=None if validation is None else replace(validation, top=1, episodes=1),
    )
    stages = tuple(replace(s, generations=None if s.generations is None
                           else min(s.generations, 1)) for s in spec.stages)
    return replace(spec, episode=episode, evolution=evolution, stages=stages)
