"""The ``task:``, ``evolution:`` and ``stages:`` sections of an experiment file.

``evolution.optimiser`` chooses the search: ``ga`` (the genetic algorithm over whole genomes, the
default) or ``esp`` (Enforced Sub-Populations, the ESP robots paper: one sub-population per hidden
neuron of
every module whose generator is an ESP network; :mod:`evosub.run.esp`), set up by
``evolution.esp``.

They are frozen dataclasses read by :mod:`evosub.spec.reader`, so an unknown key or a bad value is
reported at its line. Settings that the optimiser or the task would reject (an unknown selection
scheme, a mutation parameter that does not exist, a task parameter the task does not take) are
checked here, at load time, because a typo must fail before an hour of evaluations, not after.

:func:`resolve` fills every default in — stage worlds, tasks and budgets, the default mutation
list — so the ``spec.yaml`` written into a run folder says everything the run did.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Literal

from evosub.errors import SpecValueError, bad_value, check_counts, check_seed
from evosub.evolution import make_selection
from evosub.evolution.variation import check_crossover, check_mutations
from evosub.genomes import MAX_BITS
from evosub.registry import unknown_name_hint
from evosub.worlds.engines import ENGINES, unknown_engine
from evosub.worlds.tasks import Task, TaskError, make_task, task_class, task_params


@dataclass(frozen=True)
class TaskSpec:
    """A fitness function by name (``phi``, ``collect``, …) and its parameters.

    The parameters are the task class's dataclass fields, checked here once (names, types,
    ranges: :func:`evosub.worlds.tasks.task_params`); the resolved spec lists them all.
    ``single_pole`` and ``double_pole`` bring their own world (``world: pole``).
    """

    name: str = "phi"
    params: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        try:
            task_class(self.name)
        except TaskError as exc:
            raise SpecValueError("name", str(exc)) from None
        try:
            resolved = task_params(self.name, self.params)
        except TaskError as exc:
            raise SpecValueError("params", str(exc)) from None
        object.__setattr__(self, "params", resolved)

    @property
    def world(self) -> str | None:
        """The world the task brings with it (``"pole"``), or ``None``."""
        return task_class(self.name).world

    @property
    def needs_gripper(self) -> bool:
        """Whether the task reads a gripper's ``holding`` event (the collect task)."""
        return bool(task_class(self.name).needs_gripper)

    @property
    def signals(self) -> dict[str, str]:
        """``{actuator: parameter}`` of the world actuators a controller signal drives."""
        return dict(task_class(self.name).signals)

    def build(self, life: int) -> Task:
        """The task, for an episode of ``life`` control steps."""
        return make_task(self.name, self.params, life=life)


@dataclass(frozen=True)
class GenomeSpec:
    """How an architecture's parameters become genes.

    ``links: all`` makes every ordered pair of modules an evolvable link (the
    evolution-and-learning chapter: "the pattern
    of connectivity among the modules ... [is] encoded as a binary string and evolved"); the
    architecture's own present/absent links are then only its hand-set starting point.
    ``links: architecture`` evolves only the links the architecture marks ``evolvable``.
    """

    encoding: Literal["binary", "gray", "real"] = "binary"
    bits: int = 8
    activation_range: tuple[float, float] = (-10.0, 10.0)
    generator_range: tuple[float, float] = (-1.0, 1.0)
    links: Literal["architecture", "all"] = "architecture"

    def __post_init__(self) -> None:
        if self.encoding == "real":
            object.__setattr__(self, "bits", 0)
        elif not 1 <= self.bits <= MAX_BITS:
            raise bad_value("bits", self.bits, f"an integer from 1 to {MAX_BITS}")
        for key in ("activation_range", "generator_range"):
            low, high = getattr(self, key)
            if not low < high:
                raise bad_value(key, f"[{low}, {high}]", "[low, high] with low < high")


