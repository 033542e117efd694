"""The run commands of the ``evosub`` CLI: ``evolve``, ``resume``, ``plot``, and ``replay`` /
``graph`` of a run folder's champion.

:mod:`evosub.cli` imports this module only when one of these commands runs, so ``evosub
validate`` or ``--help`` never load the evolution machinery (pybullet, matplotlib). Progress
goes to stderr (one line per generation); what was written goes to stdout.
"""

from __future__ import annotations

import argparse
import logging
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

from evosub.commands.arguments import REPLAY_ENGINE
from evosub.commands.coevo import cmd_coevolve, cmd_coresume, is_roles_run
from evosub.commands.fleet import (
    cmd_fleet_evolve,
    cmd_fleet_resume,
    fleet_plot,
    fleet_replay,
    is_fleet_run,
)
from evosub.commands.prepare import prepare_experiment
from evosub.commands.progress import ProgressDisplay
from evosub.commands.replay import check_epoch, replay
from evosub.commands.sweep import is_sweep, parse_seeds, plot_sweep, sweep, sweep_runs
from evosub.errors import SpecError
from evosub.plots.fitness import fitness_png
from evosub.plots.graph import graph_png
from evosub.run.backends import WorkerError
from evosub.run.champion import load_champion
from evosub.run.evaluate import ChunkEvaluator
from evosub.run.evolve import evolve, resume
from evosub.run.folder import RunFolder
from evosub.spec.experiment import Experiment, experiment_path
from evosub.spec.fleet_experiment import declares_fleet
from evosub.spec.roles import declares_roles
from evosub.worlds.engines import ENGINES, unknown_engine
from evosub.worlds.scene import SceneSpec

logger = logging.getLogger("evosub")
EXIT_INTERRUPTED = 130


def display(args: argparse.Namespace) -> ProgressDisplay:
    """The progress display the command line's ``-q`` / ``-v`` ask for."""
    return ProgressDisplay(quiet=args.quiet, verbose=args.verbose)


def _report(summary: Any) -> None:
    folder = summary.folder
    print(f"champion (stage {summary.champion_stage}): fitness {summary.champion_fitness:.4f}; "
          f"{len(summary.metrics)} generation(s), {summary.seconds:.1f} s evolving")
    if summary.target_reached_at is not None:
        print(f"target reached after {summary.target_reached_at} evaluations")
    for name in ("spec.yaml", "metrics.csv", "checkpoints", "champion.json", "fitness.png"):
        print(f"  {folder / name}")


def cmd_evolve(args: argparse.Namespace) -> int:
    path = experiment_path(args.file)
    if args.lockstep:
        check_lockstep(args, path)
    if declares_fleet(path):  # eight ESP robots in one fleet world: evosub.commands.fleet
        return cmd_fleet_evolve(args, path)
    if declares_roles(path):  # several populations: evosub.commands.coevo
        return cmd_coevolve(args, path, display(args))
    if args.seeds is not None:
        return _evolve_sweep(args)
    experiment = prepare_experiment(args.file, args.set, args.seed, args.generations,
                                    args.population, args.stage)
    out = args.out or str(Path("runs") / experiment.spec.name)
    try:
        summary = evolve(experiment, out, workers=args.workers, progress=display(args).evolution,
                         force=args.force, backend=args.backend, address=args.address)
    except KeyboardInterrupt:
        return _interrupted(out)
    except WorkerError as exc:
        return _lost_worker(out, exc)
    _report(summary)
    return 0


def _evolve_sweep(args: argparse.Namespace) -> int:
    """``evolve --seeds``: one run per seed and the sweep's summary (:mod:`.sweep`)."""
    if args.seed is not None:
        raise SpecError("--seed", 0, "", "give --seed or --seeds, not both")
    if args.force:
        raise SpecError("--force", 0, "", "a sweep keeps what it finds (finished seeds are "
                                          "skipped, a started one resumed): remove the sweep "
                                          "folder to start it again")
    seeds = parse_seeds(args.seeds)

    def make(seed: int) -> Experiment:
        return prepare_experiment(args.file, args.set, seed, args.generations, args.population,
                                  args.stage)

    first = make(seeds[0])  # every check before anything is written
    out = Path(args.out or Path("runs") / f"{first.spec.name}-sweep")
    show = display(args)
    try:
        rows = sweep(make, seeds, out, workers=args.workers, display=show,
                     lockstep=args.lockstep, backend=args.backend, address=args.address)
    except KeyboardInterrupt:
        print(f"interrupted; continue the sweep with the same command (finished seeds are "
              f"skipped, the one in progress resumed): {out}", file=sys.stderr)
        return EXIT_INTERRUPTED
    for row in rows:
        print(f"seed {row['seed']}: best {row['best_fitness']:.4f}, champion "
              f"{row['champion_score']:.4f} ({row['generations']} generations)")
    for name in ("sweep.csv", "sweep.md", "fitness.png"):
        print(f"  {out / name}")
    return 0


def check_lockstep(args: argparse.Namespace, path: Path) -> None:
    """``--lockstep`` where it cannot run is one line (exit 2): it evolves a sweep's seeds
    together, and co-evolution and fleets have loops of their own."""
    if args.seeds is None:
        raise SpecError("--lockstep", 0, "", "evolves several seeds together (expected "
                                             "--seeds, e.g. --seeds 0-9)")
    if declares_fleet(path) or declares_roles(path):
        kind = "a fleet" if declares_fleet(path) else "a co-evolution"
        raise SpecError("--lockstep", 0, "", f"{path} is {kind} experiment, which has its own "
                                             "loop (expected a one-population experiment; "
                                             "evolve its seeds without --lockstep)")


