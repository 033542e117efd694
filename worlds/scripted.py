"""Scripted robots and goals around any scene engine: the behaviour-switching paper's world.

The paper's world (§4.1, §4.4) has goals that disappear once reached, two approach sensors
(a goal on the left, a goal on the right) and robots that move on their own, seeing only the
walls. None of that is physics, so it lives here, once, around whichever engine steps the
scene (:func:`evosub.worlds.engines.make_world` wraps a scene whose ``scripted`` is true):

- the robots with a ``motion`` are driven by :func:`bounce_commands` from their pose and
  contact flag — the same numpy rule whatever the engine, so the pybullet replay of a run
  evolved on the kinematic engine meets the same moving obstacles; the engine simulates
  them as robots, so the controlled robot's IR sees them and touching one is a collision;
- the controller sees and drives only the other robots (the first: ``n_robots`` counts
  those), with three more channels: ``goal`` (left, right), ``goal_reached`` (1 on the
  step a goal was reached) and ``touch`` (1 while the body touches anything: the paper's
  touch sensor, and the reinforcement a learner gets on an obstacle);
- the events gain ``goals_reached`` (this step) and ``goals_left``.

An entry's goals and scripted state are reset with it, so an entry's episode still depends
on its own seed alone (the World contract).

The engine's poses and events are read once per control step and kept until the next
``reset`` or ``step`` (or any call forwarded to the engine, which may change them): the
scripted robots, the goals, the wrapper's channels and the caller's ``events()`` and
``poses()`` all need them, and each read builds every event anew (robot contact, zones)
— four reads a step were a third of a kinematic generation's time.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from evosub.worlds.protocol import Readings, Seed, World
from evosub.worlds.scene import MotionSpec, SceneSpec

GOAL_CHANNELS = {"goal": 2, "goal_reached": 1, "touch": 1}
"""The channels this wrapper adds (``interface`` declares them for a scripted scene)."""


def wrap_angle(a: np.ndarray) -> np.ndarray:
    """Angles in (-pi, pi]."""
    return np.arctan2(np.sin(a), np.cos(a))


GRACE_STEPS = 10
"""Control steps after a turn in which a scripted robot ignores touching: it is still in
contact with what it turned away from, and must drive off before a touch means a new bump."""


def bounce_commands(
    poses: np.ndarray, touching: np.ndarray, target: np.ndarray, turning: np.ndarray,
    grace: np.ndarray, bounds: tuple[float, float, float, float], clearance: np.ndarray,
    speed: np.ndarray, turn_step: np.ndarray, turn: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The ``bounce`` rule for scripted robots: ``(wheels (P, S, 2), target, turning, grace)``.

    Args:
        poses: ``(P, S, 3)`` the scripted robots' poses now.
        touching: ``(P, S)`` whether each touched anything in the last step.
        target: ``(P, S)`` the heading a turn under way aims at.
        turning: ``(P, S)`` whether a turn is under way.
        grace: ``(P, S)`` steps left in which touching is ignored (:data:`GRACE_STEPS`).
        bounds: The arena's bounding box ``(x0, y0, x1, y1)``.
        clearance: ``(S,)`` distance from a wall's line at which a robot heading into it
            turns (its radius, half the wall and the spec's clearance).
        speed, turn: ``(S,)`` wheel fractions driving straight and spinning.
        turn_step: ``(S,)`` radians one control step of spinning at ``turn`` turns.

    A robot heading into a wall it is within ``clearance`` of takes the heading mirrored in
    that wall (both components at a corner); one that touched something else turns back
    (unless it has just turned: ``grace``).
    It spins on the spot toward the target, the last step scaled so it stops on it, then
    drives straight again. Pure numpy of the pose: every engine runs the same rule.
    """
    x, y, h = poses[..., 0], poses[..., 1], poses[..., 2]
    hx, hy = np.cos(h), np.sin(h)
    x0, y0, x1, y1 = bounds
    flip_x = ((x > x1 - clearance) & (hx > 0)) | ((x < x0 + clearance) & (hx < 0))
    flip_y = ((y > y1 - clearance) & (hy > 0)) | ((y < y0 + clearance) & (hy < 0))
    wall = (flip_x | flip_y) & ~turning
    mirrored = np.arctan2(np.where(flip_y, -hy, hy), np.where(flip_x, -hx, hx))
    bumped = touching & ~turning & ~wall & (grace <= 0)
    target = np.where(wall, mirrored, np.where(bumped, wrap_angle(h + np.pi), target))
    turning = turning | wall | bumped
    diff = wrap_angle(target - h)
    fraction = np.minimum(np.abs(diff) / turn_step, 1.0)  # the last step lands on the target
    spin = np.sign(diff) * fraction * turn
    wheels = np.stack([np.where(turning, -spin, speed), np.where(turning, spin, speed)], -1)
    ends = turning & (fraction < 1.0)  # a step that reaches the target ends the turn
    grace = np.where(ends, GRACE_STEPS, np.maximum(grace - 1, 0))
    return wheels, target, turning & ~ends, grace


