"""Incremental evolution end to end: stages, the GA, evaluation, run folders, resume.

For each stage (seed 003 §1.5) the genome grows by the segments of the modules the stage adds
(earlier segments frozen); the first stage starts from a random population, a later one from the
previous stage's champion (every individual a copy) or its final population, the new genes
random. Each generation is asked of the optimiser — the GA, or ESP (:mod:`evosub.optimisers`)
— evaluated (trials aggregated by mean or worst case), told, and checkpointed with everything a
resume needs — the optimiser and its RNG state, the metrics so far — so that a run resumed from
any checkpoint continues bit-identically. With ``evolution.target`` a stage stops at the end of
the generation in which a genome first reached it; that evaluation's number is recorded.

Pole-balancing experiments (``world: pole``) run the same loop on
:class:`~evosub.pole_eval.PoleChunkEvaluator` instead of a pybullet world.

Seeds: episode seeds are ``SeedSequence([run_seed, generation, individual, trial])`` with
``generation`` counted over the whole run (stage 2's first generation follows stage 1's last);
each stage's GA and its new random genes draw from ``SeedSequence([run_seed, 2**32 - 1, stage])``.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from contextlib import ExitStack
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from evosub.arbitration import Controller
from evosub.evaluate import EvalSetup, Evaluator, make_backend, stage_controller
from evosub.evolution import ESP, OPTIMISERS, GeneticAlgorithm, aggregate_fitness
from evosub.experiment import Experiment, ExperimentSpec, check_experiment
from evosub.fitplot import fitness_png
from evosub.genome_map import GenomeMap, stage_maps
from evosub.genomes import extend_population, genome_to_dict, save_genome
from evosub.optimisers import Optimiser, make_esp
from evosub.pole_eval import (
    PoleExperiment,
    PoleSetup,
    check_pole_experiment,
    pole_controller,
    wants_pole,
)
from evosub.runs import RunError, RunFolder
from evosub.spec import Source, dump, load
from evosub.worlds.world import World

logger = logging.getLogger("evosub.evolve")
STAGE_TAG = 2**32 - 1
Progress = Callable[[dict[str, Any]], None]
AnyExperiment = Experiment | PoleExperiment


@dataclass(frozen=True)
class RunSummary:
    """What a finished (or resumed) run did."""

    folder: Path
    rows: list[dict[str, Any]]
    champion_fitness: float
    champion_stage: str
    seconds: float
    target_reached_at: int | None = None


def genome_maps(spec: ExperimentSpec) -> list[GenomeMap]:
    return stage_maps(spec.architecture, spec.evolution.genome,
                      [(s.name, s.modules) for s in spec.stages])


def portable(experiment: AnyExperiment) -> ExperimentSpec:
    """The resolved spec with world files as absolute paths, so it loads from the run folder."""
    base = experiment.path.parent

    def fix(ref: str) -> str:
        if ref.endswith((".yaml", ".yml")) and (base / ref).exists():
            return str((base / ref).resolve())
        return ref

    spec = experiment.spec
    return replace(spec, world=fix(spec.world), stages=tuple(
        replace(s, world=None if s.world is None else fix(s.world)) for s in spec.stages))


def check_any_experiment(spec: ExperimentSpec, source: Source, path: Path) -> AnyExperiment:
    """Resolve and check a parsed experiment: a robot one, or a pole one (``world: pole``)."""
    if wants_pole(spec.world, spec.task.name):
        return check_pole_experiment(spec, source, path)
    return check_experiment(spec, source, path)


def load_any_run_experiment(folder: RunFolder) -> AnyExperiment:
    """The experiment a run folder's ``spec.yaml`` describes, robot or pole."""
    if not folder.spec_path.exists():
        raise RunError(folder.path, "no spec.yaml: not an evosub run folder")
    spec, source = load(ExperimentSpec, folder.spec_path)
    return check_any_experiment(spec, source, folder.spec_path)


