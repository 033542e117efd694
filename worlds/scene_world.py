"""What both scene engines share: the batch's bookkeeping around the simulator.

``SceneWorld`` holds what does not depend on how the world is simulated — the channels and
actuators of the scene, the batch and robot axes, the battery, the wheel commands applied,
zone membership and switching, which entries a reset restarts, the events every task reads —
so the pybullet engine (:mod:`evosub.worlds.bullet`) and the kinematic engine
(:mod:`evosub.worlds.kinematic`) implement only the simulation itself: placing, stepping and
sensing.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from typing import Any

import numpy as np

from evosub.robots.model import RobotModel
from evosub.worlds.contact import robot_contact
from evosub.worlds.engines import engine_interface
from evosub.worlds.protocol import Seed
from evosub.worlds.scene import SceneSpec
from evosub.worlds.zones import ZoneTable


class SceneWorld:
    """``batch`` copies of a scene; arrays are ``(batch, robots, width)``."""

    _battery: np.ndarray
    _closed: bool

    def __init__(self, scene: SceneSpec, batch: int = 1) -> None:
        if batch < 1:
            raise ValueError(f"batch must be >= 1, got {batch}")
        self.scene = scene
        self.batch = batch
        self.models: list[RobotModel] = [r.model for r in scene.robots]  # type: ignore[misc]
        self.n_robots = len(self.models)
        self.channels, self.actuators = engine_interface(scene)
        self.model = self.models[0]
        self._radii = np.array([m.radius for m in self.models])
        self.zones = ZoneTable.from_specs(scene.zones)
        shape = (batch, self.n_robots)
        self._battery: np.ndarray = np.ones(shape)
        self._wheels: np.ndarray = np.zeros((*shape, 2))
        self._collision: np.ndarray = np.zeros(shape, dtype=bool)
        self._inside: np.ndarray = np.zeros((*shape, len(self.zones.names)), dtype=bool)
        self._on_charger: np.ndarray = np.zeros(shape, dtype=bool)
        self._zone_enabled: np.ndarray = np.tile(self.zones.enabled, (batch, 1))
        self._obs: dict[str, np.ndarray] = {}
        self.steps = 0
        self._closed = False

    # -- what an engine provides ---------------------------------------------------------
    def _xy(self) -> np.ndarray:
        """``(batch, robots, 2)`` the robots' positions now."""
        raise NotImplementedError

    def events(self) -> dict[str, np.ndarray]:
        """Per-step facts a fitness needs (``World.events``): the engine's."""
        raise NotImplementedError

    # -- shared steps of reset and step ---------------------------------------------------
    def _entries(self, seeds: Sequence[Seed], mask: np.ndarray | None) -> np.ndarray:
        """``(batch,)`` bool: the entries a reset restarts (checking one seed per entry)."""
        if len(seeds) != self.batch:
            raise ValueError(
                f"reset needs {self.batch} seeds (one per batch entry), got {len(seeds)}"
            )
        return np.ones(self.batch, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)

    def _restart(self, todo: np.ndarray) -> None:
        """A full battery, stopped wheels and the scene's zones in the restarted entries.

        Fresh arrays, not in-place writes: observations handed out earlier must never change
        under their holder's feet.
        """
        fresh = todo[:, None]
        self._battery = np.where(fresh, 1.0, self._battery)
        self._wheels = np.where(fresh[..., None], 0.0, self._wheels)
        self._zone_enabled = np.where(fresh, self.zones.enabled, self._zone_enabled)
        if todo.all():
            self.steps = 0

    def _keep_others(
        self, todo: np.ndarray, before: Mapping[str, np.ndarray], fresh: Mapping[str, np.ndarray]
    ) -> dict[str, np.ndarray]:
        """After a masked reset: the restarted entries' new readings, the others' old ones.

        An entry never depends on another one being restarted (its readings, and — each
        engine sees to it — its noise stream, are untouched).
        """
        keep = ~todo[:, None, None]
        self._obs = {
            k: np.where(keep, before[k], v) if k in before else v for k, v in fresh.items()
        }
        return dict(self._obs)

    def _wheel_commands(self, commands: Mapping[str, np.ndarray]) -> np.ndarray:
        """``commands["wheels"]`` as a float array, after checking actuators and shape."""
        unknown = set(commands) - set(self.actuators)
        if unknown:
            known = ", ".join(self.actuators)
            raise KeyError(f"unknown actuator(s) {sorted(unknown)} (this world has: {known})")
        wheels = np.asarray(commands["wheels"], dtype=float)
        if wheels.shape != self._wheels.shape:
            raise ValueError(f"wheels must be {self._wheels.shape}, got {wheels.shape}")
        return wheels

    def _zone_events(self, names: Collection[str] | None = None) -> dict[str, Any]:
        """The events of every scene: contact, zones, battery, the wheel commands applied
        (those of ``names`` alone, when given: each is made only if asked for).

        ``contact`` (this robot touches another robot) comes from the poses alone
        (:func:`evosub.worlds.contact.robot_contact`), the same rule in both engines.
        """
        every = names is None
        names = () if names is None else names
        inside, zones = self._inside, self.zones
        out: dict[str, Any] = {}
        if every or "collision" in names:
            out["collision"] = self._collision.copy()
        if every or "contact" in names:
            out["contact"] = robot_contact(self._xy(), self._radii)
        if every or "zone" in names:
            out["zone"] = zones.first(inside)
        for key, kind in (("on_charger", "charger"), ("on_reward", "reward"),
                          ("in_poison", "poison")):
            if every or key in names:
                out[key] = zones.of_kind(inside, kind)
        if every or "battery_empty" in names:
            out["battery_empty"] = self._battery <= 0.0
        if every or "wheels" in names:
            out["wheels"] = self._wheels.copy()
        return out

    def events_of(self, names: Collection[str]) -> dict[str, np.ndarray]:
        """The events of ``names`` (those of them the world has): ``events()`` restricted, for
        a task that reads a few of them (:attr:`evosub.worlds.tasks.Task.reads`). An engine
        that can make fewer overrides this."""
        return {k: v for k, v in self.events().items() if k in names}

    # -- the protocol's shared parts -------------------------------------------------------
    def observations(self) -> dict[str, np.ndarray]:
        """The readings of the last ``reset`` or ``step`` (copies)."""
        return {k: v.copy() for k, v in self._obs.items()}

    def set_zone_enabled(self, name: str, enabled: np.ndarray | bool) -> None:
        """Switch a zone on or off, per batch entry (e.g. the reward side of the CTRNN paper).

        The current floor reading follows at once (its noise kept), so a robot that starts a
        trial on a zone switched on before its first step sees it in that first step.
        """
        before = self.zones.floor_reading(self._inside)
        self._zone_enabled = self._zone_enabled.copy()
        self._zone_enabled[:, self.zones.index(name)] = enabled
        self._inside = self.zones.inside(self._xy(), self._zone_enabled)
        self._on_charger = np.ascontiguousarray(self.zones.of_kind(self._inside, "charger"))
        change = (self.zones.floor_reading(self._inside) - before)[..., None]
        if np.any(change):
            floor = np.clip(self._obs["floor"] + change, 0.0, 1.0)
            self._obs = {**self._obs, "floor": floor}

    def set_battery(self, charge: np.ndarray | float) -> None:
        """Set the battery charge, ``(batch, robots)`` or a scalar (tasks, tests)."""
        self._battery = np.clip(np.broadcast_to(charge, self._battery.shape), 0.0, 1.0).astype(
            float
        )
        self._obs = {**self._obs, "battery": self._battery[..., None].copy()}

    def close(self) -> None:
        """Release the engine's resources (idempotent)."""
        self._closed = True

    def __enter__(self) -> Any:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