@dataclass(frozen=True)
class ESPSpec:
    """ESP's settings; the defaults are the ESP robots paper's.

    Each ESP module's network is one member of each of its sub-populations (one per hidden
    neuron, one for the hidden bias unit), ``population`` members each. A generation asks
    ``population × trials`` networks so that every member takes part in ``trials`` of them
    (51 × 10 = 510) and is credited with their mean fitness; each network is one genome of the
    run, evaluated over ``evolution.trials`` episodes. Breeding per sub-population: the
    ``elitism`` best unchanged, ``(population − elitism − outsiders) / 2`` pairs (24 of 51) by
    normalised roulette, single-point crossover with ``crossover_prob``, each allele mutated with
    ``mutation_rate`` by ``mutation_noise`` of scale ``mutation_scale``, and ``outsiders``
    perturbed copies of the best (every allele moved by Normal(0, ``outsider_scale``)). Initial
    weights are ``±Exp(init_scale)`` (most near 0). The weight cap is not set here: it is the
    module's generator weight range (the ESP robots paper: [−1, 1]), which must be symmetric.

    The seed does not say how large a mutation is; 0.3 (Gaussian) is the ESP code's habit.
    """

    population: int = 51
    trials: int = 10
    elitism: int = 1
    crossover_prob: float = 0.75
    mutation_rate: float = 0.01
    mutation_noise: Literal["gaussian", "cauchy"] = "gaussian"
    mutation_scale: float = 0.3
    outsiders: int = 2
    outsider_scale: float = 0.05
    init_scale: float = 0.25

    def __post_init__(self) -> None:
        if self.population < 2:
            raise bad_value("population", self.population, ">= 2")
        if self.trials < 1:
            raise bad_value("trials", self.trials, ">= 1")
        for key in ("elitism", "outsiders"):
            if getattr(self, key) < 0:
                raise bad_value(key, getattr(self, key), ">= 0")
        if self.elitism + self.outsiders >= self.population:
            raise SpecValueError("outsiders", f"elitism + outsiders ({self.elitism} + "
                                 f"{self.outsiders}) leave no room for offspring (expected "
                                 f"fewer than the population, {self.population})")
        for key in ("crossover_prob", "mutation_rate"):
            if not 0.0 <= getattr(self, key) <= 1.0:
                raise bad_value(key, getattr(self, key), "a probability in [0, 1]")
        for key in ("mutation_scale", "outsider_scale", "init_scale"):
            if not getattr(self, key) > 0:
                raise bad_value(key, getattr(self, key), "> 0")


@dataclass(frozen=True)
class ValidationSpec:
    """Each generation's best re-scored on fixed episodes: ``evolution.validation``.

    After every generation the ``top`` individuals by training fitness are evaluated again on
    ``episodes`` validation episodes — the same episodes every generation, seeded apart from
    every training episode — on ``engine`` (default: the experiment's own). The run's champion
    is the best by that validation score, not by one lucky training evaluation; ``metrics.csv``
    gains the validation score of the generation's best and the transfer gap, averaged over the
    ``top``: with another ``engine`` than the training one, their score on the training engine
    minus their score on ``engine``, the same validation episodes on both — what moving a
    champion of the kinematic engine into pybullet costs; with the same engine, training
    fitness minus validation score — what luck gave them.

    ``every`` validates only every n-th generation (and a stage's last): on a slow validation
    engine the re-checks can cost more than the generation itself (64 camera rays a step in
    pybullet), and the champion is then the best of the generations checked.
    """

    top: int = 3
    episodes: int = 10
    engine: str | None = None
    every: int = 1

    def __post_init__(self) -> None:
        for key in ("top", "episodes", "every"):
            if getattr(self, key) < 1:
                raise bad_value(key, getattr(self, key), ">= 1")
        if self.engine is not None and self.engine not in ENGINES:
            raise SpecValueError("engine", unknown_engine(self.engine))


WORLD_AGGREGATIONS = ("mean", "worst", "random")


