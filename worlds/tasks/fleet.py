"""The six scenarios of the ESP robots paper as per-robot fitness (docs/scenarios_r8.md).

The paper names its scenarios — obstacle avoidance, individual and team waypoint seeking,
predator-prey, mutualism, parasitism — but gives no fitness functions. Each here is a sum of a
few per-robot terms, weighted per team, so that the behaviour the paper reports is what pays
and nothing else does:

- ``speed``: per step alive, the robot's speed over the vehicle's top speed (moving, not
  idling; a dead robot earns nothing more, so surviving pays);
- ``visit``: per first visit the world credits the robot with (``reached``);
- ``complete``: per waypoint satisfied that the robot had visited (``completed``: shared by
  all its visitors, so helping a teammate finish a complex goal pays);
- ``near`` / ``apart``: per step alive with an opponent-team robot seen within ``distance`` m
  (by the robot's own opponent sensors: line of sight, 24 m) / with none seen that close;
- ``crash``: subtracted once per death by collision.

Per-step terms are divided by ``life`` (the trial's steps), so they are shares of the trial in
[0, 1]; counts are not. Weights are pairs per team: ``_red`` and ``_green``. The task sees
every robot (``multi_robot``) and scores every robot (``per_robot``: ``fitness()`` is
``(P, robots)``), from the world's events and readings alone, with numpy only.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from evosub.worlds.tasks.base import Task, TaskError

TERMS = ("speed", "visit", "complete", "near", "apart")


@dataclass
class FleetTask(Task):
    """Per-robot fitness of a fleet world: a weighted sum of the module docstring's terms."""

    per_robot: ClassVar[bool] = True
    multi_robot: ClassVar[bool] = True
    speed_red: float = 0.0
    speed_green: float = 0.0
    visit_red: float = 0.0
    visit_green: float = 0.0
    complete_red: float = 0.0
    complete_green: float = 0.0
    near_red: float = 0.0
    near_green: float = 0.0
    apart_red: float = 0.0
    apart_green: float = 0.0
    crash: float = 0.0
    distance: float = 2.0
    top_speed: float = 0.5

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.distance > 0 or not self.top_speed > 0:
            raise TaskError(f"fleet distance and top_speed: got {self.distance} and "
                            f"{self.top_speed} (expected both > 0)")
        self._score = np.zeros((0, 0))
        self._alive = np.zeros((0, 0), dtype=bool)

    def weights(self, team: np.ndarray) -> dict[str, np.ndarray]:
        """Each term's weight for robots of ``team`` (0 red, 1 green), same shape."""
        return {t: np.where(team == 0, getattr(self, f"{t}_red"), getattr(self, f"{t}_green"))
                for t in TERMS}

    def reset(self, batch: int, bounds: object = None) -> None:
        self._score = np.zeros((batch, 0))
        self._alive = np.ones((batch, 0), dtype=bool)

    def step(self, obs: Mapping[str, np.ndarray], commands: Mapping[str, np.ndarray],
             events: Mapping[str, np.ndarray], objects: np.ndarray | None = None) -> None:
        alive = np.asarray(events["alive"], dtype=bool)
        if self._score.shape != alive.shape:
            self._score = np.zeros(alive.shape)
        w = self.weights(np.asarray(events["team"]))
        per_step = w["speed"] * obs["speed"][..., 0] / self.top_speed
        near = obs["opponent_robots"].min(axis=-1) <= self.distance
        per_step = per_step + np.where(near, w["near"], w["apart"])
        self._score += np.where(alive, per_step, 0.0) / self.life
        self._score += w["visit"] * events["reached"] + w["complete"] * events["completed"]
        self._score -= self.crash * np.asarray(events["collision"], dtype=float)
        self._alive = alive

    def done(self) -> np.ndarray:
        """Every robot of the entry is dead: nothing can change any score."""
        if not self._alive.size:
            return np.zeros(len(self._alive), dtype=bool)
        return np.asarray(~self._alive.any(axis=-1))

    def fitness(self) -> np.ndarray:
        """``(P, robots)``."""
        return self._score.copy()


@dataclass
class AvoidTask(FleetTask):
    """Obstacle avoidance: keep moving fast, never hit anything."""

    speed_red: float = 1.0
    speed_green: float = 1.0
    crash: float = 0.5


@dataclass
class WaypointTask(FleetTask):
    """Individual waypoint seeking: every first visit to a goal of one's team pays one, on top
    of a small share for safe motion (so trained avoiders keep avoiding while they learn)."""

    speed_red: float = 0.1
    speed_green: float = 0.1
    visit_red: float = 1.0
    visit_green: float = 1.0
    crash: float = 0.5


@dataclass
class TeamWaypointTask(FleetTask):
    """Team waypoint seeking: goals need several robots; a visit pays a little, the goal's
    completion pays every robot that visited it — going alone to a two-robot goal is worth a
    quarter of arriving together."""

    speed_red: float = 0.1
    speed_green: float = 0.1
    visit_red: float = 0.25
    visit_green: float = 0.25
    complete_red: float = 1.0
    complete_green: float = 1.0
    crash: float = 0.5


@dataclass
class PredatorPreyTask(FleetTask):
    """Red hunts green: a predator earns the share of the trial it has a prey within
    ``distance``; a prey earns the share it is alive with no predator that close."""

    near_red: float = 1.0
    apart_green: float = 1.0
    crash: float = 0.5


@dataclass
class MutualismTask(FleetTask):
    """Both teams gain from company of the other colour: each robot earns the share of the trial
    it has a robot of the other team within ``distance`` (and none gains at the other's
    cost)."""

    near_red: float = 1.0
    near_green: float = 1.0
    crash: float = 0.5


@dataclass
class ParasitismTask(FleetTask):
    """Green parasites, red hosts: hosts seek their waypoints and pay for every step a parasite
    is near; parasites earn exactly those steps."""

    speed_red: float = 0.1
    visit_red: float = 1.0
    near_red: float = -0.5
    near_green: float = 1.0
    crash: float = 0.5