def load_run_experiment(folder: RunFolder) -> Experiment:
    """The robot experiment a run folder's ``spec.yaml`` describes (a pole one is an error)."""
    if not folder.spec_path.exists():
        raise RunError(folder.path, "no spec.yaml: not an evosub run folder")
    spec, source = load(ExperimentSpec, folder.spec_path)
    return check_experiment(spec, source, folder.spec_path)


def _make_ga(experiment: AnyExperiment, gmap: GenomeMap, stage: int, previous: Optimiser | None
             ) -> Optimiser:
    """The stage's optimiser: ``OPTIMISERS[evolution.optimiser]``, a GA or ESP."""
    spec = experiment.spec
    ev = spec.evolution
    ga_seed, genes_seed = np.random.SeedSequence([ev.seed, STAGE_TAG, stage]).spawn(2)
    cls = OPTIMISERS.resolve(ev.optimiser)
    if issubclass(cls, ESP):  # ESP evolves networks: evosub.optimisers puts them into genomes
        return make_esp(spec.architecture, ev.esp, gmap, experiment.source, ga_seed, cls)
    if not issubclass(cls, GeneticAlgorithm):
        raise TypeError(f"optimiser {ev.optimiser!r}: a run builds a GA or an ESP, not {cls}")
    initial = None
    if isinstance(previous, GeneticAlgorithm):
        start = spec.stages[stage].start
        champion = previous.champion
        if start == "champion" and champion is not None:
            old = champion.genes
        else:
            old = previous.population
        initial = extend_population(previous.layout, gmap.layout, old,
                                    np.random.default_rng(genes_seed), n=ev.population)
    return cls(
        gmap.layout, ev.population, np.random.default_rng(ga_seed),
        selection=ev.selection, selection_params=ev.selection_params, elitism=ev.elitism,
        crossover=ev.crossover, crossover_prob=ev.crossover_prob,
        crossover_params=ev.crossover_params, mutations=list(ev.mutations or ()),
        initial_population=initial,
    )


