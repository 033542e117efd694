"""What every task is: fitness accumulated over an episode from what a robot sensed, did and caused.

A task sees, after every control step, the observation ``(P, width)`` per channel, the commands
``(P, width)`` per actuator, the world's events ``(P,)`` (``(P, 2)`` for ``wheels``), and — if it
asks for them (``needs_objects``) — the object positions ``(P, K, 3)``; a ``multi_robot`` task sees
every robot, the robot axis kept. It uses numpy only, so the
same fitness can score episodes from another engine or from a real robot's log.

A task's parameters are its dataclass fields (``life`` excepted: the episode's length, set by the
evaluator); the experiment reader checks a file's ``task.params`` against them once
(:func:`evosub.worlds.tasks.task_params`), and the task's ``__post_init__`` checks their ranges.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np


class TaskError(ValueError):
    """A task name or parameter that does not exist or is out of range."""


Bounds = tuple[float, float, float, float]  # x_min, y_min, x_max, y_max


@dataclass
class Task:
    """The base of every task: the hooks the episode runner calls, and a fitness.

    Attributes:
        life: Control steps the fitness is normalised by (the episode's steps).
        needs_objects: Whether ``step`` needs the object positions.
        needs_poses: Whether the task is shown the robot's pose (:meth:`see_poses`): no
            sensor channel carries it, and a coverage score is made of it.
        reads: The events :meth:`step` reads, or ``None``: any. The episode runner then has
            the world make those alone each step (where it can: ``events_of``), and fetches
            any other one the step asks for after all, so a wrong list costs time, never a
            number.
        world: The world the task brings with it (``"pole"``: the cart-pole), or ``None`` for
            a task scored in an experiment's scene.
        signals: ``{actuator: parameter}``: world actuators driven by a controller signal
            whose name is the task parameter ``parameter`` (the cart's ``force``).
        per_robot: Whether :meth:`fitness` scores every robot of the world, ``(P, robots)``,
            rather than the one controlled robot, ``(P,)``: several populations meeting in one
            episode each take their own column (the pursuit's predator and prey;
            :mod:`evosub.worlds.meeting`).
        multi_robot: Whether :meth:`step` is given every robot's observations, commands and
            events with the robot axis kept, ``(P, robots, width)`` / ``(P, robots)``, rather
            than robot 0's: a task about how robots meet needs them all.
    """

    needs_objects: ClassVar[bool] = False
    needs_gripper: ClassVar[bool] = False
    """Whether the task scores what a gripper does (it reads the ``holding`` event), so that
    its world must give a robot a gripper: checked when the experiment is read."""
    needs_poses: ClassVar[bool] = False
    reads: ClassVar[frozenset[str] | None] = None
    world: ClassVar[str | None] = None
    signals: ClassVar[Mapping[str, str]] = {}
    per_robot: ClassVar[bool] = False
    multi_robot: ClassVar[bool] = False
    life: int = 200

    def __post_init__(self) -> None:
        if self.life < 1:
            raise TaskError(f"life: got {self.life} (expected an integer >= 1)")

    def reset(self, batch: int, bounds: Bounds | None = None) -> None:
        """Start a new episode for ``batch`` entries (``bounds``: the arena's)."""

    def see_walls(self, walls: np.ndarray) -> None:
        """The arena's walls ``(S, 4)`` (each ``x0, y0, x1, y1``, its centre line), given by a
        runner that plays in a scene (``tasks.scene_walls``) before the first step and kept
        over resets: a task that scores what the robot can see (the coverage task's
        ``reach``) needs them."""

    def start_trial(self, trial: int, side: np.ndarray) -> None:
        """A trial starts; ``side`` ``(P,)`` is each entry's reward alternative during it."""

    def see_poses(self, poses: np.ndarray) -> None:
        """The robot's pose ``(P, 3)`` once a trial is set up and after every control step
        (called only when ``needs_poses``)."""

    def end_trial(self, trial: int) -> None:
        """The trial's last step was taken."""

    def step(
        self,
        obs: Mapping[str, np.ndarray],
        commands: Mapping[str, np.ndarray],
        events: Mapping[str, np.ndarray],
        objects: np.ndarray | None = None,
    ) -> None:
        """Account for one control step."""
        raise NotImplementedError

    def done(self) -> np.ndarray:
        """``(P,)``: nothing can change the entry's fitness before the next trial starts."""
        raise NotImplementedError

    def fitness(self) -> np.ndarray:
        """``(P,)`` fitness of the episode so far."""
        raise NotImplementedError

    def episode_steps(self) -> int | None:
        """The episode length the task itself sets (a benchmark's limit), or ``None``."""
        return None

    def world_config(self) -> Any:
        """The configuration of the world the task brings (``world`` is not ``None``)."""
        raise TaskError(f"{type(self).__name__} is scored in an experiment's scene")
