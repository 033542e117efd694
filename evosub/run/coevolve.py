"""Co-evolution end to end: several populations, their meetings, run folders, resume.

Each generation every role's optimiser is asked for its population; every individual of each
role meets its opponents (:func:`evosub.evolution.coevolution.opponents`: the other population's
hall of fame, a sample of it, or all of it) for ``evolution.trials`` tournaments each; its
fitness is over its tournaments (``evolution.aggregate``, the mean by default) and each
optimiser is told its own. Then each role's best of the generation joins its hall of fame — so
generation g meets the champions of generations g−n … g−1 (docs/coevolution.md).

Seeds: meeting ``(generation, role, individual, opponent, trial)`` is played with
``SeedSequence([run_seed, generation, role, individual, opponent, trial])``, so it is the same
whatever the batch or the worker; each role's optimiser draws from
``SeedSequence([run_seed, ROLE_TAG, role])``; the opponents a generation samples (``sample``,
and generation 0 of ``hall_of_fame``) from ``SeedSequence([run_seed, OPPONENT_TAG, generation,
role])`` — a function of the generation alone, so a resumed run draws what it would have drawn.

A run folder holds ``spec.yaml`` (the resolved roles experiment), ``checkpoints/`` (every
role's optimiser with its RNG state, its hall of fame and its metrics: a resume continues
bit-identically), ``fitness.png`` (every role's mean and best) and per role
``ROLE/metrics.csv``, ``ROLE/champion.json`` (the role's best of the last generation: a
best-ever fitness was earned against other opponents and compares with nothing) and
``ROLE/champions.npz`` (every generation's champion: what ``evosub ciao`` plays).
"""

from __future__ import annotations

import io
import logging
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from evosub.evolution import ESP, OPTIMISERS, aggregate_fitness
from evosub.evolution.coevolution import HallOfFame, opponents
from evosub.files import write_bytes
from evosub.genomes import genome_to_dict, save_genome
from evosub.plots.coevolution import population_png
from evosub.run.backends import Backend, check_backend, make_backend
from evosub.run.checks import check_runnable
from evosub.run.esp import make_esp
from evosub.run.failures import stop_if_all_failed
from evosub.run.folder import RunError, RunFolder
from evosub.run.genome_map import GenomeMap
from evosub.run.loop import Progress
from evosub.run.meetings import MeetingChunk, MeetingSetup, meeting_setup
from evosub.run.optimisers import Optimiser, make_ga
from evosub.run.runlog import log_to
from evosub.run.setup import genome_maps, install
from evosub.spec.experiment import Experiment
from evosub.spec.reader import load
from evosub.spec.roles import (
    RolesExperiment,
    RolesExperimentSpec,
    check_roles_experiment,
    dump_roles,
)

logger = logging.getLogger(__name__)
ROLE_TAG = 2**32 - 4
"""Second entry of a role optimiser's seed (apart from the stage optimisers' ``2**32 - 1``)."""
OPPONENT_TAG = 2**32 - 5
"""Second entry of the seed of a generation's opponent draw."""
CHECKPOINT_KIND = "evosub.coevolution"


def role_optimiser(experiment: Experiment, gmap: GenomeMap, index: int) -> Optimiser:
    """Role ``index``'s optimiser (its ``evolution.optimiser``), seeded apart from every other
    role's."""
    ev = experiment.spec.evolution
    ga_seed, genes_seed = np.random.SeedSequence([ev.seed, ROLE_TAG, index]).spawn(2)
    cls = OPTIMISERS.resolve(ev.optimiser)
    if issubclass(cls, ESP):
        return make_esp(experiment.spec.architecture, ev.esp, gmap, experiment.source, ga_seed,
                        cls)
    return make_ga(cls, experiment, gmap, 0, None, (ga_seed, genes_seed))


def meeting_seed(run_seed: int, generation: int, role: int, individual: int, opponent: int,
                 trial: int) -> np.random.SeedSequence:
    """The seed of one tournament (docs/coevolution.md)."""
    return np.random.SeedSequence([run_seed, generation, role, individual, opponent, trial])


def opponent_rng(run_seed: int, generation: int, role: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([run_seed, OPPONENT_TAG, generation,
                                                         role]))


