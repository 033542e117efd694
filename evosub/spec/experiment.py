"""Experiment files: a world, an architecture, and how its episodes run.

One YAML file per experiment (``experiments/*.yaml``). This module reads the
parts every command needs — the world, the architecture, the episode — and
resolves the world relative to the file. Evolution adds the ``task:``,
``evolution:`` and ``stages:`` sections (:mod:`evosub.spec.evolution`); a loaded
experiment has them resolved, every default filled in, and each stage's world
loaded and checked.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import yaml

from evosub.arbitration import Controller
from evosub.errors import Source, SpecError, SpecValueError, bad_value, check_counts, check_seed
from evosub.spec.architecture import ArchitectureSpec, build_controller, check_architecture
from evosub.spec.evolution import (
    EvolutionSpec,
    StageSpec,
    TaskSpec,
    resolve_evolution,
    resolve_stages,
    stage_problems,
)
from evosub.spec.reader import compose, load, read_text
from evosub.spec.scenes import load_scene, scene_path
from evosub.spec.smoke import smoke_budget
from evosub.spec.stock import find, stock_names
from evosub.worlds.engines import (
    DEFAULT_ENGINE,
    ENGINES,
    WorldSpec,
    interface,
    make_world,
    unknown_engine,
)
from evosub.worlds.episode import PoisonSchedule, RewardSchedule, TrialPlan, single_trial
from evosub.worlds.protocol import World
from evosub.worlds.scene import SceneSpec, check_scene
from evosub.worlds.tasks import TASKS


@dataclass(frozen=True)
class EpisodeSpec:
    """How long an episode lasts, how it is timed, and what trials it is made of.

    ``control_dt`` (if given) replaces the scene's: the evolution-and-learning chapter runs its
    Khepera
    at one action every few hundred milliseconds, the scenes at 10 Hz.

    The CTRNN paper's episodes (:mod:`evosub.worlds.episode`): ``epochs`` independent epochs
    (every state re-initialised; each its own batch entry) of ``trials`` trials
    of ``steps`` control steps each — or ``trial_steps``, one length per trial
    (the T-maze's ``[360, 180, 180, 180, 180]``) — with the robot re-placed
    between trials and the controller's ``reset_on: epoch`` state kept, and
    ``reward`` / ``poison`` schedules switching the world's zones.

    ``engine`` picks the implementation of the World protocol that steps the scene
    (:data:`evosub.worlds.engines.ENGINES`).
    """

    steps: int = 600
    control_dt: float | None = None
    seed: int = 0
    epochs: int = 1
    trials: int = 1
    trial_steps: tuple[int, ...] | None = None
    reward: RewardSchedule | None = None
    poison: PoisonSchedule | None = None
    engine: str = DEFAULT_ENGINE

    def __post_init__(self) -> None:
        if self.engine not in ENGINES:
            raise SpecValueError("engine", unknown_engine(self.engine))
        check_counts(self, ("steps", "epochs", "trials"))
        if self.control_dt is not None and not self.control_dt > 0:
            raise bad_value("control_dt", self.control_dt, "> 0")
        check_seed(self)
        if self.trial_steps is not None:
            if len(self.trial_steps) != self.trials:
                raise SpecValueError("trial_steps", f"got {len(self.trial_steps)} lengths "
                                     f"(expected one per trial: {self.trials})")
            if min(self.trial_steps) < 1:
                raise bad_value("trial_steps", list(self.trial_steps), "every length >= 1 step")
        if self.poison is not None:
            if self.reward is None:
                raise SpecValueError("poison", "a poison schedule follows a reward schedule "
                                     "(expected episode.reward too)")
            if len(self.poison.zones) != len(self.reward.zones):
                raise SpecValueError("poison", f"got {len(self.poison.zones)} zones (expected one "
                                     f"per reward zone: {len(self.reward.zones)})")

    def plan(self) -> TrialPlan:
        """The trials every epoch plays."""
        lengths = self.trial_steps if self.trial_steps is not None else (self.steps,) * self.trials
        return TrialPlan(tuple(lengths), self.epochs, self.reward, self.poison)


@dataclass(frozen=True)
class ExperimentSpec:
    """An experiment file (the sections every command reads)."""

    name: str
    world: str
    architecture: ArchitectureSpec
    episode: EpisodeSpec = field(default_factory=EpisodeSpec)
    description: str = ""
    task: TaskSpec = field(default_factory=TaskSpec)
    evolution: EvolutionSpec = field(default_factory=EvolutionSpec)
    stages: tuple[StageSpec, ...] = ()

    def resolved(self) -> ExperimentSpec:
        """Every default filled in: the stages (one of all modules if none are listed), their
        worlds, tasks and budgets, and the mutation list."""
        stages = resolve_stages(
            self.name, self.world, self.task, self.evolution, self.stages, self.architecture.names
        )
        return replace(self, stages=stages, evolution=resolve_evolution(self.evolution))


@dataclass(frozen=True)
class Experiment:
    """A loaded experiment: the spec, where it came from, and the world of each stage.

    Attributes:
        spec: The resolved spec (every default filled in).
        source: Where it was read, for error messages.
        world: The first stage's world: a scene (retimed by ``episode.control_dt``) or the
            configuration of the world a task brings (the cart-pole).
        path: The experiment file.
        stage_worlds: Each stage's world, in stage order.
        worlds: The worlds every individual is evaluated in (``evolution.worlds``), in the
            listed order; empty without it (each stage trains in its own world).
    """

    spec: ExperimentSpec
    source: Source
    world: WorldSpec
    path: Path
    stage_worlds: tuple[WorldSpec, ...] = ()
    worlds: tuple[WorldSpec, ...] = ()

    def stage(self, name: str) -> int:
        """The index of the stage called ``name``."""
        names = [s.name for s in self.spec.stages]
        if name not in names:
            raise self.source.error(
                ("stages",), f"unknown stage {name!r} (expected one of: {', '.join(names)})"
            )
        return names.index(name)

    def plan(self, stage: int = 0) -> TrialPlan:
        """The trials every epoch of ``stage`` plays: the task's own length if it sets one."""
        task = self.spec.stages[stage].task or self.spec.task
        steps = task.build(life=1).episode_steps()
        return self.spec.episode.plan() if steps is None else single_trial(steps)

    def make_world(self, batch: int = 1, engine: str | None = None) -> World:
        """``batch`` copies of :attr:`world` on ``engine`` (default: the experiment's).

        Raises:
            SpecError: ``engine`` is not a registered engine (it came from the command line).
        """
        engine = engine or self.spec.episode.engine
        if engine not in ENGINES:
            raise SpecError("--engine", 0, "", unknown_engine(engine))
        return make_world(self.world, batch, engine)

    def make_controller(self) -> Controller:
        """The whole architecture, built for the body of :attr:`world` (none is opened)."""
        channels, actuators = body(self.world, self.spec.task)
        return build_controller(
            self.spec.architecture, channels, actuators, self.source, ("architecture",)
        )


def body(world: WorldSpec, task: TaskSpec) -> tuple[dict[str, int], tuple[str, ...]]:
    """The sensors and arbitrated actuators a controller has in ``world`` under ``task``.

    The world's actuators, less those the task drives from a controller signal (the cart's
    ``force``): those are not resources modules compete for.
    """
    channels, actuators = interface(world)
    driven = task.signals
    return channels, tuple(a for a in actuators if a not in driven)


def stock_experiments() -> list[str]:
    """The names of the experiments shipped in ``experiments/`` (not the study files there,
    which name an ``experiment`` instead of having an ``architecture``)."""
    out = []
    for name in stock_names("experiment"):
        path = find("experiment", name)
        node = compose(read_text(path), str(path))
        keys = {k.value for k, _ in node.value} if isinstance(node, yaml.MappingNode) else set()
        if "architecture" in keys or "experiment" not in keys:
            out.append(name)
    return out


def experiment_path(name_or_path: str | Path) -> Path:
    """A stock experiment by name, or the given file."""
    return find("experiment", name_or_path)


def _task_worlds() -> dict[str, list[str]]:
    """World names that tasks bring, and the tasks that bring each."""
    out: dict[str, list[str]] = {}
    for name in TASKS:
        world = TASKS.resolve(name).world
        if world is not None:
            out.setdefault(world, []).append(name)
    return out


def resolve_world(
    spec: ExperimentSpec, base: Path, source: Source, ref: str | None = None,
    key: tuple = ("world",), task: TaskSpec | None = None,
) -> WorldSpec:
    """The world of the experiment (or of a stage: ``ref``, written at ``key``, with ``task``).

    A task that brings its own world (the cart-pole's) gets it, configured by its parameters;
    otherwise the world is a scene — a stock name or a path relative to the file — retimed by
    ``episode.control_dt``.
    """
    ref = spec.world if ref is None else ref
    task = spec.task if task is None else task
    if task.world is not None:
        if ref != task.world:
            raise source.error(key, f"task {task.name} brings its own world: set "
                               f"{key[-1]}: {task.world} (got {ref!r}; expected that world)")
        return task.build(life=1).world_config()
    brought = _task_worlds()
    if ref in brought:
        raise source.error(key, f"world {ref!r} comes with the task(s) {', '.join(brought[ref])}, "
                           f"not with task {task.name!r} (expected a scene here)")
    candidate = base / ref if ref.endswith((".yaml", ".yml")) else None
    try:
        scene, models, scene_source = load_scene(
            candidate if candidate is not None and candidate.exists() else scene_path(ref)
        )
    except SpecError as exc:
        if exc.file == ref:  # the name itself was wrong: point at the key
            raise source.error(key, exc.message) from None
        raise
    if task.needs_gripper and not any(robot.gripper is not None for robot in scene.robots):
        # found by the fuzz sweep: a stage without its own task ran the file's collect task in
        # the recharge world, and every evaluation failed on the missing ``holding`` event
        raise source.error(key, f"task {task.name!r} scores objects grasped and released, and "
                           f"world {ref!r} has no robot with a gripper (expected a scene whose "
                           "robot has `gripper:`, such as collect, or a task of its own here)")
    if spec.episode.control_dt is not None:
        try:
            scene = replace(scene, control_dt=spec.episode.control_dt)
        except SpecValueError as exc:
            raise source.error(("episode", "control_dt"), str(exc)) from None
        check_scene(scene, models, scene_source)
    return scene


def load_experiment(name_or_path: str | Path) -> Experiment:
    """Read and check an experiment; build nothing yet."""
    path = experiment_path(name_or_path)
    spec, source = load(ExperimentSpec, path)
    return check_experiment(spec, source, path)


def check_experiment(spec: ExperimentSpec, source: Source, path: Path) -> Experiment:
    """Resolve and check a parsed experiment: its architecture, the world of every stage, and
    what the optimiser needs — every check a run needs, before anything is evaluated.

    Under ``EVOSUB_SMOKE`` the budget is first cut to a smoke test's (:mod:`evosub.spec.smoke`)."""
    spec = smoke_budget(spec)
    check_architecture(spec.architecture, source, ("architecture",))
    for key, message in stage_problems(spec.stages, spec.architecture.names):
        raise source.error(("stages", *key), message)
    world = resolve_world(spec, path.parent, source)
    spec = spec.resolved()
    worlds = tuple(
        world if stage.world == spec.world and stage.task == spec.task
        else resolve_world(spec, path.parent, source, stage.world, ("stages", i, "world"),
                           stage.task)
        for i, stage in enumerate(spec.stages)
    )
    training = _training_worlds(spec, path.parent, source, world)
    _check_zones(spec.episode, worlds + training, source)
    return Experiment(spec, source, world, path, worlds, training)


def _training_worlds(
    spec: ExperimentSpec, base: Path, source: Source, world: WorldSpec
) -> tuple[WorldSpec, ...]:
    """The worlds of ``evolution.worlds``, each loaded and checked to give the controller the
    body the experiment's world gives it (the same channels and actuators)."""
    if spec.evolution.worlds is None:
        return ()
    for i, stage in enumerate(spec.stages):
        if stage.world != spec.world:
            raise source.error(("stages", i, "world"), "a stage cannot have its own world when "
                               "evolution.worlds lists the worlds every stage is evaluated in "
                               "(expected no world: here)")
    out = []
    want = interface(world)
    for i, name in enumerate(spec.evolution.worlds.names):
        key = ("evolution", "worlds", "names", i)
        scene = resolve_world(spec, base, source, name, key)
        if interface(scene) != want:
            raise source.error(key, f"world {name!r} gives the robot other channels or "
                               f"actuators than world {spec.world!r} (expected the same robot "
                               "in every world)")
        out.append(scene)
    return tuple(out)


def _check_zones(episode: EpisodeSpec, worlds: tuple[WorldSpec, ...], source: Source) -> None:
    """Every zone the episode's schedules switch exists in every stage's world."""
    for key, schedule in (("reward", episode.reward), ("poison", episode.poison)):
        if schedule is None:
            continue
        for world in worlds:
            known = {z.name for z in world.zones} if isinstance(world, SceneSpec) else set()
            for name in schedule.zones:
                if name not in known:
                    raise source.error(("episode", key, "zones"), (
                        f"world {getattr(world, 'name', 'pole')!r} has no zone {name!r} "
                        f"(expected one of its zones: {', '.join(sorted(known)) or 'none'})"))
