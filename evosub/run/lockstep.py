"""Several runs of one experiment evolved in lockstep: one evaluation per generation for all.

On the kinematic engine a generation costs mostly fixed Python overhead per control step,
nearly independent of the batch (an ``r9_switch`` generation: 8.6 s of CPU for 50 entries, 9.5 s
for 150), so ten seeds evolved one after the other cost ten times one run, while one batch
carrying the ten runs' populations costs little more than one. :class:`Lockstep` does that:
each generation every run's optimiser is asked, all the genomes are evaluated as one population
(:meth:`~evosub.run.evaluate.Evaluator.evaluate_parts`: grouped by the worlds they play in,
split over the workers as one, each world batch within ``world_batch``'s limit), the fitness is
split back, and each run is told, validated (all runs' best in one batch,
:func:`~evosub.run.validation.validate_many`), checkpointed and its champion written by the
same :class:`~evosub.run.loop.Run` methods a run alone uses.

Nothing of a run depends on the others: an episode is seeded by ``SeedSequence([run_seed,
generation, individual, trial])`` alone and an entry's result is the same whatever its batch,
so each run folder is the one ``evosub evolve --seed S`` writes (timing columns apart), and
resumes alone with ``evosub resume DIR/seed-S``. Its ``evolve.log`` holds its own records
(its generations' lines, its resume, its target); the set's lines and the shared evaluation's
records go to the set's log (the sweep's ``DIR/lockstep.log``:
:func:`~evosub.run.runlog.set_log_to`). A run that reaches ``evolution.target`` leaves the
lockstep; the others go on. Stages advance together: a run that is ahead after a resume
(killed between two runs' checkpoints) waits for the others at its stage.
"""

from __future__ import annotations

import contextlib
import logging
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from evosub.run.backends import check_backend, make_backend
from evosub.run.checks import check_runnable
from evosub.run.evaluate import Evaluator, Part
from evosub.run.evolve import continue_run, load_run_experiment, portable, resumable_run
from evosub.run.folder import RunError, RunFolder
from evosub.run.loop import Progress, Run, RunSummary, StageWork
from evosub.run.runlog import log_to, tag
from evosub.run.validation import validate_many
from evosub.spec.experiment import Experiment
from evosub.spec.reader import dump

logger = logging.getLogger(__name__)


class Lockstep:
    """Runs of one experiment (different run seeds) evolved together, generation by
    generation; ``progress`` gets one ``{"event": "lockstep", ...}`` row per generation of the
    set (:func:`set_row`) and the set's ``evaluations`` events."""

    def __init__(self, runs: list[Run], workers: int = 1, progress: Progress | None = None,
                 backend: str = "process", address: str | None = None) -> None:
        self.runs = runs
        self.workers = workers
        self.progress = progress
        self.backend = backend
        self.address = address

    def run(self) -> list[RunSummary]:
        evaluator = Evaluator(make_backend(self.workers, self.backend, self.address))
        stages = len(self.runs[0].spec.stages)
        try:
            for stage in range(stages):
                members = [r for r in self.runs if r.stage == stage]
                self._stage(evaluator, members)
                if stage + 1 < stages:
                    for r in members:
                        r.next_stage()
        finally:
            evaluator.close()
        return [r.finish() for r in self.runs]

    def _stage(self, evaluator: Evaluator, members: list[Run]) -> None:
        works = [(r, r.stage_work()) for r in members]
        active = [(r, w) for r, w in works if w is not None]
        if not active:
            return
        evaluator.configure(active[0][1].setup)  # the same but for the run seed: rows carry it
        try:
            while active:
                self._generation(evaluator, active)
                active = [(r, w) for r, w in active if r.wants_generation(w.budget)]
        finally:
            for _, w in works:
                if w is not None:
                    w.close()
        for r, w in works:
            if w is not None:
                r.plot()

    def _generation(self, evaluator: Evaluator, active: list[tuple[Run, StageWork]]) -> None:
        start = time.perf_counter()
        asked = [r.ask() for r, _ in active]
        parts = [Part(genes, generation, r.spec.evolution.seed,
                      w.setup.generation_worlds(generation))
                 for (r, w), (genes, generation) in zip(active, asked, strict=True)]
        raws = evaluator.evaluate_parts(parts, self._tick(active, asked))
        told = [r.tell(genes, raw, w)
                for (r, w), (genes, _), raw in zip(active, asked, raws, strict=True)]
        due = [k for k, (r, w) in enumerate(active) if r.validation_due(told[k], w)]
        if due:
            validators = [active[k][1].validator for k in due]
            assert all(v is not None for v in validators)
            results, errors = validate_many(
                validators, [told[k].genes for k in due],  # type: ignore[arg-type]
                [told[k].fitness for k in due], [told[k].stats.generation for k in due],
                [active[k][0].validated for k in due])
            for error in errors:
                logger.error("a validation episode failed:\n%s", error)
            for k, (checked, best) in zip(due, results, strict=True):
                active[k][0].take_validation(checked, best, [])
        seconds = time.perf_counter() - start
        for (r, w), t in zip(active, told, strict=True):  # each run's share of the time
            r.close_generation(t, w, seconds / len(active))
        if self.progress is not None:
            self.progress(set_row(active, told, seconds))

    def _tick(self, active: list[tuple[Run, StageWork]],
              asked: list[tuple[np.ndarray, int]]) -> Any:
        if self.progress is None:
            return None
        progress = self.progress
        run, work = active[0]
        stage, budget = run.spec.stages[run.stage].name, work.budget
        # the stage's generation, as a run alone shows it (``asked`` holds the run-wide one
        # that seeds the episodes: stage 2's first would read 21/20)
        generation = min(r.optimiser.generation for r, _ in active
                         if r.optimiser is not None)

        def tick(done: float, total: int) -> None:
            progress({"event": "evaluations", "stage": stage, "generation": generation,
                      "of": budget, "done": done, "total": total})

        return tick