@dataclass(frozen=True)
class Schedule:
    """A generation's meetings: focal role ``r``'s rows are ``rows[r]`` of the chunk list."""

    chunk: MeetingChunk
    rows: tuple[slice, ...]
    tournaments: tuple[int, ...]  # per role: opponents × trials


def schedule(populations: list[np.ndarray], halls: list[HallOfFame], mode: str, n: int,
             trials: int, run_seed: int, generation: int) -> Schedule:
    """Every meeting of a generation: each individual of each role against each of its
    opponents (one per other role), ``trials`` times, individual-major."""
    roles = len(populations)
    genes: list[list[np.ndarray]] = [[] for _ in range(roles)]
    seeds: list[np.random.SeedSequence] = []
    rows, tournaments, start = [], [], 0
    for r in range(roles):
        rng = opponent_rng(run_seed, generation, r)
        rivals = {s: opponents(mode, n, halls[s], populations[s], rng)
                  for s in range(roles) if s != r}
        k = len(next(iter(rivals.values())))
        size = len(populations[r])
        ind = np.repeat(np.arange(size), k * trials)
        opp = np.tile(np.repeat(np.arange(k), trials), size)
        tri = np.tile(np.arange(trials), size * k)
        for s in range(roles):
            genes[s].append(populations[r][ind] if s == r else rivals[s][opp])
        seeds += [meeting_seed(run_seed, generation, r, int(i), int(o), int(t))
                  for i, o, t in zip(ind, opp, tri)]
        rows.append(slice(start, start + len(ind)))
        tournaments.append(k * trials)
        start += len(ind)
    chunk = MeetingChunk(tuple(np.concatenate(g) for g in genes), tuple(seeds))
    return Schedule(chunk, tuple(rows), tuple(tournaments))


def play_chunks(backend: Backend, chunk: MeetingChunk, progress: Any = None) -> np.ndarray:
    """``(m, roles)`` fitness of a chunk's meetings, split over the backend's workers."""
    m = len(chunk.seeds)
    parts = np.array_split(np.arange(m), min(backend.workers, max(m, 1)))
    chunks = [MeetingChunk(tuple(g[idx] for g in chunk.genes),
                           tuple(chunk.seeds[i] for i in idx)) for idx in parts if idx.size]
    results = backend.map(chunks, progress)  # type: ignore[arg-type]
    errors = [error for result in results for error in result.errors]
    for error in errors:
        logger.error("a meeting failed:\n%s", error)
    fitness = np.concatenate([r.fitness for r in results], axis=0)
    stop_if_all_failed(fitness, errors, "this generation's meetings")
    return fitness


def portable(experiment: RolesExperiment) -> RolesExperimentSpec:
    """The resolved spec with a world file as an absolute path, so it loads from the run
    folder."""
    spec = experiment.spec
    ref = spec.world
    base = experiment.path.parent
    if ref.endswith((".yaml", ".yml")) and (base / ref).exists():
        return replace(spec, world=str((base / ref).resolve()))
    return spec


def load_run_roles(folder: RunFolder) -> RolesExperiment:
    """The roles experiment a run folder's ``spec.yaml`` describes."""
    if not folder.spec_path.exists():
        raise RunError(folder.path, "no spec.yaml: not an evosub run folder")
    spec, source = load(RolesExperimentSpec, folder.spec_path)
    return check_roles_experiment(spec, source, folder.spec_path)


@dataclass(frozen=True)
class CoevolutionSummary:
    """What a finished (or resumed) co-evolution did: every role's metrics rows."""

    folder: Path
    metrics: dict[str, list[dict[str, Any]]]
    seconds: float


