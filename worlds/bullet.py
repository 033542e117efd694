"""The pybullet engine: a batch of identical worlds stepping in lockstep.

``BulletWorld`` holds one pybullet DIRECT client per batch entry (measured: more
robots in one world, or more clients, buy nothing; processes do). Each control
step makes the few pybullet calls a robot needs — servo the planar joints,
step the physics, read the joints, cast the sensor rays, list the contacts —
in two short loops over the clients, and does everything else (kinematics,
sensor models, zones, battery, noise) as one numpy computation over the
``(batch, robots)`` axes. Entry ``i`` of a batch therefore behaves exactly as
the same seed in a batch of one.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from evosub.robots.body import CLEARANCE, ray_mask
from evosub.robots.gripper import GripperBank
from evosub.robots.physics import pb
from evosub.robots.sensors import add_noise
from evosub.worlds.build import Client, build_client
from evosub.worlds.placement import scatter, start_poses
from evosub.worlds.scene import SceneSpec
from evosub.worlds.scene_world import SceneWorld
from evosub.worlds.sensing import RayLayout, cast

Seed = int | np.random.SeedSequence


class BulletWorld(SceneWorld):
    """``batch`` copies of a scene in pybullet; arrays are ``(batch, robots, width)``."""

    _battery: np.ndarray  # (set by SceneWorld; declared for mypy, which loses them here)
    _closed: bool

    def __init__(self, scene: SceneSpec, batch: int = 1) -> None:
        super().__init__(scene, batch)
        self.lights = np.array(
            [(*light.position, light.intensity, light.falloff) for light in scene.lights],
            dtype=float,
        ).reshape(-1, 5)
        grippers = [r.gripper for r in scene.robots]
        cameras = [r.camera for r in scene.robots]
        self._layouts = [
            RayLayout.build(m, self.lights, batch, g, c)
            for m, g, c in zip(self.models, grippers, cameras)
        ]
        self._line = np.array([r.constraint == "line" for r in scene.robots])
        # Per-robot constants, shaped to broadcast against (batch, robots[, 2]).
        self._max_speed = np.array([m.max_speed for m in self.models])[:, None]
        self._axis = np.array([m.axis for m in self.models])
        spec = [m.battery for m in self.models]
        self._drain_idle = np.array([1.0 / b.life_idle for b in spec])
        self._drain_slope = np.array([1.0 / b.life_active - 1.0 / b.life_idle for b in spec])
        self._charge_rate = np.array([1.0 / b.recharge for b in spec])
        self._still = np.array([b.still for b in spec])
        self._body_z = [CLEARANCE + m.height / 2 for m in self.models]
        self._clients: list[Client] = [build_client(scene) for _ in range(batch)]
        # Every client is built the same way, so a body has the same uid in all of them
        self._brightness = self._clients[0].brightness_table()
        objects = [c.objects for c in self._clients]
        heights = [o.height for o in scene.objects]
        self._grippers: dict[int, GripperBank] = {
            k: GripperBank(g, [c.bodies[k] for c in self._clients], objects, heights)
            for k, g in enumerate(grippers)
            if g is not None
        }
        self._masks = [ray_mask(k) for k in range(self.n_robots)]
        shape = (batch, self.n_robots)
        self._poses = np.zeros((*shape, 3))
        self._cos_h = np.ones(shape)
        self._sin_h = np.zeros(shape)
        self._rngs: list[np.random.Generator] = [np.random.default_rng(0) for _ in range(batch)]
        self._noise_rows: np.ndarray | None = None

    # -- life cycle ---------------------------------------------------------------------
    def reset(
        self, seeds: Sequence[Seed], mask: np.ndarray | None = None
    ) -> dict[str, np.ndarray]:
        """Start a new episode (or trial) in every entry, or in those of ``mask``.

        One seed per entry (those outside ``mask`` are ignored): the seed
        alone decides the entry's start poses, object scatter and sensor
        noise, whatever the batch it is in. A reset entry gets a full battery
        and the scene's zones.
        """
        todo = self._entries(seeds, mask)
        for i in np.flatnonzero(todo).tolist():
            self._rngs[i] = np.random.default_rng(seeds[i])
        for bank in self._grippers.values():
            bank.reset(todo)  # constraints are not part of the saved state: drop them first
        for i, client in enumerate(self._clients):
            if not todo[i]:
                continue
            rng = self._rngs[i]
            pb.restoreState(client.initial_state, physicsClientId=client.cid)
            poses = start_poses(self.scene, self.models, rng)
            for body, (x, y, h) in zip(client.bodies, poses):
                body.set_pose(x, y, h)
            self._poses[i] = poses
            for uid, spec in zip(client.objects, self.scene.objects):
                xy = scatter(self.scene, spec.position, spec.scatter, spec.diameter / 2, rng)
                pb.resetBasePositionAndOrientation(
                    uid, (*xy, spec.height / 2), (0, 0, 0, 1), physicsClientId=client.cid
                )
                pb.resetBaseVelocity(uid, (0, 0, 0), (0, 0, 0), physicsClientId=client.cid)
        self._restart(todo)
        if todo.all():
            return self._sense()
        before = self._obs
        self._noise_rows = todo  # only the restarted entries draw noise
        try:
            fresh_obs = self._sense()
        finally:
            self._noise_rows = None
        return self._keep_others(todo, before, fresh_obs)

    def step(self, commands: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Advance every entry by one control step and return the new readings.

        Args:
            commands: ``{"wheels": (batch, robots, 2)}`` in [-1, 1]; left then
                right wheel, as fractions of the model's ``max_speed``. With a
                gripper, optionally ``"gripper": (batch, robots, 2)``: arm
                target (1 lowered, 0 lifted) and finger target (1 closed, 0
                open); without it the gripper keeps its last targets. A robot
                whose battery is empty does not move.
        """
        wheels = self._wheel_commands(commands)
        if not np.isfinite(wheels).all():
            wheels = np.nan_to_num(wheels, nan=0.0, posinf=1.0, neginf=-1.0)
        wheels = np.minimum(np.maximum(wheels, -1.0), 1.0)
        empty = self._battery <= 0.0
        if empty.any():
            wheels = np.where(empty[..., None], 0.0, wheels)
        self._wheels = wheels
        speed = wheels * self._max_speed  # (P, R, 2) rim speeds
        forward = 0.5 * (speed[..., 0] + speed[..., 1])
        velocity = np.stack(
            [
                forward * self._cos_h,
                forward * self._sin_h,
                np.where(self._line, 0.0, (speed[..., 1] - speed[..., 0]) / self._axis),
            ],
            -1,
        ).tolist()
        if self._grippers:
            self._move_grippers(commands.get("gripper"), empty)
        substeps = self.scene.substeps
        for i, client in enumerate(self._clients):
            cid = client.cid
            for body, v in zip(client.bodies, velocity[i]):
                body.drive(*v)
            for _ in range(substeps):
                pb.stepSimulation(physicsClientId=cid)
        for k, bank in self._grippers.items():
            bank.check_grip(self.models[k].radius)
        self.steps += 1
        # The battery drains with the commands just applied, and charges only
        # in a robot standing still on a charger (the evolution-and-learning chapter's recharge
        # module
        # freezes the motors to recharge; a charger that fed a moving robot
        # would pay evolution to shuttle across it forever).
        activity = 0.5 * (np.abs(wheels[..., 0]) + np.abs(wheels[..., 1]))
        charging = self._on_charger & (activity <= self._still)
        rate = np.where(
            charging, self._charge_rate, -(self._drain_idle + activity * self._drain_slope)
        )
        self._battery = np.minimum(
            np.maximum(self._battery + rate * self.scene.control_dt, 0.0), 1.0
        )
        return self._sense()

    def _move_grippers(self, targets: np.ndarray | None, empty: np.ndarray) -> None:
        if targets is not None:
            targets = np.asarray(targets, dtype=float)
            if targets.shape != self._wheels.shape:
                raise ValueError(f"gripper must be {self._wheels.shape}, got {targets.shape}")
        for k, bank in self._grippers.items():
            if targets is not None:
                bank.command(targets[:, k])
            frozen = empty[:, k]
            if frozen.any():  # an empty battery stops every motor, the gripper's too
                bank.arm_target = np.where(frozen, bank.arm, bank.arm_target)
                bank.finger_target = np.where(frozen, bank.fingers, bank.finger_target)
            bank.advance(self.scene.control_dt, self._body_z[k])

    def close(self) -> None:
        """Disconnect every client (idempotent)."""
        if self._closed:
            return
        for client in self._clients:
            pb.disconnect(physicsClientId=client.cid)
        self._closed = True

    # -- queries ------------------------------------------------------------------------
    def poses(self) -> np.ndarray:
        """``(batch, robots, 3)``: x, y (m) and heading (radians, in (-pi, pi])."""
        out = self._poses.copy()
        out[..., 2] = np.arctan2(self._sin_h, self._cos_h)
        return out

    def events(self) -> dict[str, np.ndarray]:
        """Per-step facts a fitness needs, each ``(batch, robots)``.

        ``collision``: the body touches anything; ``contact``: it touches another
        robot (centres within the sum of radii + 1 mm, :mod:`evosub.worlds.contact`);
        ``zone``: the index (in ``zones.names``) of the first enabled zone under the
        centre, −1 for none; ``on_charger``, ``on_reward``, ``in_poison``; ``battery_empty``;
        ``wheels``: the commands actually applied, ``(batch, robots, 2)``.
        With a gripper: ``holding`` (index of the object held, −1 none),
        ``grasped`` and ``released`` (this step).
        """
        return {**self._zone_events(), **self._gripper_events()}

    def _gripper_events(self) -> dict[str, np.ndarray]:
        if not self._grippers:
            return {}
        shape = (self.batch, self.n_robots)
        held, grasped, released = np.full(shape, -1), np.zeros(shape, bool), np.zeros(shape, bool)
        for k, bank in self._grippers.items():
            held[:, k], grasped[:, k], released[:, k] = bank.held, bank.grasped, bank.released
        return {"holding": held, "grasped": grasped, "released": released}

    def object_positions(self) -> np.ndarray:
        """``(batch, objects, 3)`` positions of the movable objects."""
        out = np.zeros((self.batch, len(self.scene.objects), 3))
        for i, client in enumerate(self._clients):
            for j, uid in enumerate(client.objects):
                out[i, j] = pb.getBasePositionAndOrientation(uid, physicsClientId=client.cid)[0]
        return out

    def _xy(self) -> np.ndarray:
        return self._poses[..., :2]

    @property
    def client_ids(self) -> list[int]:
        """The pybullet client of each batch entry (rendering, debugging)."""
        return [c.cid for c in self._clients]

    # -- internals ----------------------------------------------------------------------
    def _sense(self) -> dict[str, np.ndarray]:
        """Read joints, cast rays, list contacts; then the sensor models in numpy."""
        self._poses = np.array(
            [
                [
                    [j[0] for j in pb.getJointStates(b.uid, b.joints, physicsClientId=c.cid)]
                    for b in c.bodies
                ]
                for c in self._clients
            ],
            dtype=float,
        )
        self._cos_h = np.cos(self._poses[..., 2])
        self._sin_h = np.sin(self._poses[..., 2])
        buffers = []
        for k, layout in enumerate(self._layouts):
            bank = self._grippers.get(k)
            beam = bank.barrier_ray(layout.model.radius) if bank else None
            buffers.append(
                layout.place(self._poses[:, k], self._cos_h[:, k], self._sin_h[:, k], beam)
            )
        want_uids = bool(self._grippers) or "camera" in self.channels
        frac, uids, self._collision = cast(self._clients, buffers, self._masks, want_uids)
        s = self.model.ir.count
        ir = np.empty((self.batch, self.n_robots, s))
        light = np.empty((self.batch, self.n_robots, s))
        for k, layout in enumerate(self._layouts):
            ir[:, k], light[:, k] = layout.readings(
                frac[:, k], self._poses[:, k], self._cos_h[:, k], self._sin_h[:, k], self.lights
            )
        if len(self.zones.names):
            self._inside = self.zones.inside(self._poses[..., :2], self._zone_enabled)
            self._on_charger = self.zones.of_kind(self._inside, "charger")
            floor = self.zones.floor_reading(self._inside)[..., None]
        else:
            floor = np.zeros((self.batch, self.n_robots, 1))
        if self.scene.noise > 0:
            ir, light, floor = self._noisy(ir, light, floor)
        battery = self._battery[..., None].copy()
        self._obs = {"ir": ir, "light": light, "floor": floor, "battery": battery}
        if uids is not None and self._grippers:
            last = np.array([layout.n_rays - 1 for layout in self._layouts])
            self._obs.update(self._gripper_readings(uids[:, np.arange(self.n_robots), last]))
        if uids is not None and "camera" in self.channels:
            self._obs["camera"] = self._camera(frac, uids)
        return dict(self._obs)

    def _gripper_readings(self, beam_hits: np.ndarray) -> dict[str, np.ndarray]:
        barrier = np.zeros((self.batch, self.n_robots, 1))
        state = np.zeros((self.batch, self.n_robots, 2))
        for k, bank in self._grippers.items():
            bank.observe(beam_hits[:, k].tolist())
            barrier[:, k], state[:, k] = bank.readings()
        return {"barrier": barrier, "gripper_state": state}

    def _camera(self, frac: np.ndarray, uids: np.ndarray) -> np.ndarray:
        """The camera channel; robots without a camera read zeros."""
        out = np.zeros((self.batch, self.n_robots, self.channels["camera"]))
        for k, layout in enumerate(self._layouts):
            if layout.camera is None:
                continue
            surface = self._brightness[uids[:, k, layout.pixels] + 1]  # uid -1: nothing, 0
            camera = layout.camera_readings(surface, frac[:, k], self._poses[:, k], self.lights)
            if self.scene.noise > 0:
                (camera,) = self._noisy(camera[:, None])
                camera = camera[:, 0]
            out[:, k] = camera
        return out

    def _noisy(self, *channels: np.ndarray) -> tuple[np.ndarray, ...]:
        """Per-entry noise from each entry's own generator (batch-invariant); during a masked
        reset only the restarted entries draw."""
        out = tuple(c.copy() for c in channels)
        rows = self._noise_rows
        for i, rng in enumerate(self._rngs):
            if rows is not None and not rows[i]:
                continue
            for c in out:
                c[i] = add_noise(c[i], self.scene.noise, rng)
        return out

