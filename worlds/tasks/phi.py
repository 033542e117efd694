"""The evolution-and-learning chapter's navigation fitness Φ (§1.3 / §1.5.1) and its collecting
variant.

- ``phi``: Φ = V (1 − √Δv) (1 − i) per action, with V = (|l| + |r|) / 2 the mean absolute wheel
  speed, Δv = |l − r| / 2 the wheel-speed difference (commands in [−1, 1], i.e. the seed's
  ±0.5 doubled) and i the most active IR sensor; accumulated over the life and normalised by the
  life limit (the episode's steps, 200 actions), so a robot whose battery runs out scores 0 for
  the rest of its life. The wheels used are those the world applied, which an empty battery
  zeroes.
- ``collect``: Φ plus ``grasp_bonus`` per object grasped and ``release_bonus`` per grasped object
  whose centre later lies outside the arena (the bounding box of its walls) while not held, each
  counted once per object — a robot can collect and release at most every object once.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar, Protocol

import numpy as np

from evosub.worlds.tasks.base import Bounds, Task, TaskError


class ObjectLedger:
    """Which objects a robot has held, and which of those it let lie outside the arena.

    What the collect task's bonuses count, kept apart from the task so that the behaviour
    meter (:mod:`evosub.worlds.behaviour`) counts exactly what the fitness paid for, from the
    same rule: an object is *held* once the world's ``holding`` event has named it, and *out*
    once it lies outside ``bounds`` (the wall box) while not held after having been held — so
    an object pushed or seen outside without a grasp earns nothing, and each counts once.

    Attributes:
        held: ``(P, K)`` objects held at some step so far.
        out: ``(P, K)`` held objects that later lay outside the arena unheld.
    """

    def __init__(self, batch: int, bounds: Bounds) -> None:
        self.bounds = bounds
        self.held = np.zeros((batch, 0), dtype=bool)
        self.out = np.zeros((batch, 0), dtype=bool)

    def update(
        self, holding: np.ndarray, objects: np.ndarray, active: np.ndarray | None = None
    ) -> None:
        """One step: ``holding`` ``(P,)`` (index of the object held, −1 none), ``objects``
        ``(P, K, 3)``; only the entries of the boolean mask ``active`` (default all) change."""
        p, k = objects.shape[:2]
        if self.held.shape != (p, k):
            self.held = np.zeros((p, k), dtype=bool)
            self.out = np.zeros((p, k), dtype=bool)
        holding = np.asarray(holding).astype(np.int64)
        now = np.zeros((p, k), dtype=bool)
        rows = np.flatnonzero(holding >= 0)
        now[rows, holding[rows]] = True
        x0, y0, x1, y1 = self.bounds
        x, y = objects[..., 0], objects[..., 1]
        outside = (x < x0) | (x > x1) | (y < y0) | (y > y1)
        if active is None:
            self.held |= now
            self.out |= outside & self.held & ~now
        else:
            keep = np.asarray(active, dtype=bool)[:, None]
            self.held |= now & keep
            self.out |= outside & self.held & ~now & keep


@dataclass
class PhiTask(Task):
    """The evolution-and-learning chapter's navigation fitness Φ (eq. 1.1), accumulated per action.

    Attributes:
        life: Actions the life is normalised by; set by the evaluator to the episode's steps.
    """

    reads: ClassVar[frozenset[str] | None] = frozenset({"wheels", "battery_empty", "on_charger"})

    def __post_init__(self) -> None:
        super().__post_init__()
        self._sum = np.zeros(0)
        self._dead = np.zeros(0, dtype=np.int64)

    def reset(self, batch: int, bounds: Bounds | None = None) -> None:
        """Start a new episode for ``batch`` entries."""
        del bounds
        self._sum = np.zeros(batch)
        self._dead = np.zeros(batch, dtype=np.int64)

    def start_trial(self, trial: int, side: np.ndarray) -> None:
        """A trial starts (the world re-placed the robot and refilled its battery).

        ``side`` ``(P,)`` is each entry's reward alternative during the trial (see
        :mod:`evosub.worlds.episode`); Φ does not care.
        """
        del trial, side
        self._dead = np.zeros_like(self._dead)

    def end_trial(self, trial: int) -> None:
        """The trial's last step was taken."""
        del trial

    def phi(self, obs: Mapping[str, np.ndarray], events: Mapping[str, np.ndarray]) -> np.ndarray:
        """Φ of the last action, ``(P,)``."""
        wheels = np.asarray(events["wheels"], dtype=float)
        left, right = wheels[:, 0], wheels[:, 1]
        v = 0.5 * (np.abs(left) + np.abs(right))
        dv = np.minimum(0.5 * np.abs(left - right), 1.0)
        # np.minimum/np.maximum and the method: the same numbers as np.clip(np.max(...)),
        # without the two Python wrappers, every control step
        i = np.minimum(np.maximum(obs["ir"].max(axis=1), 0.0), 1.0)
        return v * (1.0 - np.sqrt(dv)) * (1.0 - i)

    def step(
        self,
        obs: Mapping[str, np.ndarray],
        commands: Mapping[str, np.ndarray],
        events: Mapping[str, np.ndarray],
        objects: np.ndarray | None = None,
    ) -> None:
        """Account for one control step."""
        del commands, objects
        self._sum = self._sum + self.phi(obs, events)
        dead = np.asarray(events["battery_empty"], bool) & ~np.asarray(events["on_charger"], bool)
        self._dead = np.where(dead, self._dead + 1, 0)

    def done(self) -> np.ndarray:
        """``(P,)``: nothing can change the fitness any more (an empty battery off the charger).

        The robot cannot move again, so every later Φ is exactly 0: stopping the episode early
        gives the same fitness, bit for bit.
        """
        return self._dead > 0

    def fitness(self) -> np.ndarray:
        """``(P,)`` fitness of the episode so far."""
        return self._sum / self.life


