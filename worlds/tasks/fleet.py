"""The six scenarios of the ESP robots paper as per-robot fitness (docs/scenarios_r8.md).

The paper names its scenarios — obstacle avoidance, individual and team waypoint seeking,
predator-prey, mutualism, parasitism — but gives no fitness functions. Each here is a sum of a
few per-robot terms, weighted per team, so that the behaviour the paper reports is what pays
and nothing else does:

- ``explore``: new ground — cells of side ``cell`` (1 m) the robot's centre has entered,
  times ``cell``, over ``top_speed`` × ``life``: with the fleet worlds' 1 s control step, about
  1 for a robot that drives straight at top speed all trial. This is the term that pays
  travelling. The paper says its robots learn "safely moving about their environment" and
  names no measure; new cells (not distance driven, not distance from the start) is chosen
  because a robot circling in place drives far and earns almost nothing, and one that shuttles
  back and forth along a corridor earns its length once, so only roaming keeps paying;
- ``speed``: per step alive, the robot's speed over the vehicle's top speed. No scenario
  weights it any more: it paid circling in place (docs/results/r8/README.md), which drives
  fast and goes nowhere;
- ``visit``: per first visit the world credits the robot with (``reached``);
- ``complete``: per waypoint satisfied that the robot had visited (``completed``: shared by
  all its visitors, so helping a teammate finish a complex goal pays);
- ``near`` / ``apart``: per step alive with an opponent-team robot seen within ``distance`` m
  (by the robot's own opponent sensors: line of sight, 24 m) / with none seen that close;
- ``dead``: the share of the trial left when the robot died, counted once at its death (so a
  trial that ends early because every robot is dead counts it in full). Predator-prey and
  parasitism weight it for the hunted side, at what being caught costs per step: otherwise
  dying is the cheapest escape (a wreck is not sensed, so no predator is "near" it any more),
  and in the first mixed-start predator-prey run three of the four prey champions crashed in
  their first steps (docs/results/r8/README.md);
- ``crash``: subtracted once per death by collision.

Per-step terms are divided by ``life`` (the trial's steps), so they are shares of the trial in
[0, 1]; counts are not. Weights are pairs per team: ``_red`` and ``_green``. The task sees
every robot (``multi_robot``) and scores every robot (``per_robot``: ``fitness()`` is
``(P, robots)``), from the world's events, readings and poses (``needs_poses``), with numpy
only; the cells are :class:`~evosub.worlds.tasks.coverage.CoverageGrid`'s over the map's box
(``bounds``), one row per robot.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from evosub.worlds.tasks.base import Bounds, Task, TaskError
from evosub.worlds.tasks.coverage import CoverageGrid

TERMS = ("speed", "explore", "visit", "complete", "near", "apart", "dead")
CRASH = 0.02
"""Every scenario's cost of a death by collision, on top of the income the death ends (the
paper: "both involved robots would lose points"). It is small on purpose: in a 400-step trial
a robot that merely crawls ahead at 0.02 m/s covers about 8 m (0.045), and a cost that dwarfs
that makes every network that moves faster — and so, before it has learned to steer, crashes —
score below the crawlers. At 0.5, 21 generations of obstacle avoidance kept every best network
at 0.02-0.1; at 0.1, 120 generations did (the robots crawled straight ahead and survived,
docs/results/r8/README.md). At 0.02 a robot that drives at 0.1 m/s for 15 m and then crashes
beats a crawler, and one that drives and survives beats both."""


@dataclass
class FleetTask(Task):
    """Per-robot fitness of a fleet world: a weighted sum of the module docstring's terms."""

    per_robot: ClassVar[bool] = True
    multi_robot: ClassVar[bool] = True
    needs_poses: ClassVar[bool] = True
    speed_red: float = 0.0
    speed_green: float = 0.0
    explore_red: float = 0.0
    explore_green: float = 0.0
    visit_red: float = 0.0
    visit_green: float = 0.0
    complete_red: float = 0.0
    complete_green: float = 0.0
    near_red: float = 0.0
    near_green: float = 0.0
    apart_red: float = 0.0
    apart_green: float = 0.0
    dead_red: float = 0.0
    dead_green: float = 0.0
    crash: float = 0.0
    distance: float = 2.0
    top_speed: float = 0.5
    cell: float = 1.0

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.distance > 0 or not self.top_speed > 0 or not self.cell > 0:
            raise TaskError(f"fleet distance, top_speed and cell: got {self.distance}, "
                            f"{self.top_speed} and {self.cell} (expected all > 0)")
        self._score = np.zeros((0, 0))
        self._alive = np.zeros((0, 0), dtype=bool)
        self._team = np.zeros((0, 0), dtype=np.int64)
        self._bounds: Bounds | None = None
        self._grid: CoverageGrid | None = None
        self._steps = 0

    def weights(self, team: np.ndarray) -> dict[str, np.ndarray]:
        """Each term's weight for robots of ``team`` (0 red, 1 green), same shape."""
        return {t: np.where(team == 0, getattr(self, f"{t}_red"), getattr(self, f"{t}_green"))
                for t in TERMS}

    def reset(self, batch: int, bounds: Bounds | None = None) -> None:
        """``bounds``: the map's box, needed when a team weights ``explore``."""
        if bounds is None and (self.explore_red or self.explore_green):
            raise TaskError("a fleet task that weights explore needs the map's bounds (its "
                            "cells cover the map's box)")
        self._score = np.zeros((batch, 0))
        self._alive = np.ones((batch, 0), dtype=bool)
        self._bounds, self._grid = bounds, None
        self._steps = 0

    def see_poses(self, poses: np.ndarray) -> None:
        """Every robot's pose ``(P, robots, 3)`` at the start and after every step: the cells
        its centre enters (a dead robot stands still, so it enters no more)."""
        poses = np.asarray(poses, dtype=float)
        p, r = poses.shape[:2]
        if self._bounds is None:
            return
        if self._grid is None or self._grid.visited.shape[0] != p * r:
            self._grid = CoverageGrid(self._bounds, self.cell, p * r)
        self._grid.visit(poses[..., :2].reshape(p * r, 2))

    def explored(self) -> np.ndarray:
        """``(P, robots)`` the explore term before its weight: new ground over the most a
        robot driving at ``top_speed`` for ``life`` steps of 1 s could cover."""
        if self._grid is None:
            return np.zeros(self._score.shape)
        cells = self._grid.counts().reshape(self._score.shape)
        return cells * self.cell / (self.top_speed * self.life)

    def step(self, obs: Mapping[str, np.ndarray], commands: Mapping[str, np.ndarray],
             events: Mapping[str, np.ndarray], objects: np.ndarray | None = None) -> None:
        alive = np.asarray(events["alive"], dtype=bool)
        if self._score.shape != alive.shape:
            self._score = np.zeros(alive.shape)
            self._alive = np.ones(alive.shape, dtype=bool)
        self._steps += 1
        self._team = np.asarray(events["team"])
        w = self.weights(self._team)
        per_step = w["speed"] * obs["speed"][..., 0] / self.top_speed
        near = obs["opponent_robots"].min(axis=-1) <= self.distance
        per_step = per_step + np.where(near, w["near"], w["apart"])
        self._score += np.where(alive, per_step, 0.0) / self.life
        self._score += w["visit"] * events["reached"] + w["complete"] * events["completed"]
        self._score -= self.crash * np.asarray(events["collision"], dtype=float)
        died = self._alive & ~alive
        self._score += np.where(died, w["dead"] * max(self.life - self._steps, 0) / self.life, 0.0)
        self._alive = alive

    def done(self) -> np.ndarray:
        """Every robot of the entry is dead: nothing can change any score."""
        if not self._alive.size:
            return np.zeros(len(self._alive), dtype=bool)
        return np.asarray(~self._alive.any(axis=-1))

    def fitness(self) -> np.ndarray:
        """``(P, robots)``."""
        if self._grid is None or not self._score.size:
            return self._score.copy()
        explore = self.weights(np.broadcast_to(self._team, self._score.shape))["explore"]
        return self._score + explore * self.explored()


