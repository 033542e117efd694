"""The CTRNN paper's reward-zone tasks (§3, §4) for episodes of trials
(:mod:`evosub.worlds.episode`)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from evosub.worlds.tasks.base import Bounds, Task, TaskError


@dataclass
class RewardTimeTask(Task):
    """The CTRNN paper §3: time on the reward zone, balanced between its two positions.

    Per epoch, ``f_k`` counts the steps spent on the reward zone in trials whose reward is
    alternative ``k``; the epoch scores ``(f_0 + f_1 − |f_0 − f_1|) / life`` (``life`` = the
    epoch's steps), so a robot that only ever finds one side scores 0 — "without taking the
    absolute difference … evolved controllers found the sub-optimal solution of only
    accumulating fitness in one end". Averaged over epochs (``aggregate: mean``) this is the
    seed's fitness exactly.
    """

    def reset(self, batch: int, bounds: Bounds | None = None) -> None:
        super().reset(batch, bounds)
        self._time = np.zeros((batch, 2))
        self._side = np.zeros(batch, dtype=np.int64)

    def start_trial(self, trial: int, side: np.ndarray) -> None:
        super().start_trial(trial, side)
        side = np.asarray(side, dtype=np.int64)
        if side.min(initial=0) < 0 or side.max(initial=0) > 1:
            raise TaskError("reward_time needs a reward schedule of exactly two zones")
        self._side = side

    def step(
        self,
        obs: Mapping[str, np.ndarray],
        commands: Mapping[str, np.ndarray],
        events: Mapping[str, np.ndarray],
        objects: np.ndarray | None = None,
    ) -> None:
        del obs, commands, objects
        on = np.asarray(events["on_reward"], dtype=float)
        self._time[np.arange(len(on)), self._side] += on

    def done(self) -> np.ndarray:
        return np.zeros(len(self._side), dtype=bool)

    def fitness(self) -> np.ndarray:
        f0, f1 = self._time[:, 0], self._time[:, 1]
        return (f0 + f1 - np.abs(f0 - f1)) / self.life


@dataclass
class RewardEndTask(Task):
    """The CTRNN paper §4: the number of trials an individual ends inside the reward zone.

    Stepping on an enabled poison zone kills the robot: it scores nothing for the rest of the
    epoch (and the epoch's remaining steps are skipped once every entry is dead). Summed over
    epochs (``aggregate: sum``) the maximum is epochs × trials — the seed's 20.
    """

    def reset(self, batch: int, bounds: Bounds | None = None) -> None:
        super().reset(batch, bounds)
        self._score = np.zeros(batch)
        self._killed = np.zeros(batch, dtype=bool)
        self._on = np.zeros(batch, dtype=bool)

    def start_trial(self, trial: int, side: np.ndarray) -> None:
        del trial, side
        self._on = np.zeros_like(self._killed)

    def step(
        self,
        obs: Mapping[str, np.ndarray],
        commands: Mapping[str, np.ndarray],
        events: Mapping[str, np.ndarray],
        objects: np.ndarray | None = None,
    ) -> None:
        del obs, commands, objects
        self._killed |= np.asarray(events["in_poison"], dtype=bool)
        self._on = np.asarray(events["on_reward"], dtype=bool) & ~self._killed

    def end_trial(self, trial: int) -> None:
        del trial
        self._score += self._on & ~self._killed

    def done(self) -> np.ndarray:
        return self._killed.copy()

    def fitness(self) -> np.ndarray:
        return self._score.copy()