@dataclass
class CollectTask(PhiTask):
    """Φ plus bonuses for collecting objects and releasing them outside the arena (§1.5.1).

    Attributes:
        grasp_bonus: Per object grasped (once per object).
        release_bonus: Per grasped object released outside the arena (once per object).
        settle: Steps an empty robot waits before its episode may stop, so that an object it
            released just before has landed.
    """

    needs_objects: ClassVar[bool] = True
    needs_gripper: ClassVar[bool] = True
    reads: ClassVar[frozenset[str] | None] = frozenset(
        {"wheels", "battery_empty", "on_charger", "holding"})
    grasp_bonus: float = 0.5
    release_bonus: float = 0.5
    settle: int = 10

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.settle < 0:
            raise TaskError(f"settle: got {self.settle} (expected an integer >= 0)")
        self._ledger = ObjectLedger(0, (-np.inf, -np.inf, np.inf, np.inf))

    def reset(self, batch: int, bounds: Bounds | None = None) -> None:
        super().reset(batch)
        if bounds is None:
            raise TaskError("the collect task needs the arena's bounds")
        self._ledger = ObjectLedger(batch, bounds)

    def step(
        self,
        obs: Mapping[str, np.ndarray],
        commands: Mapping[str, np.ndarray],
        events: Mapping[str, np.ndarray],
        objects: np.ndarray | None = None,
    ) -> None:
        super().step(obs, commands, events)
        if objects is None:
            raise TaskError("the collect task needs the object positions every step")
        self._ledger.update(events["holding"], objects)

    def done(self) -> np.ndarray:
        return self._dead > self.settle

    def fitness(self) -> np.ndarray:
        ledger = self._ledger
        bonus = self.grasp_bonus * ledger.held.sum(axis=1) + self.release_bonus * ledger.out.sum(
            axis=1
        )
        if bonus.shape != self._sum.shape:  # no step taken yet
            bonus = np.zeros_like(self._sum)
        return super().fitness() + bonus


class Battery(Protocol):
    """What :func:`phi_ceiling_without_recharge` needs of a battery (``robots.BatterySpec``)."""

    def seconds_of_life(self, speed: float) -> float: ...


def phi_ceiling_without_recharge(battery: Battery, control_dt: float, steps: int) -> float:
    """The most Φ a robot that never recharges can score: the evolution-and-learning chapter's
    "maximum without recharging".

    Φ per action is at most V, the mean absolute wheel command (Δv = 0, no IR lit), and a robot
    driving at V lives ``battery.seconds_of_life(V) / control_dt`` actions of the ``steps`` the
    life is normalised by; the bound is the best V. Evolution can only beat it by recharging. It
    depends on the action time: with the evolution-and-learning chapter's 40–60 s battery and 200
    actions it is 0.40 at
    0.5 s per action and 0.67 at 0.3 s.
    """
    speeds = np.linspace(0.0, 1.0, 1001)
    lives = np.array([battery.seconds_of_life(float(v)) for v in speeds]) / control_dt
    return float(np.max(speeds * np.minimum(np.floor(lives + 1e-9), steps)) / steps)
