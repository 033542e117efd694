"""Eight ESP robots evolving together in one fleet world (the ESP robots paper; R8).

Each role (one robot) has its own :class:`~evosub.evolution.ESP` — one sub-population per hidden
neuron plus one for the hidden bias — and all of them form one
:class:`~evosub.evolution.ESPGroup`: network ``j`` of every robot drives it in shared trial ``j``
(the paper's eight robots tested "at the same time, in the same environment"). A generation is
``population × esp.trials`` trials (51 × 10 = 510); every robot's network is credited with its
own fitness in its trial (the task's per-robot score), every member with the mean over its
networks, then each population breeds. Outsiders are each robot's own perturbed best
(``outsiders: own``) or the best members of a teammate's population (``outsiders: team``: the
teammates take turns, one per generation, so every teammate's genes come by).

The networks are the ESP generator's (:class:`~evosub.behaviours.gen_esp.ESPGenerator`: inputs
and bias to the hidden neurons, hidden neurons and bias unit to the outputs), run for every robot
of every trial of a batch as one numpy computation per control step; its ten outputs are the
fleet world's commands (the world picks the strongest steering and throttle units, moves the
motors half-way and feeds the memory outputs back).

Seeds: trial ``j`` of generation ``g`` starts from ``SeedSequence([episode.seed, g, j])`` and
robot ``r``'s optimiser draws from ``SeedSequence([evolution.seed, ROLE_TAG, r])``, so results do
not depend on the batch. A run folder holds ``spec.yaml``, ``metrics.csv`` (per generation and
robot: best, mean, median and std of its networks' fitness, and the share of its trials it
ended alive), ``champions.json`` (each robot's best network of the last generation: the team a
replay shows) and ``checkpoints/`` (every population with its RNG state: a resume continues
bit-identically).
"""

from __future__ import annotations

import csv
import io
import json
import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from evosub.behaviours.gen_esp import ESPGenerator
from evosub.evolution import ESP, ESPGroup
from evosub.files import write_text
from evosub.run.folder import RunError, RunFolder
from evosub.spec.fleet_experiment import (
    FleetExperiment,
    FleetExperimentSpec,
    check_continue,
    check_fleet_experiment,
    dump_fleet_experiment,
    fleet_path,
    network,
)
from evosub.spec.overrides import load_with_overrides
from evosub.worlds.engines import make_world, world_batch
from evosub.worlds.fleet import ACTUATORS, CHANNELS, FleetScene
from evosub.worlds.kinematic.fleet_world import FleetWorld
from evosub.worlds.tasks import task_class

logger = logging.getLogger(__name__)
ROLE_TAG = 2**32 - 6
"""Second entry of a robot optimiser's seed (apart from the other runners' tags)."""
CHECKPOINT_KIND = "evosub.fleet_esp"
Progress = Callable[[dict[str, Any]], None]


