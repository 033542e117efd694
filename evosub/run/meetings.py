"""Evaluating meetings: one individual of every role in one world entry, many entries at once.

A :class:`MeetingChunk` lists meetings — the genes each role plays and the meeting's seed — and
a :class:`MeetingEvaluator` (one per process, like :class:`~evosub.run.evaluate.ChunkEvaluator`)
plays them in batched worlds (:func:`evosub.worlds.meeting.play_meeting`) and returns every
role's fitness ``(meetings, roles)``. A meeting's result depends on its genes and seed alone, so
the chunking, the batch size, the backend and the number of workers never change a number.
:class:`MeetingSetup` carries what a worker needs and says which evaluator it wants
(:meth:`MeetingSetup.make_evaluator`), so the process pool and Ray backends run it unchanged.
"""

from __future__ import annotations

import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from evosub.arbitration import Controller
from evosub.run.evaluate import ChunkResult, Tick
from evosub.run.setup import EvalSetup, install, stage_setup
from evosub.spec.roles import RolesExperiment
from evosub.worlds.engines import make_world, world_batch
from evosub.worlds.episode import TrialPlan
from evosub.worlds.meeting import MeetingScore, play_meeting
from evosub.worlds.protocol import Seed, World
from evosub.worlds.scene import SceneSpec
from evosub.worlds.tasks import arena_bounds, scene_walls


@dataclass(frozen=True, eq=False)
class MeetingSetup:
    """Everything a process needs to play meetings; picklable and immutable.

    Attributes:
        names: The roles, in file order (the columns of every fitness array).
        robots: The scene robot each role drives.
        roles: Each role's evaluation setup (its architecture, genome map, body).
        world: The scene.
        engine: The engine that steps it.
        plan: The trials of one tournament.
        batch: Most meetings one world steps in lockstep (speed only, never results).
    """

    names: tuple[str, ...]
    robots: tuple[int, ...]
    roles: tuple[EvalSetup, ...]
    world: SceneSpec
    engine: str
    plan: TrialPlan
    batch: int

    def make_evaluator(self) -> MeetingEvaluator:
        """What a backend builds for this setup in each process."""
        return MeetingEvaluator(self)

    def with_engine(self, engine: str) -> MeetingSetup:
        return MeetingSetup(self.names, self.robots, self.roles, self.world, engine, self.plan,
                            self.batch)


def meeting_setup(experiment: RolesExperiment, batch: int | None = None) -> MeetingSetup:
    """The :class:`MeetingSetup` of a loaded roles experiment."""
    roles = tuple(stage_setup(e, 0) for e in experiment.roles.values())
    first = roles[0]
    world = experiment.world
    return MeetingSetup(
        names=experiment.names,
        robots=tuple(experiment.robot(n) for n in experiment.names),
        roles=roles, world=world, engine=first.engine, plan=first.plan,
        batch=experiment.spec.evolution.batch if batch is None else batch,
    )


@dataclass(frozen=True, eq=False)
class MeetingChunk:
    """Meetings to play: ``genes[r]`` ``(m, L_r)`` is what role ``r`` plays in each, ``seeds``
    their ``m`` seeds."""

    genes: tuple[np.ndarray, ...]
    seeds: tuple[Seed, ...]


class MeetingEvaluator:
    """Plays meeting chunks of one setup; owns a batched world and one controller per role."""

    def __init__(self, setup: MeetingSetup) -> None:
        self.setup = setup
        self._world: World | None = None
        self._controllers: list[Controller] | None = None
        self._bounds = arena_bounds(setup.world.arena.segments())
        self._walls = scene_walls(setup.world)

    def close(self) -> None:
        if self._world is not None:
            self._world.close()
        self._world = None
        self._controllers = None

    def _ensure(self, batch: int) -> tuple[World, list[Controller]]:
        if self._world is not None and self._world.batch != batch:
            self.close()  # the controllers hold the old batch's state and links too
        if self._world is None:
            self._world = make_world(self.setup.world, batch, self.setup.engine)
        if self._controllers is None:
            self._controllers = [r.controller() for r in self.setup.roles]
        return self._world, self._controllers

    def play(self, genes: Sequence[np.ndarray], seeds: Sequence[Seed],
             after_step: Callable[[], None] | None = None,
             on_step: Callable[[int, dict, dict], None] | None = None) -> np.ndarray:
        """``(n, roles)`` fitness of meetings ``k`` = ``genes[r][k]`` for every role, seed
        ``seeds[k]``, all in one world batch of ``n`` entries. Errors are raised."""
        world, controllers = self._ensure(len(seeds))
        for controller, role, g in zip(controllers, self.setup.roles, genes):
            install(controller, role.gmap, np.asarray(g, dtype=np.float64))
        task = self.setup.roles[0].task
        steps = self.setup.plan.steps
        score = MeetingScore(lambda: task.build(life=steps), self.setup.robots, len(seeds),
                             self._bounds, self._walls)
        play_meeting(world, list(zip(self.setup.robots, controllers)), seeds, self.setup.plan,
                     score, after_step=after_step, on_step=on_step)
        return score.fitness()

    def evaluate(self, chunk: MeetingChunk, tick: Tick | None = None) -> ChunkResult:
        """``(m, roles)`` fitness of a chunk, in world batches of at most ``setup.batch`` (as
        many as the engine holds: :func:`~evosub.worlds.engines.world_batch`; equal sizes,
        the last padded); a batch that fails is NaN and its error returned."""
        jobs, roles = len(chunk.seeds), len(self.setup.names)
        out = np.full((jobs, roles), np.nan)
        errors: list[str] = []
        if jobs == 0:
            return ChunkResult(out)
        n_batches = -(-jobs // world_batch(self.setup.engine, self.setup.batch))
        size = -(-jobs // n_batches)
        for start in range(0, jobs, size):
            stop = min(start + size, jobs)
            pad = list(range(start, stop)) + [stop - 1] * (size - (stop - start))
            step = None if tick is None else _stepper(tick, start * roles, (stop - start) * roles,
                                                      self.setup.plan.steps)
            try:
                fit = self.play([g[pad] for g in chunk.genes], [chunk.seeds[k] for k in pad],
                                after_step=step)
                out[start:stop] = fit[: stop - start]
            except Exception:  # noqa: BLE001 - a failed meeting is the worst, and logged
                errors.append(traceback.format_exc())
                self.close()  # the world may be in any state: rebuild it
            if tick is not None:
                tick(stop * roles)
        return ChunkResult(out, tuple(errors))


def _stepper(tick: Tick, start: int, size: int, steps: int) -> Callable[[], None]:
    """An ``after_step`` hook: the batch's share of its steps, in fitness entries done."""
    count = [0]

    def step() -> None:
        count[0] += 1
        tick(start + size * min(count[0] / steps, 1.0))

    return step
