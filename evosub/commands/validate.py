"""``evosub validate``: recognise what a YAML file is and check it fully.

A file — or a stock name (an experiment, a scene or a robot model, looked up in that order) —
is checked exactly as the command that would use it checks it: an experiment with every stage's
world, its optimiser's needs and its controller built for the body; a scene with its robot
models; a robot model alone.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import yaml

from evosub.commands.prepare import prepare_experiment
from evosub.errors import SpecError
from evosub.robots.model import RobotModel
from evosub.run.checks import check_runnable
from evosub.spec.experiment import ExperimentSpec, check_experiment
from evosub.spec.fleet_experiment import load_fleet_experiment
from evosub.spec.fleets import load_fleet
from evosub.spec.reader import compose, load, read_text
from evosub.spec.roles import load_roles_experiment
from evosub.spec.scenes import load_scene
from evosub.spec.stock import (
    PACKAGES,
    is_file_reference,
    stock_path,
    unknown_anything,
)
from evosub.spec.study import load_study, study_runs, study_scenes


def _check_scene(path: Path) -> None:
    load_scene(path)


def _check_experiment(path: Path) -> None:
    spec, source = load(ExperimentSpec, path)
    experiment = check_experiment(spec, source, path)
    check_runnable(experiment)
    experiment.make_controller()  # channel checks need the body's sensors


def _check_study(path: Path) -> None:
    study = load_study(path)
    experiment = str(study.experiment_path())
    study_scenes(study, prepare_experiment(experiment, list(study.spec.sets)))
    for run in study_runs(study, Path("runs")):
        prepare_experiment(experiment, list(run.sets))


def _check_roles(path: Path) -> None:
    experiment = load_roles_experiment(path)
    for role in experiment.roles.values():
        check_runnable(role)


def _check_fleet(path: Path) -> None:
    load_fleet(path)


def _check_fleet_experiment(path: Path) -> None:
    load_fleet_experiment(path)


def _check_robot(path: Path) -> None:
    load(RobotModel, path)


# The top-level key that tells a file's kind, and the checker for that kind.
KINDS: dict[str, tuple[str, Callable[[Path], None]]] = {
    "fleet": ("fleet experiment", _check_fleet_experiment),
    "roles": ("co-evolution experiment", _check_roles),
    "arena": ("world", _check_scene),
    "teams": ("fleet world", _check_fleet),
    "architecture": ("experiment", _check_experiment),
    "max_speed": ("robot model", _check_robot),
    "experiment": ("study", _check_study),
}


def resolve(name_or_path: str | Path) -> Path:
    """The file to validate: the path itself, or the stock file of that name."""
    if is_file_reference(name_or_path):
        return Path(name_or_path)
    for kind in ("experiment", "scene", "robot model"):
        path = stock_path(kind, str(name_or_path))
        if path is not None:
            return path
    raise SpecError(str(name_or_path), 0, "", unknown_anything(str(name_or_path),
                                                               tuple(PACKAGES)))


def validate_file(name_or_path: str | Path) -> str:
    """Check a file (or stock name); return its kind, or raise :class:`SpecError`."""
    path = resolve(name_or_path)
    node = compose(read_text(path), str(path))
    if not isinstance(node, yaml.MappingNode):
        raise SpecError(str(path), 1, "", "expected a mapping at the top of the file")
    keys = {k.value for k, _ in node.value}
    for key, (kind, check) in KINDS.items():
        if key in keys:
            check(path)
            return kind
    expected = ", ".join(f"'{k}' for a {kind}" for k, (kind, _) in KINDS.items())
    raise SpecError(str(path), 1, "", f"cannot tell what this file is (expected {expected})")
