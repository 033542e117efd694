"""Meetings: several robots of one world, each driven by its own controller, in one episode.

:func:`evosub.worlds.episode.play` drives robot 0 of every entry with one policy. Co-evolution
(the evolution-and-learning chapter's §1.4: a predator and a prey in one arena) needs every
evolving robot stepped by its own population's controller in the same batched world; one batch
entry is one *meeting* — one individual of each role — and the batch axis carries many meetings
at once, so a generation of tournaments is one batched world stepped in lockstep.

Per-role fitness comes from the same episode, in one of two ways (:class:`MeetingScore`):

- a task with ``per_robot = True`` returns ``(P, robots)`` from one instance that sees the whole
  world (``multi_robot = True``: observations ``(P, robots, width)``, events ``(P, robots)``,
  poses ``(P, robots, 3)``) — a pursuit's time to contact is one number for both sides;
- any other task is scored once per role robot, each instance fed that robot's view, as
  :func:`~evosub.worlds.episode.play` feeds robot 0's.

Seeds follow :func:`~evosub.worlds.episode.play`'s rule: an entry's seed splits into a world
stream, a controller stream (split again, one child per controller in the order given) and a
schedule stream, so a meeting's episode depends on its seed alone — not on its batch, its place
in it, or the worker that played it. Robots no role drives get zero commands (wheels stopped).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from evosub.worlds.episode import Policy, TrialPlan, robot_view
from evosub.worlds.protocol import Seed, World
from evosub.worlds.tasks import Bounds, Task


class MeetingScore:
    """Per-role fitness of a batch of meetings, from one ``per_robot`` task or one task per
    role robot (see the module docstring)."""

    def __init__(self, make_task: Callable[[], Task], robots: Sequence[int], batch: int,
                 bounds: Bounds | None, walls: np.ndarray | None = None) -> None:
        self.robots = [int(r) for r in robots]
        first = make_task()
        self.shared = bool(getattr(first, "per_robot", False))
        self.whole = bool(getattr(first, "multi_robot", False))
        self.tasks = [first] if self.shared else [first] + [make_task() for _ in self.robots[1:]]
        for task in self.tasks:
            task.reset(batch, bounds)
            if walls is not None:
                task.see_walls(walls)
        self.needs_objects = any(t.needs_objects for t in self.tasks)
        self.needs_poses = any(t.needs_poses for t in self.tasks)

    def _views(self, obs: dict[str, np.ndarray], commands: dict[str, np.ndarray],
               events: dict[str, np.ndarray]) -> list[tuple[Task, dict, dict, dict]]:
        if self.shared and self.whole:
            return [(self.tasks[0], obs, commands, events)]
        robots = self.robots[:1] if self.shared else self.robots
        return [(task, robot_view(obs, r), robot_view(commands, r), robot_view(events, r))
                for task, r in zip(self.tasks, robots)]

    def start_trial(self, trial: int, side: np.ndarray) -> None:
        for task in self.tasks:
            task.start_trial(trial, side)

    def see_poses(self, poses: np.ndarray) -> None:
        if self.shared:
            self.tasks[0].see_poses(poses if self.whole else poses[:, self.robots[0]])
        else:
            for task, r in zip(self.tasks, self.robots):
                task.see_poses(poses[:, r])

    def step(self, obs: dict[str, np.ndarray], commands: dict[str, np.ndarray],
             events: dict[str, np.ndarray], objects: np.ndarray | None) -> None:
        for task, o, c, e in self._views(obs, commands, events):
            task.step(o, c, e, objects)

    def end_trial(self, trial: int) -> None:
        for task in self.tasks:
            task.end_trial(trial)

    def done(self) -> np.ndarray:
        """``(P,)``: no role's fitness can change before the next trial."""
        return np.logical_and.reduce([np.asarray(t.done(), dtype=bool) for t in self.tasks])

    def fitness(self) -> np.ndarray:
        """``(P, roles)``: each role robot's fitness, in the order of ``robots``."""
        if self.shared:
            per_robot = np.asarray(self.tasks[0].fitness(), dtype=np.float64)
            return per_robot[:, self.robots]
        return np.stack([np.asarray(t.fitness(), dtype=np.float64) for t in self.tasks], axis=1)


