"""An experiment as a command line asks for it: ``--set`` and budget overrides applied, every
check a run needs made. Kept apart from the run commands so ``evosub validate`` can use it
without loading the simulator and the plots."""

from __future__ import annotations

from dataclasses import replace

from evosub.errors import SpecError
from evosub.registry import unknown_name_hint
from evosub.run.checks import check_runnable
from evosub.spec.experiment import Experiment, ExperimentSpec, check_experiment, experiment_path
from evosub.spec.overrides import load_with_overrides


def prepare_experiment(
    file: str,
    sets: list[str] | None = None,
    seed: int | None = None,
    generations: int | None = None,
    population: int | None = None,
    stage: str | None = None,
) -> Experiment:
    """Load an experiment with the command line's overrides applied and stages cut at ``stage``.

    The file is read once, with the ``--set`` assignments (and ``--seed``, ``--population``,
    ``--generations`` as assignments of their own) applied to its YAML tree; ``--generations``
    also sets every stage's budget; ``--stage NAME`` runs the stages up to and including NAME.
    Every check a run needs is made here, before anything is evaluated.
    """
    path = experiment_path(file)
    assignments = list(sets or [])
    if seed is not None:
        assignments.append(f"evolution.seed={seed}")
    if population is not None:
        assignments.append(f"evolution.population={population}")
    if generations is not None:
        assignments.append(f"evolution.generations={generations}")
    spec, source = load_with_overrides(ExperimentSpec, path, assignments)
    if population is not None and spec.evolution.optimiser == "esp":
        raise SpecError("--population", 0, "", f"{path.name} evolves with ESP, which has no "
                        "single population: set the members of each sub-population with "
                        "--set evolution.esp.population=N")
    if generations is not None and spec.stages:
        spec = replace(spec, stages=tuple(replace(s, generations=generations) for s in spec.stages))
    experiment = check_experiment(spec, source, path)
    check_runnable(experiment)
    if stage is None:
        return experiment
    names = [s.name for s in experiment.spec.stages]
    if stage not in names:
        raise SpecError("--stage", 0, "", f"{stage!r} is not a stage of {path.name} "
                        f"({unknown_name_hint(stage, names)})")
    last = names.index(stage) + 1
    return replace(
        experiment,
        spec=replace(experiment.spec, stages=experiment.spec.stages[:last]),
        stage_worlds=experiment.stage_worlds[:last],
    )