def commands(net: ESPGenerator, obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Every robot's raw output units from its readings (``net`` holds ``(B · R, n_params)``)."""
    b, r = obs["laser"].shape[:2]
    x = np.concatenate([obs[c] for c in CHANNELS], axis=2).reshape(b * r, -1)
    out = net.forward(x).reshape(b, r, -1)
    s, t = ACTUATORS["steering"], ACTUATORS["throttle"]
    return {"steering": out[..., :s], "throttle": out[..., s:s + t], "memory": out[..., s + t:]}


@dataclass
class Trials:
    """What a batch of trials gave: per trial and robot (scene order)."""

    fitness: np.ndarray  # (B, R)
    alive: np.ndarray  # (B, R): alive at the end
    poses: np.ndarray | None = None  # (T + 1, B, R, 3) when recorded
    active: np.ndarray | None = None  # (T + 1, B, W) when recorded
    living: np.ndarray | None = None  # (T + 1, B, R) when recorded


def play(scene: FleetScene, task_name: str, task_params: dict[str, Any], steps: int,
         params: np.ndarray, seeds: list[np.random.SeedSequence], net: ESPGenerator,
         world: FleetWorld | None = None, record: bool = False,
         engine: str = "kinematic") -> Trials:
    """Trials ``params (B, R, n_params)`` (robot axis in scene order) from ``seeds``, in
    ``world`` or, without one, in a world of their own on ``engine``.

    A trial ends when its steps are up or every robot of it is dead (nothing can change a score
    then); a batch ends when all its trials have.
    """
    b, r, _ = params.shape
    own = world is None
    world = fleet_world(scene, b, engine) if world is None else world
    try:
        net.set_params(params.reshape(b * r, -1))
        task = task_class(task_name)(**task_params, life=steps)
        task.reset(b, scene.grid.grid.bounds)
        obs = world.reset(seeds)
        poses, active = [world.poses()], [world.waypoints()["active"]]
        living = [world.events()["alive"]]
        task.see_poses(poses[0])
        for _ in range(steps):
            cmd = commands(net, obs)
            obs = world.step(cmd)
            task.step(obs, cmd, world.events())
            task.see_poses(world.poses())
            if record:
                poses.append(world.poses())
                active.append(world.waypoints()["active"])
                living.append(world.events()["alive"])
            if task.done().all():
                break
        fitness = np.asarray(task.fitness(), dtype=float)
        alive = world.events()["alive"]
    finally:
        if own:
            world.close()
    if not record:
        return Trials(fitness, alive)
    return Trials(fitness, alive, np.stack(poses), np.stack(active), np.stack(living))


def fleet_world(scene: FleetScene, batch: int, engine: str) -> FleetWorld:
    """``batch`` entries of ``scene`` on ``engine`` (every fleet engine is a FleetWorld)."""
    world = make_world(scene, batch, engine)
    assert isinstance(world, FleetWorld)
    return world


def trial_seeds(seed: int, generation: int, trials: range) -> list[np.random.SeedSequence]:
    return [np.random.SeedSequence([seed, generation, j]) for j in trials]


class FleetRun:
    """One fleet run folder being evolved."""

    def __init__(self, experiment: FleetExperiment, folder: RunFolder,
                 progress: Progress | None = None) -> None:
        self.experiment, self.spec, self.folder = experiment, experiment.spec, folder
        self.progress = progress
        self.net = network(experiment)
        esp = self.spec.esp
        self.group = ESPGroup([
            ESP(self.net.esp_segments(), esp.population,
                np.random.SeedSequence([self.spec.evolution.seed, ROLE_TAG, i]),
                trials=esp.trials, elitism=esp.elitism, crossover_prob=esp.crossover_prob,
                mutation_rate=esp.mutation_rate, mutation_noise=esp.mutation_noise,
                mutation_scale=esp.mutation_scale, outsiders=esp.outsiders,
                outsider_scale=esp.outsider_scale, init_scale=esp.init_scale,
                weight_cap=self.net.weight_range[1])
            for i in range(len(experiment.robots))])
        self.rows: list[dict[str, Any]] = []
        self.champions: list[dict[str, Any]] = []
        self.generation = 0
        self.elapsed = 0.0

    # ------------------------------------------------------------------ state
    def _checkpoint(self) -> None:
        state = self.group.state_dict()
        arrays = state.pop("arrays")
        meta = {"kind": CHECKPOINT_KIND, "generation": self.generation, "elapsed": self.elapsed,
                "group": state, "rows": self.rows, "champions": self.champions}
        self.folder.save_checkpoint(self.generation, meta, arrays)

    def restore(self) -> None:
        """Continue from the newest good checkpoint."""
        self.folder.remove_partial_writes()
        ckpt = self.folder.load_checkpoint()
        meta = ckpt.meta
        try:
            if meta.get("kind") != CHECKPOINT_KIND:
                raise ValueError(f"not a fleet checkpoint (kind {meta.get('kind')!r})")
            self.group.load_state_dict({**meta["group"], "arrays": ckpt.arrays})
            self.rows = list(meta["rows"])
            self.champions = list(meta["champions"])
            self.generation = int(meta["generation"])
            self.elapsed = float(meta["elapsed"])
        except (KeyError, IndexError, ValueError, TypeError) as exc:
            raise RunError(ckpt.path, f"does not fit this run's spec.yaml ({exc})") from None
        logger.info("resuming from %s (generation %d)", ckpt.path.name, self.generation)

    def start_from(self, source: Path) -> None:
        """Trained robots go on learning: every sub-population starts as the newest checkpoint
        of the run in ``source`` left it (this run's own RNGs, counters and outsiders)."""
        ckpt = RunFolder(source).load_checkpoint()
        if ckpt.meta.get("kind") != CHECKPOINT_KIND:
            raise RunError(ckpt.path, "not a fleet checkpoint (expected a fleet run's)")
        old = ESPGroup.from_state_dict({**ckpt.meta["group"], "arrays": ckpt.arrays})
        for mine, theirs in zip(self.group.members, old.members, strict=True):
            if [s.shape for s in mine.subpops] != [s.shape for s in theirs.subpops]:
                raise RunError(ckpt.path, "its robots have other networks (expected the same "
                                          "network and population size)")
            mine.subpops = [s.copy() for s in theirs.subpops]
        logger.info("robots start from %s (generation %s)", ckpt.path, ckpt.meta["generation"])

    # ------------------------------------------------------------------ files
    def write_files(self) -> None:
        buf = io.StringIO()
        columns = ["generation", "role", "robot", "team", "best", "mean", "median", "std",
                   "alive", "fleet_alive", "seconds"]
        writer = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
        writer.writeheader()
        for row in self.rows:
            writer.writerow({k: row[k] for k in columns})
        write_text(self.folder.path / "metrics.csv", buf.getvalue())
        if self.champions:
            write_text(self.folder.path / "champions.json", json.dumps(
                {"experiment": self.spec.name, "generation": self.generation - 1,
                 "robots": self.champions}, indent=1))

    # ------------------------------------------------------------------ loop
    def run(self) -> None:
        spec, ex = self.spec, self.experiment
        n = self.group.n_networks
        engine = spec.episode.engine
        batch = world_batch(engine, min(spec.evolution.batch, n))
        with fleet_world(ex.scene, batch, engine) as world:
            tail = None if n % batch == 0 else fleet_world(ex.scene, n % batch, engine)
            try:
                while self.generation < spec.evolution.generations:
                    self._generation(world, tail)
                    self.write_files()
            finally:  # a pybullet world holds clients: release the tail's too
                if tail is not None:
                    tail.close()
        self.folder.remove_partial_writes()
        self.folder.mark_finished(self.generation)

    def _partners(self, generation: int) -> list[int | None]:
        """This generation's outsider source per robot: a teammate, in turn, or its own."""
        return [mates[generation % len(mates)] if mates else None
                for mates in self.experiment.partners]

    def _generation(self, world: FleetWorld, tail: FleetWorld | None) -> None:
        start = time.perf_counter()
        spec, ex, g = self.spec, self.experiment, self.generation
        self.group.partners = self._partners(g)
        nets = self.group.ask()
        episodes = self.group.episodes()  # (N, R): rows of role r's network in trial j
        n, roles = episodes.shape
        params = np.empty((n, roles, nets.shape[1]))
        for i, robot in enumerate(ex.robots):
            params[:, robot] = nets[episodes[:, i]]
        fitness, alive = np.empty((n, roles)), np.empty((n, roles), dtype=bool)
        for lo in range(0, n, world.batch):
            hi = min(lo + world.batch, n)
            here = world if hi - lo == world.batch else tail
            out = play(ex.scene, spec.task.name, spec.task.params, spec.episode.steps,
                       params[lo:hi], trial_seeds(spec.episode.seed, g, range(lo, hi)),
                       self.net, here)
            fitness[lo:hi], alive[lo:hi] = out.fitness, out.alive
            if self.progress is not None:
                self.progress({"event": "trials", "generation": g, "done": hi, "total": n})
        order = list(ex.robots)
        mine = fitness[:, order]  # role order
        stats = self.group.tell(mine.T.ravel())
        seconds = time.perf_counter() - start
        self.elapsed += seconds
        self.champions = []
        for i, (name, st) in enumerate(zip(ex.names, stats, strict=True)):
            robot = order[i]
            best = int(np.argmax(np.where(np.isfinite(mine[:, i]), mine[:, i], -np.inf)))
            self.rows.append({"generation": g, "role": name, "robot": robot,
                              "team": ex.scene.robots[robot][0], "best": st.best,
                              "mean": st.mean, "median": st.median, "std": st.std,
                              "alive": float(alive[:, robot].mean()),
                              "fleet_alive": float(alive.mean()), "seconds": seconds})
            self.champions.append({"role": name, "robot": robot, "fitness": float(mine[best, i]),
                                   "trial": best, "genes": nets[episodes[best, i]].tolist()})
        self.generation += 1
        self._checkpoint()
        if self.progress is not None:
            self.progress({"event": "generation", "generation": g, "seconds": seconds,
                           "rows": self.rows[-roles:]})


def portable(experiment: FleetExperiment) -> FleetExperimentSpec:
    """The spec with a fleet world file (and any ``continue_from``) as absolute paths, so that
    it loads from the run folder. A stock world keeps its name: it loads from the installed
    package wherever the run folder goes (an absolute path to a checkout would not)."""
    spec = experiment.spec
    stock = not spec.fleet.endswith((".yaml", ".yml"))
    world = spec.fleet if stock else str(fleet_path(spec.fleet, experiment.path.parent))
    cont = None if spec.continue_from is None else str(Path(spec.continue_from).resolve())
    return replace(spec, fleet=world, continue_from=cont)


def evolve_fleet(experiment: FleetExperiment, out: str | Path, progress: Progress | None = None,
                 force: bool = False) -> RunFolder:
    """Evolve ``experiment`` into the run folder ``out`` (which must not hold a run yet)."""
    folder = RunFolder(out)
    source = check_continue(experiment)
    with folder.claim(force):
        folder.write_spec(dump_fleet_experiment(portable(experiment)))
        run = FleetRun(experiment, folder, progress)
        if source is not None:
            run.start_from(source)
        run.run()
    return folder


def load_run_fleet(folder: RunFolder) -> FleetExperiment:
    """The fleet experiment a run folder's ``spec.yaml`` describes."""
    if not folder.spec_path.exists():
        raise RunError(folder.path, "no spec.yaml: not an evosub run folder")
    spec, source = load_with_overrides(FleetExperimentSpec, folder.spec_path, [])
    return check_fleet_experiment(spec, source, folder.spec_path)


def resume_fleet(out: str | Path, generations: int | None = None,
                 progress: Progress | None = None) -> RunFolder:
    """Continue the fleet run in ``out`` from its newest good checkpoint (``generations``: a
    new budget, written back to ``spec.yaml``)."""
    folder = RunFolder(out)
    experiment = load_run_fleet(folder)
    with folder.lock():
        folder.refuse_if_finished(generations)
        folder.load_checkpoint()
        folder.unmark_finished()
        if generations is not None:
            spec = experiment.spec
            spec = replace(spec, evolution=replace(spec.evolution, generations=generations))
            experiment = replace(experiment, spec=spec)
            folder.write_spec(dump_fleet_experiment(spec))
        run = FleetRun(experiment, folder, progress)
        run.restore()
        run.run()
    return folder
