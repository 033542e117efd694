"""The co-evolution side of the CLI: ``evosub evolve`` / ``resume`` of a roles experiment
(:mod:`evosub.spec.roles`), and ``evosub ciao RUN`` — the master tournament and the run's
relative-performance index.

:mod:`evosub.commands.runs` hands a file (or run folder) that declares ``roles:`` here; the
flags mean what they mean for any experiment, except those that have no sense with several
populations (``--stage``, ``--seeds``), which are refused in one line.
"""

from __future__ import annotations

import argparse
import csv
import io
import sys
from pathlib import Path

from evosub.commands.progress import ProgressDisplay
from evosub.errors import SpecError
from evosub.files import write_text
from evosub.plots.coevolution import ciao_png
from evosub.run.ciao import master_tournament, run_index
from evosub.run.coevolve import CoevolutionSummary, coevolve, resume_coevolution
from evosub.run.folder import RunFolder
from evosub.spec.roles import declares_roles, load_roles_experiment

EXIT_INTERRUPTED = 130


def is_roles_run(folder: str | Path) -> bool:
    """Whether ``folder`` is the run folder of a roles experiment."""
    spec = RunFolder(folder).spec_path
    return spec.is_file() and declares_roles(spec)


def _report(summary: CoevolutionSummary) -> None:
    folder = summary.folder
    for name, rows in summary.metrics.items():
        if rows:
            last = rows[-1]
            print(f"{name}: {len(rows)} generation(s); last generation best {last['best']:.4f}, "
                  f"mean {last['mean']:.4f}")
    print(f"{summary.seconds:.1f} s co-evolving")
    print(f"  {folder / 'spec.yaml'}")
    print(f"  {folder / 'checkpoints'}")
    print(f"  {folder / 'fitness.png'}")
    for name in summary.metrics:
        print(f"  {folder / name} (metrics.csv, champion.json, champions.npz)")


def _interrupted(out: str | Path) -> int:
    """Ctrl-C: one line saying how far the run got and how to continue it; exit status 130."""
    folder = RunFolder(out)
    try:
        done = len(folder.load_checkpoint().meta.get("roles", {}).popitem()[1]["metrics"])
    except (SpecError, KeyError, IndexError):
        done = 0
    where = f"after generation {done}" if done else "before the first generation finished"
    print(f"interrupted {where}; continue with: evosub resume {folder.path}", file=sys.stderr)
    return EXIT_INTERRUPTED


def cmd_coevolve(args: argparse.Namespace, path: Path, display: ProgressDisplay) -> int:
    """``evosub evolve`` of a roles experiment."""
    for flag, value in (("--seeds", args.seeds), ("--stage", args.stage)):
        if value is not None:
            raise SpecError(flag, 0, "", f"{path.name} co-evolves several populations; "
                            f"{flag} is for single-population experiments (run one seed at a "
                            "time with --seed)")
    sets = list(args.set or [])
    for key, value in (("seed", args.seed), ("generations", args.generations),
                       ("population", args.population)):
        if value is not None:
            sets.append(f"evolution.{key}={value}")
    experiment = load_roles_experiment(path, sets)
    out = args.out or str(Path("runs") / experiment.spec.name)
    try:
        summary = coevolve(experiment, out, workers=args.workers, progress=display.evolution,
                           force=args.force, backend=args.backend, address=args.address)
    except KeyboardInterrupt:
        return _interrupted(out)
    _report(summary)
    return 0


def cmd_coresume(args: argparse.Namespace, display: ProgressDisplay) -> int:
    """``evosub resume`` of a roles run."""
    try:
        summary = resume_coevolution(args.dir, workers=args.workers,
                                     generations=args.generations, progress=display.evolution,
                                     backend=args.backend, address=args.address)
    except KeyboardInterrupt:
        return _interrupted(args.dir)
    _report(summary)
    return 0


def cmd_ciao(args: argparse.Namespace) -> int:
    """``evosub ciao RUN``: the master tournament (CSV + PNG) and the relative index."""
    folder = Path(args.dir)
    if not is_roles_run(folder):
        raise SpecError(str(folder), 0, "", "not the run folder of a roles experiment "
                        "(expected what evosub evolve writes for a file with roles:)")
    display = ProgressDisplay(quiet=args.quiet, verbose=args.verbose)

    def counter(done: int, total: int) -> None:
        display.advance("master tournament", done, total, "meetings")

    result = master_tournament(folder, trials=args.trials, engine=args.engine,
                               every=args.every, tick=counter)
    display.finish()
    names, first = result.names, result.first
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([f"{names[0]}_generation", f"{names[1]}_generation",
                     f"{names[0]}_fitness", f"{names[1]}_fitness"])
    ga, gb = result.generations
    for i, a in enumerate(ga):
        for j, b in enumerate(gb):
            writer.writerow([int(a), int(b), repr(float(first[i, j])),
                             repr(float(result.second[i, j]))])
    png_path = Path(args.output) if args.output else folder / "ciao.png"
    csv_path = write_text(png_path.with_suffix(".csv"), buf.getvalue())
    index = run_index(folder)
    png = ciao_png(png_path, first, names, generations=result.generations,
                   title=f"{folder.name}: master tournament ({args.trials} tournament(s) per "
                         f"cell); relative performance {index:+.0f}")
    print(f"relative performance index ({names[0]} vs {names[1]}, population means): "
          f"{index:+.2f}")
    print(f"{names[0]} fitness over the tournament: mean {first.mean():.4f}; on the diagonal "
          f"(same generation) {first.diagonal().mean():.4f}")
    print(f"  wrote {csv_path}")
    print(f"  wrote {png}")
    return 0

