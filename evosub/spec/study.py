"""Study files: one experiment trained in each of several worlds and in all of them at once.

The generality paper asks whether an evolved controller is general: it evolves one controller in
each of
eight environments, tests each in all eight (its Table 3), and then evolves controllers in all
eight at once, by the mean fitness and by the worst (§4). A study file says which experiment,
which worlds, and which of those runs; ``evosub study FILE --out DIR`` runs them
(:mod:`evosub.commands.study`)::

    name: coverage_study
    experiment: coverage.yaml        # relative to this file, or a stock experiment's name
    worlds: [coverage_a, coverage_b] # scene names or files (relative to this file)
    labels: [a, b]                   # short names for tables and run folders (default: worlds)
    single: true                     # one run trained in each world alone
    combined: [mean, worst]          # runs trained in all worlds (evolution.worlds.aggregate)
    rounds: 5                        # advance every run in this many steps of the budget
    test_engines: [kinematic, pybullet]  # every champion is tested in every world on these
    sets: []                         # --set assignments for every run (evolution.population=10)
    held_out: 0                      # also test on this many generated layouts (spec/layouts.py)
    held_out_seed: 0

The key ``experiment`` tells a study file from an experiment file (which has
``architecture``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from evosub.errors import Source, SpecError, SpecValueError, bad_value
from evosub.spec.experiment import Experiment, resolve_world
from evosub.spec.reader import load
from evosub.worlds.engines import ENGINES, unknown_engine
from evosub.worlds.scene import SceneSpec


@dataclass(frozen=True)
class StudySpec:
    """A study file (see the module doc).

    ``rounds`` splits the runs' budget: in round ``k`` every run is evolved (or resumed) up to
    ``k / rounds`` of its generations, so a study stopped early — by a deadline or Ctrl-C —
    has every run equally far, and its table is written after every round.
    """

    name: str
    experiment: str
    worlds: tuple[str, ...]
    labels: tuple[str, ...] | None = None
    single: bool = True
    combined: tuple[Literal["mean", "worst", "random"], ...] = ("mean", "worst")
    rounds: int = 1
    test_engines: tuple[str, ...] = ("kinematic",)
    sets: tuple[str, ...] = ()
    held_out: int = 0
    held_out_seed: int = 0
    description: str = ""

    def __post_init__(self) -> None:
        if not self.worlds:
            raise SpecValueError("worlds", "needs at least one world (expected a list of scene "
                                 "names or files)")
        if len(set(self.worlds)) != len(self.worlds):
            raise SpecValueError("worlds", "a world is listed twice (expected each once)")
        if self.labels is not None:
            if len(self.labels) != len(self.worlds):
                raise SpecValueError("labels", f"got {len(self.labels)} labels (expected one label "
                                     f"per world: {len(self.worlds)})")
            bad = [x for x in self.labels if not x or "/" in x or x.startswith(".")]
            if bad or len(set(self.labels)) != len(self.labels):
                raise SpecValueError("labels", "got an empty, repeated or path-like label "
                                     "(expected labels that are distinct plain words: they "
                                     "name run folders)")
        taken = set(self.world_labels) & set(self.combined)
        if taken:
            raise SpecValueError("labels", f"label {sorted(taken)[0]!r} is also a combined "
                                 "run's name (expected names apart from the combined runs')")
        if len(set(self.combined)) != len(self.combined):
            raise SpecValueError("combined", "a combined run is listed twice (expected each "
                                             "once)")
        if not self.single and not self.combined:
            raise SpecValueError("combined", "a study with single: false needs combined runs "
                                             "(expected at least one)")
        if self.rounds < 1:
            raise bad_value("rounds", self.rounds, "an integer >= 1")
        if self.held_out < 0:
            raise bad_value("held_out", self.held_out, "an integer >= 0")
        if not self.test_engines:
            raise SpecValueError("test_engines", "needs at least one engine (expected a list "
                                 "of engine names)")
        for engine in self.test_engines:
            if engine not in ENGINES:
                raise SpecValueError("test_engines", unknown_engine(engine))

    @property
    def world_labels(self) -> tuple[str, ...]:
        """The label of each world (the world names without them)."""
        if self.labels is not None:
            return self.labels
        return tuple(Path(w).stem for w in self.worlds)

    def runs(self) -> list[tuple[str, tuple[str, ...], str]]:
        """``(label, worlds, aggregate)`` of each run, in the order they are run: each world
        alone (aggregate ``single``), then the combined runs."""
        out: list[tuple[str, tuple[str, ...], str]] = []
        if self.single:
            out += [(label, (w,), "single") for label, w in zip(self.world_labels, self.worlds)]
        out += [(how, self.worlds, how) for how in self.combined]
        return out


@dataclass(frozen=True)
class Study:
    """A loaded study: the spec, where it came from, and the file."""

    spec: StudySpec
    source: Source
    path: Path

    def world_ref(self, world: str) -> str:
        """A world as an experiment names it: a file made absolute, a stock name as it is."""
        candidate = self.path.parent / world
        if world.endswith((".yaml", ".yml")) and candidate.exists():
            return str(candidate.resolve())
        return world

    def experiment_path(self) -> Path:
        """The study's experiment: a file next to the study, or a stock experiment."""
        from_here = self.path.parent / self.spec.experiment
        return from_here if from_here.exists() else Path(self.spec.experiment)


def load_study(path: str | Path) -> Study:
    """Read a study file; its experiment and worlds are checked when the study runs them."""
    path = Path(path)
    if not path.exists():
        raise SpecError(str(path), 0, "", "no such study file")
    spec, source = load(StudySpec, path)
    return Study(spec, source, path)


@dataclass(frozen=True)
class StudyRun:
    """One run of a study: its label, folder and the ``--set`` assignments that make it."""

    label: str
    folder: Path
    sets: tuple[str, ...]


def study_runs(study: Study, out: Path) -> list[StudyRun]:
    """The study's runs, in the order they are run."""
    out_runs = []
    for label, worlds, how in study.spec.runs():
        refs = [study.world_ref(w) for w in worlds]
        if how == "single":
            sets = (f"world={refs[0]}",)
        else:
            names = ", ".join(f"'{r}'" for r in refs)
            sets = (f"evolution.worlds={{names: [{names}], aggregate: {how}}}",)
        out_runs.append(StudyRun(label, out / "runs" / label, (*study.spec.sets, *sets)))
    return out_runs


def study_scenes(study: Study, base: Experiment) -> list[SceneSpec]:
    """The study's worlds as the experiment plays them (retimed by its ``episode``); a world
    that does not exist is an error at its line of the study file."""
    scenes = []
    for i, world in enumerate(study.spec.worlds):
        scene = resolve_world(base.spec, study.path.parent, study.source, world, ("worlds", i))
        if not isinstance(scene, SceneSpec):
            raise study.source.error(("worlds", i), "a study's worlds are scenes")
        scenes.append(scene)
    return scenes
