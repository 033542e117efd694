"""Which implementation of the World protocol steps a world, and what a world looks like to a
controller before it is built.

A scene (:class:`~evosub.worlds.scene.SceneSpec`) runs on an *engine* chosen by name from
:data:`ENGINES` — ``pybullet``, the physics reference — and the cart-pole
(:class:`~evosub.worlds.pole.PoleConfig`) is its own numpy world. ``kinematic``
(:mod:`evosub.worlds.kinematic`, numba) advances a whole batch in one compiled call per step,
for bulk evolution; ``pybullet`` is the reference to validate, replay and render in. Engines
are registered as ``"module:Class"`` paths, imported when first chosen, so naming one never
loads another's libraries. A new engine is one entry here and a pass of
:func:`evosub.worlds.contract.check_world`.

:func:`interface` gives a world's channels and actuators from its spec alone, so building a
controller (to check an architecture, or to write a champion) never opens a simulator.
"""

from __future__ import annotations

from typing import Any, TypeAlias

from evosub.registry import Registry, unknown_name_hint
from evosub.worlds.fleet import ACTUATORS as FLEET_ACTUATORS
from evosub.worlds.fleet import CHANNELS as FLEET_CHANNELS
from evosub.worlds.fleet import FleetScene
from evosub.worlds.pole import PoleConfig, PoleWorld
from evosub.worlds.protocol import World
from evosub.worlds.scene import SceneSpec
from evosub.worlds.scripted import GOAL_CHANNELS, ScriptedWorld

WorldSpec: TypeAlias = SceneSpec | PoleConfig | FleetScene

ENGINES: Registry[Any] = Registry(
    "engine",
    {
        "pybullet": "evosub.worlds.bullet:BulletWorld",
        "kinematic": "evosub.worlds.kinematic:KinematicWorld",
    },
)

DEFAULT_ENGINE = "pybullet"

ENGINE_MAX_BATCH = {"pybullet": 64}
"""The most entries one world of an engine holds; ``evolution.batch`` above it is split into
several worlds of at most this many. A pybullet entry is a physics client of ~28 MB, so the
batch of 2,000 meetings a kinematic co-evolution steps at once would need ~56 GB on pybullet
(a validation re-check, a replay, or ``--set episode.engine=pybullet``); and pybullet gains
little from wider batches (recharge, 60 steps, CPU time: 2.5k entry-steps/s at 16 entries,
2.8k at 32, 2.7k at 64, 3.4k at 128). Results never depend on the batch, so the cap changes
memory, never a number."""


def world_batch(engine: str, batch: int) -> int:
    """The entries a world of ``engine`` should hold when ``batch`` are asked for."""
    return min(batch, ENGINE_MAX_BATCH.get(engine, batch))

FLEET_ENGINES: Registry[Any] = Registry(
    "fleet engine", {"kinematic": "evosub.worlds.kinematic.fleet_world:FleetWorld",
                     "pybullet": "evosub.worlds.fleet_bullet:BulletFleetWorld"})
"""The engines that run a fleet world (:mod:`evosub.worlds.fleet`): the kinematic one to
evolve in, pybullet (walls as boxes, robots as cylinders, rays) to validate and replay."""


def unknown_engine(name: str) -> str:
    """The message for an engine name no entry of :data:`ENGINES` has (closest suggested)."""
    return f"unknown engine {name!r} ({unknown_name_hint(name, sorted(ENGINES))})"


def interface(spec: WorldSpec) -> tuple[dict[str, int], tuple[str, ...]]:
    """``(channels, actuators)`` of the world ``spec`` describes, without building it.

    Every engine gives a scene the same channels: ``ir`` and ``light`` (one per IR sensor),
    ``floor``, ``battery``; ``camera`` (its sectors) when a robot carries one; ``barrier`` and
    ``gripper_state`` with a gripper, which also adds the ``gripper`` actuator; ``goal``,
    ``goal_reached`` and ``touch`` in a scene with goals or scripted robots
    (:mod:`evosub.worlds.scripted`).
    """
    if isinstance(spec, PoleConfig):
        return {"pole": spec.n_obs}, ("force",)
    if isinstance(spec, FleetScene):
        return dict(FLEET_CHANNELS), tuple(FLEET_ACTUATORS)
    channels, actuators = engine_interface(spec)
    if spec.scripted:
        channels.update(GOAL_CHANNELS)
    return channels, actuators


def engine_interface(spec: SceneSpec) -> tuple[dict[str, int], tuple[str, ...]]:
    """What a scene engine itself reads and drives (:func:`interface` before any wrapper)."""
    counts = {r.model.ir.count for r in spec.robots}  # type: ignore[union-attr]
    if len(counts) > 1:
        raise ValueError("all robots of a world must have the same number of IR sensors")
    count = counts.pop()
    channels = {"ir": count, "light": count, "floor": 1, "battery": 1}
    sectors = {r.camera.sectors for r in spec.robots if r.camera is not None}
    if len(sectors) > 1:
        raise ValueError("all cameras of a world must have the same number of sectors")
    if sectors:
        channels["camera"] = sectors.pop()
    if any(r.gripper is not None for r in spec.robots):
        channels.update({"barrier": 1, "gripper_state": 2})
        return channels, ("wheels", "gripper")
    return channels, ("wheels",)


def make_world(spec: WorldSpec, batch: int = 1, engine: str = DEFAULT_ENGINE) -> World:
    """``batch`` copies of the world ``spec`` on ``engine`` (the cart-pole ignores it)."""
    if isinstance(spec, PoleConfig):
        return PoleWorld(spec, batch)
    if isinstance(spec, FleetScene):
        if engine not in FLEET_ENGINES:
            raise ValueError(f"a fleet world runs on {' or '.join(sorted(FLEET_ENGINES))} "
                             f"(got {engine!r})")
        fleet: World = FLEET_ENGINES.resolve(engine)(spec, batch)
        return fleet
    cls = ENGINES.resolve(engine)
    world: World = cls(spec, batch)
    if spec.scripted:
        channels, actuators = interface(spec)
        return ScriptedWorld(world, spec, channels, actuators)  # type: ignore[return-value]
    return world
