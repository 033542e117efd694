"""Tasks by name: what an experiment's ``task: {name, params}`` scores.

``TASKS`` is the registry (user tasks: ``"package.module:Class"``, a :class:`Task` subclass);
:func:`task_params` checks a file's parameters against the task's dataclass fields — names,
types and ranges — once, when the file is read.
"""

from __future__ import annotations

import dataclasses
import math
import typing
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from evosub.registry import Registry, UnknownNameError
from evosub.worlds.tasks.balance import BalanceTask, SinglePoleTask
from evosub.worlds.tasks.base import Bounds, Task, TaskError
from evosub.worlds.tasks.coverage import CoverageGrid, CoverageTask
from evosub.worlds.tasks.fleet import (
    AvoidTask,
    FleetTask,
    MutualismTask,
    ParasitismTask,
    PredatorPreyTask,
    TeamWaypointTask,
    WaypointTask,
)
from evosub.worlds.tasks.goals import GoalsTask, StraightAvoidTask
from evosub.worlds.tasks.phi import (
    CollectTask,
    ObjectLedger,
    PhiTask,
    phi_ceiling_without_recharge,
)
from evosub.worlds.tasks.pursuit import PursuitTask
from evosub.worlds.tasks.reward import RewardEndTask, RewardTimeTask

if TYPE_CHECKING:
    from evosub.worlds.scene import SceneSpec

__all__ = [
    "TASKS",
    "BalanceTask",
    "Bounds",
    "CollectTask",
    "CoverageGrid",
    "CoverageTask",
    "FleetTask",
    "GoalsTask",
    "ObjectLedger",
    "PhiTask",
    "PursuitTask",
    "RewardEndTask",
    "RewardTimeTask",
    "SinglePoleTask",
    "StraightAvoidTask",
    "Task",
    "TaskError",
    "arena_bounds",
    "make_task",
    "phi_ceiling_without_recharge",
    "scene_walls",
    "task_class",
    "task_params",
]

TASKS: Registry[type[Task]] = Registry(
    "task",
    {
        "phi": PhiTask,
        "collect": CollectTask,
        "coverage": CoverageTask,
        "reward_time": RewardTimeTask,
        "reward_end": RewardEndTask,
        "single_pole": SinglePoleTask,
        "double_pole": BalanceTask,
        "pursuit": PursuitTask,
        "fleet": FleetTask,
        "fleet_avoid": AvoidTask,
        "fleet_waypoints": WaypointTask,
        "fleet_team_waypoints": TeamWaypointTask,
        "fleet_predator_prey": PredatorPreyTask,
        "fleet_mutualism": MutualismTask,
        "fleet_parasitism": ParasitismTask,
        "straight_avoid": StraightAvoidTask,
        "goals": GoalsTask,
    },
    base=Task,
)

_SET_BY_EVALUATOR = ("life",)
_TYPE_NAMES = {bool: "true or false", int: "an integer", float: "a number", str: "a string"}


def task_class(name: str) -> type[Task]:
    """The task called ``name`` (a :class:`TaskError` listing the known ones if none is)."""
    try:
        return TASKS.resolve(name)
    except (UnknownNameError, ImportError, TypeError) as exc:
        raise TaskError(str(exc)) from None


def task_params(name: str, params: Mapping[str, Any]) -> dict[str, Any]:
    """Task ``name``'s parameters with every default filled in; a :class:`TaskError` names the
    first unknown, mistyped or out-of-range one. ``life`` is not a parameter: it is the
    episode's length."""
    cls = task_class(name)
    hints = typing.get_type_hints(cls)
    fields = {
        f.name: f for f in dataclasses.fields(cls) if f.init and f.name not in _SET_BY_EVALUATOR
    }
    unknown = sorted(set(params) - set(fields))
    if unknown:
        raise TaskError(
            f"task {name!r} has no parameter(s) {', '.join(unknown)} (expected "
            f"{'one of: ' + ', '.join(fields) if fields else 'no parameters'})"
        )
    resolved: dict[str, Any] = {}
    for key, f in fields.items():
        value = params.get(key, f.default)
        kind = hints[key]
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if kind in _TYPE_NAMES and type(value) is not kind:
            raise TaskError(f"{name}.{key}: got {value!r} (expected {_TYPE_NAMES[kind]})")
        if kind is float and not np.isfinite(value):
            raise TaskError(f"{name}.{key}: got {value!r} (expected a finite number)")
        resolved[key] = value
    make_task(name, resolved, life=1)  # the task's own range checks
    return resolved


def make_task(name: str, params: Mapping[str, Any], life: int) -> Task:
    """Build a task by name with resolved parameters."""
    cls = task_class(name)
    try:
        return cls(life=life, **params)
    except TypeError as exc:
        raise TaskError(f"task {name!r}: {exc}") from None


def scene_walls(scene: SceneSpec) -> np.ndarray:
    """What hides one part of a scene from another, as the ``(S, 4)`` segments
    :meth:`Task.see_walls` takes: the arena's walls (centre lines) and the outline of every
    solid the engines build (``scene.solids``: the obstacles and a map's boxes; a box's four
    sides, a cylinder's as a 16-gon round it)."""
    out = [[*a, *b] for a, b in scene.arena.segments()]
    for ob in scene.solids:
        x, y = ob.position
        if ob.shape == "box":
            assert ob.size is not None
            hx, hy = ob.size[0] / 2, ob.size[1] / 2
            yaw = math.radians(ob.yaw)  # scene files give degrees
            c, s = math.cos(yaw), math.sin(yaw)
            corners = [(x + c * u - s * v, y + s * u + c * v)
                       for u, v in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))]
        else:
            assert ob.radius is not None
            r = ob.radius / math.cos(math.pi / 16)  # the 16-gon round the circle, not in it
            corners = [(x + r * math.cos(a), y + r * math.sin(a))
                       for a in np.arange(16) * (2 * math.pi / 16)]
        out += [[*corners[i], *corners[(i + 1) % len(corners)]] for i in range(len(corners))]
    return np.array(out, dtype=float).reshape(-1, 4)


def arena_bounds(segments: list[tuple[tuple[float, float], tuple[float, float]]]) -> Bounds:
    """The bounding box of an arena's wall segments (outside it is "outside the arena")."""
    if not segments:
        return (-np.inf, -np.inf, np.inf, np.inf)
    pts = np.array([p for seg in segments for p in seg], dtype=float)
    return (
        float(pts[:, 0].min()),
        float(pts[:, 1].min()),
        float(pts[:, 0].max()),
        float(pts[:, 1].max()),
    )
