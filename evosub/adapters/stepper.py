"""Episodes one control step at a time, each batch entry on its own clock: what the
Gymnasium and PettingZoo environments step.

:func:`evosub.worlds.episode.play` runs whole episodes in a loop it owns; an RL library wants
to own the loop instead — give an action, get readings, a reward and whether the episode is
over. :class:`SteppedEpisodes` is ``play`` turned inside out, kept to the same rules so that
a controller driven through it scores exactly what evolution scores:

- an entry's seed is split into world, controller and schedule streams
  (:func:`~evosub.worlds.episode.episode_streams`); trial k > 0 re-places the robot with the
  k-th child of the world stream, switches the plan's zones and starts the task's trial;
- a trial ends after its steps, or as soon as the task says nothing can change the fitness
  any more (``task.done()``: an empty battery off the charger, poison); a trial that starts
  done is skipped, as ``play`` skips it;
- the reward of a step is the change of the task's fitness, so an episode's rewards add up
  to the fitness evolution would give it (``info``-style :attr:`fitness` holds it exactly);
- the episode is *terminated* when it ends with the task done, *truncated* when its last
  trial ran to the life limit.

Entries start and end at different steps (a vector environment restarts one while the others
go on): the world restarts them with a masked ``reset``; the task, whose hooks act on the
whole batch, is given them through :func:`splice` — the hook runs on a copy, and the entries
concerned take their state from it. No step loops over entries in Python.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from evosub.worlds.engines import WorldSpec, make_world
from evosub.worlds.episode import TrialPlan, episode_streams
from evosub.worlds.protocol import Seed, World
from evosub.worlds.scene import SceneSpec
from evosub.worlds.tasks import Task, arena_bounds, scene_walls


@dataclass(frozen=True, eq=False)
class EpisodeSpec:
    """What an environment plays: a world, a task, the trials of an episode, an engine.

    Attributes:
        name: Shown in error messages and renders (the experiment's name).
        world: A scene (retimed by the experiment's ``control_dt``) or the cart-pole's config.
        task: Builds the fitness: ``task.build(life=plan.steps)`` (a ``TaskSpec``).
        plan: Trials, epochs and zone schedules of one episode.
        engine: The engine that steps a scene (``kinematic`` or ``pybullet``).
    """

    name: str
    world: WorldSpec
    task: Any
    plan: TrialPlan
    engine: str

    @classmethod
    def of_setup(cls, setup: Any, name: str = "") -> EpisodeSpec:
        """What an evaluation setup (:class:`~evosub.run.setup.EvalSetup`) plays, one
        episode at a time: the same world, task, trials and engine."""
        return cls(name or "evosub", setup.world, setup.task, setup.plan, setup.engine)

    @property
    def control_dt(self) -> float | None:
        """Seconds of one control step (``None`` for a world without one)."""
        return getattr(self.world, "control_dt", None)


def splice(target: Any, source: Any, mask: np.ndarray) -> None:
    """Give the entries of ``mask`` their state from ``source``, a copy of ``target`` that a
    task hook (``reset``, ``start_trial``, ``end_trial``) acted on as a whole batch.

    A task keeps its per-entry state in arrays with the batch axis first (and in helper
    objects holding such arrays, like the collect task's object ledger); everything else is
    shared and left alone. An array still empty along a later axis (the ledger before its
    first step) stands for zeros of the other's shape.
    """
    n = len(mask)
    for name, new in vars(source).items():
        old = vars(target).get(name)
        if isinstance(new, np.ndarray) and isinstance(old, np.ndarray):
            if new.ndim == 0 or new.shape[0] != n or old.shape[0] != n:
                continue
            if old.shape != new.shape:
                shape = old.shape if new.size == 0 else new.shape
                old = old if old.shape == shape else np.zeros(shape, old.dtype)
                new = new if new.shape == shape else np.zeros(shape, new.dtype)
            out = old.copy()
            out[mask] = new[mask]
            setattr(target, name, out)
        elif (
            old is not None and type(old) is type(new) and hasattr(new, "__dict__")
            and not callable(new)
        ):
            splice(old, new, mask)


class SteppedEpisodes:
    """``batch`` episodes of ``spec`` on one batched world, stepped from outside.

    Arrays are ``(batch, robots, width)`` as the world's. The task scores robot 0, as
    :func:`~evosub.worlds.episode.play` does.
    """

    def __init__(self, spec: EpisodeSpec, batch: int, engine: str | None = None) -> None:
        self.spec = spec
        self.plan = spec.plan
        self.batch = batch
        self.world: World = make_world(spec.world, batch, engine or spec.engine)
        self.bounds = (
            arena_bounds(spec.world.arena.segments()) if isinstance(spec.world, SceneSpec)
            else None
        )
        self.task: Task = spec.task.build(life=self.plan.steps)
        self.task.reset(batch, self.bounds)
        if isinstance(spec.world, SceneSpec):
            self.task.see_walls(scene_walls(spec.world))
        self.trial_lengths = np.asarray(self.plan.trial_steps, dtype=np.int64)
        self.trial = np.zeros(batch, dtype=np.int64)
        self.t = np.zeros(batch, dtype=np.int64)  # steps taken in the current trial
        self.first = np.zeros(batch, dtype=np.int64)
        self.running = np.zeros(batch, dtype=bool)
        self.fitness = np.zeros(batch)
        self.new_trial = np.zeros(batch, dtype=bool)
        self.controller_rngs: list[np.random.Generator | None] = [None] * batch
        self._trial_seeds: list[list[np.random.SeedSequence]] = [[] for _ in range(batch)]
        self.obs: dict[str, np.ndarray] = {}

    # -- task hooks on some entries -----------------------------------------------------------
    def _on_entries(self, mask: np.ndarray, hook: str, *args: Any) -> None:
        """Call the task's ``hook(*args)`` for the entries of ``mask`` only."""
        if not mask.any():
            return
        if mask.all():
            getattr(self.task, hook)(*args)
            return
        other = copy.deepcopy(self.task)
        getattr(other, hook)(*args)
        splice(self.task, other, mask)

    def _start_trials(self, mask: np.ndarray) -> None:
        """Zones and task for the trial each entry of ``mask`` is now in."""
        side = self.plan.side(self.first, self.trial)
        if self.plan.reward is not None or self.plan.poison is not None:
            self.plan.apply_zones(self.world, side, self.trial)
            self.obs = self.world.observations()  # the floor as the switched zones make it
        for trial in np.unique(self.trial[mask]):
            self._on_entries(mask & (self.trial == trial), "start_trial", int(trial), side)

    # -- the environment's calls --------------------------------------------------------------
    def reset(
        self, seeds: Sequence[Seed], mask: np.ndarray | None = None,
        epochs: Sequence[int] | None = None,
    ) -> dict[str, np.ndarray]:
        """Start an episode in the entries of ``mask`` (default all) from ``seeds`` (one per
        entry; only those of ``mask`` are read) and ``epochs`` (the plan's epoch index, for
        its reward schedule; default 0). The readings of every entry."""
        todo = np.ones(self.batch, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        idx = [int(k) for k in np.flatnonzero(todo)]
        world_seeds, rngs, schedule_rngs = episode_streams([seeds[k] for k in idx])
        full: list[Seed] = [0] * self.batch
        for i, k in enumerate(idx):
            full[k] = world_seeds[i]
            self.controller_rngs[k] = rngs[i]
            n = self.plan.trials - 1
            self._trial_seeds[k] = world_seeds[i].spawn(n) if n > 0 else []
        index = np.zeros(len(idx), dtype=np.int64) if epochs is None else np.asarray(
            [epochs[k] for k in idx], dtype=np.int64)
        self.first[todo] = self.plan.first_sides(index, schedule_rngs)
        self.obs = self.world.reset(full, None if todo.all() else todo)
        self.trial[todo] = 0
        self.t[todo] = 0
        self.running[todo] = True
        self.new_trial[todo] = True
        self._on_entries(todo, "reset", self.batch, self.bounds)
        self._start_trials(todo)
        self.fitness[todo] = self.task.fitness()[todo]
        self._end_trials(todo & self.task.done())
        return self.obs

    def step(
        self, commands: Mapping[str, np.ndarray]
    ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, np.ndarray]:
        """Apply ``{actuator: (batch, robots, width)}``; readings, reward ``(batch,)``,
        terminated and truncated ``(batch,)`` (entries not running get 0 and False)."""
        if not self.running.any():
            raise RuntimeError("no episode is running: reset() first")
        self.new_trial[:] = False
        self.obs = self.world.step(commands)
        events = {k: v[:, 0] for k, v in self.world.events().items()}
        objects = self.world.object_positions() if self.task.needs_objects else None
        view = {k: v[:, 0] for k, v in self.obs.items()}
        self.task.step(view, {k: np.asarray(v)[:, 0] for k, v in commands.items()}, events,
                       objects)
        was_running = self.running.copy()
        self.t[self.running] += 1
        ended = self.running & (
            self.task.done() | (self.t >= self.trial_lengths[self.trial])
        )
        terminated, truncated = self._end_trials(ended)
        fitness = self.task.fitness()
        reward = np.where(was_running, fitness - self.fitness, 0.0)
        self.fitness = np.where(was_running, fitness, self.fitness)
        return self.obs, reward, terminated, truncated

    def _end_trials(self, ended: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """End the trials of ``ended``; start the next ones (skipping those that start done)
        or end the episodes. Terminated and truncated ``(batch,)``."""
        terminated = np.zeros(self.batch, dtype=bool)
        truncated = np.zeros(self.batch, dtype=bool)
        last = self.plan.trials - 1
        while ended.any():
            for trial in np.unique(self.trial[ended]):
                self._on_entries(ended & (self.trial == trial), "end_trial", int(trial))
            over = ended & (self.trial == last)
            done = self.task.done()
            terminated |= over & done
            truncated |= over & ~done
            self.running &= ~over
            nxt = ended & ~over
            if not nxt.any():
                break
            self.trial[nxt] += 1
            self.t[nxt] = 0
            self.new_trial |= nxt
            seeds: list[Seed] = [0] * self.batch
            for k in np.flatnonzero(nxt):
                seeds[k] = self._trial_seeds[k][int(self.trial[k]) - 1]
            self.world.reset(seeds, nxt)
            self.obs = self.world.observations()
            self._start_trials(nxt)
            ended = nxt & self.task.done()
        return terminated, truncated

    def close(self) -> None:
        self.world.close()
