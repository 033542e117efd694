"""Fleet experiments: eight ESP robots, each a role with its own ESP, in one fleet world.

The ESP robots paper (docs/references.md) trains eight robots at once in one map, each driven by
its own 26-6-10 network whose hidden neurons evolve in seven sub-populations of 51 (ESP). A
fleet experiment file declares that: the fleet world (``fleet:``, a file of ``worlds/fleets/``
by name or a path), the scenario's task, the trial length, one role per robot and the ESP
settings every role shares::

    name: esp_fleet_avoid
    fleet: office_avoid                 # worlds/fleets/office_avoid.yaml
    task: {name: fleet_avoid}           # per robot: one fitness per robot and trial
    episode: {steps: 7500, seed: 0}     # a trial: 7,500 control steps
    roles:                              # each robot its own population
      robot_1: {robot: 0}               # outsiders: own (perturbed copies of its best) or
      robot_2: {robot: 1, outsiders: team}  # team (the best of a teammate's population)
    esp: {population: 51, trials: 10}   # ESPSpec: the paper's defaults
    network: {hidden: 6}
    evolution: {generations: 200, seed: 0, batch: 510}
    continue_from: runs/esp_fleet_avoid # optional: trained robots go on learning here

It is its own kind of file (recognised by its top-level ``fleet:``), not a ``roles:``
co-evolution experiment: the robots do not meet a hall of fame of other populations; all eight
populations are evaluated together, network ``j`` of every robot in shared trial ``j`` (the
paper's "while one robot's chromosomes were being tested, seven other robots ... were also
being tested at the same time, in the same environment").
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Literal

import yaml

from evosub.behaviours.gen_esp import ESPGenerator
from evosub.errors import MAX_COUNT, Source, bad_value, check_seed
from evosub.spec.evolution import ESPSpec, TaskSpec
from evosub.spec.fleets import load_fleet
from evosub.spec.footprint import check_memory
from evosub.spec.overrides import load_with_overrides
from evosub.spec.reader import compose, read_text, to_plain
from evosub.spec.smoke import SMOKE_STEPS, smoke_enabled
from evosub.worlds.engines import FLEET_ENGINES, world_batch
from evosub.worlds.fleet import ACTUATORS, CHANNELS, FleetScene

FLEETS = Path(str(resources.files("evosub.worlds.fleets")))
"""The stock fleet worlds (``fleet: NAME`` is ``worlds/fleets/NAME.yaml``)."""


@dataclass(frozen=True)
class FleetRoleSpec:
    """One robot's population: the scene robot it drives and where its outsiders come from."""

    robot: int
    outsiders: Literal["own", "team"] = "own"

    def __post_init__(self) -> None:
        if self.robot < 0:
            raise bad_value("robot", self.robot, "an index >= 0 into the fleet's robots")


@dataclass(frozen=True)
class FleetNetworkSpec:
    """The network every robot has: the paper's 26 inputs and 10 outputs are the world's
    channels; ``hidden`` neurons (6) sum their inputs (``linear``, the paper's) or squash them."""

    hidden: int = 6
    hidden_activation: Literal["linear", "tanh", "sigmoid"] = "linear"

    def __post_init__(self) -> None:
        if not 1 <= self.hidden <= 64:
            raise bad_value("hidden", self.hidden, "an integer from 1 to 64")


@dataclass(frozen=True)
class FleetEpisodeSpec:
    """A trial: ``steps`` control steps (the paper: 7,500), seeds from ``seed``, on ``engine``
    (``kinematic`` to evolve in; ``pybullet`` to check what it evolved: docs/fleet.md)."""

    steps: int = 7500
    seed: int = 0
    engine: str = "kinematic"

    def __post_init__(self) -> None:
        if not 1 <= self.steps <= 10**6:
            raise bad_value("steps", self.steps, "an integer from 1 to 1000000")
        check_seed(self)
        if self.engine not in FLEET_ENGINES:
            raise bad_value("engine", self.engine, " or ".join(sorted(FLEET_ENGINES)))


