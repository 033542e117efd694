"""``FleetWorld``: the fleet world (``worlds/fleet.py``) on the kinematic engine.

The World protocol with the robot axis carrying the eight robots of one meeting: readings
``(batch, robots, width)`` for the channels of :data:`evosub.worlds.fleet.CHANNELS`, commands
``(batch, robots, width)`` for :data:`~evosub.worlds.fleet.ACTUATORS`. Walls are the map's
cells, traversed by the compiled grid routines (:mod:`evosub.worlds.kinematic.grid`), so the
cost of a step does not grow with the size of the map. The only per-entry Python is at a reset:
drawing the start poses from the entry's own generator (``randomise``: uniform noise around
each robot's pose, redrawn where the robot would overlap a wall or an earlier robot).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from evosub.worlds.fleet import ACTUATORS, CHANNELS, TEAMS, FleetScene
from evosub.worlds.kinematic.fleet import BTOP, fleet_sense, fleet_step, hidden_cells
from evosub.worlds.kinematic.grid import clearance, disc_hits

Seed = int | np.random.SeedSequence
TRIES = 100
"""Start-pose draws per robot before it keeps its nominal pose (checked free at load)."""
SECTORS = np.radians([0.0, 90.0, 180.0, -90.0])  # front, left, back, right
BEAMS = np.radians(np.arange(-90.0, 91.0, 30.0))  # seven beams over the front 180 degrees


class FleetWorld:
    """``batch`` copies of a fleet scene (see the module docstring)."""

    def __init__(self, scene: FleetScene, batch: int = 1) -> None:
        if batch < 1:
            raise ValueError(f"batch must be >= 1, got {batch}")
        self.scene, self.batch = scene, batch
        grid = scene.grid.grid
        self._solid = np.ascontiguousarray(grid.solid)
        self._clear = clearance(self._solid)
        self._res, (self._ox, self._oy) = grid.resolution, grid.origin
        v = scene.vehicle
        self._v = v
        robots = scene.robots
        self.n_robots = len(robots)
        self.teams = np.array([TEAMS.index(t) for t, _ in robots])
        self._bot = np.array([(TEAMS.index(t), scene.top_speed(t)) for t, _ in robots],
                             dtype=float).reshape(-1, 2)
        self._home = np.array([(x, y, np.radians(h)) for _, (x, y, h) in robots], dtype=float)
        self._wps = np.array([(*w.position, w.radius, TEAMS.index(w.team), w.needs)
                              for w in scene.waypoints], dtype=float).reshape(-1, 5)
        self._hidden = hidden_cells(self._solid, self._clear, self._res, self._ox, self._oy,
                                    self._wps, v.sector_range)
        self._turns = np.radians(np.asarray(v.steering, dtype=float))
        self._speeds = np.asarray(v.speeds, dtype=float)
        hop = 0.5 * min(self._res, v.radius)  # no hop longer than half a cell or a radius
        self._substeps = max(1, int(np.ceil(self._bot[:, BTOP].max() * scene.control_dt / hop)))
        self.channels = dict(CHANNELS)
        self.actuators = tuple(ACTUATORS)
        self.steps = 0
        shape = (batch, self.n_robots)
        n_wp = len(scene.waypoints)
        self._pose = np.zeros((*shape, 3))
        self._vel = np.zeros((*shape, 2))
        self._alive = np.ones(shape, dtype=bool)
        self._memory = np.zeros((*shape, 2))
        self._active = np.ones((batch, n_wp), dtype=bool)
        self._visited = np.zeros((batch, n_wp, self.n_robots), dtype=bool)
        self._collision = np.zeros(shape, dtype=bool)
        self._reached = np.zeros(shape, dtype=bool)
        self._completed = np.zeros(shape, dtype=bool)
        self._out = {name: np.zeros((batch, self.n_robots, w)) for name, w in CHANNELS.items()}

    # -- life cycle ---------------------------------------------------------------------
    def reset(self, seeds: Sequence[Seed], mask: np.ndarray | None = None
              ) -> dict[str, np.ndarray]:
        """Start an episode in every entry (or those of ``mask``) from its seed alone."""
        if len(seeds) != self.batch:
            raise ValueError(f"reset needs {self.batch} seeds, got {len(seeds)}")
        todo = np.ones(self.batch, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        if todo.shape != (self.batch,):
            raise ValueError(f"mask must be ({self.batch},), got {todo.shape}")
        for i in np.flatnonzero(todo).tolist():
            self._pose[i] = self._start(np.random.default_rng(seeds[i]))
        self._vel[todo] = 0.0
        self._alive[todo] = True
        self._memory[todo] = 0.0
        self._active[todo] = True
        self._visited[todo] = False
        for events in (self._collision, self._reached, self._completed):
            events[todo] = False
        if mask is None:
            self.steps = 0
        return self._sense()

    def _start(self, rng: np.random.Generator) -> np.ndarray:
        noise = self.scene.randomise
        sx, sy = noise.spread
        spread = np.array([sx, sy, np.radians(noise.heading)])
        out = self._home.copy()
        for k in range(self.n_robots):
            if not spread.any():
                break
            for _ in range(TRIES):
                pose = self._home[k] + rng.uniform(-1.0, 1.0, 3) * spread
                if not self._blocked(pose[:2], out[:k]):
                    out[k] = pose
                    break
        return out

    def _blocked(self, xy: np.ndarray, others: np.ndarray) -> bool:
        r = self._v.radius
        if disc_hits(self._solid, self._clear, self._res, self._ox, self._oy, xy[0], xy[1], r):
            return True
        return bool((np.hypot(*(others[:, :2] - xy).T) < 2 * r).any())

    def step(self, commands: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """One control step, one compiled call (:func:`~evosub.worlds.kinematic.fleet.
        fleet_step`): the strongest steering and throttle outputs pick the commands; the memory
        outputs, capped, are the next ``memory`` readings."""
        given = self._given(commands)
        v, out = self._v, self._out
        fleet_step(self._pose, self._vel, self._alive, self._memory, *given, v.memory_cap,
                   self._bot, self._turns, self._speeds, v.response, v.radius,
                   self.scene.control_dt, self._substeps, self._solid, self._clear, self._res,
                   self._ox, self._oy, self._collision, self._wps, self._active, self._visited,
                   self._reached, self._completed, BEAMS, v.laser_range, SECTORS,
                   np.radians(v.sector_width) / 2, v.sector_range, out["speed"], out["laser"],
                   out["team_robots"], out["opponent_robots"], out["team_waypoints"],
                   out["opponent_waypoints"], self._hidden)
        self.steps += 1
        return self._readings()

    def _given(self, commands: Mapping[str, np.ndarray]) -> list[np.ndarray]:
        """The commands of :data:`ACTUATORS`, in its order, checked for their shapes (every
        engine of a fleet world takes the same)."""
        given = []
        for name, width in ACTUATORS.items():
            if name not in commands:
                raise ValueError(f"missing command {name!r} (actuators: "
                                 f"{', '.join(ACTUATORS)})")
            value = np.ascontiguousarray(commands[name], dtype=float)
            if value.shape != (self.batch, self.n_robots, width):
                raise ValueError(f"{name} must be {(self.batch, self.n_robots, width)}, got "
                                 f"{value.shape}")
            given.append(value)
        return given

    def _sense(self) -> dict[str, np.ndarray]:
        v, out = self._v, self._out
        fleet_sense(self._pose, self._vel, self._alive, self._bot, self._wps, self._active,
                    BEAMS, v.laser_range, SECTORS, np.radians(v.sector_width) / 2,
                    v.sector_range, v.radius, self._solid, self._clear, self._res, self._ox,
                    self._oy, out["speed"], out["laser"], out["team_robots"],
                    out["opponent_robots"], out["team_waypoints"], out["opponent_waypoints"],
                    self._hidden)
        return self._readings()

    def _readings(self) -> dict[str, np.ndarray]:
        self._out["memory"][...] = self._memory
        return {k: a.copy() for k, a in self._out.items()}

    # -- queries ------------------------------------------------------------------------
    def observations(self) -> dict[str, np.ndarray]:
        return {k: a.copy() for k, a in self._out.items()}

    def poses(self) -> np.ndarray:
        """``(batch, robots, 3)``: x, y (m) and heading (radians, in (-pi, pi])."""
        out = self._pose.copy()
        out[..., 2] = np.arctan2(np.sin(out[..., 2]), np.cos(out[..., 2]))
        return out

    def events(self) -> dict[str, np.ndarray]:
        """``alive``; ``collision`` (died in the last step); ``reached`` (credited a first
        visit to a goal); ``completed`` (a goal this robot visited was satisfied); ``team``
        (0 red, 1 green: constant, so a task scores each team without knowing the scene) —
        each ``(batch, robots)``."""
        return {"alive": self._alive.copy(), "collision": self._collision.copy(),
                "reached": self._reached.copy(), "completed": self._completed.copy(),
                "team": np.broadcast_to(self.teams, self._alive.shape).copy()}

    def waypoints(self) -> dict[str, np.ndarray]:
        """``active`` ``(batch, waypoints)`` and ``visits`` (how many robots have reached
        each): what a replay draws (dark when satisfied, an X when partly)."""
        return {"active": self._active.copy(), "visits": self._visited.sum(axis=2)}

    def close(self) -> None:
        """Nothing to release (idempotent): the world is arrays."""

    def __enter__(self) -> FleetWorld:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
