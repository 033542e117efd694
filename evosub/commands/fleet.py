"""The fleet side of the CLI (R8): ``evosub evolve`` / ``resume`` of a fleet experiment
(:mod:`evosub.spec.fleet_experiment`), and ``evosub replay RUN`` / ``plot RUN`` of its run
folder: per-robot fitness curves, one trial of the eight champions as a trajectory plot and a
GIF.

:mod:`evosub.commands.runs` hands a file (or run folder) with a top-level ``fleet:`` here;
flags that have no sense for it (``--seeds``, ``--stage``, ``--population``: the population is
``esp.population``) are refused in one line.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from evosub.errors import SpecError
from evosub.plots.fleet import plot_fleet
from evosub.plots.fleet_runs import fleet_fitness_png, fleet_gif
from evosub.run.fleet_esp import evolve_fleet, load_run_fleet, network, play, resume_fleet
from evosub.run.folder import RunFolder
from evosub.spec.fleet_experiment import declares_fleet, load_fleet_experiment
from evosub.worlds.engines import FLEET_ENGINES

EXIT_INTERRUPTED = 130


def is_fleet_run(folder: str | Path) -> bool:
    spec = RunFolder(folder).spec_path
    return spec.is_file() and declares_fleet(spec)


def _say(args: argparse.Namespace) -> Any:
    if args.quiet:
        return None

    def show(event: dict[str, Any]) -> None:
        if event["event"] != "generation":
            return
        rows = event["rows"]
        means = " ".join(f"{float(r['mean']):.3f}" for r in rows)
        print(f"generation {event['generation']}: {event['seconds']:.1f} s; mean per robot "
              f"{means}; alive at the end {float(rows[0]['fleet_alive']):.0%}",
              file=sys.stderr, flush=True)

    return show


def cmd_fleet_evolve(args: argparse.Namespace, path: Path) -> int:
    for flag, value in (("--seeds", args.seeds), ("--stage", args.stage),
                        ("--population", args.population)):
        if value is not None:
            raise SpecError(flag, 0, "", f"{path.name} is a fleet experiment; {flag} is not "
                            "taken (set esp.population with --set; one seed at a time)")
    sets = list(args.set or [])
    for key, value in (("seed", args.seed), ("generations", args.generations)):
        if value is not None:
            sets.append(f"evolution.{key}={value}")
    experiment = load_fleet_experiment(path, sets)
    out = args.out or str(Path("runs") / experiment.spec.name)
    try:
        folder = evolve_fleet(experiment, out, _say(args), force=args.force)
    except KeyboardInterrupt:
        print(f"interrupted; continue with: evosub resume {out}", file=sys.stderr)
        return EXIT_INTERRUPTED
    return _report(folder)


def cmd_fleet_resume(args: argparse.Namespace) -> int:
    try:
        folder = resume_fleet(args.dir, args.generations, _say(args))
    except KeyboardInterrupt:
        print(f"interrupted; continue with: evosub resume {args.dir}", file=sys.stderr)
        return EXIT_INTERRUPTED
    return _report(folder)


def _report(folder: RunFolder) -> int:
    rows = read_rows(folder.path)
    print(f"{len({r['generation'] for r in rows})} generation(s)")
    for name in ("spec.yaml", "metrics.csv", "champions.json", "checkpoints"):
        print(f"  {folder.path / name}")
    return 0


def read_rows(run: Path) -> list[dict[str, Any]]:
    with (run / "metrics.csv").open(newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def fleet_plot(run: Path, out: Path | None = None) -> Path:
    """``evosub plot RUN`` of a fleet run: per-robot curves and the share alive."""
    return fleet_fitness_png(read_rows(run), out or run / "fitness.png",
                             title=f"{run.name}: fitness per robot per generation")


def fleet_replay(run: Path, out: Path, seed: int | None = None, steps: int | None = None,
                 gif: bool = True, engine: str | None = None) -> list[Path]:
    """One trial of the run's champions (each robot's best network of the last generation),
    on ``engine`` (default: the run's ``episode.engine``)."""
    experiment = load_run_fleet(RunFolder(run))
    spec = experiment.spec
    engine = spec.episode.engine if engine is None else engine
    if engine not in FLEET_ENGINES:
        raise SpecError("--engine", 0, "", f"a fleet run replays on "
                        f"{' or '.join(sorted(FLEET_ENGINES))} (got {engine!r})")
    record = json.loads((run / "champions.json").read_text(encoding="utf-8"))
    n = len(experiment.scene.robots)
    genes = np.zeros((1, n, len(record["robots"][0]["genes"])))
    for robot in record["robots"]:
        genes[0, int(robot["robot"])] = robot["genes"]
    seed = spec.episode.seed if seed is None else seed
    steps = spec.episode.steps if steps is None else steps
    result = play(experiment.scene, spec.task.name, spec.task.params, steps, genes,
                  [np.random.SeedSequence([seed, 2**32 - 7])], network(experiment), record=True,
                  engine=engine)
    assert result.poses is not None and result.active is not None and result.living is not None
    poses, alive = result.poses[:, 0], result.living[:, 0]
    fitness = " ".join(f"{f:.2f}" for f in result.fitness[0])
    files = [plot_fleet(experiment.scene, poses, result.alive[0], out / "trajectories.png",
                        result.active[-1, 0], None,
                        title=f"{spec.name}: the champions of generation {record['generation']}"
                              f", one trial of {len(poses) - 1} steps on {engine}; "
                              f"{int(result.alive[0].sum())} of {n} alive (hollow: wrecks); "
                              f"fitness {fitness}")]
    if gif:
        files.append(fleet_gif(experiment.scene, poses, alive, out / "replay.gif",
                               every=max(1, len(poses) // 100), scale=1))
    return files
