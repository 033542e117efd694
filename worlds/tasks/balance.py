"""Pole balancing as a task that brings its own world: ``single_pole`` and ``double_pole``.

The cart-pole (:class:`evosub.worlds.pole.PoleWorld`) is the benchmark ESP and NEAT report
evaluation counts on, so the task *is* the problem: its parameters say which cart (velocities
seen or not, friction, start angle) and when an episode counts as balanced, and an experiment
that names it runs in ``world: pole``. Why a task parameter and not two stages: with and without
velocities are two problems (the second needs memory), each with its own published evaluation
count, not one problem learned incrementally.

Fitness is the number of actions both poles stay up, at most ``max_steps`` (Gomez & Miikkulainen
1999; Stanley & Miikkulainen 2002: solved at 100,000). The cart is pushed by the architecture's
signal ``signal`` (a module's ``force``, in [−1, 1] × 10 N), which drives the world's actuator
``force``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from evosub.worlds.pole import PoleConfig, double_pole, single_pole
from evosub.worlds.tasks.base import Bounds, Task, TaskError


@dataclass
class BalanceTask(Task):
    """Actions balanced, up to ``max_steps``; the cart is the task's own world.

    Attributes:
        velocities: Whether the network sees the velocities (False: the non-Markov task).
        max_steps: Actions after which an episode counts as balanced (and stops).
        initial_angle_deg: The long pole's start angle.
        initial_angle_spread_deg: Half-width of a seeded uniform spread of that angle.
        mu_c: Cart–track friction (0 as in the NEAT code; Wieland's 5e-4 is an option).
        signal: The controller signal that is the force: ``<module>.<name>``, or a bare name
            that exactly one module emits.
    """

    world: ClassVar[str | None] = "pole"
    signals: ClassVar[Mapping[str, str]] = {"force": "signal"}
    poles: ClassVar[int] = 2
    velocities: bool = True
    max_steps: int = 100_000
    initial_angle_deg: float = 4.5
    initial_angle_spread_deg: float = 0.0
    mu_c: float = 0.0
    signal: str = "force"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.max_steps < 1:
            raise TaskError(f"max_steps: got {self.max_steps} (expected an integer >= 1)")
        if not self.initial_angle_spread_deg >= 0:
            raise TaskError(
                f"initial_angle_spread_deg: got {self.initial_angle_spread_deg} (expected >= 0)"
            )
        if not self.mu_c >= 0:
            raise TaskError(f"mu_c: got {self.mu_c} (expected >= 0)")
        if not self.signal:
            raise TaskError("signal: empty (expected a controller signal, e.g. brain.force)")
        self._balanced = np.zeros(0)
        self._failed = np.zeros(0, dtype=bool)

    def world_config(self) -> PoleConfig:
        """The cart these parameters describe."""
        base = single_pole() if self.poles == 1 else double_pole()
        return replace(
            base,
            velocities=self.velocities,
            max_steps=self.max_steps,
            initial_angle_deg=self.initial_angle_deg,
            initial_angle_spread_deg=self.initial_angle_spread_deg,
            mu_c=self.mu_c,
        )

    def episode_steps(self) -> int:
        return self.max_steps

    def reset(self, batch: int, bounds: Bounds | None = None) -> None:
        del bounds
        self._balanced = np.zeros(batch)
        self._failed = np.zeros(batch, dtype=bool)

    def step(
        self,
        obs: Mapping[str, np.ndarray],
        commands: Mapping[str, np.ndarray],
        events: Mapping[str, np.ndarray],
        objects: np.ndarray | None = None,
    ) -> None:
        del obs, commands, objects
        self._balanced = np.asarray(events["balanced"], dtype=np.float64).copy()
        self._failed = np.asarray(events["failed"], dtype=bool).copy()

    def done(self) -> np.ndarray:
        return self._failed.copy()

    def fitness(self) -> np.ndarray:
        return self._balanced.copy()


@dataclass
class SinglePoleTask(BalanceTask):
    """The single long pole (12° bound)."""

    poles: ClassVar[int] = 1
