"""Evolving an experiment into a run folder, and resuming the run a folder holds.

:func:`evolve` checks the experiment and the backend before anything is written, claims the
folder, writes the resolved ``spec.yaml`` and runs the loop (:class:`~evosub.run.loop.Run`);
:func:`resume` continues a folder's run from its newest good checkpoint, bit-identically.
:func:`resumable_run` and :func:`continue_run` are the two halves of a resume, for
:mod:`evosub.run.lockstep`, which resumes several folders as one set. The loop's types are
importable from here too, where the callers have always found them.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from evosub.run.backends import check_backend
from evosub.run.checks import check_runnable
from evosub.run.folder import RunError, RunFolder
from evosub.run.loop import Progress, Run, RunSummary, StageWork, Told
from evosub.run.runlog import log_to
from evosub.spec.experiment import Experiment, ExperimentSpec, check_experiment
from evosub.spec.reader import dump, load

__all__ = ["Progress", "Run", "RunSummary", "StageWork", "Told", "continue_run", "evolve",
           "load_run_experiment", "portable", "resumable_run", "resume"]


def portable(experiment: Experiment) -> ExperimentSpec:
    """The resolved spec with world files as absolute paths, so it loads from the run folder."""
    base = experiment.path.parent

    def fix(ref: str) -> str:
        if ref.endswith((".yaml", ".yml")) and (base / ref).exists():
            return str((base / ref).resolve())
        return ref

    spec = experiment.spec
    evolution = spec.evolution
    if evolution.worlds is not None:
        evolution = replace(evolution, worlds=replace(
            evolution.worlds, names=tuple(fix(n) for n in evolution.worlds.names)))
    return replace(spec, world=fix(spec.world), evolution=evolution, stages=tuple(
        replace(s, world=None if s.world is None else fix(s.world)) for s in spec.stages))


def load_run_experiment(folder: RunFolder) -> Experiment:
    """The experiment a run folder's ``spec.yaml`` describes."""
    if not folder.spec_path.exists():
        raise RunError(folder.path, "no spec.yaml: not an evosub run folder (expected the "
                                    "folder evosub evolve writes; a run killed before writing "
                                    "it left nothing to resume: evolve it again)")
    spec, source = load(ExperimentSpec, folder.spec_path)
    return check_experiment(spec, source, folder.spec_path)


def evolve(experiment: Experiment, out: str | Path, workers: int = 1,
           progress: Progress | None = None, force: bool = False, backend: str = "process",
           address: str | None = None) -> RunSummary:
    """Evolve ``experiment`` into the run folder ``out`` (which must not hold a run yet),
    on ``workers`` workers of ``backend`` (:data:`~evosub.run.backends.BACKENDS`)."""
    check_runnable(experiment)  # before anything is written
    check_backend(backend, address)
    folder = RunFolder(out)
    with folder.claim(force):
        folder.write_spec(dump(portable(experiment)))
        with log_to(folder):
            return Run(experiment, folder, workers, progress, backend, address).run()


def resume(out: str | Path, workers: int = 1, generations: int | None = None,
           progress: Progress | None = None, backend: str = "process",
           address: str | None = None) -> RunSummary:
    """Continue the run in ``out`` from its newest good checkpoint (from its first generation
    when it was killed before writing one: its ``spec.yaml`` and seed make it the same run).

    ``generations`` sets the budget of the stage in progress and of the stages after it; stages
    already finished keep theirs. The updated budget is written back to ``spec.yaml``.
    """
    check_backend(backend, address)
    folder = RunFolder(out)
    experiment = load_run_experiment(folder)
    with folder.lock():
        return _resume(folder, experiment, workers, generations, progress, backend, address)


def _resume(folder: RunFolder, experiment: Experiment, workers: int, generations: int | None,
            progress: Progress | None, backend: str, address: str | None) -> RunSummary:
    folder.refuse_if_finished(generations)
    run, started = resumable_run(folder, experiment, workers, generations, progress, backend,
                                 address)
    with log_to(folder):
        continue_run(run, started)
        return run.run()


def resumable_run(folder: RunFolder, experiment: Experiment, workers: int,
                  generations: int | None, progress: Progress | None, backend: str,
                  address: str | None) -> tuple[Run, bool]:
    """The :class:`Run` that continues the run in ``folder`` (whose lock the caller holds),
    ``generations`` applied as :func:`resume` says; and whether it has a checkpoint to
    restore (:func:`continue_run`)."""
    started = folder.has_checkpoint()  # no checkpoint at all: killed before the first one
    ckpt_stage = int(folder.load_checkpoint().meta.get("stage", 0)) if started else 0  # bad: stop
    folder.unmark_finished()
    if generations is not None:
        spec = experiment.spec
        stages = tuple(replace(s, generations=generations) if i >= ckpt_stage else s
                       for i, s in enumerate(spec.stages))
        evolution = replace(spec.evolution, generations=generations)
        experiment = replace(experiment, spec=replace(spec, stages=stages, evolution=evolution))
        folder.write_spec(dump(experiment.spec))
    return Run(experiment, folder, workers, progress, backend, address), started


def continue_run(run: Run, started: bool) -> None:
    """Restore ``run`` from its newest good checkpoint, or — killed before writing one — let
    it start again from its first generation (its spec.yaml and seed make it the same run)."""
    if started:
        run.restore()
    else:  # spec.yaml is all the run left: it starts again, and seeds make it the same run
        run.folder.remove_partial_writes()
        run.log.info("no checkpoint yet: starting the run from its first generation")
