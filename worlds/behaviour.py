"""Behaviour metrics beside fitness: what a robot did in an episode, not what it scored.

Fitness alone let a degenerate strategy pass as reproduced (issue 11): a recharge champion that
parks on the charger and spins in place scores, yet never explores. So ``evosub replay`` and
``evosub assess`` also report what the robot did, per episode:

- **coverage**: the share of the arena's cells the robot's centre entered, on a grid of
  :data:`CELL` over the wall box (:func:`evosub.worlds.tasks.arena_bounds`);
- **the charger**: visits (entries into a zone of kind ``charger``), full recharges (visits in
  which the battery rose to :data:`FULL_CHARGE`), and the time spent on it;
- **laps** of a looping corridor: the net winding of the robot's centre around the arena's
  centre, where an obstacle makes the arena a loop (the evolution-and-learning chapter §1.3's
  corridor);
- **objects** (the collect task, §1.5): grasp events, objects grasped, and grasped objects left
  outside the arena — counted by the task's own :class:`~evosub.worlds.tasks.ObjectLedger`, so
  the meter and the fitness can never disagree on what was collected.

:class:`BehaviourMeter` is batched like the world: it is fed once per control step with the
whole batch — poses ``(P, robots, 3)``, readings ``{channel: (P, robots, width)}``, events
``{name: (P, robots)}`` — and updates every entry with numpy over the batch axis. It measures
robot 0, the robot the controller drives (:func:`evosub.worlds.episode.robot_view`). Like the
tasks it needs numpy only, so it could measure a real robot's log as well.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from evosub.worlds.episode import StepHook, TrialHook
from evosub.worlds.protocol import World
from evosub.worlds.scene import SceneSpec, overlaps_fixed
from evosub.worlds.tasks import CoverageGrid, ObjectLedger, arena_bounds

CELL = 0.1
"""Side of a coverage cell (m): about three Khepera diameters, so a cell is "been there", not
"brushed its corner"; the 60 × 45 cm recharge arena is 6 × 5 cells."""

FULL_CHARGE = 0.99
"""The battery level that counts as full. Not 1.0: charging adds ``control_dt / recharge`` per
step, and such a sum of floats can stop a few ulps short of 1.0 (0.5 plus five steps of 0.1 is
0.9999999999999999), so a robot that drives off the moment its battery is full would not count;
and a real robot's log would be noisy. 1 % is at most half a charging step at every shipped
action time (0.1 s: 2 % per step; 0.5 s: 10 %), so a battery at 0.99 is full to within a step."""


@dataclass(frozen=True)
class Behaviour:
    """What each batch entry's robot did; every array is ``(P,)``.

    The scene decides which metrics mean anything: coverage needs a walled arena (``cells_total
    > 0``), the charger metrics a charger zone, laps a loop (``looping``), the object counts
    objects. :meth:`table` holds only those.

    Attributes:
        steps: Control steps the time shares are of (the episode's length).
        control_dt: Seconds per control step.
        cells: Coverage cells the robot's centre entered (its start cell included).
        cells_total: Cells of the wall box — obstacle-covered cells included, so the share is
            out of the same number for every controller in a scene and needs no obstacle
            rasterising; in the corridor the inner block's cells cannot be reached.
        charger_visits: Entries into a charger zone (being on it at the first step counts).
        full_recharges: Visits during which the battery rose to :data:`FULL_CHARGE` from below.
        charger_steps: Steps ending on a charger.
        winding: Net turns of the robot's centre around the arena's centre, counter-clockwise
            positive: one lap forward and one back is 0.
        grasps: Grasp events (an object grasped, dropped and grasped again counts twice).
        objects_grasped: Distinct objects held at some step.
        objects_outside: Grasped objects later lying outside the arena unheld (the collect
            task's release bonus).
    """

    steps: int
    control_dt: float
    cells: np.ndarray
    cells_total: int
    charger_visits: np.ndarray
    full_recharges: np.ndarray
    charger_steps: np.ndarray
    winding: np.ndarray
    grasps: np.ndarray
    objects_grasped: np.ndarray
    objects_outside: np.ndarray
    has_charger: bool = False
    looping: bool = False
    has_objects: bool = False

    @property
    def coverage(self) -> np.ndarray:
        """``(P,)`` the share of the arena's cells visited."""
        return self.cells / self.cells_total if self.cells_total else np.zeros(len(self.cells))

    @property
    def laps(self) -> np.ndarray:
        """``(P,)`` whole laps completed, either way round (``floor(|winding|)``)."""
        return np.floor(np.abs(self.winding) + 1e-9).astype(np.int64)

    def table(self) -> dict[str, np.ndarray]:
        """``{metric: (P,)}`` of the metrics this scene has, in printing order."""
        out: dict[str, np.ndarray] = {}
        if self.cells_total:
            out.update(coverage=self.coverage, cells=self.cells)
        if self.has_charger:
            out.update(charger_visits=self.charger_visits, full_recharges=self.full_recharges,
                       charger_seconds=self.charger_steps * self.control_dt,
                       charger_share=self.charger_steps / max(self.steps, 1))
        if self.looping:
            out.update(laps=self.laps, winding=self.winding)
        if self.has_objects:
            out.update(grasps=self.grasps, objects_grasped=self.objects_grasped,
                       objects_outside=self.objects_outside)
        return out

    def as_dict(self, entry: int) -> dict[str, int | float]:
        """One entry's metrics as JSON numbers (ints stay ints)."""
        return {k: v[entry].item() for k, v in self.table().items()}

    def lines(self, entry: int = 0) -> list[str]:
        """What a replay prints about entry ``entry``'s behaviour (indented, one per topic)."""
        m = self.as_dict(entry)
        out = []
        if "coverage" in m:
            out.append(f"  visited {m['cells']} of {self.cells_total} cells of "
                       f"{CELL:g} m ({m['coverage']:.0%} of the arena)")
        if "charger_visits" in m:
            out.append(f"  on the charger {m['charger_seconds']:.1f} s ({m['charger_share']:.0%} "
                       f"of the episode), {m['full_recharges']} full recharge(s) in "
                       f"{m['charger_visits']} visit(s)")
        if "laps" in m:
            out.append(f"  {m['laps']} lap(s) of the loop (net winding {m['winding']:+.2f})")
        if "grasps" in m:
            out.append(f"  {m['grasps']} grasp(s) of {m['objects_grasped']} object(s), "
                       f"{m['objects_outside']} released outside the arena")
        return out


def _loops(scene: SceneSpec, centre: np.ndarray) -> bool:
    """Whether an obstacle covers the arena's centre, so that going round it is a lap."""
    # a point, but the box test is strict: a micrometre of radius makes "inside" count
    return bool(scene.solids) and bool(overlaps_fixed(scene, centre[None], 1e-6)[0])


class BehaviourMeter:
    """Accumulates :class:`Behaviour` for a batch of ``batch`` episodes of ``scene``.

    Call :meth:`start_trial` whenever the world has (re)placed the robots — the first trial
    too — and :meth:`step` after every control step; :meth:`hooks` wires both into
    :func:`evosub.worlds.episode.play`. ``steps`` is the episode's length the time shares are
    of (default: the steps fed).

    ``active`` (``(P,)`` bool, default all) marks the entries a step counts for. The episode
    runner stops a trial once every entry's task is done, so an entry alone in its batch plays
    no step after it is done while one in a larger batch plays on: leaving those steps out
    keeps an entry's metrics independent of its batch, as its fitness is.
    """

    def __init__(self, scene: SceneSpec, batch: int, steps: int | None = None) -> None:
        self.batch = batch
        self.control_dt = scene.control_dt
        self.episode_steps = steps
        x0, y0, x1, y1 = arena_bounds(scene.arena.segments())
        bounded = all(math.isfinite(v) for v in (x0, y0, x1, y1))
        self._grid = CoverageGrid((x0, y0, x1, y1), CELL, batch)
        self._centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2]) if bounded else np.zeros(2)
        self.has_charger = any(z.kind == "charger" for z in scene.zones)
        self.looping = _loops(scene, self._centre)
        self.has_objects = bool(scene.objects)
        self._ledger = ObjectLedger(batch, (x0, y0, x1, y1))
        self._visits = np.zeros(batch, dtype=np.int64)
        self._full = np.zeros(batch, dtype=np.int64)
        self._on_steps = np.zeros(batch, dtype=np.int64)
        self._grasps = np.zeros(batch, dtype=np.int64)
        self._winding = np.zeros(batch)
        self._angle = np.zeros(batch)
        self._on = np.zeros(batch, dtype=bool)
        self._credited = np.zeros(batch, dtype=bool)
        self._battery = np.ones(batch)
        self._steps = 0

    def _xy(self, poses: np.ndarray) -> np.ndarray:
        xy = np.asarray(poses, dtype=float)[:, 0, :2]
        if xy.shape != (self.batch, 2):
            raise ValueError(f"poses must be ({self.batch}, robots, 3), got {np.shape(poses)}")
        return xy

    def _bearing(self, xy: np.ndarray) -> np.ndarray:
        d = xy - self._centre
        return np.arctan2(d[:, 1], d[:, 0])

    def start_trial(self, poses: np.ndarray, obs: Mapping[str, np.ndarray]) -> None:
        """The robots were just placed: a lap, a charger visit, a recharge start afresh.

        The jump from the last trial's pose to the new one is no motion of the robot's, so it
        neither winds nor enters; the start cell is visited (the robot is in it).
        """
        xy = self._xy(poses)
        everyone = np.ones(self.batch, dtype=bool)
        self._grid.visit(xy, everyone)
        self._angle = self._bearing(xy)
        self._on = np.zeros(self.batch, dtype=bool)
        self._credited = np.zeros(self.batch, dtype=bool)
        if "battery" in obs:
            self._battery = np.asarray(obs["battery"], dtype=float)[:, 0, 0].copy()

    def step(
        self,
        poses: np.ndarray,
        obs: Mapping[str, np.ndarray],
        events: Mapping[str, np.ndarray],
        objects: np.ndarray | None = None,
        active: np.ndarray | None = None,
    ) -> None:
        """Account for one control step of every entry (those of ``active``, if given)."""
        a = np.ones(self.batch, dtype=bool) if active is None else np.asarray(active, bool)
        xy = self._xy(poses)
        self._steps += 1
        self._grid.visit(xy, a)

        angle = self._bearing(xy)
        turn = (angle - self._angle + np.pi) % (2 * np.pi) - np.pi
        self._winding = self._winding + np.where(a, turn, 0.0)
        self._angle = np.where(a, angle, self._angle)

        on = np.asarray(events["on_charger"], dtype=bool)[:, 0]
        entered = a & on & ~self._on
        self._visits += entered
        self._on_steps += a & on
        self._credited &= ~entered  # a new visit has not recharged yet
        if "battery" in obs:
            battery = np.asarray(obs["battery"], dtype=float)[:, 0, 0]
            # on the charger now or a step ago: charging is decided where the step began
            rose = (a & (on | self._on) & ~self._credited
                    & (battery >= FULL_CHARGE) & (self._battery < FULL_CHARGE))
            self._full += rose
            self._credited |= rose
            self._battery = np.where(a, battery, self._battery)
        self._on = np.where(a, on, self._on)

        if "grasped" in events:
            self._grasps += a & np.asarray(events["grasped"], dtype=bool)[:, 0]
        if self.has_objects:
            if objects is None or "holding" not in events:
                raise ValueError("a scene with objects needs their positions and the "
                                 "'holding' event every step")
            self._ledger.update(np.asarray(events["holding"])[:, 0], objects, active=a)

    def result(self) -> Behaviour:
        """The metrics so far (copies: later steps do not change them)."""
        return Behaviour(
            steps=self.episode_steps if self.episode_steps is not None else self._steps,
            control_dt=self.control_dt,
            cells=self._grid.counts(),
            cells_total=self._grid.total,
            charger_visits=self._visits.copy(),
            full_recharges=self._full.copy(),
            charger_steps=self._on_steps.copy(),
            winding=self._winding / (2 * np.pi),
            grasps=self._grasps.copy(),
            objects_grasped=self._ledger.held.sum(axis=1).astype(np.int64),
            objects_outside=self._ledger.out.sum(axis=1).astype(np.int64),
            has_charger=self.has_charger,
            looping=self.looping,
            has_objects=self.has_objects,
        )

    def hooks(
        self, world: World, done: Callable[[], np.ndarray] | None = None
    ) -> tuple[TrialHook, StepHook]:
        """``(on_trial, on_step)`` for :func:`~evosub.worlds.episode.play` on ``world``.

        With ``done`` (the task's), an entry stops counting from the first step its task is
        done before, until the next trial — the steps an entry alone in its batch would not
        play (see the class doc).
        """
        active = np.ones(self.batch, dtype=bool)

        def on_trial(trial: int, side: np.ndarray) -> None:
            del trial, side
            self.start_trial(world.poses(), world.observations())
            active[:] = True if done is None else ~np.asarray(done(), dtype=bool)

        def on_step(t: int, obs: dict[str, np.ndarray], commands: dict[str, np.ndarray]) -> None:
            del t, commands
            objects = world.object_positions() if self.has_objects else None  # type: ignore[attr-defined]
            self.step(world.poses(), obs, world.events(), objects, active=active)
            if done is not None:
                np.logical_and(active, ~np.asarray(done(), dtype=bool), out=active)

        return on_trial, on_step