@dataclass(frozen=True)
class FleetEvolutionSpec:
    """The run: ``generations``, its ``seed``, trials simulated at once (``batch``)."""

    generations: int = 200
    seed: int = 0
    batch: int = 510

    def __post_init__(self) -> None:
        for key in ("generations", "batch"):
            if not 1 <= getattr(self, key) <= MAX_COUNT:
                raise bad_value(key, getattr(self, key), f"an integer from 1 to {MAX_COUNT}")
        check_seed(self)


@dataclass(frozen=True)
class FleetExperimentSpec:
    """A fleet experiment file (see the module docstring)."""

    name: str
    fleet: str
    roles: dict[str, FleetRoleSpec]
    task: TaskSpec = field(default_factory=lambda: TaskSpec(name="fleet_avoid"))
    episode: FleetEpisodeSpec = field(default_factory=FleetEpisodeSpec)
    network: FleetNetworkSpec = field(default_factory=FleetNetworkSpec)
    esp: ESPSpec = field(default_factory=ESPSpec)
    evolution: FleetEvolutionSpec = field(default_factory=FleetEvolutionSpec)
    continue_from: str | None = None
    description: str = ""


@dataclass(frozen=True)
class FleetExperiment:
    """A checked fleet experiment.

    Attributes:
        spec: As read (with ``--set`` assignments and the smoke budget applied).
        source: Where it was read.
        path: The file.
        scene: The fleet world.
        robots: Per role, in file order, its robot's index in the scene.
        partners: Per role, the roles whose populations give it outsiders (its teammates, in
            scene order; empty: its own best).
    """

    spec: FleetExperimentSpec
    source: Source
    path: Path
    scene: FleetScene
    robots: tuple[int, ...]
    partners: tuple[tuple[int, ...], ...]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.spec.roles)


def declares_fleet(path: str | Path) -> bool:
    """Whether the YAML file at ``path`` is a fleet experiment (a top-level ``fleet:``)."""
    node = compose(read_text(path), str(path))
    return isinstance(node, yaml.MappingNode) and any(k.value == "fleet" for k, _ in node.value)


def fleet_path(ref: str, base: Path) -> Path:
    """A fleet world reference: a path (relative to ``base``) or a stock name."""
    if ref.endswith((".yaml", ".yml")):
        return (base / ref).resolve()
    return FLEETS / f"{ref}.yaml"


def load_fleet_experiment(path: str | Path, sets: list[str] | None = None) -> FleetExperiment:
    """Read (with ``--set`` assignments) and check a fleet experiment."""
    path = Path(path)
    spec, source = load_with_overrides(FleetExperimentSpec, path, list(sets or []))
    return check_fleet_experiment(spec, source, path)


SENSORS = tuple(c for c in CHANNELS if c != "memory")
"""The network's inputs before its memory: the world's channels in the paper's order."""


def network(experiment: FleetExperiment | FleetExperimentSpec) -> ESPGenerator:
    """The generator every robot's network is: 24 sensor inputs + 2 memory, ``hidden`` neurons,
    5 steering + 3 throttle units and 2 memory outputs."""
    spec = experiment.spec if isinstance(experiment, FleetExperiment) else experiment
    heads = [{"name": "steer", "choices": list(range(ACTUATORS["steering"]))},
             {"name": "speed", "choices": list(range(ACTUATORS["throttle"]))}]
    return ESPGenerator(inputs=SENSORS, n_hidden=spec.network.hidden, heads=heads,
                        n_memory=ACTUATORS["memory"],
                        hidden_activation=spec.network.hidden_activation, wheels=None,
                        channel_widths=dict(CHANNELS))


