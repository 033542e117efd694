"""What evaluating one stage needs, built once per stage from a loaded experiment.

:func:`stage_setup` turns an experiment's stage into an :class:`EvalSetup` — the stage's
architecture, world spec and engine, genome map, task and trial plan, the run seed, and the
actuators driven by controller signals — immutable and picklable, so the same object configures
the in-process evaluator and every worker of a pool. Nothing here opens a simulator: a
controller's body comes from :func:`evosub.spec.experiment.body`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from evosub.arbitration import Controller
from evosub.errors import Source
from evosub.run.genome_map import GenomeMap, stage_maps
from evosub.spec.architecture import ArchitectureSpec, build_controller
from evosub.spec.evolution import TaskSpec
from evosub.spec.experiment import Experiment, ExperimentSpec, body
from evosub.worlds.engines import WorldSpec
from evosub.worlds.episode import TrialPlan, single_trial
from evosub.worlds.seed_batch import SeedBatch

WORLD_TAG = 2**32 - 3
"""Second entry of the seed of ``random``'s per-generation world draw (apart from episode
seeds, whose second entry is a generation, and validation's ``2**32 - 2``)."""


@dataclass(frozen=True, eq=False)
class EvalSetup:
    """Everything needed to evaluate one stage's genomes; picklable and immutable.

    Attributes:
        architecture: The experiment's architecture, restricted to the stage's modules.
        source: Where it was read, for error messages.
        world: The stage's world (a scene, retimed; or the cart-pole's configuration).
        engine: The engine that steps a scene (``episode.engine``).
        gmap: The stage's genome map.
        task: The stage's fitness.
        plan: The trials an epoch is made of (:mod:`evosub.worlds.episode`).
        trials: Episodes per individual (each ``plan.epochs`` epochs).
        run_seed: First entry of every episode's ``SeedSequence``.
        batch: Most episodes one world steps in lockstep (speed only, never results).
        signals: ``{actuator: signal}`` for actuators a controller signal drives.
        worlds: The worlds each individual is evaluated in (``evolution.worlds``); empty:
            ``world`` alone.
        world_aggregate: How the worlds' fitness is combined: ``mean``, ``worst``, or
            ``random`` (one world per generation, :meth:`generation_worlds`).
    """

    architecture: ArchitectureSpec
    source: Source
    world: WorldSpec
    engine: str
    gmap: GenomeMap
    task: TaskSpec
    plan: TrialPlan
    trials: int
    run_seed: int
    batch: int = 40
    signals: dict[str, str] = field(default_factory=dict)
    worlds: tuple[WorldSpec, ...] = ()
    world_aggregate: str = "mean"

    @property
    def training_worlds(self) -> tuple[WorldSpec, ...]:
        """The worlds training evaluates in, in order (``world`` alone by default)."""
        return self.worlds or (self.world,)

    def generation_worlds(self, generation: int) -> tuple[int, ...]:
        """Indices of the worlds generation ``generation`` is evaluated in.

        Every world, except with ``random``: one drawn from
        ``SeedSequence([run_seed, WORLD_TAG, generation])`` — a function of the generation
        alone, so a resumed run draws what it would have drawn, and no state is saved.
        """
        n = len(self.training_worlds)
        if self.world_aggregate != "random":
            return tuple(range(n))
        rng = np.random.default_rng(np.random.SeedSequence([self.run_seed, WORLD_TAG,
                                                            int(generation)]))
        return (int(rng.integers(n)),)

    def world_reduction(self) -> str:
        """The reduction over the evaluated worlds (one world under ``random``: its fitness)."""
        return "mean" if self.world_aggregate == "random" else self.world_aggregate

    @property
    def episodes_per_genome(self) -> int:
        """Episodes (batch entries) per individual: trials × epochs, epoch = row % epochs."""
        return self.trials * self.plan.epochs

    def with_steps(self, steps: int) -> EvalSetup:
        """The same setup playing one plain trial of ``steps`` (``replay --steps``)."""
        return replace(self, plan=single_trial(steps))

    def controller(self) -> Controller:
        """A controller for the stage's modules, for the body of the stage's world."""
        channels, actuators = body(self.world, self.task)
        return build_controller(
            self.architecture, channels, actuators, self.source, ("architecture",)
        )


def genome_maps(spec: ExperimentSpec) -> list[GenomeMap]:
    """Each stage's genome map (a stage's genome extends the previous one's)."""
    return stage_maps(
        spec.architecture, spec.evolution.genome, [(s.name, s.modules) for s in spec.stages]
    )


