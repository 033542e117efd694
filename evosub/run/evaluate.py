"""Evaluation: genomes → fitness, one chunk of a generation at a time.

The unit of work is a :class:`Chunk` — some individuals of one generation, with their genes —
and a :class:`ChunkEvaluator` turns a chunk into raw fitness ``(individuals, rows)`` (rows =
trials × epochs, :mod:`evosub.worlds.episode`). It holds a batched world (any engine's, or the
cart-pole: :func:`evosub.worlds.engines.make_world`) and a controller, built once and reused for
every chunk of the same size, and nothing else: episode ``(generation, individual, trial)`` is
seeded by ``SeedSequence([run_seed, generation, individual, trial])`` alone, and an entry's
episode is bit-identical whatever its batch or its place in it. So evaluating a chunk is
idempotent, and the fitness does not depend on the backend (:mod:`evosub.run.backends`), the
number of workers, or which worker ran what.

Failures never reach selection as numbers: a batch that raises gets NaN (the optimiser records
it as the worst and logs it), and the error text travels back with the result to be logged by
the parent process.
"""

from __future__ import annotations

import logging
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from evosub.registry import Registry
from evosub.run.failures import stop_if_all_failed
from evosub.run.setup import EvalSetup, episode_seeds, install
from evosub.worlds.behaviour import Behaviour, BehaviourMeter
from evosub.worlds.engines import make_world, world_batch
from evosub.worlds.episode import Policy, SignalActuators, play
from evosub.worlds.protocol import World
from evosub.worlds.scene import SceneSpec
from evosub.worlds.tasks import PhiTask, Task, arena_bounds, scene_walls

if TYPE_CHECKING:
    from evosub.arbitration import Controller

logger = logging.getLogger(__name__)

STEPPERS: Registry[Any] = Registry(
    "stepper", {"compiled": "evosub.accel:accelerate", "phi": "evosub.accel.phi:CompiledPhi"})
"""How the evaluator steps a controller: :func:`evosub.accel.accelerate` (its compiled step
where every module is one that step knows, else the controller itself); and a plain Φ task:
:class:`evosub.accel.phi.CompiledPhi` (the same accounting in one compiled call). Found by
name, as the engines are, so that importing the evaluator — loading a controller does —
imports no numba."""
Tick = Callable[[float], None]
"""Progress inside an evaluation: called with the episodes done so far (fractions while a
world batch is part-way through its steps), so a long generation can show how far it got."""


@dataclass(frozen=True, eq=False)
class Chunk:
    """Some individuals of one generation: indices into the population and their genes.

    ``worlds`` are the indices of the training worlds to play in (default: those of the
    generation, :meth:`~evosub.run.setup.EvalSetup.generation_worlds`). Runs evolved in
    lockstep (:mod:`evosub.run.lockstep`) share one chunk: ``run_seeds`` and ``generations``
    then give each individual's own run seed and generation (default: the setup's run seed and
    ``generation`` for all), so its episodes are seeded exactly as in its run alone.
    """

    generation: int
    individuals: np.ndarray  # (n,) int
    genes: np.ndarray  # (n, L)
    worlds: tuple[int, ...] | None = None
    run_seeds: np.ndarray | None = None  # (n,) int
    generations: np.ndarray | None = None  # (n,) int


@dataclass(frozen=True, eq=False)
class ChunkResult:
    """Raw fitness ``(n, worlds × rows)`` of a chunk (world-major: the first ``rows`` columns
    are the first world's) and the errors met while computing it."""

    fitness: np.ndarray
    errors: tuple[str, ...] = field(default=())


