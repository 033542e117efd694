"""``BulletFleetWorld``: the fleet world (``worlds/fleet.py``) on pybullet, to validate and
replay what the kinematic engine evolved (issue 12: "the kinematic engine for evolution …
pybullet to validate and replay").

The same World protocol, channels, commands, events and ``waypoints()`` as
:class:`~evosub.worlds.kinematic.fleet_world.FleetWorld`, which it extends: the start poses
(drawn from each entry's own generator), the motor and waypoint state and every query are
that class's, so both engines start an entry from the same poses and credit waypoints with
the same compiled routine. What pybullet does here is the geometry:

- the walls are the map's occupied cells as merged static boxes (``OccupancyGrid.boxes``, as
  a Khepera scene with a ``map:`` builds them), with four more around the image, because
  everything outside the map is solid;
- the robots are cylinders, kinematic bodies moved by the paper's steering and throttle
  (there is no wheel physics to model: the robots steer), in the kinematic engine's hops of at
  most half a cell or half a radius, one robot after another in index order;
- a hop that overlaps a wall or another robot (alive or dead) is found by pybullet's closest
  points (penetration), and kills as in the kinematic engine;
- the range beams and the sectors' lines of sight are ``rayTestBatch`` rays (the lines of
  sight hit walls only: robots do not occlude).

One DIRECT client per batch entry, as :class:`~evosub.worlds.bullet.BulletWorld`; keep batches
to ``ENGINE_MAX_BATCH["pybullet"]``. Each client's bodies are made once; a reset only moves
them. The per-robot Python in :meth:`_move` is there because a crash must be found at the hop
where it happens, robot by robot (a robot that dies stops the others that would have hit it
later in the step); robots that no wall box and no other robot can reach within the step
are advanced with numpy and never queried.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from evosub.robots.body import ALL_GROUPS, SCENE_GROUP, robot_group
from evosub.robots.physics import pb
from evosub.worlds.build import scene_body
from evosub.worlds.fleet import FleetScene
from evosub.worlds.kinematic.fleet import BTOP, SPEED, TURN, fleet_waypoints
from evosub.worlds.kinematic.fleet_world import BEAMS, SECTORS, FleetWorld

HEIGHT = 0.5
"""Walls and robots are this tall (m); every ray runs at half of it. The fleet world is flat:
the height only has to be the same for both."""
RAY_START = 1e-4
"""A beam starts this far (m) outside its own robot's cylinder (which it must not see). The
disc of a living or dead robot overlaps nothing, so the stretch skipped holds no wall or
robot unless one is within 0.1 mm of the rim."""
WALL_MARGIN = 1e-6
"""The wall boxes' collision margin (m). Bullet rounds a box's corners by its margin, 1 mm by
default: a robot's disc then cleared a cell corner the kinematic engine's exact disc test
hits (by 0.34 mm, in the first champion replay compared), and a beam could slip past one.
At 1 µm contacts and beams agree with the grid to about a micrometre; 0 would break the ray
tests (they miss the box). The cylinders keep the default: at 1 µm their ray tests fail."""
REFINE = 0.05
"""A beam that hit is cast again from this far (m) before its hit to this far beyond: Bullet's
ray cast against a convex shape iterates to a tolerance relative to the ray's length (an 8 m
beam read up to 1 mm short of a face); over 10 cm it is within a few micrometres. A ray
nearly along a wall cannot start its second cast clear of it (Bullet reports a hit at once)
and keeps the first reading."""
MARGIN = 0.01
"""Slack (m) around a step's swept box when asking which wall boxes it could touch."""


def _box_shape(cid: int, sx: float, sy: float) -> int:
    return int(pb.createCollisionShape(pb.GEOM_BOX, halfExtents=(sx / 2, sy / 2, HEIGHT / 2),
                                       physicsClientId=cid))