def check_fleet_experiment(spec: FleetExperimentSpec, source: Source,
                           path: Path) -> FleetExperiment:
    """Every check before anything runs, each at its key's line."""
    if smoke_enabled():
        spec = replace(spec, episode=replace(spec.episode, steps=min(spec.episode.steps,
                                                                     SMOKE_STEPS)),
                       evolution=replace(spec.evolution,
                                         generations=min(spec.evolution.generations, 1)))
    world = fleet_path(spec.fleet, path.parent)
    if not world.is_file():
        stock = sorted(p.stem for p in FLEETS.glob("*.yaml"))
        raise source.error(("fleet",), f"no fleet world {spec.fleet!r} (expected a file, or one "
                           f"of the stock fleet worlds: {', '.join(stock)})")
    scene, _ = load_fleet(world)
    if not spec.roles:
        raise source.error(("roles",), "expected one role per robot of the fleet world")
    if not spec.task.name.startswith("fleet"):
        raise source.error(("task", "name"), f"task {spec.task.name!r} does not score a fleet "
                           "(expected fleet or one of the fleet_... tasks)")
    n = len(scene.robots)
    robots: dict[int, str] = {}
    for name, role in spec.roles.items():
        if not name or not name.replace("_", "").isalnum():
            raise source.error(("roles", name), f"role names are plain words (letters, digits, "
                               f"_), got {name!r}")
        if role.robot >= n:
            raise source.error(("roles", name, "robot"), f"got {role.robot} (expected a robot of "
                               f"fleet {spec.fleet!r}: 0 to {n - 1})")
        if role.robot in robots:
            raise source.error(("roles", name, "robot"), f"robot {role.robot} is already role "
                               f"{robots[role.robot]!r}'s (expected one robot per role)")
        robots[role.robot] = name
    if len(robots) != n:
        missing = sorted(set(range(n)) - set(robots))
        raise source.error(("roles",), f"robots {missing} have no role (expected one role per "
                           f"robot of fleet {spec.fleet!r}: all {n} move in every trial)")
    order = [spec.roles[name].robot for name in spec.roles]
    teams = [scene.robots[r][0] for r in order]
    partners = []
    for i, (name, role) in enumerate(spec.roles.items()):
        mates = tuple(j for j, t in enumerate(teams) if t == teams[i] and j != i)
        if role.outsiders == "team" and not mates:
            raise source.error(("roles", name, "outsiders"), f"robot {role.robot} has no "
                               "teammate (expected own)")
        partners.append(mates if role.outsiders == "team" else ())
    # Every robot's ESP holds its sub-populations, the networks a generation asks and a batch
    # of trials: sized here, before any exists (evosub.spec.footprint).
    batch = min(world_batch(spec.episode.engine, spec.evolution.batch),
                spec.esp.population * spec.esp.trials)
    check_memory(source, network(spec).n_params, spec.esp.population, spec.esp.trials, batch,
                 (("esp", "population"), ("evolution", "batch")), copies=n)
    return FleetExperiment(spec, source, path, scene, tuple(order), tuple(partners))


def check_continue(experiment: FleetExperiment) -> Path | None:
    """``continue_from`` (relative to the working directory, as ``--out``) is a fleet run folder
    with checkpoints and the same roles, network and population size: checked when a run starts,
    not by ``validate`` (the trained run need not exist yet)."""
    spec, source = experiment.spec, experiment.source
    if spec.continue_from is None:
        return None
    folder = Path(spec.continue_from).resolve()
    run_spec = folder / "spec.yaml"
    if not run_spec.is_file() or not declares_fleet(run_spec):
        raise source.error(("continue_from",), f"{folder} is not a fleet run folder (expected "
                           "the folder of a finished fleet run, with its spec.yaml)")
    if not (folder / "checkpoints").is_dir():
        raise source.error(("continue_from",), f"{folder} has no checkpoints (expected the "
                           "run's checkpoints/: the trained populations)")
    old, _ = load_with_overrides(FleetExperimentSpec, run_spec, [])
    if list(old.roles) != list(spec.roles) or old.network != spec.network or \
            old.esp.population != spec.esp.population:
        raise source.error(("continue_from",), f"{folder} trained other robots (expected the "
                           "same roles, network and population size)")
    return folder


def dump_fleet_experiment(spec: FleetExperimentSpec) -> str:
    """The resolved spec as YAML (every default filled in) for a run folder's ``spec.yaml``."""
    return yaml.safe_dump(to_plain(spec), sort_keys=False, default_flow_style=None)
