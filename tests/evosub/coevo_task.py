"""A tiny per-robot task for co-evolution tests: robot 0 chases, robot 1 keeps away.

Robot 0 scores 1 − (mean distance between the two robots) / (arena diagonal) and robot 1 its
complement, from the same episode: the simplest zero-sum pair of fitnesses that depends on
both controllers. Named in test files as ``coevo_task:ChaseTask`` (tests/evosub on the path,
``coevo_task`` allowed).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from evosub.worlds.tasks import Task


@dataclass
class ChaseTask(Task):
    """Mean distance between robots 0 and 1, as a fitness for each (see the module doc)."""

    per_robot: ClassVar[bool] = True
    multi_robot: ClassVar[bool] = True
    needs_poses: ClassVar[bool] = True

    def reset(self, batch, bounds=None):
        x0, y0, x1, y1 = bounds if bounds is not None else (0.0, 0.0, 1.0, 1.0)
        self._diagonal = float(np.hypot(x1 - x0, y1 - y0))
        self._sum = np.zeros(batch)
        self._steps = 0
        self._poses = None

    def see_poses(self, poses):
        assert poses.ndim == 3, "a multi_robot task sees every robot's pose"
        self._poses = poses

    def step(self, obs, commands, events, objects=None):
        assert obs["ir"].ndim == 3 and commands["wheels"].ndim == 3
        d = np.hypot(*(self._poses[:, 0, :2] - self._poses[:, 1, :2]).T)
        self._sum += d
        self._steps += 1

    def done(self):
        return np.zeros(self._sum.shape, dtype=bool)

    def fitness(self):
        mean = self._sum / max(self._steps, 1) / self._diagonal
        return np.stack([1.0 - mean, mean], axis=1)