def build_fleet_client(scene: FleetScene, n_robots: int) -> tuple[int, set[int], list[int]]:
    """A DIRECT client holding ``scene``'s walls and robots: ``(client, wall uids, robot uids)``.

    Walls carry the scene group, robot ``k`` its own group bit (as a Khepera world's robots),
    so a ray can be told to see walls only."""
    cid = pb.connect(pb.DIRECT)
    grid = scene.grid.grid
    x0, y0, x1, y1 = grid.bounds
    pad = 1.0  # the frame outside the image: solid, as the kinematic grid treats it
    frame = [((x0 + x1) / 2, y0 - pad / 2, x1 - x0 + 2 * pad, pad),
             ((x0 + x1) / 2, y1 + pad / 2, x1 - x0 + 2 * pad, pad),
             (x0 - pad / 2, (y0 + y1) / 2, pad, y1 - y0),
             (x1 + pad / 2, (y0 + y1) / 2, pad, y1 - y0)]
    shapes: dict[tuple[float, float], int] = {}
    walls = set()
    for x, y, sx, sy in [*grid.boxes(), *frame]:
        if (sx, sy) not in shapes:
            shapes[(sx, sy)] = _box_shape(cid, sx, sy)
        uid = scene_body(cid, shapes[(sx, sy)], -1, (x, y, HEIGHT / 2))
        pb.changeDynamics(uid, -1, collisionMargin=WALL_MARGIN, physicsClientId=cid)
        walls.add(uid)
    disc = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=scene.vehicle.radius,
                                   height=HEIGHT, physicsClientId=cid)
    robots = []
    for k, (_, (x, y, _)) in enumerate(scene.robots):
        uid = pb.createMultiBody(0.0, disc, -1, basePosition=(x, y, HEIGHT / 2),
                                 physicsClientId=cid)
        pb.setCollisionFilterGroupMask(uid, -1, robot_group(k), ALL_GROUPS, physicsClientId=cid)
        robots.append(uid)
    assert len(robots) == n_robots
    return cid, walls, robots