def stage_architecture(spec: ArchitectureSpec, modules: tuple[str, ...]) -> ArchitectureSpec:
    """The architecture restricted to a stage's modules (and the links among them)."""
    return replace(
        spec,
        modules=tuple(m for m in spec.modules if m.label in modules),
        links=tuple(k for k in spec.links if k.source in modules and k.target in modules),
    )


def resolve_signal(controller: Controller, signal: str) -> str:
    """The full name of a one-number controller signal; ValueError names the candidates."""
    names = list(controller.signal_widths)
    if signal in names:
        chosen = signal
    else:
        matches = [n for n in names if n.rpartition(".")[2] == signal]
        if len(matches) != 1:
            raise ValueError(
                f"signal {signal!r} names {len(matches)} of the architecture's signals "
                f"(expected one of: {', '.join(names) or 'none'}, as <module>.<signal>)"
            )
        chosen = matches[0]
    if controller.signal_widths[chosen] != 1:
        raise ValueError(
            f"signal {chosen!r} has width {controller.signal_widths[chosen]} (expected a "
            "signal of width 1: an actuator driven by a signal takes one number)"
        )
    return chosen


def signal_actuators(task: TaskSpec, controller: Controller, source: Source) -> dict[str, str]:
    """``{actuator: full signal name}`` for the actuators the task drives by signals."""
    out: dict[str, str] = {}
    for actuator, param in type(task.build(life=1)).signals.items():
        try:
            out[actuator] = resolve_signal(controller, task.params[param])
        except ValueError as exc:
            raise source.error(("task", "params", param), str(exc)) from None
    return out


def stage_setup(
    experiment: Experiment,
    stage: int,
    *,
    gmap: GenomeMap | None = None,
    trials: int | None = None,
    batch: int | None = None,
) -> EvalSetup:
    """The :class:`EvalSetup` of ``experiment``'s stage ``stage`` (index).

    ``trials`` and ``batch`` default to the experiment's ``evolution`` settings (a replay
    scores one episode at a time: ``trials=1, batch=1``).
    """
    spec = experiment.spec
    stage_spec = spec.stages[stage]
    gmap = genome_maps(spec)[stage] if gmap is None else gmap
    task = stage_spec.task or spec.task
    setup = EvalSetup(
        architecture=stage_architecture(spec.architecture, gmap.modules),
        source=experiment.source,
        world=experiment.stage_worlds[stage],
        engine=spec.episode.engine,
        gmap=gmap,
        task=task,
        plan=experiment.plan(stage),
        trials=spec.evolution.trials if trials is None else trials,
        run_seed=spec.evolution.seed,
        batch=spec.evolution.batch if batch is None else batch,
        worlds=experiment.worlds,
        world_aggregate=(spec.evolution.worlds.aggregate if spec.evolution.worlds is not None
                         else "mean"),
    )
    signals = signal_actuators(task, setup.controller(), experiment.source)
    return replace(setup, signals=signals) if signals else setup


def install(controller: Controller, gmap: GenomeMap, genes: np.ndarray) -> None:
    """Install one batch entry per genome row."""
    params = gmap.decode(genes)
    controller.set_parameters(params.activation, params.links, params.generators or None)


def episode_seed(run_seed: int, generation: int, individual: int, trial: int) -> Any:
    """The seed of one episode (docs/architecture.md, "Concepts"): independent of backend, workers
    and batches."""
    return np.random.SeedSequence([run_seed, generation, individual, trial])


def episode_seeds(run_seeds: Sequence[int] | np.ndarray, generations: Sequence[int] | np.ndarray,
                  individuals: Sequence[int] | np.ndarray, rows: int) -> Sequence[Any]:
    """``episode_seed(run_seeds[k], generations[k], individuals[k], r)`` for every individual
    ``k`` and row ``r < rows``, individual-major: the same seeds as a
    :class:`~evosub.worlds.seed_batch.SeedBatch` (no object per episode until one is asked
    for) when every number is one ``uint32`` word, else as a list."""
    n = len(individuals)
    ids = [[int(x) for x in v] for v in (run_seeds, generations, individuals)]
    if n and rows > 0 and all(0 <= min(v) and max(v) <= 0xFFFFFFFF for v in ids):
        table = np.array(ids, dtype=np.int64).T  # (n, 3)
        words = np.empty((n, rows, 4), dtype=np.int64)
        words[..., :3] = table[:, None, :]
        words[..., 3] = np.arange(rows)
        batch = SeedBatch.from_ints(words.reshape(n * rows, 4))
        if batch is not None:
            return batch
    return [episode_seed(int(s), int(g), int(i), r)
            for s, g, i in zip(run_seeds, generations, individuals, strict=True)
            for r in range(rows)]
