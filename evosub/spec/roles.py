"""Experiments with several populations in one world: ``roles:`` and ``coevolution:``.

A *roles experiment* names one role per evolving robot of its scene (the predator and the prey
of the evolution-and-learning chapter's §1.4), each with the robot it drives, its own
architecture and its own optimiser and population; ``coevolution:`` says whom each individual
meets. Its file has no top-level ``architecture:`` (each role has one)::

    name: chase
    world: pair                      # a scene with (at least) one robot per role
    episode: {steps: 500, engine: kinematic}
    task: {name: pursuit}            # per_robot: one fitness per robot, from the same episode
    roles:
      predator: {robot: 0, architecture: {...}, evolution: {population: 100}}
      prey:     {robot: 1, architecture: {...}, evolution: {population: 100}}
    coevolution: {opponents: hall_of_fame, n: 10}
    evolution: {generations: 100, trials: 1, seed: 0, batch: 2000, population: 100, ...}

The top-level ``evolution:`` holds what the run shares — ``seed``, ``generations``, ``trials``
(tournaments per opponent), ``aggregate``, ``batch`` — and the defaults of every role's
optimiser; a role's ``evolution:`` overrides the optimiser's settings (``population``,
``selection``, ``mutations``, ``genome`` …) but not the run's. Each role is checked as an
experiment of its own (:class:`~evosub.spec.experiment.ExperimentSpec` with the role's
architecture and evolution), so every check of a plain experiment holds for it, and its
errors point at the role's keys (``roles.prey.architecture.modules[0]…``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Literal

import yaml

from evosub.errors import MAX_COUNT, KeyPath, Source, SpecError, SpecValueError, bad_value
from evosub.spec.architecture import ArchitectureSpec
from evosub.spec.evolution import EvolutionSpec, TaskSpec
from evosub.spec.experiment import EpisodeSpec, Experiment, ExperimentSpec, check_experiment
from evosub.spec.overrides import load_with_overrides
from evosub.spec.reader import compose, read_text, to_plain
from evosub.spec.smoke import SMOKE_STEPS, smoke_enabled
from evosub.worlds.scene import SceneSpec

RUN_KEYS = ("seed", "generations", "trials", "aggregate", "batch")
"""``evolution`` keys the whole run shares: a role may not set them."""
UNSUPPORTED = ("validation", "worlds", "target")
"""``evolution`` keys a roles experiment does not take (yet)."""


@dataclass(frozen=True)
class RoleSpec:
    """One evolving population: the scene robot it drives, its architecture, its optimiser."""

    robot: int
    architecture: ArchitectureSpec
    evolution: EvolutionSpec = field(default_factory=EvolutionSpec)

    def __post_init__(self) -> None:
        if self.robot < 0:
            raise bad_value("robot", self.robot, "an index >= 0 into the scene's robots")


@dataclass(frozen=True)
class CoevolutionSpec:
    """Who meets whom (docs/coevolution.md).

    ``hall_of_fame``: every individual meets the champions of the other population's last
    ``n`` generations (§1.4: "the best competitors of the ten previous generations");
    ``sample``: ``n`` members of the other population's current generation; ``all``: all of
    it. Each meeting is played ``evolution.trials`` times; an individual's fitness is the mean
    over its tournaments.
    """

    opponents: Literal["hall_of_fame", "sample", "all"] = "hall_of_fame"
    n: int = 10

    def __post_init__(self) -> None:
        if not 1 <= self.n <= MAX_COUNT:
            raise bad_value("n", self.n, f"an integer from 1 to {MAX_COUNT}")


@dataclass(frozen=True)
class RolesExperimentSpec:
    """A roles experiment file (see the module docstring)."""

    name: str
    world: str
    roles: dict[str, RoleSpec]
    coevolution: CoevolutionSpec = field(default_factory=CoevolutionSpec)
    episode: EpisodeSpec = field(default_factory=EpisodeSpec)
    description: str = ""
    task: TaskSpec = field(default_factory=TaskSpec)
    evolution: EvolutionSpec = field(default_factory=EvolutionSpec)


@dataclass(frozen=True)
class RoleSource(Source):
    """The file's source seen from one role: ``architecture…`` and the ``evolution`` keys the
    role sets are that role's (``roles.NAME.…``); the rest are the file's own."""

    role: str = ""

    def full(self, path: KeyPath) -> KeyPath:
        prefix: KeyPath = ("roles", self.role)
        if path[:1] == ("architecture",) or (*prefix, *path[:2]) in self.lines:
            return (*prefix, *path)
        return path

    def line(self, path: KeyPath) -> int:
        return super().line(self.full(path))

    def error(self, path: KeyPath, message: str) -> SpecError:
        return SpecError(self.file, self.line(path), self.full(path), message)


@dataclass(frozen=True)
class RolesExperiment:
    """A loaded roles experiment: the spec, and each role checked as an experiment of its own.

    Attributes:
        spec: The spec with every role's evolution resolved (the top level's defaults filled
            in, the run's keys copied) — what a run folder's ``spec.yaml`` records.
        source: Where it was read.
        path: The file.
        world: The scene every meeting is played in.
        roles: ``{role: Experiment}`` in file order; each has the role's architecture and
            evolution and the shared world, episode and task.
    """

    spec: RolesExperimentSpec
    source: Source
    path: Path
    world: SceneSpec
    roles: dict[str, Experiment]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.roles)

    def robot(self, role: str) -> int:
        return self.spec.roles[role].robot


def declares_roles(path: str | Path) -> bool:
    """Whether the YAML file at ``path`` is a roles experiment (has a top-level ``roles:``)."""
    node = compose(read_text(path), str(path))
    return isinstance(node, yaml.MappingNode) and any(k.value == "roles" for k, _ in node.value)


def load_roles_experiment(path: str | Path, sets: list[str] | None = None) -> RolesExperiment:
    """Read (with ``--set`` assignments applied) and check a roles experiment."""
    path = Path(path)
    spec, source = load_with_overrides(RolesExperimentSpec, path, list(sets or []))
    return check_roles_experiment(spec, source, path)


def check_roles_experiment(spec: RolesExperimentSpec, source: Source,
                           path: Path) -> RolesExperiment:
    """Every check of a roles experiment, in one pass, before anything runs."""
    spec = _smoke(spec)
    if len(spec.roles) < 2:
        raise source.error(("roles",), f"got {len(spec.roles)} role(s) (expected at least two "
                                       "populations to co-evolve)")
    for key in UNSUPPORTED:
        if getattr(spec.evolution, key) is not None:
            raise source.error(("evolution", key), "not taken by a roles experiment (expected "
                               "it only in an experiment with one architecture)")
    roles: dict[str, Experiment] = {}
    resolved: dict[str, RoleSpec] = {}
    robots: dict[int, str] = {}
    for name, role in spec.roles.items():
        where: KeyPath = ("roles", name)
        if not name or not name.replace("_", "").isalnum():
            raise source.error(where, f"role names are plain words (letters, digits, _), got "
                               f"{name!r}")
        evolution = _role_evolution(spec.evolution, role.evolution, source, name)
        single = ExperimentSpec(name=name, world=spec.world,
                                architecture=role.architecture, episode=spec.episode,
                                description=spec.description, task=spec.task,
                                evolution=evolution)
        experiment = check_experiment(single, RoleSource(source.file, source.lines, name), path)
        world = experiment.world
        if not isinstance(world, SceneSpec):
            raise source.error(("task", "name"), f"task {spec.task.name!r} brings its own "
                               "world; a roles experiment needs a scene with one robot per role")
        if role.robot >= len(world.robots):
            raise source.error((*where, "robot"), f"got {role.robot} (expected a robot of scene "
                               f"{spec.world!r}: 0 to {len(world.robots) - 1})")
        if role.robot in robots:
            raise source.error((*where, "robot"), f"robot {role.robot} is already role "
                               f"{robots[role.robot]!r}'s (expected one robot per role)")
        robots[role.robot] = name
        roles[name] = experiment
        resolved[name] = replace(role, evolution=experiment.spec.evolution)
    _check_coevolution(spec, source)
    spec = replace(spec, roles=resolved)
    first = next(iter(roles.values()))
    world = first.world
    assert isinstance(world, SceneSpec)
    return RolesExperiment(spec, source, path, world, roles)


def _smoke(spec: RolesExperimentSpec) -> RolesExperimentSpec:
    """The smoke-test budget (:mod:`evosub.spec.smoke`): one generation of short episodes."""
    if not smoke_enabled():
        return spec
    return replace(spec, episode=replace(spec.episode, steps=min(spec.episode.steps, SMOKE_STEPS)),
                   evolution=replace(spec.evolution,
                                     generations=min(spec.evolution.generations, 1)))


def _role_evolution(top: EvolutionSpec, own: EvolutionSpec, source: Source,
                    role: str) -> EvolutionSpec:
    """The role's evolution: the top level's, with the keys the role's file section sets."""
    given = [f.name for f in fields(EvolutionSpec)
             if ("roles", role, "evolution", f.name) in source.lines]
    for key in given:
        if key in RUN_KEYS:
            raise source.error(("roles", role, "evolution", key), "is the run's, shared by every "
                               "role (expected it in the top-level evolution: section)")
        if key in UNSUPPORTED and getattr(own, key) is not None:
            raise source.error(("roles", role, "evolution", key), "not taken by a roles "
                               "experiment")
    try:
        return replace(top, **{k: getattr(own, k) for k in given})
    except SpecValueError as exc:
        key = exc.field_name
        path: KeyPath = ("roles", role, "evolution", key) if key in given else ("evolution", key)
        raise source.error(path, str(exc)) from None


def _check_coevolution(spec: RolesExperimentSpec, source: Source) -> None:
    co = spec.coevolution
    if co.opponents == "all" and len(spec.roles) != 2:
        raise source.error(("coevolution", "opponents"), "all pits every pair of two "
                           f"populations; got {len(spec.roles)} roles (expected hall_of_fame "
                           "or sample)")
    if co.opponents == "sample":
        for name, role in spec.roles.items():
            size = role.evolution.population if ("roles", name, "evolution", "population") in \
                source.lines else spec.evolution.population
            if co.n > size:
                raise source.error(("coevolution", "n"), f"got {co.n} (expected at most role "
                                   f"{name!r}'s population, {size}, to sample without "
                                   "replacement)")



def dump_roles(spec: RolesExperimentSpec) -> str:
    """The resolved spec as YAML for a run folder's ``spec.yaml``: every default filled in,
    each role's evolution without the run's keys (they are the top level's), so that the file
    loads back as the same experiment."""
    plain = to_plain(spec)
    for role in plain["roles"].values():
        for key in (*RUN_KEYS, *UNSUPPORTED):
            role["evolution"].pop(key, None)
    return yaml.safe_dump(plain, sort_keys=False, default_flow_style=None)