def set_row(active: list[tuple[Run, StageWork]], told: list[Any], seconds: float
            ) -> dict[str, Any]:
    """One generation of the set, for the display: each run's best and mean, the set's best
    ever, its wall time and evaluations; and under ``runs`` each run's own row (as a run alone
    reports it, ``seconds`` its share) with the ``log`` extra that sends its line to its own
    ``evolve.log`` alone (:mod:`evosub.run.runlog`)."""
    run, work = active[0]
    rows = [r.metrics[-1] for r, _ in active]
    runs = [{**r.metrics[-1], "of": w.budget, "best_ever": t.stats.best_ever,
             "log": tag(r.folder)} for (r, w), t in zip(active, told, strict=True)]
    return {"event": "lockstep", "stage": run.spec.stages[run.stage].name,
            "generation": max(int(row["generation"]) for row in rows), "of": work.budget,
            "seeds": [r.spec.evolution.seed for r, _ in active],
            "best": [float(row["best"]) for row in rows],
            "mean": [float(row["mean"]) for row in rows],
            "best_ever": max(float(t.stats.best_ever) for t in told),
            "reached": [r.spec.evolution.seed for (r, w) in active
                        if not r.wants_generation(w.budget)
                        and len(r.metrics) and "target_reached_at" in r.metrics[-1]],
            "evaluations": sum(int(row["evaluations"]) for row in rows), "seconds": seconds,
            "runs": runs}


def evolve_lockstep(jobs: list[tuple[Path, Experiment | None]], workers: int = 1,
                    progress: Progress | None = None, backend: str = "process",
                    address: str | None = None) -> list[RunSummary]:
    """Evolve the runs ``jobs`` in lockstep: ``(folder, experiment)`` starts a new run of
    ``experiment`` in ``folder`` (emptying a folder that holds no checkpoint), ``(folder,
    None)`` continues the run in it from its newest good checkpoint. The experiments must be
    the same but for their run seed (and budgets). Returns each run's summary, in order."""
    check_backend(backend, address)
    with contextlib.ExitStack() as stack:
        runs = []
        for out, experiment in jobs:
            folder = RunFolder(out)
            if experiment is not None:
                check_runnable(experiment)
                stack.enter_context(folder.claim(force=folder.exists()))
                folder.write_spec(dump(portable(experiment)))
                run = Run(experiment, folder, workers, None, backend, address)
                stack.enter_context(log_to(folder, own_only=True))
            else:
                stack.enter_context(folder.lock())
                run, started = resumable_run(folder, load_run_experiment(folder), workers,
                                             None, None, backend, address)
                stack.enter_context(log_to(folder, own_only=True))
                continue_run(run, started)
            runs.append(run)
        _check_same(runs)
        return Lockstep(runs, workers, progress, backend, address).run()


def _neutral(experiment: Experiment) -> str:
    """The resolved spec with what may differ between runs of one lockstep set (seed,
    budgets) blanked."""
    spec = portable(experiment)
    return dump(replace(spec, evolution=replace(spec.evolution, seed=0, generations=0),
                        stages=tuple(replace(s, generations=0) for s in spec.stages)))


def _check_same(runs: list[Run]) -> None:
    first = _neutral(runs[0].experiment)
    for run in runs[1:]:
        if _neutral(run.experiment) != first:
            raise RunError(run.folder.path, "its spec.yaml differs from "
                                            f"{runs[0].folder.path.name}'s in more than the "
                                            "run seed and budgets (expected runs of one "
                                            "experiment): resume it alone with `evosub resume "
                                            f"{run.folder.path}`")