class BulletFleetWorld(FleetWorld):
    """``batch`` copies of a fleet scene in pybullet (see the module docstring)."""

    def __init__(self, scene: FleetScene, batch: int = 1) -> None:
        super().__init__(scene, batch)
        self._clients: list[tuple[int, set[int], list[int]]] = []
        self._closed = False
        try:
            for _ in range(batch):
                self._clients.append(build_fleet_client(scene, self.n_robots))
        except BaseException:
            self.close()
            raise

    # -- motion ---------------------------------------------------------------------------
    def step(self, commands: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """One control step: the kinematic engine's motor model and hops (``_move_entry``'s
        arithmetic restated over the batch in numpy, operation for operation, so free paths
        agree to the last bit of a cosine: tests/worlds/test_fleet_bullet.py), pybullet's
        contacts, then waypoints (the kinematic engine's routine) and pybullet's sensing."""
        steering, throttle, memory_out = self._given(commands)
        alive, v = self._alive, self._v
        memory = np.where(np.isfinite(memory_out), memory_out, 0.0)
        self._memory[alive] = np.clip(memory, -v.memory_cap, v.memory_cap)[alive]
        steer = np.argmax(np.where(np.isfinite(steering), steering, 0.0), axis=2)
        gear = np.argmax(np.where(np.isfinite(throttle), throttle, 0.0), axis=2)
        vel, pose = self._vel, self._pose
        vel[~alive] = 0.0
        target = np.minimum(self._speeds[gear], self._bot[:, BTOP])
        speed = vel[..., SPEED] + v.response * (target - vel[..., SPEED])
        turn = vel[..., TURN] + v.response * (self._turns[steer] - vel[..., TURN])
        vel[..., SPEED] = np.where(alive, speed, 0.0)
        vel[..., TURN] = np.where(alive, turn, 0.0)
        pose[..., 2] = np.where(alive, pose[..., 2] + vel[..., TURN], pose[..., 2])
        self._collision[...] = False
        self._move()
        vel[~self._alive, TURN] = 0.0
        fleet_waypoints(self._pose, self._alive, self._bot, self._wps, self._active,
                        self._visited, self._reached, self._completed)
        self.steps += 1
        return self._sense()

    def _move(self) -> None:
        """The hops of every robot (as ``_move_entry`` of the kinematic kernel): robots that
        nothing can reach this step in numpy, the others one by one with pybullet's tests."""
        pose, vel, alive = self._pose, self._vel, self._alive
        r, dt, n_sub = self._v.radius, self.scene.control_dt, self._substeps
        cos, sin = np.cos(pose[..., 2]), np.sin(pose[..., 2])
        reach = vel[..., SPEED] * dt
        hop = reach / n_sub
        moving = alive & (vel[..., SPEED] != 0.0)
        gap = pose[:, :, None, :2] - pose[:, None, :, :2]
        span = 2.0 * r + reach[:, :, None] + reach[:, None, :]
        near = (gap ** 2).sum(-1) < span ** 2
        near &= ~np.eye(self.n_robots, dtype=bool)
        near &= (moving[:, :, None] | moving[:, None, :])
        ex, ey = pose[..., 0] + reach * cos, pose[..., 1] + reach * sin
        risky = np.zeros_like(moving)
        walls: dict[tuple[int, int], list[int]] = {}
        for p, k in zip(*(i.tolist() for i in np.nonzero(moving)), strict=True):
            cid, wall_ids, _ = self._clients[p]
            lo = (min(pose[p, k, 0], ex[p, k]) - r - MARGIN,
                  min(pose[p, k, 1], ey[p, k]) - r - MARGIN, 0.0)
            hi = (max(pose[p, k, 0], ex[p, k]) + r + MARGIN,
                  max(pose[p, k, 1], ey[p, k]) + r + MARGIN, HEIGHT)
            found = pb.getOverlappingObjects(lo, hi, physicsClientId=cid) or ()
            hits = sorted({uid for uid, _ in found if uid in wall_ids})
            if hits:
                walls[(p, k)] = hits
        for p, k in walls:
            risky[p, k] = True
        risky |= moving & near.any(axis=2)
        free = moving & ~risky
        for _ in range(n_sub):  # the same additions, hop by hop, as the kinematic kernel
            pose[..., 0] = np.where(free, pose[..., 0] + hop * cos, pose[..., 0])
            pose[..., 1] = np.where(free, pose[..., 1] + hop * sin, pose[..., 1])
        for p in np.flatnonzero(risky.any(axis=1)).tolist():
            self._hops(p, risky[p], walls, near[p], hop[p], cos[p], sin[p])

    def _hops(self, p: int, risky: np.ndarray, walls: dict[tuple[int, int], list[int]],
              near: np.ndarray, hop: np.ndarray, cos: np.ndarray, sin: np.ndarray) -> None:
        """Entry ``p``'s robots that could touch something, hop by hop in index order."""
        pose, vel, alive, collision = self._pose, self._vel, self._alive, self._collision
        cid, _, bodies = self._clients[p]
        self._place(p)
        order = np.flatnonzero(risky).tolist()
        for _ in range(self._substeps):
            for k in order:
                if not alive[p, k] or vel[p, k, SPEED] == 0.0:
                    continue
                x, y = pose[p, k, 0] + hop[k] * cos[k], pose[p, k, 1] + hop[k] * sin[k]
                pb.resetBasePositionAndOrientation(bodies[k], (x, y, HEIGHT / 2), (0, 0, 0, 1),
                                                   physicsClientId=cid)
                crashed = any(self._touch(cid, bodies[k], w) for w in walls.get((p, k), ()))
                for j in np.flatnonzero(near[k]).tolist():
                    if self._touch(cid, bodies[k], bodies[j]):
                        crashed = True
                        if alive[p, j]:
                            alive[p, j], collision[p, j] = False, True
                            vel[p, j, SPEED] = 0.0
                if crashed:
                    alive[p, k], collision[p, k] = False, True
                    vel[p, k, SPEED] = 0.0
                    pb.resetBasePositionAndOrientation(
                        bodies[k], (pose[p, k, 0], pose[p, k, 1], HEIGHT / 2), (0, 0, 0, 1),
                        physicsClientId=cid)
                else:
                    pose[p, k, 0], pose[p, k, 1] = x, y

    @staticmethod
    def _touch(cid: int, a: int, b: int) -> bool:
        """Whether bodies ``a`` and ``b`` overlap (penetrate; touching is not a crash, as in
        the kinematic engine's strict tests)."""
        points = pb.getClosestPoints(a, b, 0.0, physicsClientId=cid) or ()
        return any(pt[8] < 0.0 for pt in points)

    def _place(self, p: int) -> None:
        """Entry ``p``'s bodies where its robots are."""
        cid, _, bodies = self._clients[p]
        for uid, (x, y, _) in zip(bodies, self._pose[p], strict=True):
            pb.resetBasePositionAndOrientation(uid, (x, y, HEIGHT / 2), (0, 0, 0, 1),
                                               physicsClientId=cid)

    # -- sensing --------------------------------------------------------------------------
    def _sense(self) -> dict[str, np.ndarray]:
        """Every robot's readings: beams and lines of sight are pybullet rays, entry by entry;
        which thing is nearest in which sector is numpy over the whole batch (the kinematic
        kernel's rules: living robots only, active waypoints only, the range when none)."""
        v, out, pose = self._v, self._out, self._pose
        n, n_wp = self.n_robots, len(self._wps)
        xy, h = pose[..., :2], pose[..., 2]
        gap = xy[:, None, :, :] - xy[:, :, None, :]  # [p, k, j]: from robot k to robot j
        d_rr = np.sqrt(gap[..., 0] * gap[..., 0] + gap[..., 1] * gap[..., 1])
        b_rr = np.arctan2(gap[..., 1], gap[..., 0]) - h[..., None]
        wgap = self._wps[None, None, :, :2] - xy[:, :, None, :]
        d_rw = np.sqrt(wgap[..., 0] * wgap[..., 0] + wgap[..., 1] * wgap[..., 1])
        b_rw = np.arctan2(wgap[..., 1], wgap[..., 0]) - h[..., None]
        other = ~np.eye(n, dtype=bool)
        want_rr = other & self._alive[:, None, :] & (d_rr < v.sector_range)
        want_rr = np.triu(want_rr | want_rr.transpose(0, 2, 1), 1)  # traced once per pair
        want_rw = self._active[:, None, :] & (d_rw < v.sector_range) & (d_rw > 0.0)
        seen_rr = np.zeros((self.batch, n, n), dtype=bool)
        seen_rw = d_rw == 0.0
        for p in range(self.batch):
            self._place(p)
            self._rays(p, want_rr[p], want_rw[p], seen_rr[p], seen_rw[p])
        seen_rr |= seen_rr.transpose(0, 2, 1)
        out["speed"][..., 0] = self._vel[..., SPEED]
        same = self._bot[:, None, 0] == self._bot[None, :, 0]
        valid = other & self._alive[:, None, :] & seen_rr
        out["team_robots"][...] = self._sectors(d_rr, b_rr, valid & same)
        out["opponent_robots"][...] = self._sectors(d_rr, b_rr, valid & ~same)
        if n_wp:
            mine = self._wps[None, :, 3] == self._bot[:, None, 0]
            valid_w = self._active[:, None, :] & seen_rw
            out["team_waypoints"][...] = self._sectors(d_rw, b_rw, valid_w & mine)
            out["opponent_waypoints"][...] = self._sectors(d_rw, b_rw, valid_w & ~mine)
        else:
            out["team_waypoints"][...] = out["opponent_waypoints"][...] = v.sector_range
        return self._readings()

    def _sectors(self, dist: np.ndarray, bearing: np.ndarray, valid: np.ndarray) -> np.ndarray:
        """``(batch, robots, 4)``: per sector the nearest valid thing's distance, else the
        range (``valid``, ``dist``, ``bearing``: ``(batch, robots, things)``)."""
        v = self._v
        off = (bearing[..., None] - SECTORS + np.pi) % (2.0 * np.pi) - np.pi
        inside = (np.abs(off) <= np.radians(v.sector_width) / 2) & valid[..., None]
        near = np.where(inside & (dist[..., None] < v.sector_range), dist[..., None],
                        v.sector_range)
        return near.min(axis=2) if near.shape[2] else np.full(near.shape[:2] + (4,),
                                                                v.sector_range)

    def _rays(self, p: int, want_rr: np.ndarray, want_rw: np.ndarray, seen_rr: np.ndarray,
              seen_rw: np.ndarray) -> None:
        """Entry ``p``'s beams (walls and robots) and lines of sight (walls only): two
        ``rayTestBatch`` calls; fills ``laser`` and the ``seen_*`` rows in place."""
        v, cid = self._v, self._clients[p][0]
        pose = self._pose[p]
        z = HEIGHT / 2
        angle = pose[:, 2:3] + BEAMS[None, :]
        c, s = np.cos(angle).ravel(), np.sin(angle).ravel()
        x, y = np.repeat(pose[:, 0], len(BEAMS)), np.repeat(pose[:, 1], len(BEAMS))
        start = v.radius + RAY_START
        frm = np.stack([x + start * c, y + start * s, np.full_like(x, z)], axis=1)
        to = np.stack([x + v.laser_range * c, y + v.laser_range * s, np.full_like(x, z)], 1)
        hits = pb.rayTestBatch(frm.tolist(), to.tolist(), physicsClientId=cid)
        laser = np.array([start + f * (v.laser_range - start) if uid >= 0 else v.laser_range
                          for uid, _, f, *_ in hits])
        hit = np.flatnonzero([uid >= 0 for uid, *_ in hits])
        if len(hit):  # again over the last few cm: the cast's error grows with its length
            lo = np.maximum(laser[hit] - REFINE, start)
            hi = np.minimum(laser[hit] + REFINE, v.laser_range)
            ch, sh, zh = c[hit], s[hit], np.full(len(hit), z)
            again = pb.rayTestBatch(
                np.stack([x[hit] + lo * ch, y[hit] + lo * sh, zh], 1).tolist(),
                np.stack([x[hit] + hi * ch, y[hit] + hi * sh, zh], 1).tolist(),
                physicsClientId=cid)
            # a miss, or a hit at its very start (it began within Bullet's ~1 mm tolerance of
            # the surface: a ray nearly along a wall), keeps the first cast's reading
            fine = np.array([f if uid >= 0 and f > 0 else np.nan for uid, _, f, *_ in again])
            laser[hit] = np.where(np.isnan(fine), laser[hit], lo + fine * (hi - lo))
        self._out["laser"][p] = laser.reshape(self.n_robots, len(BEAMS))
        ka, kz = np.nonzero(want_rr)
        kr, kw = np.nonzero(want_rw)
        if len(ka) + len(kr) == 0:
            return
        a = np.concatenate([pose[ka, :2], pose[kr, :2]])
        b = np.concatenate([pose[kz, :2], self._wps[kw, :2]])
        hz = np.full((len(a), 1), z)
        clear = pb.rayTestBatch(np.hstack([a, hz]).tolist(), np.hstack([b, hz]).tolist(),
                                collisionFilterMask=SCENE_GROUP, physicsClientId=cid)
        visible = np.array([uid < 0 for uid, *_ in clear], dtype=bool)
        seen_rr[ka, kz] = visible[:len(ka)]
        seen_rw[kr, kw] = visible[len(ka):]

    # -- life cycle -----------------------------------------------------------------------
    def close(self) -> None:
        """Disconnect every client (idempotent)."""
        if self._closed:
            return
        for cid, _, _ in self._clients:
            pb.disconnect(physicsClientId=cid)
        self._closed = True
