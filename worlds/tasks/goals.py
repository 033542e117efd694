"""The behaviour-switching paper's two fitness functions: obstacle avoidance alone (§3.3) and
reaching every goal among moving obstacles (§4.2)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from evosub.worlds.tasks.base import Bounds, Task, TaskError


@dataclass
class StraightAvoidTask(Task):
    """§3.3: full speed straight ahead in free space scores most; each collision costs.

    Per control step ``max(0, V) (1 − √Δv) − penalty · collision``, with ``V = (l + r)/2``
    and ``Δv = |l − r| / 2`` of the wheel commands applied, summed over the episode and
    divided by its steps (1 at best). Standing still scores 0 ("if the robot does not do
    anything, accumulate 0 score"), driving straight into a wall collides step after step.
    ``penalty`` is the paper's "weighted factor of collision punishment", 10.
    """

    penalty: float = 10.0

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.penalty < 0:
            raise TaskError(f"straight_avoid.penalty: got {self.penalty} (expected >= 0)")

    def reset(self, batch: int, bounds: Bounds | None = None) -> None:
        super().reset(batch, bounds)
        self._score = np.zeros(batch)
        self.collisions = np.zeros(batch, dtype=np.int64)

    def step(
        self,
        obs: Mapping[str, np.ndarray],
        commands: Mapping[str, np.ndarray],
        events: Mapping[str, np.ndarray],
        objects: np.ndarray | None = None,
    ) -> None:
        del obs, commands, objects
        wheels = np.asarray(events["wheels"], dtype=float)
        v = 0.5 * (wheels[:, 0] + wheels[:, 1])
        dv = 0.5 * np.abs(wheels[:, 0] - wheels[:, 1])
        hit = np.asarray(events["collision"], dtype=bool)
        self._score += np.maximum(v, 0.0) * (1.0 - np.sqrt(dv)) - self.penalty * hit
        self.collisions += hit

    def done(self) -> np.ndarray:
        return np.zeros(len(self._score), dtype=bool)

    def fitness(self) -> np.ndarray:
        return self._score / self.life


@dataclass
class GoalsTask(Task):
    """§4.2: ``full`` for every goal reached without a collision; 0 on a collision or a
    deadlock; in between, ``full`` × the share of the goals reached.

    A deadlock is the robot's centre staying within ``deadlock_distance`` m of one point for
    ``deadlock_steps`` control steps (the paper's "stops at some time step", ``s_{t+1} =
    s_t``: spinning on the spot is stopped too). The episode of an entry ends at its
    collision, its deadlock or its last goal. Needs a scene with goals (the ``goals_reached``
    and ``goals_left`` events of :mod:`evosub.worlds.scripted`).
    """

    needs_poses = True
    full: float = 2000.0
    deadlock_steps: int = 100
    deadlock_distance: float = 0.01

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.full <= 0:
            raise TaskError(f"goals.full: got {self.full} (expected > 0)")
        if self.deadlock_steps < 1:
            raise TaskError(f"goals.deadlock_steps: got {self.deadlock_steps} "
                            "(expected an integer >= 1)")
        if self.deadlock_distance < 0:
            raise TaskError(f"goals.deadlock_distance: got {self.deadlock_distance} "
                            "(expected a distance >= 0)")

    def reset(self, batch: int, bounds: Bounds | None = None) -> None:
        super().reset(batch, bounds)
        self.reached = np.zeros(batch, dtype=np.int64)
        self.total = np.zeros(batch, dtype=np.int64)
        self.collided = np.zeros(batch, dtype=bool)
        self.deadlocked = np.zeros(batch, dtype=bool)
        self._left = np.full(batch, -1, dtype=np.int64)
        self._anchor = np.full((batch, 2), np.nan)
        self._since = np.zeros(batch, dtype=np.int64)

    def see_poses(self, poses: np.ndarray) -> None:
        xy = np.asarray(poses, dtype=float)[:, :2]
        moved = ~(np.hypot(*(xy - self._anchor).T) <= self.deadlock_distance)  # NaN: moved
        live = ~self.done()
        self._anchor = np.where((moved & live)[:, None], xy, self._anchor)
        self._since = np.where(moved, 0, self._since + live)
        self.deadlocked |= live & (self._since >= self.deadlock_steps)

    def step(
        self,
        obs: Mapping[str, np.ndarray],
        commands: Mapping[str, np.ndarray],
        events: Mapping[str, np.ndarray],
        objects: np.ndarray | None = None,
    ) -> None:
        del obs, commands, objects
        if "goals_left" not in events:
            raise TaskError("the goals task needs a scene with goals (scene 'goals:')")
        live = ~self.done()
        got = np.asarray(events["goals_reached"], dtype=np.int64)
        self._left = np.asarray(events["goals_left"], dtype=np.int64)
        self.reached += np.where(live, got, 0)
        self.total = self.reached + self._left
        self.collided |= live & np.asarray(events["collision"], dtype=bool)

    def done(self) -> np.ndarray:
        return self.collided | self.deadlocked | (self._left == 0)

    def fitness(self) -> np.ndarray:
        share = self.reached / np.maximum(self.total, 1)
        return np.where(self.collided | self.deadlocked, 0.0, self.full * share)


__all__ = ["GoalsTask", "StraightAvoidTask"]