class CoevolutionRun:
    """One run folder being co-evolved."""

    def __init__(self, experiment: RolesExperiment, folder: RunFolder, workers: int = 1,
                 progress: Progress | None = None, backend: str = "process",
                 address: str | None = None) -> None:
        self.experiment = experiment
        self.spec = experiment.spec
        self.folder = folder
        self.workers, self.backend, self.address = workers, backend, address
        self.progress = progress
        self.names = experiment.names
        self.maps = [genome_maps(e.spec)[0] for e in experiment.roles.values()]
        self.optimisers = [role_optimiser(e, m, k) for k, (e, m) in
                           enumerate(zip(experiment.roles.values(), self.maps))]
        n = self.spec.coevolution.n
        self.halls = [HallOfFame(n, m.layout.size) for m in self.maps]
        self.metrics: dict[str, list[dict[str, Any]]] = {name: [] for name in self.names}
        self.elapsed = 0.0
        self.generation = 0

    # ------------------------------------------------------------------ state
    def _checkpoint(self) -> None:
        meta: dict[str, Any] = {"kind": CHECKPOINT_KIND, "generation": self.generation,
                                "elapsed": self.elapsed, "roles": {}}
        arrays: dict[str, np.ndarray] = {}
        for name, optimiser, hall in zip(self.names, self.optimisers, self.halls):
            state = optimiser.state_dict()
            for key, value in state.pop("arrays").items():
                arrays[f"{name}.optimiser.{key}"] = value
            values, hall_arrays = hall.state()
            for key, value in hall_arrays.items():
                arrays[f"{name}.hall.{key}"] = value
            meta["roles"][name] = {"optimiser": state, "hall": values,
                                   "metrics": self.metrics[name]}
        self.folder.save_checkpoint(self.generation, meta, arrays)

    def restore(self) -> None:
        """Continue from the newest good checkpoint."""
        self.folder.remove_partial_writes()
        ckpt = self.folder.load_checkpoint()
        meta, arrays = ckpt.meta, ckpt.arrays
        try:
            if meta.get("kind") != CHECKPOINT_KIND:
                raise ValueError(f"not a co-evolution checkpoint (kind {meta.get('kind')!r})")
            for k, name in enumerate(self.names):
                role = meta["roles"][name]

                def part(kind: str, name: str = name) -> dict[str, np.ndarray]:
                    prefix = f"{name}.{kind}."
                    return {key[len(prefix):]: v for key, v in arrays.items()
                            if key.startswith(prefix)}

                self.optimisers[k].load_state_dict({**role["optimiser"],
                                                    "arrays": part("optimiser")})
                self.halls[k] = HallOfFame.from_state(role["hall"], part("hall"))
                self.metrics[name] = list(role["metrics"])
            self.generation = int(meta["generation"])
            self.elapsed = float(meta["elapsed"])
        except (KeyError, IndexError, ValueError, TypeError) as exc:
            raise RunError(ckpt.path, f"does not fit this run's spec.yaml ({exc})") from None
        logger.info("resuming from %s (generation %d)", ckpt.path.name, self.generation)

    # ------------------------------------------------------------------ files
    def _write_roles(self, setup: MeetingSetup) -> None:
        """Per role: metrics.csv, champion.json (+ genome), champions.npz."""
        for k, name in enumerate(self.names):
            role = RunFolder(self.folder.path / name)
            role.write_metrics(self.metrics[name])
            hall = self.halls[k]
            if not len(hall):
                continue
            buf = io.BytesIO()
            np.savez(buf, genes=hall.genes, fitness=hall.fitness, generations=hall.generations)
            write_bytes(role.path / "champions.npz", buf.getvalue())
            genes, fitness = hall.genes[-1], float(hall.fitness[-1])
            gmap = self.maps[k]
            controller = setup.roles[k].controller()
            install(controller, gmap, genes[None])
            controller.reset(1)
            meta = {"experiment": self.spec.name, "stage": name, "role": name,
                    "robot": setup.robots[k], "fitness": fitness,
                    "run_seed": self.spec.evolution.seed,
                    "found_in_generation": int(hall.generations[-1])}
            save_genome(role.path / "champion.genome.json", gmap.layout, genes, meta)
            role.write_champion({**meta, "stage_index": 0, "generations": self.generation,
                                 "genome": genome_to_dict(gmap.layout, genes, meta),
                                 "controller": controller.to_dict()})

    def plot(self) -> Path:
        return population_png(self.folder.path / "fitness.png", self.metrics,
                              title=f"{self.spec.name}: population fitness (run seed "
                                    f"{self.spec.evolution.seed})")

    # ------------------------------------------------------------------ loop
    def run(self) -> CoevolutionSummary:
        setup = meeting_setup(self.experiment)
        backend = make_backend(self.workers, self.backend, self.address)
        try:
            backend.configure(setup)  # type: ignore[arg-type]
            budget = self.spec.evolution.generations
            while self.generation < budget:
                self._generation(backend, budget)
                self._write_roles(setup)
        finally:
            backend.close()
        self._write_roles(setup)
        if any(self.metrics.values()):
            self.plot()
        self.folder.remove_partial_writes()
        self.folder.mark_finished(self.generation)
        return CoevolutionSummary(self.folder.path, self.metrics, self.elapsed)

    def _generation(self, backend: Backend, budget: int) -> None:
        start = time.perf_counter()
        ev, co = self.spec.evolution, self.spec.coevolution
        g = self.generation
        populations = [opt.ask() for opt in self.optimisers]
        plan = schedule(populations, self.halls, co.opponents, co.n, ev.trials, ev.seed, g)
        total = len(plan.chunk.seeds) * len(self.names)
        tick = None
        if self.progress is not None:
            progress = self.progress

            def tick(done: float) -> None:
                progress({"event": "evaluations", "stage": "+".join(self.names),
                          "generation": g, "of": budget, "done": done, "total": total})

        raw = play_chunks(backend, plan.chunk, tick)
        rows = []
        for k, name in enumerate(self.names):
            mine = raw[plan.rows[k], k].reshape(len(populations[k]), 1, plan.tournaments[k])
            fitness = aggregate_fitness(mine, environments="mean", trials=ev.aggregate)
            stats = self.optimisers[k].tell(fitness)
            finite = np.where(np.isfinite(fitness), fitness, -np.inf)
            best = int(np.argmax(finite))
            self.halls[k].add(populations[k][best], float(fitness[best]), g)
            done = self.metrics[name][-1]["total_evaluations"] if self.metrics[name] else 0
            rows.append({"stage": name, "generation": stats.generation, "best": stats.best,
                         "mean": stats.mean, "median": stats.median, "std": stats.std,
                         "evaluations": int(mine.size), "total_evaluations":
                         int(done + mine.size), "nonfinite": stats.n_nonfinite})
            self.metrics[name].append(rows[-1])
        seconds = time.perf_counter() - start
        self.elapsed += seconds
        for row in rows:
            row["seconds"] = seconds
        self.generation += 1
        self._checkpoint()
        if self.progress is not None:
            for row, optimiser in zip(rows, self.optimisers):
                champ = optimiser.champion
                self.progress({**row, "of": budget,
                               "best_ever": row["best"] if champ is None else champ.fitness})