@dataclass(frozen=True)
class WorldsSpec:
    """Evaluate every individual in several worlds: ``evolution.worlds``.

    The generality paper asks whether a controller evolved in one environment is general, and
    trains one in
    eight at once (§4): each individual plays its episodes in every world of ``names`` (stock
    scene names or files, relative to the experiment file, as ``world:``) and its fitness is
    the ``mean`` over them (§4.2: evolution may sacrifice one world for the others), the
    ``worst`` (§4.3: the weakest world counts), or — ``random`` — the fitness in one world
    drawn afresh each generation for the whole population (§4.1, which the seed found never
    converges). Trials are reduced first (``evolution.aggregate``), then worlds. The
    experiment's ``world`` stays the one a replay shows; it need not be in the list.
    """

    names: tuple[str, ...]
    aggregate: Literal["mean", "worst", "random"] = "mean"

    def __post_init__(self) -> None:
        if not self.names:
            raise SpecValueError("names", "needs at least one world (expected a list of scene "
                                 "names or files)")
        seen = [n for i, n in enumerate(self.names) if n in self.names[:i]]
        if seen:
            raise SpecValueError("names", f"world {seen[0]!r} is listed twice (expected each "
                                          "once)")


@dataclass(frozen=True)
class EvolutionSpec:
    """The GA and its budget.

    ``seed`` is the run seed: episode ``(generation, individual, trial)`` is seeded with
    ``SeedSequence([seed, generation, individual, trial])``. ``batch`` bounds the episodes one
    world steps in lockstep (a pybullet client costs ~28 MB, so a pybullet world holds at most
    ``evosub.worlds.engines.ENGINE_MAX_BATCH``); it never changes a result.
    ``mutations`` defaults to a bit flip of 0.01 per bit (plus Gaussian mutation for real genes).

    ``optimiser: esp`` evolves the ESP modules' networks with :class:`ESPSpec`'s settings
    instead; ``population``, ``selection``, ``elitism``, crossover and ``mutations`` are the GA's
    and are not used then. ``target`` stops a stage as soon as a genome's fitness reaches it
    (pole balancing: the steps that count as solved); the evaluation that first reached it is
    logged and reported. ``worlds`` evaluates every individual in several worlds
    (:class:`WorldsSpec`).
    """

    population: int = 80
    generations: int = 20
    trials: int = 1
    aggregate: Literal["mean", "worst", "sum"] = "mean"
    seed: int = 0
    selection: str = "roulette"
    selection_params: dict[str, Any] = field(default_factory=dict)
    elitism: int = 1
    crossover: str | None = "single_point"
    crossover_prob: float = 0.1
    crossover_params: dict[str, Any] = field(default_factory=dict)
    mutations: tuple[dict[str, Any], ...] | None = None
    genome: GenomeSpec = field(default_factory=GenomeSpec)
    batch: int = 40
    optimiser: Literal["ga", "esp"] = "ga"
    esp: ESPSpec = field(default_factory=ESPSpec)
    target: float | None = None
    validation: ValidationSpec | None = None
    worlds: WorldsSpec | None = None

    def __post_init__(self) -> None:
        if self.optimiser == "esp" and self.genome.encoding != "real":
            raise SpecValueError("optimiser", "esp evolves real-valued weights (expected "
                                 "evolution.genome.encoding: real; it is "
                                 f"{self.genome.encoding})")
        check_counts(self, ("population", "trials", "batch"))
        check_counts(self, ("generations",), low=0)
        check_seed(self)
        if self.generations < 0:
            raise bad_value("generations", self.generations, ">= 0")
        if not 0 <= self.elitism <= self.population:
            raise bad_value("elitism", self.elitism, "in [0, population]")
        try:
            make_selection(self.selection, self.selection_params, self.population)
        except ValueError as exc:
            key = "selection" if "unknown selection" in str(exc) else "selection_params"
            raise SpecValueError(key, str(exc)) from None
        try:
            check_crossover(self.crossover, self.crossover_prob, self.crossover_params)
        except ValueError as exc:
            key = "crossover_prob" if "crossover_prob" in str(exc) else "crossover"
            raise SpecValueError(key, str(exc)) from None
        if self.mutations is not None:
            try:
                mutations = tuple(check_mutations(self.mutations))
            except ValueError as exc:
                raise SpecValueError("mutations", str(exc)) from None
            object.__setattr__(self, "mutations", mutations)

    def default_mutations(self) -> tuple[dict[str, Any], ...]:
        """What ``mutations: null`` means for this genome encoding."""
        out: list[dict[str, Any]] = [{"kind": "bit_flip", "rate": 0.01}]  # link bits are bits
        if self.genome.encoding == "real":
            out.append({"kind": "gaussian", "rate": 0.1, "sigma": 0.1})
        return tuple(out)