class Run:
    """One run folder being evolved."""

    def __init__(self, experiment: AnyExperiment, folder: RunFolder, workers: int = 1,
                 progress: Progress | None = None) -> None:
        self.experiment = experiment
        self.spec = experiment.spec
        self.folder = folder
        self.workers = workers
        self.progress = progress
        self.maps = genome_maps(self.spec)
        self.rows: list[dict[str, Any]] = []
        self.elapsed = 0.0
        self.stage = 0
        self.ga: Optimiser | None = None

    # ------------------------------------------------------------------ state
    def restore(self) -> None:
        """Continue from the newest good checkpoint."""
        self.folder.remove_partial_writes()
        ckpt = self.folder.load_checkpoint()
        meta = ckpt.meta
        try:
            self.stage = int(meta["stage"])
            gmap = self.maps[self.stage]
            state = {**meta["ga"], "arrays": ckpt.arrays}
            ga = _make_ga(self.experiment, gmap, self.stage, None)
            ga.load_state_dict(state)
        except (KeyError, IndexError, ValueError, TypeError) as exc:
            raise RunError(ckpt.path, f"does not fit this run's spec.yaml ({exc})") from None
        self.ga = ga
        self.rows = list(meta["metrics"])
        self.elapsed = float(meta["elapsed"])
        logger.info("resuming from %s (stage %s, generation %d)", ckpt.path.name,
                    self.spec.stages[self.stage].name, ga.generation)

    def _checkpoint(self) -> None:
        assert self.ga is not None
        state = self.ga.state_dict()
        arrays = state.pop("arrays")
        meta = {
            "stage": self.stage, "stage_name": self.spec.stages[self.stage].name,
            "ga": state, "metrics": self.rows, "elapsed": self.elapsed,
        }
        self.folder.save_checkpoint(len(self.rows), meta, arrays)
        self.folder.write_metrics(self.rows)

    def _champion(self, controller: Controller) -> None:
        assert self.ga is not None and self.ga.champion is not None
        champ = self.ga.champion
        gmap = self.maps[self.stage]
        controller.set_parameters(*_install_args(gmap, champ.genes))
        controller.reset(1)  # learned generator state exists from a reset on (its start value)
        stage = self.spec.stages[self.stage]
        meta = {"experiment": self.spec.name, "stage": stage.name,
                "fitness": champ.fitness, "run_seed": self.spec.evolution.seed}
        save_genome(self.folder.path / "champion.genome.json", gmap.layout, champ.genes, meta)
        self.folder.write_champion({
            **meta,
            "stage_index": self.stage,
            "generations": self.ga.generation,
            "genome": genome_to_dict(gmap.layout, champ.genes, meta),
            "controller": controller.to_dict(),
        })

    def plot(self) -> Path:
        return fitness_png(self.folder.path / "fitness.png", [self.rows],
                           title=f"{self.spec.name}: fitness (run seed {self.spec.evolution.seed})")

    # ------------------------------------------------------------------ loop
    def run(self) -> RunSummary:
        evaluator = Evaluator(make_backend(self.workers))
        try:
            while self.stage < len(self.spec.stages):
                self._run_stage(evaluator)
                if self.stage + 1 == len(self.spec.stages):
                    break
                self.stage += 1
                self.ga = _make_ga(self.experiment, self.maps[self.stage], self.stage, self.ga)
        finally:
            evaluator.close()
        if self.rows:
            self.plot()
        assert self.ga is not None
        champ = self.ga.champion
        reached = [r["target_reached_at"] for r in self.rows if "target_reached_at" in r]
        return RunSummary(self.folder.path, self.rows,
                          float("nan") if champ is None else champ.fitness,
                          self.spec.stages[self.stage].name, self.elapsed,
                          reached[0] if reached else None)

    def _reached_target(self) -> bool:
        target = self.spec.evolution.target
        champ = None if self.ga is None else self.ga.champion
        return target is not None and champ is not None and champ.fitness >= target

    def _record_target(self, fitness: np.ndarray, rows: int, done: int) -> None:
        """Note the episode count at which the first genome reached the target (ask order)."""
        target = self.spec.evolution.target
        first = int(np.flatnonzero(np.asarray(fitness) >= target)[0])
        at = done + (first + 1) * rows
        self.rows[-1]["target_reached_at"] = at
        logger.info("target %g reached by genome %d of generation %d: %d evaluations", target,
                    first, self.rows[-1]["generation"], at)

    def _setup(self, stack: ExitStack) -> tuple[EvalSetup | PoleSetup, Controller]:
        """The stage's evaluation setup, and a controller for writing its champion."""
        spec, stage = self.spec, self.spec.stages[self.stage]
        gmap, source = self.maps[self.stage], self.experiment.source
        if isinstance(self.experiment, PoleExperiment):
            pole = PoleSetup(spec.architecture, source, gmap, stage.task or spec.task,
                             spec.evolution.trials, spec.evolution.seed, spec.evolution.batch)
            return pole, pole_controller(spec.architecture, pole.config, source, gmap.modules)
        setup = EvalSetup(
            spec.architecture, source, self.experiment.stage_scenes[self.stage],
            gmap, stage.task or spec.task, spec.episode.steps,
            spec.evolution.trials, spec.evolution.seed, spec.evolution.batch,
            plan=spec.episode.plan(),
        )
        world = stack.enter_context(World(setup.scene, 1))
        return setup, stage_controller(setup, world)

    def _run_stage(self, evaluator: Evaluator) -> None:
        spec, stage = self.spec, self.spec.stages[self.stage]
        if self.ga is None:
            self.ga = _make_ga(self.experiment, self.maps[self.stage], self.stage, None)
        ga = self.ga
        budget = int(stage.generations or 0)
        if ga.generation >= budget or self._reached_target():
            return
        with ExitStack() as stack:
            setup, controller = self._setup(stack)
            evaluator.configure(setup)
            while ga.generation < budget and not self._reached_target():
                start = time.perf_counter()
                genes = ga.ask()
                raw = evaluator.evaluate(genes, len(self.rows))
                fitness = aggregate_fitness(raw[:, None, :], trials=spec.evolution.aggregate)
                stats = ga.tell(fitness)
                seconds = time.perf_counter() - start
                self.elapsed += seconds
                done = self.rows[-1]["total_evaluations"] if self.rows else 0
                self.rows.append({
                    "stage": stage.name, "generation": stats.generation, "best": stats.best,
                    "mean": stats.mean, "median": stats.median, "std": stats.std,
                    "evaluations": int(raw.size), "total_evaluations": int(done + raw.size),
                    "nonfinite": stats.n_nonfinite, "seconds": seconds,
                })
                if self._reached_target():  # for the first time: the loop stops here
                    self._record_target(fitness, raw.shape[1], done)
                self._checkpoint()
                if ga.champion is not None:
                    self._champion(controller)
                if self.progress is not None:
                    self.progress({**self.rows[-1], "of": budget, "best_ever": stats.best_ever})
        self.plot()