def goal_sensors(
    poses: np.ndarray, goals: np.ndarray, left: np.ndarray, reach: float | None, ahead: float
) -> np.ndarray:
    """``(P, R, 2)`` the approach sensors (left, right) toward each robot's nearest goal.

    Args:
        poses: ``(P, R, 3)`` the controlled robots' poses.
        goals: ``(G, 2)`` goal positions.
        left: ``(P, G)`` which goals are still there.
        reach: How far the sensors see (``None``: anywhere).
        ahead: Half-angle (radians) in which a goal lights both sensors.
    """
    p, r = poses.shape[:2]
    if goals.shape[0] == 0:
        return np.zeros((p, r, 2))
    d = goals[None, None, :, :] - poses[:, :, None, :2]  # (P, R, G, 2)
    dist = np.hypot(d[..., 0], d[..., 1])
    seen = left[:, None, :] & (dist <= (np.inf if reach is None else reach))
    dist = np.where(seen, dist, np.inf)
    nearest = np.argmin(dist, axis=2)  # (P, R)
    any_seen = np.isfinite(np.take_along_axis(dist, nearest[..., None], 2)[..., 0])
    dn = np.take_along_axis(d, nearest[..., None, None], 2)[:, :, 0]
    bearing = wrap_angle(np.arctan2(dn[..., 1], dn[..., 0]) - poses[..., 2])
    on_left = any_seen & (bearing >= -ahead)
    on_right = any_seen & (bearing <= ahead)
    return np.stack([on_left, on_right], axis=-1).astype(float)


