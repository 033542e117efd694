"""``KinematicWorld``: the World protocol on a compiled 2-D kinematic simulation.

The same scene YAML, robot models, channels, shapes, units, noise and events as the
pybullet engine (``worlds/bullet.py``, the reference this file follows line by line),
but every entry of the batch advances in one compiled call per control step
(:func:`evosub.worlds.kinematic.kernel.advance`) instead of a pybullet client per
entry: no Python loop over entries or robots in ``step``, so a whole population ×
trials fits in one batch. The Python side only validates commands, allocates the
fresh output arrays (readings handed out are never changed afterwards) and, at a
reset, seeds each entry's generator; the start poses and object scatter of
``worlds.placement`` are then drawn in compiled code from that generator's PCG64
stream (``kinematic.placement``) — the pybullet engine's draws, so an entry starts
where pybullet's would for the same seed — and the kernel continues the very same
stream for the sensor noise.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence

import numpy as np

from evosub.worlds.kinematic.kernel import advance
from evosub.worlds.kinematic.layout import Layout
from evosub.worlds.kinematic.motion import ARM, ARM_T, FINGERS, FINGERS_T, GRASPED, HELD, RELEASED
from evosub.worlds.kinematic.placement import place, placement_tables
from evosub.worlds.kinematic.rng import state_of
from evosub.worlds.kinematic.seeding import seed_states
from evosub.worlds.scene import SceneSpec
from evosub.worlds.scene_world import SceneWorld

Seed = int | np.random.SeedSequence


class KinematicWorld(SceneWorld):
    """``batch`` copies of a scene; arrays are ``(batch, robots, width)`` (as ``BulletWorld``)."""

    _wheels: np.ndarray
    _obs: dict[str, np.ndarray]
    _collision: np.ndarray
    _inside: np.ndarray

    def __init__(self, scene: SceneSpec, batch: int = 1) -> None:
        super().__init__(scene, batch)
        self._gripper = np.array([r.gripper is not None for r in scene.robots])
        self._has_gripper = bool(self._gripper.any())
        self._layout = Layout.build(scene, self.models)
        self._placement = placement_tables(scene, self.models)
        shape = (batch, self.n_robots)
        n_objects = len(scene.objects)
        self._pose = np.zeros((*shape, 3))
        self._objects = np.zeros((batch, n_objects, 3))
        self._grip = np.zeros((*shape, 5))  # arm, fingers, their targets, z at grasp
        self._gripi = np.full((*shape, 4), -1, dtype=np.int64)  # held, seen, grasped, released
        self._gripi[..., GRASPED:] = 0
        self._rng = np.zeros((batch, 4), dtype=np.uint64)
        self._cache = np.ones((*shape, 3))  # cos, sin of each heading; anything near
        self._held = np.zeros(batch, dtype=bool)  # entries step() leaves as they are (hold)
        self._any_held = False
        self._everyone = np.ones(batch, dtype=bool)  # the kernel's ``active`` (only read)
        # what the kernel writes for a camera or gripper the scene's robots do not have:
        # never handed out, so one set of arrays serves every step
        s = self.model.ir.count
        self._unread = (np.zeros((batch, self.n_robots, self._layout.n_sectors)),
                        np.zeros((batch, self.n_robots, 1)), np.zeros((batch, self.n_robots, 2)))
        self._ir_count = s
        lay = self._layout  # the kernel's arguments that never change, in its order
        self._fixed = (lay.solids, len(lay.boxes) + len(lay.cylinders), lay.robots, lay.ir_ends,
                       lay.ir_table, lay.sensor_axes, lay.cam_angles, lay.cam_ends,
                       lay.cam_bounds, lay.lights, lay.zones, scene.control_dt, lay.substeps,
                       lay.step_limit, scene.noise)
        self._camera = "camera" in self.channels
        self._n_zones = len(self.zones.names)

    # -- life cycle ---------------------------------------------------------------------
    def reset(
        self, seeds: Sequence[Seed], mask: np.ndarray | None = None
    ) -> dict[str, np.ndarray]:
        """Start a new episode in every entry, or in those of ``mask`` (as ``World.reset``).

        As in the pybullet engine, only the restarted entries are read again: the others keep
        their readings and their noise streams, so an entry never depends on another one
        being restarted.
        """
        todo = self._entries(seeds, mask)
        self._held = self._held & ~todo
        self._any_held = bool(self._held.any())
        restarted = np.flatnonzero(todo).tolist()
        # default_rng(seed)'s PCG64 state: all at once from the seeds' pools, or one by one
        batched = getattr(seeds, "pcg64_states", None)  # a SeedBatch: made for all at once
        states = (batched()[restarted] if batched is not None
                  else seed_states([seeds[i] for i in restarted]))
        if states is not None:
            self._rng[restarted] = states
        else:
            for i in restarted:
                self._rng[i] = state_of(np.random.default_rng(seeds[i]))
        # worlds.placement's start_poses and scatter, compiled, on the same streams
        place(todo, self._rng, self._pose, self._objects, *self._placement)
        self._grip[todo] = 0.0
        self._gripi[todo, :, :GRASPED] = -1
        self._gripi[todo, :, GRASPED:] = 0
        self._restart(todo)
        if todo.all():
            return self._advance(False)
        before, streams = self._obs, self._rng[~todo].copy()
        fresh_obs = self._advance(False, everyone=True)
        self._rng[~todo] = streams  # the others drew noise in the kernel: undo that
        return self._keep_others(todo, before, fresh_obs)

    def hold(self, mask: np.ndarray) -> None:
        """Leave the entries of ``mask`` as they are from the next ``step`` on, until their
        next ``reset``: no motion, no noise drawn, the same readings and events.

        For an entry whose outcome is settled (a pursuit that ended in contact, while the
        rest of the batch plays on): skipping it changes nothing that can still be scored,
        and its own stream stays untouched, so every other entry is as it was.
        """
        mask = np.asarray(mask, dtype=bool)
        if mask.shape != (self.batch,):
            raise ValueError(f"hold mask must be ({self.batch},), got {mask.shape}")
        self._held = mask.copy()
        self._any_held = bool(mask.any())

    def step(self, commands: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Advance every entry by one control step (the commands of ``World.step``)."""
        wheels = self._wheel_commands(commands)
        applied = self._wheels  # a held entry keeps the commands it last applied
        # a fresh copy: the kernel makes it the commands applied (NaN 0, clipped, an
        # empty battery's zeroed), as World.step does in numpy
        self._wheels = np.array(wheels, dtype=float, order="C")
        if self._has_gripper:
            self._target_grippers(commands.get("gripper"), self._battery <= 0.0)
        self.steps += 1
        if not self._any_held:
            return self._advance(True)
        self._wheels[self._held] = applied[self._held]
        return self._advance(True, everyone=False)

    def _target_grippers(self, targets: np.ndarray | None, empty: np.ndarray) -> None:
        """``GripperBank.command`` and the empty-battery freeze of ``World._move_grippers``."""
        grip = self._grip[:, self._gripper]
        if targets is not None:
            targets = np.asarray(targets, dtype=float)
            if targets.shape != self._wheels.shape:
                raise ValueError(f"gripper must be {self._wheels.shape}, got {targets.shape}")
            grip[..., ARM_T : FINGERS_T + 1] = np.clip(
                np.nan_to_num(targets[:, self._gripper], nan=0.0), 0.0, 1.0
            )
        frozen = empty[:, self._gripper]
        if frozen.any():  # an empty battery stops every motor, the gripper's too
            grip[..., ARM_T] = np.where(frozen, grip[..., ARM], grip[..., ARM_T])
            grip[..., FINGERS_T] = np.where(frozen, grip[..., FINGERS], grip[..., FINGERS_T])
        self._grip[:, self._gripper] = grip

    # -- queries ------------------------------------------------------------------------
    def poses(self) -> np.ndarray:
        """``(batch, robots, 3)``: x, y (m) and heading (radians, in (-pi, pi])."""
        out = self._pose.copy()
        out[..., 2] = np.arctan2(np.sin(self._pose[..., 2]), np.cos(self._pose[..., 2]))
        return out

    def events(self) -> dict[str, np.ndarray]:
        """Per-step facts a fitness needs, each ``(batch, robots)`` (see ``World.events``)."""
        return self._events(None)

    def events_of(self, names: Collection[str]) -> dict[str, np.ndarray]:
        """The events of ``names`` alone, each made only if asked for (the same arrays as
        :meth:`events`'s)."""
        return self._events(names)

    def _events(self, names: Collection[str] | None) -> dict[str, np.ndarray]:
        out = self._zone_events(names)
        if self._has_gripper:
            if names is None or "holding" in names:
                out["holding"] = self._gripi[..., HELD].copy()
            if names is None or "grasped" in names:
                out["grasped"] = self._gripi[..., GRASPED] != 0
            if names is None or "released" in names:
                out["released"] = self._gripi[..., RELEASED] != 0
        return out

    def object_positions(self) -> np.ndarray:
        """``(batch, objects, 3)`` positions of the movable objects."""
        return self._objects.copy()

    def _xy(self) -> np.ndarray:
        return self._pose[..., :2]

    # -- internals ----------------------------------------------------------------------
    def _advance(self, move: bool, everyone: bool = True) -> dict[str, np.ndarray]:
        """Call the kernel with fresh output arrays; keep them as the new readings.

        Unless ``everyone``, the held entries (:meth:`hold`) are skipped and keep their last
        readings, events and applied commands.
        """
        b, r = self.batch, self.n_robots
        held = None if everyone else self._held
        if held is not None:
            before = (self._obs, self._collision, self._inside)
        ir, light = np.empty((2, b, r, self._ir_count))  # each C-contiguous, as the kernel's
        floor = np.empty((b, r, 1))
        camera, barrier, gstate = self._unread
        if self._camera:
            camera = np.zeros((b, r, self._layout.n_sectors))
        if self._has_gripper:
            barrier, gstate = np.zeros((b, r, 1)), np.zeros((b, r, 2))
        self._collision = np.empty((b, r), dtype=bool)
        self._inside = np.empty((b, r, self._n_zones), dtype=bool)
        advance(
            move, self._everyone if held is None else ~held,
            self._wheels, self._pose, self._battery, self._on_charger, self._objects,
            self._grip, self._gripi, self._zone_enabled, self._rng, self._cache, *self._fixed,
            ir, light, floor, camera, barrier, gstate, self._collision, self._inside,
        )
        self._obs = {"ir": ir, "light": light, "floor": floor,
                     "battery": self._battery[..., None].copy()}
        if self._has_gripper:
            self._obs.update({"barrier": barrier, "gripper_state": gstate})
        if self._camera:
            self._obs["camera"] = camera
        if held is not None:
            obs, collision, inside = before
            for key, value in self._obs.items():
                value[held] = obs[key][held]
            self._collision[held] = collision[held]
            self._inside[held] = inside[held]
        return dict(self._obs)