class ChunkEvaluator:
    """Evaluates chunks of one stage; owns its world and controller (one per process).

    With several training worlds it holds one at a time — a kinematic batch steps one scene,
    and a pybullet batch of each of eight scenes would cost gigabytes — and plays a chunk's
    worlds one after the other, each batched over the chunk's individuals. The controller is
    kept across worlds (every world gives it the same body; each episode resets it).
    """

    def __init__(self, setup: EvalSetup) -> None:
        self.setup = setup
        self._world: World | None = None
        self._world_index = -1
        self._controller: Controller | None = None
        self._fast: Policy | None = None  # the controller's compiled step, or itself
        self._fast_of: Controller | None = None
        self._bounds = [
            arena_bounds(w.arena.segments()) if isinstance(w, SceneSpec) else None
            for w in setup.training_worlds
        ]
        self._walls = [
            scene_walls(w) if isinstance(w, SceneSpec) else None
            for w in setup.training_worlds
        ]

    def close(self) -> None:
        if self._world is not None:
            self._world.close()
        self._world = self._controller = None
        self._world_index = -1

    def _ensure(self, batch: int, world: int = 0) -> tuple[World, Controller]:
        if self._world is None or self._world.batch != batch:
            self.close()
        if self._world is None or self._world_index != world:
            if self._world is not None:
                self._world.close()
            self._world = make_world(self.setup.training_worlds[world], batch, self.setup.engine)
            self._world_index = world
        if self._controller is None:
            self._controller = self.setup.controller()
        return self._world, self._controller

    def task(self) -> Any:
        """A fresh task for a world batch; a plain Φ with its compiled step (``STEPPERS``)."""
        task: Task = self.setup.task.build(life=self.setup.plan.steps)
        return STEPPERS.resolve("phi")(task) if type(task) is PhiTask else task

    def policy(self, controller: Controller) -> Policy:
        """The controller — stepped by the compiled step when it is made of the modules that
        step knows (:mod:`evosub.accel`; the same numbers as its numpy step) — with the
        actuators its signals drive (the cart's force) added."""
        if self._fast is None or self._fast_of is not controller:
            self._fast, self._fast_of = STEPPERS.resolve("compiled")(controller), controller
        if not self.setup.signals:
            return self._fast
        return SignalActuators(self._fast, self.setup.signals)

    def fitness_for_seeds(
        self, genes: np.ndarray, seeds: Sequence[Any], epochs: list[int] | None = None,
        tick: Tick | None = None, world: int = 0,
    ) -> tuple[np.ndarray, list[str]]:
        """Fitness of episode ``k`` = genome row ``k`` with seed ``seeds[k]`` (epoch index
        ``epochs[k]``, default 0) in training world ``world``, in world batches of equal
        size; ``tick`` sees the episodes done after every control step."""
        epochs = [0] * len(seeds) if epochs is None else epochs
        jobs = len(seeds)
        out = np.full(jobs, np.nan)
        errors: list[str] = []
        if jobs == 0:
            return out, errors
        n_batches = -(-jobs // world_batch(self.setup.engine, self.setup.batch))
        size = -(-jobs // n_batches)
        for start in range(0, jobs, size):
            stop = min(start + size, jobs)
            pad = list(range(start, stop)) + [stop - 1] * (size - (stop - start))
            after_step = None if tick is None else self._stepper(tick, start, stop - start)
            try:
                fit = self._episodes(genes[pad], _take(seeds, pad), [epochs[k] for k in pad],
                                     after_step=after_step, world=world)
                out[start:stop] = fit[: stop - start]
            except Exception:  # noqa: BLE001 - a failed evaluation is the worst, and logged
                errors.append(traceback.format_exc())
                self.close()  # the world may be in any state: rebuild it
            if tick is not None:
                tick(stop)
        return out, errors

    def _stepper(self, tick: Tick, start: int, size: int) -> Callable[[], None]:
        """An ``after_step`` hook: the batch's share of its epoch's steps, as episodes done."""
        steps = self.setup.plan.steps
        count = [0]

        def step() -> None:
            count[0] += 1
            tick(start + size * min(count[0] / steps, 1.0))

        return step

    def _episodes(
        self, genes: np.ndarray, seeds: Sequence[Any], epochs: list[int],
        meter: BehaviourMeter | None = None, after_step: Callable[[], None] | None = None,
        world: int = 0,
    ) -> np.ndarray:
        env, ctl = self._ensure(len(seeds), world)
        install(ctl, self.setup.gmap, genes)
        task = self.task()
        task.reset(len(seeds), self._bounds[world])
        walls = self._walls[world]
        if walls is not None:
            task.see_walls(walls)
        on_trial, on_step = meter.hooks(env, task.done) if meter is not None else (None, None)
        play(env, self.policy(ctl), seeds, self.setup.plan, epochs=epochs, task=task,
             on_trial=on_trial, on_step=on_step, after_step=after_step)
        return task.fitness()

    def assess(
        self, genes: np.ndarray, seeds: list, epochs: list[int]
    ) -> tuple[np.ndarray, Behaviour | None]:
        """Fitness ``(n,)`` and behaviour of episode ``k`` = genome row ``k``, seed ``seeds[k]``,
        epoch ``epochs[k]`` — all in one world batch of ``n`` entries (``setup.batch`` is not
        used), scored exactly as evolution scores them. The behaviour is measured by a
        :class:`~evosub.worlds.behaviour.BehaviourMeter` fed from the same episodes (``None``
        for a world that is not a scene: the cart-pole has no arena). Errors are raised."""
        world = self.setup.world
        n = len(seeds)
        meter = BehaviourMeter(world, n, steps=self.setup.plan.steps) if isinstance(
            world, SceneSpec) else None
        try:
            fitness = self._episodes(np.asarray(genes, dtype=np.float64), list(seeds),
                                     list(epochs), meter)
        except Exception:
            self.close()  # the world may be in any state: rebuild it
            raise
        return fitness, meter.result() if meter is not None else None

    def evaluate(self, chunk: Chunk, tick: Tick | None = None) -> ChunkResult:
        """Raw fitness ``(n, worlds × rows)`` of a chunk (rows = trials × epochs; the
        generation's worlds, world-major); idempotent. ``tick`` sees the chunk's episodes done,
        over all its worlds, as they progress."""
        rows, seed = self.setup.episodes_per_genome, self.setup.run_seed
        epochs = self.setup.plan.epochs
        genes = np.repeat(np.asarray(chunk.genes, dtype=np.float64), rows, axis=0)
        n = len(chunk.individuals)
        run_seeds = [seed] * n if chunk.run_seeds is None else chunk.run_seeds
        generations = [chunk.generation] * n if chunk.generations is None else chunk.generations
        seeds = episode_seeds(run_seeds, generations, chunk.individuals, rows)
        epoch_of = [r % epochs for _ in chunk.individuals for r in range(rows)]
        worlds = (self.setup.generation_worlds(chunk.generation) if chunk.worlds is None
                  else chunk.worlds)
        parts, errors = [], []
        for i, w in enumerate(worlds):  # the same seeds in every world: one world alone is a
            # plain run
            sub = None if tick is None else _offset(tick, i * len(seeds))
            fit, more = self.fitness_for_seeds(genes, seeds, epoch_of, sub, world=w)
            parts.append(fit.reshape(n, rows))
            errors += more
        return ChunkResult(np.concatenate(parts, axis=1), tuple(errors))


def _take(seeds: Sequence[Any], rows: list[int]) -> Sequence[Any]:
    """``[seeds[k] for k in rows]``; a seed batch stays one (no object made per seed)."""
    take = getattr(seeds, "take", None)
    return take(rows) if take is not None else [seeds[k] for k in rows]


def evaluator_for(setup: Any) -> Any:
    """The evaluator a backend builds in each process for ``setup``: the one the setup asks
    for (``setup.make_evaluator()``: co-evolution's meetings, :mod:`evosub.run.meetings`), or a
    :class:`ChunkEvaluator`."""
    make = getattr(setup, "make_evaluator", None)
    return ChunkEvaluator(setup) if make is None else make()


def _offset(tick: Tick, base: int) -> Tick:
    """``tick`` for one world of a chunk: the episodes of the worlds before it come first."""
    return lambda done: tick(base + done)


@dataclass(frozen=True, eq=False)
class Part:
    """One run's genomes in a generation evaluated for several runs at once (lockstep)."""

    genes: np.ndarray  # (N, L)
    generation: int
    run_seed: int
    worlds: tuple[int, ...]  # the run's generation worlds


class Evaluator:
    """Maps a population to raw fitness through a backend, one contiguous chunk per worker."""

    def __init__(self, backend: Any) -> None:
        self.backend = backend
        self.rows = 1  # episodes per genome and world, of the stage configured
        self.setup: EvalSetup | None = None

    def configure(self, setup: EvalSetup) -> None:
        self.backend.configure(setup)
        self.rows = setup.episodes_per_genome
        self.setup = setup

    def evaluate(self, genes: np.ndarray, generation: int,
                 progress: Callable[[float, int], None] | None = None) -> np.ndarray:
        """Raw fitness ``(N, worlds × trials × epochs)``; errors are logged, their episodes are
        NaN.

        ``progress(done, total)`` sees the episodes evaluated so far: after every control step
        in this process, after each worker's chunk with a pool."""
        n = genes.shape[0]
        parts = np.array_split(np.arange(n), min(self.backend.workers, n))
        chunks = [Chunk(generation, idx, genes[idx]) for idx in parts if idx.size]
        worlds = 1 if self.setup is None else len(self.setup.generation_worlds(generation))
        total = n * self.rows * worlds
        tick = None if progress is None else (lambda done: progress(done, total))
        fitness, errors = self._map(chunks, tick, f"generation {generation}")
        stop_if_all_failed(fitness, errors, f"generation {generation}")
        return fitness

    def evaluate_parts(self, parts: list[Part],
                       progress: Callable[[float, int], None] | None = None) -> list[np.ndarray]:
        """Raw fitness of each part (as :meth:`evaluate` gives it for that run alone), with
        the parts that play in the same worlds evaluated as one population, split over the
        workers as one; each row keeps its run's seed and generation (:class:`Chunk`), so
        its episodes are those of its run alone."""
        groups: dict[tuple[int, ...], list[int]] = {}
        for k, part in enumerate(parts):
            groups.setdefault(part.worlds, []).append(k)
        total = sum(len(p.genes) * self.rows * len(p.worlds) for p in parts)
        out: list[np.ndarray] = [np.empty(0)] * len(parts)
        done = 0
        for worlds, members in groups.items():
            sizes = [len(parts[k].genes) for k in members]
            genes = np.concatenate([parts[k].genes for k in members], axis=0)
            individuals = np.concatenate([np.arange(s) for s in sizes])
            seeds = np.repeat([parts[k].run_seed for k in members], sizes)
            generations = np.repeat([parts[k].generation for k in members], sizes)
            n = genes.shape[0]
            chunks = [Chunk(int(generations[idx[0]]), individuals[idx], genes[idx], worlds,
                            seeds[idx], generations[idx])
                      for idx in np.array_split(np.arange(n), min(self.backend.workers, n))
                      if idx.size]
            base = done
            tick = None if progress is None else (lambda d, b=base: progress(b + d, total))
            fitness, errors = self._map(chunks, tick, "a lockstep generation")
            for k, piece in zip(members, np.split(fitness, np.cumsum(sizes)[:-1]), strict=True):
                out[k] = piece
                stop_if_all_failed(piece, errors, f"generation {parts[k].generation} of run "
                                                  f"seed {parts[k].run_seed}")
            done += fitness.size
        return out

    def _map(self, chunks: list[Chunk], tick: Tick | None,
             what: str) -> tuple[np.ndarray, list[str]]:
        """The chunks' fitness, in order, and their errors (logged here)."""
        results = self.backend.map(chunks, tick)
        errors = [error for result in results for error in result.errors]
        for error in errors:
            logger.error("%s: an evaluation failed:\n%s", what, error)
        return np.concatenate([r.fitness for r in results], axis=0), errors

    def close(self) -> None:
        self.backend.close()