class ScriptedWorld:
    """A scene engine's world with scripted robots and goals (see the module docstring).

    Arrays are ``(batch, robots, width)`` over the controlled robots only; everything the
    wrapper does not change (``set_zone_enabled``, ``object_positions``, ``scene`` …) is the
    engine's.
    """

    def __init__(self, inner: World, scene: SceneSpec, channels: dict[str, int],
                 actuators: tuple[str, ...]) -> None:
        self.inner = inner
        self.scene = scene
        self.batch = inner.batch
        self.channels = dict(channels)
        self.actuators = tuple(actuators)
        motions = [r.motion for r in scene.robots]
        self._driven = np.array([i for i, m in enumerate(motions) if m is None])
        self._moving = np.array([i for i, m in enumerate(motions) if m is not None], dtype=int)
        self.n_robots = len(self._driven)
        models = [r.model for r in scene.robots]
        specs: list[MotionSpec] = [m for m in motions if m is not None]
        moving = [models[i] for i in self._moving]
        half_wall = scene.arena.wall_thickness / 2
        self._clearance = np.array([m.radius + half_wall + s.clearance  # type: ignore[union-attr]
                                    for m, s in zip(moving, specs)])
        self._speed = np.array([s.speed for s in specs])
        self._turn = np.array([s.turn for s in specs])
        self._turn_step = np.array([2 * s.turn * m.max_speed / m.axis  # type: ignore[union-attr]
                                    * scene.control_dt for m, s in zip(moving, specs)])
        self._bounds = scene.arena.bounds() or (-np.inf, -np.inf, np.inf, np.inf)
        self._goals = np.array([g.position for g in scene.goals], dtype=float).reshape(-1, 2)
        self._goal_radius = np.array([g.radius for g in scene.goals], dtype=float)
        self._reach = scene.goal_sensor.range
        self._ahead = math.radians(scene.goal_sensor.ahead)
        shape = (self.batch, len(self._moving))
        self._target = np.zeros(shape)
        self._turning = np.zeros(shape, dtype=bool)
        self._grace = np.zeros(shape, dtype=np.int64)
        self._left = np.ones((self.batch, len(self._goals)), dtype=bool)
        self._reached = np.zeros((self.batch, self.n_robots), dtype=np.int64)
        self._obs: Readings = {}
        self._now: tuple[np.ndarray, dict[str, np.ndarray]] | None = None

    @property
    def steps(self) -> int:
        return int(self.inner.steps)

    def __getattr__(self, name: str) -> Any:
        value = getattr(self.inner, name)
        if not callable(value):
            return value

        def forwarded(*args: Any, **kwargs: Any) -> Any:
            self._now = None  # the engine may change under this call: read it again
            return value(*args, **kwargs)

        return forwarded

    def _state(self) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Every robot's poses and the engine's events now, read once (module docstring)."""
        if self._now is None:
            self._now = (self.inner.poses(), self.inner.events())
        return self._now

    # -- the protocol ---------------------------------------------------------------------
    def reset(self, seeds: Sequence[Seed], mask: np.ndarray | None = None) -> Readings:
        """Reset the engine's entries, their goals (all back) and the scripted robots' turns."""
        self._now = None
        obs = self.inner.reset(seeds, mask)
        todo = np.ones(self.batch, dtype=bool) if mask is None else np.asarray(mask, bool)
        self._left = np.where(todo[:, None], True, self._left)
        self._turning = np.where(todo[:, None], False, self._turning)
        self._grace = np.where(todo[:, None], 0, self._grace)
        self._reached = np.where(todo[:, None], 0, self._reached)
        fresh = self._view(obs, np.zeros((self.batch, self.n_robots)))
        if todo.all() or not self._obs:
            self._obs = fresh
        else:
            keep = ~todo[:, None, None]
            self._obs = {k: np.where(keep, self._obs[k], v) for k, v in fresh.items()}
        return self.observations()

    def step(self, commands: Mapping[str, np.ndarray]) -> Readings:
        """The controlled robots' commands, the scripted robots' own; then the goals."""
        unknown = set(commands) - set(self.actuators)
        if unknown:
            raise KeyError(f"unknown actuator(s) {sorted(unknown)} (this world has: "
                           f"{', '.join(self.actuators)})")
        wheels = np.asarray(commands["wheels"], dtype=float)
        if wheels.shape != (self.batch, self.n_robots, 2):
            raise ValueError(f"wheels must be {(self.batch, self.n_robots, 2)}, got "
                             f"{wheels.shape}")
        full = np.zeros((self.batch, len(self.scene.robots), 2))
        full[:, self._driven] = wheels
        if len(self._moving):
            now, events = self._state()
            poses = now[:, self._moving]
            touching = events["collision"][:, self._moving]
            full[:, self._moving], self._target, self._turning, self._grace = bounce_commands(
                poses, touching, self._target, self._turning, self._grace, self._bounds,
                self._clearance, self._speed, self._turn_step, self._turn)
        self._now = None
        obs = self.inner.step({**commands, "wheels": full})
        reached = self._take_goals()
        self._obs = self._view(obs, reached)
        return self.observations()

    def observations(self) -> Readings:
        return {k: v.copy() for k, v in self._obs.items()}

    def poses(self) -> np.ndarray:
        """``(batch, robots, 3)`` of the controlled robots."""
        return self._state()[0][:, self._driven]

    def all_poses(self) -> np.ndarray:
        """``(batch, every robot, 3)``: the scripted robots too (trajectory figures)."""
        return self._state()[0].copy()

    def goals_left(self) -> np.ndarray:
        """``(batch, goals)`` which goals are still there."""
        return self._left.copy()

    def events(self) -> dict[str, np.ndarray]:
        """The engine's events of the controlled robots, with ``goals_reached`` (this step)
        and ``goals_left``."""
        out = {k: np.asarray(v)[:, self._driven] for k, v in self._state()[1].items()}
        out["goals_reached"] = self._reached.copy()
        out["goals_left"] = np.repeat(self._left.sum(1)[:, None], self.n_robots, axis=1)
        return out

    def close(self) -> None:
        self.inner.close()

    def __enter__(self) -> ScriptedWorld:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- internals ------------------------------------------------------------------------
    def _take_goals(self) -> np.ndarray:
        """Remove the goals a controlled robot's centre is within reach of; ``(P, R)`` counts."""
        self._reached = np.zeros((self.batch, self.n_robots), dtype=np.int64)
        if not len(self._goals):
            return self._reached
        xy = self.poses()[..., :2]
        d = np.hypot(*np.moveaxis(self._goals[None, None] - xy[:, :, None], -1, 0))
        hit = (d <= self._goal_radius) & self._left[:, None, :]  # (P, R, G)
        # a goal two robots reach at once counts for the first: no earlier robot reached it
        first = hit & (np.cumsum(hit, axis=1) - hit == 0)
        taken = first.any(axis=1)
        self._left = self._left & ~taken
        self._reached = first.sum(axis=2)
        return self._reached

    def _view(self, obs: Readings, reached: np.ndarray) -> Readings:
        out = {k: v[:, self._driven] for k, v in obs.items()}
        out["goal"] = goal_sensors(self.poses(), self._goals, self._left, self._reach,
                                   self._ahead)
        out["goal_reached"] = (np.asarray(reached) > 0).astype(float)[..., None]
        touching = np.asarray(self._state()[1]["collision"])[:, self._driven]
        out["touch"] = touching.astype(float)[..., None]
        return out


__all__ = ["GOAL_CHANNELS", "GRACE_STEPS", "ScriptedWorld", "bounce_commands", "goal_sensors"]