@dataclass(frozen=True)
class StageSpec:
    """One stage of incremental evolution (the evolution-and-learning chapter §1.5).

    ``modules`` are the modules this stage *adds* (the first stage: all its modules); earlier
    stages' genes are frozen. ``world``, ``task`` and ``generations`` default to the experiment's.
    ``start`` says how a later stage's population begins: every individual a copy of the previous
    stage's champion, or the previous stage's final population; the new genes are random.
    """

    name: str
    modules: tuple[str, ...]
    world: str | None = None
    task: TaskSpec | None = None
    generations: int | None = None
    start: Literal["champion", "population"] = "champion"

    def __post_init__(self) -> None:
        if not self.modules:
            raise SpecValueError("modules", "a stage must add at least one module (expected a "
                                            "list of module names)")
        if self.generations is not None and self.generations < 0:
            raise bad_value("generations", self.generations, ">= 0")
        if "." in self.name or "/" in self.name or not self.name:
            raise SpecValueError("name", f"got {self.name!r} (expected a plain word: stage names "
                                         "name files)")


def resolve_stages(
    name: str, world: str, task: TaskSpec, evolution: EvolutionSpec,
    stages: tuple[StageSpec, ...], modules: tuple[str, ...],
) -> tuple[StageSpec, ...]:
    """The stages with every default filled in (one stage of all modules if none are listed)."""
    if not stages:
        stages = (StageSpec(name=name, modules=modules),)
    return tuple(
        replace(
            s,
            world=s.world if s.world is not None else world,
            task=s.task if s.task is not None else task,
            generations=s.generations if s.generations is not None else evolution.generations,
        )
        for s in stages
    )


def resolve_evolution(evolution: EvolutionSpec) -> EvolutionSpec:
    """The evolution section with its default mutation list spelled out."""
    if evolution.mutations is not None:
        return evolution
    return replace(evolution, mutations=evolution.default_mutations())


def stage_problems(stages: tuple[StageSpec, ...], modules: tuple[str, ...]) -> list[tuple]:
    """``(key path, message)`` for stages that name unknown or repeated modules or stages."""
    problems: list[tuple] = []
    seen: dict[str, str] = {}
    names: list[str] = []
    for i, stage in enumerate(stages):
        if stage.name in names:
            problems.append(((i, "name"), f"two stages are named {stage.name!r}"))
        names.append(stage.name)
        for j, module in enumerate(stage.modules):
            if module not in modules:
                problems.append(((i, "modules", j),
                                 f"unknown module {module!r} "
                                 f"({unknown_name_hint(module, list(modules))})"))
            elif module in seen:
                problems.append(((i, "modules", j),
                                 f"module {module!r} is already added by stage {seen[module]!r}"))
            else:
                seen[module] = stage.name
    missing = [m for m in modules if m not in seen]
    if stages and missing and not problems:
        problems.append(((), f"no stage adds module(s) {', '.join(missing)}: every module of "
                             "the architecture must be added by one stage"))
    return problems