def coevolve(experiment: RolesExperiment, out: str | Path, workers: int = 1,
             progress: Progress | None = None, force: bool = False, backend: str = "process",
             address: str | None = None) -> CoevolutionSummary:
    """Co-evolve ``experiment``'s roles into the run folder ``out`` (which must not hold a run
    yet), on ``workers`` workers of ``backend``."""
    for role in experiment.roles.values():
        check_runnable(role)  # before anything is written
    check_backend(backend, address)
    folder = RunFolder(out)
    with folder.claim(force):
        folder.write_spec(dump_roles(portable(experiment)))
        with log_to(folder):
            return CoevolutionRun(experiment, folder, workers, progress, backend, address).run()


def resume_coevolution(out: str | Path, workers: int = 1, generations: int | None = None,
                       progress: Progress | None = None, backend: str = "process",
                       address: str | None = None) -> CoevolutionSummary:
    """Continue the co-evolution in ``out`` from its newest good checkpoint (``generations``:
    a new budget, written back to ``spec.yaml``)."""
    check_backend(backend, address)
    folder = RunFolder(out)
    experiment = load_run_roles(folder)
    with folder.lock():
        folder.refuse_if_finished(generations)
        folder.load_checkpoint()  # a run without a usable checkpoint stops here, unchanged
        folder.unmark_finished()
        if generations is not None:
            spec = experiment.spec
            spec = replace(spec, evolution=replace(spec.evolution, generations=generations))
            experiment = replace(experiment, spec=spec)
            folder.write_spec(dump_roles(spec))
        with log_to(folder):
            run = CoevolutionRun(experiment, folder, workers, progress, backend, address)
            run.restore()
            return run.run()