def _install_args(gmap: GenomeMap, genes: np.ndarray) -> tuple:
    params = gmap.decode(genes)
    return params.activation, params.links, params.generators or None


def evolve(experiment: Experiment, out: str | Path, workers: int = 1,
           progress: Progress | None = None, force: bool = False) -> RunSummary:
    """Evolve ``experiment`` into the run folder ``out`` (which must not hold a run yet)."""
    folder = RunFolder(out)
    if folder.exists() and not force:
        raise RunError(folder.path, "already holds a run: resume it with `evosub resume "
                                    f"{folder.path}`, or choose another --out (or --force)")
    if force and folder.exists():
        _clear(folder)
    folder.path.mkdir(parents=True, exist_ok=True)
    folder.write_spec(dump(portable(experiment)))
    with _log_to(folder):
        return Run(experiment, folder, workers, progress).run()


def resume(out: str | Path, workers: int = 1, generations: int | None = None,
           progress: Progress | None = None) -> RunSummary:
    """Continue the run in ``out`` from its newest good checkpoint.

    ``generations`` sets the budget of the stage in progress and of the stages after it; stages
    already finished keep theirs. The updated budget is written back to ``spec.yaml``.
    """
    folder = RunFolder(out)
    experiment = load_any_run_experiment(folder)
    ckpt_stage = int(folder.load_checkpoint().meta.get("stage", 0))
    if generations is not None:
        spec = experiment.spec
        stages = tuple(replace(s, generations=generations) if i >= ckpt_stage else s
                       for i, s in enumerate(spec.stages))
        evolution = replace(spec.evolution, generations=generations)
        experiment = replace(experiment, spec=replace(spec, stages=stages, evolution=evolution))
        folder.write_spec(dump(experiment.spec))
    with _log_to(folder):
        run = Run(experiment, folder, workers, progress)
        run.restore()
        return run.run()


def _clear(folder: RunFolder) -> None:
    for name in ("spec.yaml", "metrics.csv", "champion.json", "champion.genome.json",
                 "fitness.png", "evolve.log"):
        (folder.path / name).unlink(missing_ok=True)
    if folder.checkpoints.is_dir():
        for p in folder.checkpoints.iterdir():
            p.unlink()


class _log_to:  # noqa: N801 - used as a context manager, reads like a function
    """Copy evosub's log records to ``DIR/evolve.log`` while a run is in progress."""

    def __init__(self, folder: RunFolder) -> None:
        self.handler = logging.FileHandler(folder.path / "evolve.log", encoding="utf-8")
        self.handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: "
                                                    "%(message)s"))
        self.handler.setLevel(logging.INFO)
        self.logger = logging.getLogger("evosub")

    def __enter__(self) -> None:
        self.logger.addHandler(self.handler)
        if self.logger.level == logging.NOTSET or self.logger.level > logging.INFO:
            self.previous = self.logger.level
            self.logger.setLevel(logging.INFO)
        else:
            self.previous = self.logger.level

    def __exit__(self, *exc: object) -> None:
        self.logger.removeHandler(self.handler)
        self.handler.close()
        self.logger.setLevel(self.previous)