def cmd_resume(args: argparse.Namespace) -> int:
    if is_fleet_run(args.dir):
        return cmd_fleet_resume(args)
    if is_roles_run(args.dir):
        return cmd_coresume(args, display(args))
    try:
        summary = resume(args.dir, workers=args.workers, generations=args.generations,
                         progress=display(args).evolution, backend=args.backend,
                         address=args.address)
    except KeyboardInterrupt:
        return _interrupted(args.dir)
    except WorkerError as exc:
        return _lost_worker(args.dir, exc)
    _report(summary)
    return 0


def _interrupted(out: str | Path) -> int:
    """Ctrl-C: one line saying how far the run got and how to continue it; exit status 130."""
    folder = RunFolder(out)
    done = len(folder.read_metrics()) if (folder.path / "metrics.csv").exists() else 0
    where = f"after generation {done}" if done else "before the first generation finished"
    print(f"interrupted {where}; continue with: evosub resume {folder.path}", file=sys.stderr)
    return EXIT_INTERRUPTED


def _lost_worker(out: str | Path, exc: WorkerError) -> int:
    """Workers kept dying: one line, and how to continue from the last checkpoint."""
    print(f"{out}: {exc}; the run stopped; continue with: evosub resume {out}", file=sys.stderr)
    return 1


def run_replay(args: argparse.Namespace) -> int:
    """``evosub replay DIR``: the champion of a run folder, in its stage's world."""
    if is_fleet_run(args.file):
        out = Path(args.out) if args.out else Path(args.file) / "replay"
        for f in fleet_replay(Path(args.file), out, args.seed, args.steps, args.gif,
                              getattr(args, "engine", None)):
            print(f"  wrote {f}")
        return 0
    champion = load_champion(args.file)
    experiment, setup, genes, champ = (
        champion.experiment, champion.setup, champion.genes, champion.record
    )
    seed = experiment.spec.episode.seed if args.seed is None else args.seed
    epoch = getattr(args, "epoch", 0)
    check_epoch(epoch, setup.plan.epochs, str(args.file))
    engine = getattr(args, "engine", None) or REPLAY_ENGINE
    if engine not in ENGINES:
        raise SpecError("--engine", 0, "", unknown_engine(engine))
    result = None
    if isinstance(setup.world, SceneSpec):  # a robot to record; the cart-pole has none
        out = Path(args.out) if args.out else Path(args.file) / "replay"
        result = replay(experiment, out, seed=seed, steps=args.steps, gif=args.gif,
                        controller=champion.controller(), trace=getattr(args, "trace", False),
                        epoch=epoch, engine=engine, display=display(args))
    scored = setup if args.steps is None else setup.with_steps(args.steps)
    evaluator = ChunkEvaluator(replace(scored, engine=engine))
    try:
        fitness, errors = evaluator.fitness_for_seeds(genes[None], [seed], [epoch])
    finally:
        evaluator.close()
    if errors:  # not bad input: a bug or a broken install, and its traceback is the report
        print(f"evosub replay: scoring the champion's episode failed:\n{errors[0]}",
              file=sys.stderr)
        return 1
    print(f"{champ['experiment']} champion (stage {champ['stage']}, evolved fitness "
          f"{champ['fitness']:.4f}): this episode (seed {seed}) scores {fitness[0]:.4f}"
          f" ({setup.task.name}, {scored.plan.steps} steps at most)")
    if result is not None:
        for line in result.lines(champ["experiment"]):
            print(line)
        for f in result.files:
            print(f"  wrote {f}")
    return 0


def run_graph(args: argparse.Namespace) -> int:
    """``evosub graph DIR``: the champion's evolved inhibition graph."""
    champion = load_champion(args.file)
    gmap, genes, champ = champion.gmap, champion.genes, champion.record
    controller = champion.controller()
    drives = [m.drives for m in controller.modules]
    out = Path(args.output) if args.output else Path(args.file) / "graph.png"
    path = graph_png(out, gmap.modules, drives, gmap.present(genes), gmap.evolvable(),
                     title=f"{champ['experiment']} champion (stage {champ['stage']}, fitness "
                           f"{champ['fitness']:.3f}): evolved inhibition graph")
    print(f"wrote {path}")
    return 0


def cmd_plot(args: argparse.Namespace) -> int:
    thresholds = {f"{v:g}": v for v in args.threshold or []}
    if len(args.dirs) == 1 and is_fleet_run(args.dirs[0]):
        print(f"wrote {fleet_plot(Path(args.dirs[0]), args.output and Path(args.output))}")
        return 0
    if len(args.dirs) == 1 and is_sweep(args.dirs[0]):
        path = plot_sweep(args.dirs[0], args.output, args.title, thresholds)
        for seed, rows in sweep_runs(args.dirs[0]):
            print(f"seed {seed}: {len(rows)} generation(s), last best {rows[-1]['best']:.4f}")
        print(f"wrote {path}")
        return 0
    runs = [RunFolder(d).read_metrics() for d in args.dirs]
    if len(args.dirs) == 1:
        out = Path(args.output) if args.output else Path(args.dirs[0]) / "fitness.png"
        title = f"{Path(args.dirs[0]).name}: best and mean fitness"
    else:
        out = Path(args.output or "fitness.png")
        title = f"best and mean fitness, median and IQR over {len(runs)} runs"
    path = fitness_png(out, runs, title=args.title or title, thresholds=thresholds)
    for d, rows in zip(args.dirs, runs):
        last = rows[-1] if rows else None
        if last:
            print(f"{d}: {len(rows)} generation(s), last best {last['best']:.4f}, "
                  f"mean {last['mean']:.4f}")
    print(f"wrote {path}")
    return 0


__all__ = ["SpecError", "prepare_experiment", "run_graph",
           "run_replay"]