@dataclass
class AvoidTask(FleetTask):
    """Obstacle avoidance ("safely moving about their environment"): new ground covered, and
    never hitting anything — a crash ends the income and costs :data:`CRASH` more."""

    explore_red: float = 1.0
    explore_green: float = 1.0
    crash: float = CRASH


@dataclass
class WaypointTask(FleetTask):
    """Individual waypoint seeking: every first visit to a goal of one's team pays one, on top
    of a quarter for new ground (finding goals one cannot see needs roaming; trained avoiders
    keep their income while they learn to seek)."""

    explore_red: float = 0.25
    explore_green: float = 0.25
    visit_red: float = 1.0
    visit_green: float = 1.0
    crash: float = CRASH


@dataclass
class TeamWaypointTask(FleetTask):
    """Team waypoint seeking: goals need several robots; a visit pays a little, the goal's
    completion pays every robot that visited it — going alone to a two-robot goal is worth a
    quarter of arriving together. New ground pays a quarter, as in waypoint seeking."""

    explore_red: float = 0.25
    explore_green: float = 0.25
    visit_red: float = 0.25
    visit_green: float = 0.25
    complete_red: float = 1.0
    complete_green: float = 1.0
    crash: float = CRASH


@dataclass
class PredatorPreyTask(FleetTask):
    """Red hunts green: a predator earns the share of the trial it has a prey within
    ``distance``, and a quarter for new ground (a predator that waits in place for prey that
    start at the other end of the floor finds none). A prey forages — new ground pays it in
    full — and loses the share of the trial a predator is that close: it must keep moving and
    keep away. (Paying a prey for being alive and apart, as before, paid hiding in place.) A
    prey that dies is caught: it pays for the rest of the trial as if a predator were near
    (``dead``), or crashing would be its cheapest escape."""

    explore_red: float = 0.25
    explore_green: float = 1.0
    near_red: float = 1.0
    near_green: float = -1.0
    dead_green: float = -1.0
    crash: float = CRASH


@dataclass
class MutualismTask(FleetTask):
    """Both teams gain from company of the other colour: each robot earns the share of the trial
    it has a robot of the other team within ``distance`` (and none gains at the other's
    cost), and a quarter for new ground, so that partners who start apart are found."""

    explore_red: float = 0.25
    explore_green: float = 0.25
    near_red: float = 1.0
    near_green: float = 1.0
    crash: float = CRASH


@dataclass
class ParasitismTask(FleetTask):
    """Green parasites, red hosts: hosts seek their waypoints (and new ground, as in waypoint
    seeking) and pay for every step a parasite is near; parasites earn exactly those steps, and
    a quarter for new ground, so that hosts are found. A host that dies pays for the rest of
    the trial what a parasite near it costs (``dead``), or crashing would shake one off."""

    explore_red: float = 0.25
    explore_green: float = 0.25
    visit_red: float = 1.0
    near_red: float = -0.5
    near_green: float = 1.0
    dead_red: float = -0.5
    crash: float = CRASH
