"""The eight robots of a fleet world (the ESP robots paper; docs/fleet.md) as a PettingZoo
``ParallelEnv``.

One agent per robot — ``robot_0`` … ``robot_7``, red first, then green, in file order, as the
world numbers them — all stepped together in one :class:`~evosub.worlds.kinematic.fleet_world.
FleetWorld` (the kinematic engine: the only one that runs a fleet world).

- **observation**: the robot's 26 inputs in the paper's order (:data:`~evosub.worlds.fleet.
  CHANNELS`: ``speed`` 0, ``laser`` 1:8, ``team_robots`` 8:12, ``opponent_robots`` 12:16,
  ``team_waypoints`` 16:20, ``opponent_waypoints`` 20:24, ``memory`` 24:26), float64, in the
  world's units (m/s, m), bounded by the vehicle's ranges.
- **action**: the robot's 10 network outputs (:data:`~evosub.worlds.fleet.ACTUATORS`:
  ``steering`` 0:5, ``throttle`` 5:8, ``memory`` 8:10), a float64 ``Box`` in ± the vehicle's
  ``memory_cap`` — not the decoded turn, speed and memory. The outputs are what an evolved
  ESP network produces and what the world decodes (the strongest steering and throttle output
  win, ties to the first; memory capped), so a controller evolved in evosub steps here exactly
  as in evolution, and the decoding stays in one place, the world. A decoded action would be a
  ``Dict`` of two ``Discrete`` and a ``Box``, which most RL libraries flatten again; a user who
  wants discrete choices sends one-hot vectors. A live robot given no action gets zeros: the
  first turn (hard right) at the slowest speed.
- **reward**: the change of the robot's fitness under the scenario's task
  (:data:`SCENARIOS`, docs/scenarios_r8.md; any ``fleet*`` task by name), so a robot's
  rewards add up to its fitness while it is an agent.
- **terminated**: the robot died (it hit a wall or a robot; its wreck stays, an obstacle):
  it leaves ``agents`` and is given nothing more, as PettingZoo expects. A dead robot's task
  score can still grow when a waypoint it visited is later completed by its teammates
  (``completed``); that credit is in :meth:`~EvosubParallelEnv.fitness`, not in a reward.
  **truncated**: every robot still alive at the life limit.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

import evosub.worlds.fleets
from evosub.adapters.extras import missing_extra
from evosub.adapters.gym_env import Layout
from evosub.adapters.pettingzoo_env import EvosubParallelEnv
from evosub.spec.evolution import TaskSpec
from evosub.spec.fleets import load_fleet
from evosub.worlds.engines import make_world
from evosub.worlds.fleet import ACTUATORS, CHANNELS, FleetScene

try:
    from gymnasium import spaces
except ModuleNotFoundError as exc:
    raise missing_extra(exc, "gym") from None

FLEETS = Path(evosub.worlds.fleets.__file__).parent
"""The shipped fleet worlds (``office_avoid`` …)."""

SCENARIOS = {
    "office_avoid": "fleet_avoid",
    "office_waypoints": "fleet_waypoints",
    "office_team_waypoints": "fleet_team_waypoints",
    "office_predator_prey": "fleet_predator_prey",
    "office_predator_prey_slower": "fleet_predator_prey",
    "office_mutualism": "fleet_mutualism",
    "office_parasitism": "fleet_parasitism",
}
"""Each shipped fleet world's task, as docs/scenarios_r8.md pairs them."""


def fleet_path(scene: str | Path) -> Path:
    """A fleet world file: a path, or the name of a shipped one (``office_avoid``)."""
    path = Path(scene)
    if path.suffix in (".yaml", ".yml") or path.exists():
        return path
    return FLEETS / f"{scene}.yaml"


def spaces_of(scene: FleetScene) -> tuple[spaces.Box, spaces.Box]:
    """One robot's observation (26) and action (10) spaces, bounded by the vehicle."""
    v = scene.vehicle
    top = {"speed": max(v.speeds), "laser": v.laser_range, "memory": v.memory_cap}
    low = np.concatenate([np.full(w, -v.memory_cap if c == "memory" else 0.0)
                          for c, w in CHANNELS.items()])
    high = np.concatenate([np.full(w, top.get(c, v.sector_range)) for c, w in CHANNELS.items()])
    width = sum(ACTUATORS.values())
    return (spaces.Box(low, high, dtype=np.float64),
            spaces.Box(-v.memory_cap, v.memory_cap, (width,), np.float64))


class FleetParallelEnv(EvosubParallelEnv):
    """A fleet world's robots as agents (see the module docstring).

    Args:
        scene: A fleet world file, or a shipped one by name (default ``office_avoid``).
        task: A ``fleet*`` task by name (default: the scene's in :data:`SCENARIOS`).
        params: The task's parameters (docs/scenarios_r8.md), beside its defaults.
        steps: Control steps of an episode (the life limit).
    """

    metadata = {"name": "evosub_fleet_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(self, scene: str | Path = "office_avoid", task: str | None = None,
                 params: dict[str, Any] | None = None, steps: int = 500,
                 render_mode: str | None = None) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r} is not available (a fleet world "
                             "has no renderer here: none)")
        self.render_mode = render_mode
        path = fleet_path(scene)
        self.scene, _ = load_fleet(path)
        name = task or SCENARIOS.get(path.stem)
        if name is None:
            raise ValueError(f"{path.stem} is not a shipped fleet world: name its task "
                             f"(one of {', '.join(sorted(set(SCENARIOS.values())))})")
        self.task_spec = TaskSpec(name=name, params=dict(params or {}))
        self.layout = Layout.of_widths(CHANNELS, ACTUATORS)
        self._setup(make_world(self.scene, 1, "kinematic"), spaces_of(self.scene),
                    lambda: self.task_spec.build(life=steps), steps, self.scene.grid.grid.bounds)

    def render(self) -> None:
        """No frames: ``render_mode`` is always ``None``."""
        return None


def parallel_env(**kwargs: Any) -> FleetParallelEnv:
    """PettingZoo's conventional constructor."""
    return FleetParallelEnv(**kwargs)
