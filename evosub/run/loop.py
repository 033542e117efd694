"""The evolution loop of one run: stages, generations, checkpoints and the champion.

For each stage (the evolution-and-learning chapter §1.5) the genome grows by the segments of the
modules the stage adds
(earlier segments frozen); the stage's optimiser (:mod:`evosub.run.optimisers`) starts from a
random population, or — in a later stage — from the previous stage's champion or final
population. Each generation is asked of the optimiser, evaluated (trials aggregated by mean or
worst case), told, and checkpointed with everything a resume needs — the optimiser and its RNG
state, the metrics so far — so that a run resumed from any checkpoint continues bit-identically.
With ``evolution.target`` a stage stops at the end of the generation in which a genome first
reached it; that evaluation's number is recorded. Every kind of world — a pybullet scene, the
cart-pole — runs through the same loop: only the :class:`~evosub.run.setup.EvalSetup` differs.

Episode seeds are ``SeedSequence([run_seed, generation, individual, trial])`` with
``generation`` counted over the whole run (stage 2's first generation follows stage 1's last).
A generation comes in parts (ask, tell, validate, close) so that several runs can share its
evaluation (:mod:`evosub.run.lockstep`). Starting a run in a folder and resuming one:
:mod:`evosub.run.evolve`.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evosub.arbitration import Controller
from evosub.evolution import aggregate_fitness
from evosub.genomes import genome_to_dict, save_genome
from evosub.plots.fitness import fitness_png
from evosub.run.backends import make_backend
from evosub.run.evaluate import Evaluator
from evosub.run.folder import RunError, RunFolder
from evosub.run.optimisers import Optimiser, make_optimiser
from evosub.run.runlog import run_logger
from evosub.run.setup import EvalSetup, genome_maps, install, stage_setup
from evosub.run.validation import ValidatedChampion, Validator
from evosub.spec.experiment import Experiment

logger = logging.getLogger(__name__)
Progress = Callable[[dict[str, Any]], None]
"""Called with each finished generation's metrics row (plus ``of``, the stage's budget, and
``best_ever``), and while a generation is evaluated with ``{"event": "evaluations", "stage",
"generation", "of", "done", "total"}`` (episodes). The command line's display is one
(:mod:`evosub.commands.progress`); the loop itself prints nothing."""


@dataclass(frozen=True)
class RunSummary:
    """What a finished (or resumed) run did."""

    folder: Path
    metrics: list[dict[str, Any]]  # metrics.csv: one row per generation
    champion_fitness: float
    champion_stage: str
    seconds: float
    target_reached_at: int | None = None


class Run:
    """One run folder being evolved."""

    def __init__(self, experiment: Experiment, folder: RunFolder, workers: int = 1,
                 progress: Progress | None = None, backend: str = "process",
                 address: str | None = None) -> None:
        self.experiment = experiment
        self.spec = experiment.spec
        self.folder = folder
        self.log = run_logger(logger, folder)  # its records are its own (evosub.run.runlog)
        self.workers = workers
        self.backend = backend
        self.address = address
        self.progress = progress
        self.maps = genome_maps(self.spec)
        self.metrics: list[dict[str, Any]] = []
        self.elapsed = 0.0
        self.stage = 0
        self.optimiser: Optimiser | None = None
        self.validated: ValidatedChampion | None = None  # with evolution.validation

    # ------------------------------------------------------------------ state
    def restore(self) -> None:
        """Continue from the newest good checkpoint."""
        self.folder.remove_partial_writes()
        ckpt = self.folder.load_checkpoint()
        meta = ckpt.meta
        try:
            self.stage = int(meta["stage"])
            gmap = self.maps[self.stage]
            state = {**meta["ga"], "arrays": ckpt.arrays}  # "ga": any optimiser's state
            optimiser = make_optimiser(self.experiment, gmap, self.stage, None)
            optimiser.load_state_dict(state)
        except (KeyError, IndexError, ValueError, TypeError) as exc:
            raise RunError(ckpt.path, f"does not fit this run's spec.yaml ({exc})") from None
        self.optimiser = optimiser
        if meta.get("validated") is not None:
            self.validated = ValidatedChampion.from_state(meta["validated"], ckpt.arrays)
        self.metrics = list(meta["metrics"])
        self.elapsed = float(meta["elapsed"])
        self.log.info("resuming from %s (stage %s, generation %d)", ckpt.path.name,
                    self.spec.stages[self.stage].name, optimiser.generation)

    def _checkpoint(self) -> None:
        assert self.optimiser is not None
        state = self.optimiser.state_dict()
        arrays = state.pop("arrays")
        meta = {
            "stage": self.stage, "stage_name": self.spec.stages[self.stage].name,
            "ga": state, "metrics": self.metrics, "elapsed": self.elapsed,
        }
        if self.validated is not None:
            meta["validated"], more = self.validated.to_state()
            arrays = {**arrays, **more}
        self.folder.save_checkpoint(len(self.metrics), meta, arrays)
        self.folder.write_metrics(self.metrics)

    def champion(self) -> tuple[np.ndarray, float, dict[str, Any]] | None:
        """The run's champion: genes, fitness, extra record fields — the best by validation
        score when ``evolution.validation`` is set, else the optimiser's best ever."""
        if self.spec.evolution.validation is not None:
            v = self.validated
            if v is None:
                return None
            return v.genes, v.validation, {"training_fitness": v.fitness,
                                           "found_in_generation": v.generation}
        champ = None if self.optimiser is None else self.optimiser.champion
        return None if champ is None else (champ.genes, champ.fitness, {})

    def _champion(self, controller: Controller) -> None:
        assert self.optimiser is not None
        best = self.champion()
        if best is None:
            return
        genes, fitness, extra = best
        gmap = self.maps[self.stage]
        install(controller, gmap, genes[None])
        controller.reset(1)  # learned generator state exists from a reset on (its start value)
        stage = self.spec.stages[self.stage]
        meta = {"experiment": self.spec.name, "stage": stage.name,
                "fitness": fitness, "run_seed": self.spec.evolution.seed, **extra}
        save_genome(self.folder.path / "champion.genome.json", gmap.layout, genes, meta)
        self.folder.write_champion({
            **meta,
            "stage_index": self.stage,
            "generations": self.optimiser.generation,
            "genome": genome_to_dict(gmap.layout, genes, meta),
            "controller": controller.to_dict(),
        })

    def plot(self) -> Path:
        return fitness_png(self.folder.path / "fitness.png", [self.metrics],
                           title=f"{self.spec.name}: fitness (run seed {self.spec.evolution.seed})")

    # ------------------------------------------------------------------ loop
    def run(self) -> RunSummary:
        evaluator = Evaluator(make_backend(self.workers, self.backend, self.address))
        try:
            while self.stage < len(self.spec.stages):
                self._run_stage(evaluator)
                if self.stage + 1 == len(self.spec.stages):
                    break
                self.next_stage()
        finally:
            evaluator.close()
        return self.finish()

    def next_stage(self) -> None:
        """Move on to the next stage: its optimiser starts from this stage's (its champion or
        final population, as the experiment says)."""
        self.stage += 1
        self.validated = None  # a stage's champion is of its own genome layout
        self.optimiser = make_optimiser(
            self.experiment, self.maps[self.stage], self.stage, self.optimiser
        )

    def finish(self) -> RunSummary:
        """Close the run (:meth:`_finish`) and say what it did."""
        self._finish()
        best = self.champion()
        reached = [r["target_reached_at"] for r in self.metrics if "target_reached_at" in r]
        return RunSummary(self.folder.path, self.metrics,
                          float("nan") if best is None else best[1],
                          self.spec.stages[self.stage].name, self.elapsed,
                          reached[0] if reached else None)

    def _tick(self, stage: str, budget: int) -> Callable[[float, int], None] | None:
        """The evaluator's progress callback for the generation about to be evaluated."""
        progress, optimiser = self.progress, self.optimiser
        if progress is None or optimiser is None:
            return None
        generation = optimiser.generation

        def tick(done: float, total: int) -> None:
            progress({"event": "evaluations", "stage": stage, "generation": generation,
                      "of": budget, "done": done, "total": total})

        return tick

    def _finish(self) -> None:
        """The end of a run is a transaction: metrics, champion and plot are written again from
        the last checkpoint's state (a run killed between its last checkpoint and these writes
        is repaired by ``resume``), then the ``finished`` marker, last."""
        self.folder.write_metrics(self.metrics)
        if self.optimiser is not None:
            setup = stage_setup(self.experiment, self.stage, gmap=self.maps[self.stage])
            self._champion(setup.controller())
        if self.metrics:
            self.plot()
        self.folder.remove_partial_writes()
        self.folder.mark_finished(len(self.metrics))

    def _validates(self, generation: int, budget: int) -> bool:
        """Whether this generation's best is re-checked: every n-th, and a stage's last."""
        check = self.spec.evolution.validation
        assert check is not None
        return (generation % check.every == 0 or generation + 1 >= budget
                or self._reached_target())

    def _reached_target(self) -> bool:
        target = self.spec.evolution.target
        champ = None if self.optimiser is None else self.optimiser.champion
        return target is not None and champ is not None and champ.fitness >= target

    def _record_target(self, fitness: np.ndarray, rows: int, done: int) -> None:
        """Note the episode count at which the first genome reached the target (ask order)."""
        target = self.spec.evolution.target
        first = int(np.flatnonzero(np.asarray(fitness) >= target)[0])
        at = done + (first + 1) * rows
        self.metrics[-1]["target_reached_at"] = at
        self.log.info("target %g reached by genome %d of generation %d: %d evaluations", target,
                    first, self.metrics[-1]["generation"], at)

    def stage_work(self) -> StageWork | None:
        """What evaluating the stage in progress needs (``None``: nothing left to do in it)."""
        spec, stage = self.spec, self.spec.stages[self.stage]
        if self.optimiser is None:
            self.optimiser = make_optimiser(
                self.experiment, self.maps[self.stage], self.stage, None
            )
        budget = int(stage.generations or 0)
        if not self.wants_generation(budget):
            return None
        setup = stage_setup(self.experiment, self.stage, gmap=self.maps[self.stage])
        controller = setup.controller()  # writes champion.json: no world needed
        check = spec.evolution.validation
        validator = None if check is None else Validator(
            setup, check, spec.evolution.aggregate, self.stage)
        return StageWork(setup, controller, validator, budget)

    def wants_generation(self, budget: int) -> bool:
        """Whether the stage goes on: budget left and ``evolution.target`` not reached."""
        assert self.optimiser is not None
        return self.optimiser.generation < budget and not self._reached_target()

    def _run_stage(self, evaluator: Evaluator) -> None:
        work = self.stage_work()
        if work is None:
            return
        evaluator.configure(work.setup)
        try:
            self._generations(evaluator, work)
        finally:
            work.close()
        self.plot()

    def _generations(self, evaluator: Evaluator, work: StageWork) -> None:
        stage = self.spec.stages[self.stage]
        while self.wants_generation(work.budget):
            start = time.perf_counter()
            genes, generation = self.ask()
            raw = evaluator.evaluate(genes, generation, self._tick(stage.name, work.budget))
            told = self.tell(genes, raw, work)
            if self.validation_due(told, work):
                assert work.validator is not None
                checked, validated, errors = work.validator.validate(
                    genes, told.fitness, told.stats.generation, self.validated)
                self.take_validation(checked, validated, errors)
            self.close_generation(told, work, time.perf_counter() - start)

    # one generation in three parts, so that several runs can share its evaluation
    # (evosub.run.lockstep): ask, evaluate (the caller), tell; validate (the caller); close
    def ask(self) -> tuple[np.ndarray, int]:
        """The genomes to evaluate, and the generation number seeding their episodes."""
        assert self.optimiser is not None
        return self.optimiser.ask(), len(self.metrics)

    def tell(self, genes: np.ndarray, raw: np.ndarray, work: StageWork) -> Told:
        """Aggregate the raw fitness, tell the optimiser, and start the generation's row."""
        spec, stage, optimiser = self.spec, self.spec.stages[self.stage], self.optimiser
        assert optimiser is not None
        generation = len(self.metrics)
        worlds = work.setup.generation_worlds(generation)
        fitness = aggregate_fitness(raw.reshape(len(genes), len(worlds), -1),
                                    environments=work.setup.world_reduction(),
                                    trials=spec.evolution.aggregate)
        stats = optimiser.tell(fitness)
        done = self.metrics[-1]["total_evaluations"] if self.metrics else 0
        self.metrics.append({
            "stage": stage.name, "generation": stats.generation, "best": stats.best,
            "mean": stats.mean, "median": stats.median, "std": stats.std,
            "evaluations": int(raw.size), "total_evaluations": int(done + raw.size),
            "nonfinite": stats.n_nonfinite,
        })
        if work.setup.world_aggregate == "random":
            self.metrics[-1]["world"] = worlds[0]
        return Told(genes, fitness, stats, done, raw.shape[1])

    def validation_due(self, told: Told, work: StageWork) -> bool:
        """Whether this generation's best are re-checked (``evolution.validation``)."""
        return work.validator is not None and self._validates(told.stats.generation,
                                                              work.budget)

    def take_validation(self, checked: dict[str, float], validated: ValidatedChampion | None,
                        errors: list[str]) -> None:
        """Record what the validation of this generation's best found."""
        self.validated = validated
        for error in errors:
            self.log.error("generation %d: a validation episode failed:\n%s",
                         self.metrics[-1]["generation"], error)
        self.metrics[-1].update(checked)

    def close_generation(self, told: Told, work: StageWork, seconds: float) -> None:
        """Finish the generation's row (``seconds``: its share of the wall time, validation
        included), note the target, checkpoint, write the champion, report progress."""
        self.elapsed += seconds
        self.metrics[-1]["seconds"] = seconds
        if self._reached_target():  # for the first time: the loop stops here
            self._record_target(told.fitness, told.rows, told.done)
        self._checkpoint()
        self._champion(work.controller)
        if self.progress is not None:
            self.progress({**self.metrics[-1], "of": work.budget,
                           "best_ever": told.stats.best_ever})


@dataclass(frozen=True, eq=False)
class StageWork:
    """What a run evaluates its stage in progress with (:meth:`Run.stage_work`)."""

    setup: EvalSetup
    controller: Controller
    validator: Validator | None
    budget: int

    def close(self) -> None:
        if self.validator is not None:
            self.validator.close()


@dataclass(frozen=True, eq=False)
class Told:
    """A generation told to the optimiser (:meth:`Run.tell`)."""

    genes: np.ndarray
    fitness: np.ndarray
    stats: Any  # the optimiser's GenerationStats
    done: int  # evaluations before this generation
    rows: int  # episodes per genome