def _fresh(seed: Seed) -> np.random.SeedSequence:
    """A seed as a SeedSequence that has spawned nothing yet: ``spawn`` advances a sequence, so
    a meeting played twice from the same object (a master tournament's, a test's) would
    otherwise get other streams the second time."""
    if isinstance(seed, np.random.SeedSequence):
        return np.random.SeedSequence(seed.entropy, spawn_key=seed.spawn_key,
                                      pool_size=seed.pool_size)
    return np.random.SeedSequence(seed)


def meeting_streams(seeds: Sequence[Seed], controllers: int) -> tuple[list, list, list]:
    """Per entry: the world's seed, one generator per controller, the schedule's generator."""
    sequences = [_fresh(s) for s in seeds]
    triples = [s.spawn(3) for s in sequences]
    per_controller = [c.spawn(controllers) for _, c, _ in triples]
    rngs = [[np.random.default_rng(kids[k]) for kids in per_controller]
            for k in range(controllers)]
    return ([w for w, _, _ in triples], rngs, [np.random.default_rng(p) for _, _, p in triples])


def _commands(world: World, robots: Sequence[int],
              parts: Sequence[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """``{actuator: (P, robots, width)}``: each controller's commands at its robot, zeros
    elsewhere."""
    out: dict[str, np.ndarray] = {}
    for name in world.actuators:
        widths = [p[name].shape[1] for p in parts if name in p]
        if not widths:
            continue
        full = np.zeros((world.batch, world.n_robots, widths[0]))
        for robot, part in zip(robots, parts):
            if name in part:
                full[:, robot] = part[name]
        out[name] = full
    return out


def play_meeting(
    world: World,
    policies: Sequence[tuple[int, Policy]],
    seeds: Sequence[Seed],
    plan: TrialPlan,
    score: MeetingScore | None = None,
    after_step: Callable[[], None] | None = None,
    on_step: Callable[[int, dict, dict], None] | None = None,
) -> dict[str, np.ndarray]:
    """Play one epoch per entry with every ``(robot, policy)`` driving its robot.

    Trials, zone schedules and early stopping (``score.done()`` everywhere) are as in
    :func:`~evosub.worlds.episode.play`. ``on_step(t, obs, commands)`` sees the whole world's
    readings and commands (``(P, robots, width)``). Returns the last observation.
    """
    batch = len(seeds)
    robots = [r for r, _ in policies]
    world_seeds, rngs, schedule_rngs = meeting_streams(seeds, len(policies))
    trial_seeds = [s.spawn(plan.trials - 1) if plan.trials > 1 else [] for s in world_seeds]
    first = plan.first_sides(np.zeros(batch, dtype=np.int64), schedule_rngs)
    obs = world.reset(world_seeds)
    for (_, policy), streams in zip(policies, rngs):
        policy.reset(batch, streams, scope="epoch")
    # An engine that can leave settled entries unstepped (KinematicWorld.hold) is told
    # which are, in the epoch's last trial only: before it, an entry's controller state
    # carries into the next trial, and must see what it would have seen.
    hold = getattr(world, "hold", None)
    t = 0
    for trial, length in enumerate(plan.trial_steps):
        if trial > 0:
            obs = world.reset([s[trial - 1] for s in trial_seeds])
            for _, policy in policies:
                policy.reset(np.ones(batch, dtype=bool), scope="episode")
        side = plan.side(first, trial)
        if plan.reward is not None or plan.poison is not None:
            plan.apply_zones(world, side, trial)
            obs = world.observations()
        if score is not None:
            score.start_trial(trial, side)
            if score.needs_poses:
                score.see_poses(world.poses())
        last = trial == len(plan.trial_steps) - 1
        for _ in range(length):
            if score is not None:
                done = score.done()
                if done.all():
                    break  # no role's fitness can change in this trial any more
                if last and hold is not None and done.any():
                    hold(done)  # settled meetings: nothing they do now is ever scored
            parts = [policy.step(robot_view(obs, r)) for r, policy in policies]
            commands = _commands(world, robots, parts)
            obs = world.step(commands)
            if after_step is not None:
                after_step()
            if score is not None:
                objects: Any = world.object_positions() if score.needs_objects else None  # type: ignore[attr-defined]
                if score.needs_poses:
                    score.see_poses(world.poses())
                score.step(obs, commands, world.events(), objects)
            if on_step is not None:
                on_step(t, obs, commands)
            t += 1
        if score is not None:
            score.end_trial(trial)
    return obs
