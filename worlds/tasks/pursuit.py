"""The evolution-and-learning chapter §1.4's pursuit: predator and prey, scored by time to contact.

A tournament ends "either when the predator touched the prey or after 500 motor updates"; its
fitness is "TimetoContact normalized by the maximum number of motor updates (500) TtC for the
predator pr, and 1 - TtC for the prey py ... where 0 is worst". Read literally, that pays the
predator for catching late and the prey for being caught early — the opposite of what each
species is selected for, and of the chapter's own reading of its results ("the predators
profited of the learning ability and reported almost always better performance than the prey"
in the condition where they catch the prey fastest). The meaningful assignment, used here, is
the other way round:

* predator: ``1 − TtC / life`` — 1 for an instant catch, 0 (the worst) when the prey escapes
  for the whole tournament;
* prey: ``TtC / life`` — 1 (the best) for surviving the whole tournament, near 0 when caught at
  once.

``TtC`` is the number of control steps until the robots touch (the world's ``contact``
event, :mod:`evosub.worlds.contact`), ``life`` (the episode's steps, 500 in the chapter) when
they never do. The two fitnesses sum to 1 in every tournament, as a zero-sum contest's should.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from evosub.worlds.tasks.base import Bounds, Task, TaskError


@dataclass
class PursuitTask(Task):
    """Time to contact between a predator and its prey, one fitness per robot.

    The task sees every robot (``multi_robot``): ``step`` gets observations ``(P, robots,
    width)`` and events ``(P, robots)``, and ``fitness`` returns ``(P, robots)``
    (``per_robot``) — the predator's column ``1 − TtC/life``, every other robot's (the prey)
    ``TtC/life`` (see the module docstring for why this way round). An entry is ``done`` once
    its robots have touched: the tournament is over and nothing changes its fitness any more.
    One episode is one tournament; the chapter's 10 tournaments per individual are 10
    evaluation trials, averaged.

    Attributes:
        predator: The robot index of the predator in the scene (``predator_prey``: 0).
    """

    per_robot: ClassVar[bool] = True
    multi_robot: ClassVar[bool] = True
    life: int = 500
    predator: int = 0

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.predator < 0:
            raise TaskError(f"pursuit.predator: got {self.predator} (expected a robot index >= 0)")

    def reset(self, batch: int, bounds: Bounds | None = None) -> None:
        super().reset(batch, bounds)
        self._steps = np.zeros(batch, dtype=np.int64)
        self._caught = np.zeros(batch, dtype=bool)
        self._robots = max(2, self.predator + 1)

    def start_trial(self, trial: int, side: np.ndarray) -> None:
        del side
        if trial > 0:
            raise TaskError("pursuit scores one tournament per episode (several tournaments "
                            "are several evaluation trials, not trials of one episode)")

    def step(
        self,
        obs: Mapping[str, np.ndarray],
        commands: Mapping[str, np.ndarray],
        events: Mapping[str, np.ndarray],
        objects: np.ndarray | None = None,
    ) -> None:
        """Count the step of every tournament still on; stop the clock at contact."""
        del obs, commands, objects
        contact = np.asarray(events["contact"], dtype=bool)
        if contact.ndim != 2 or contact.shape[1] <= self.predator:
            raise TaskError(
                f"pursuit needs every robot's events (batch, robots) with the predator "
                f"(robot {self.predator}) among them, got contact of shape {contact.shape}"
            )
        self._robots = contact.shape[1]
        on = ~self._caught
        self._steps = self._steps + on
        self._caught = self._caught | (on & contact[:, self.predator])

    def done(self) -> np.ndarray:
        return self._caught.copy()

    def time_to_contact(self) -> np.ndarray:
        """``(P,)`` control steps until contact; ``life`` for a prey never caught (so far)."""
        return np.where(self._caught, self._steps, self.life)

    def fitness(self) -> np.ndarray:
        """``(P, robots)``: predator ``1 − TtC/life``, the others ``TtC/life``."""
        share = self.time_to_contact() / self.life
        out = np.repeat(share[:, None], self._robots, axis=1)
        out[:, self.predator] = 1.0 - share
        return out
