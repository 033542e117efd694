"""Seed sweeps: ``evosub evolve FILE --seeds 0-9 --out DIR``.

A result of evolution is a distribution over run seeds, never one run (the seed papers report
means over 3 or 10 replications). A sweep evolves the same experiment once per seed into
``DIR/seed-S`` — each an ordinary run folder, replayable, resumable — and summarises them:

- ``DIR/sweep.json``: the experiment, the seeds asked for, and each finished seed's result;
  written after every seed, so a sweep stopped half-way re-runs only what is left — a finished
  seed is skipped, a started one resumed from its checkpoint;
- ``DIR/sweep.csv`` and ``DIR/sweep.md``: per seed the generations run, the best training
  fitness of any generation and the champion's score (its validation score when the experiment
  validates, else its training fitness), with the median and interquartile range over seeds;
- ``DIR/fitness.png``: best, mean (and validation) fitness per generation, median over seeds
  with the IQR shaded — what ``evosub plot DIR`` redraws;
- ``DIR/lockstep.log`` with ``--lockstep``: the set's progress lines and the records of the
  evaluation the runs share (each run's own lines are in its ``seed-S/evolve.log``).
"""

from __future__ import annotations

import csv
import io
import json
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from evosub.commands.progress import ProgressDisplay
from evosub.errors import SpecError
from evosub.files import write_text
from evosub.plots.fitness import fitness_png
from evosub.run.backends import check_backend
from evosub.run.evolve import RunSummary, evolve, resume
from evosub.run.folder import RunError, RunFolder
from evosub.run.lockstep import evolve_lockstep
from evosub.run.runlog import set_log_to
from evosub.spec.experiment import Experiment

SWEEP_FILE = "sweep.json"
LOCKSTEP_LOG = "lockstep.log"
"""The log of a sweep evolved in lockstep: the set's lines (each run's are in its evolve.log)."""
SWEEP_KIND = "evosub.sweep"
_RANGE = re.compile(r"^(\d+)(?:-(\d+))?$")


def parse_seeds(text: str) -> list[int]:
    """``"0-9"``, ``"0,3,7"``, ``"0-4,10"`` → the seeds in order, each once.

    Raises:
        SpecError: anything else (``--seeds``: what was expected).
    """
    seeds: list[int] = []
    for part in text.split(","):
        match = _RANGE.match(part.strip())
        if match is None:
            raise SpecError("--seeds", 0, "", f"{text!r} is not a list of seeds (expected e.g. "
                                              "0-9, 0,3,7 or 0-4,10)")
        lo = int(match.group(1))
        hi = int(match.group(2) or lo)
        if hi < lo:
            raise SpecError("--seeds", 0, "", f"{part!r} counts down (expected low-high)")
        seeds += [s for s in range(lo, hi + 1) if s not in seeds]
    return seeds


def seed_folder(out: Path, seed: int) -> Path:
    """Where seed ``seed`` of the sweep in ``out`` is evolved."""
    return out / f"seed-{seed}"


def is_sweep(path: str | Path) -> bool:
    """Whether ``path`` is a sweep folder (it holds ``sweep.json``)."""
    return (Path(path) / SWEEP_FILE).is_file()


def read_sweep(path: str | Path) -> dict[str, Any]:
    """``sweep.json`` of the sweep folder ``path``."""
    file = Path(path) / SWEEP_FILE
    try:
        data = json.loads(file.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise RunError(file, f"unreadable sweep file ({exc})") from None
    if not isinstance(data, dict) or data.get("kind") != SWEEP_KIND:
        raise RunError(file, "not an evosub sweep file")
    return data


def sweep_runs(path: str | Path) -> list[tuple[int, list[dict[str, Any]]]]:
    """``(seed, metrics rows)`` of every seed of the sweep in ``path`` that has metrics."""
    data = read_sweep(path)
    out = []
    for seed in data["seeds"]:
        folder = RunFolder(seed_folder(Path(path), int(seed)))
        if (folder.path / "metrics.csv").is_file():
            out.append((int(seed), folder.read_metrics()))
    return out


def sweep(
    make: Callable[[int], Experiment],
    seeds: list[int],
    out: str | Path,
    workers: int = 1,
    display: ProgressDisplay | None = None,
    lockstep: bool = False,
    backend: str = "process",
    address: str | None = None,
) -> list[dict[str, Any]]:
    """Evolve one run per seed into ``out/seed-S`` (``make(S)`` gives seed S's experiment),
    skipping finished seeds and resuming started ones; write the summary; return its rows.

    ``display`` shows each seed's progress, its lines prefixed by the seed. With ``lockstep``
    the seeds left are evolved together (:mod:`evosub.run.lockstep`): the same run folders,
    one evaluation per generation for all of them. Every run evaluates on ``workers`` workers
    of ``backend`` (``address``: the Ray cluster), as ``evosub evolve --seed S`` would."""
    show = ProgressDisplay(quiet=True) if display is None else display
    progress = show.evolution
    out = Path(out)
    first = make(seeds[0])
    check_backend(backend, address)  # before anything is written
    state = read_sweep(out) if is_sweep(out) else None
    if state is not None and state["experiment"] != first.spec.name:
        raise RunError(out, f"holds a sweep of {state['experiment']!r}, not "
                            f"{first.spec.name!r}: choose another --out")
    if state is None and out.exists() and any(out.iterdir()):
        raise RunError(out, "exists and is not a sweep folder: choose another --out")
    finished: dict[str, Any] = {} if state is None else dict(state["finished"])
    asked = list(dict.fromkeys([*(state["seeds"] if state else []), *seeds]))
    out.mkdir(parents=True, exist_ok=True)
    _write_state(out, first.spec.name, asked, finished)
    if lockstep:
        _lockstep(make, seeds, out, finished, workers, show, backend, address)
        _write_state(out, first.spec.name, asked, finished)
    for k, seed in enumerate([] if lockstep else seeds):
        show.prefix = ""
        where = f"seed {seed} ({k + 1}/{len(seeds)})"
        announce = show.line
        if str(seed) in finished:
            announce(f"{where}: finished before, skipped")
            continue
        folder = RunFolder(seed_folder(out, seed))
        if _started(folder):
            announce(f"{where}: resuming {folder.path}")
            show.prefix = f"seed {seed}: "
            summary = resume(folder.path, workers=workers, progress=progress, backend=backend,
                             address=address)
        else:
            announce(f"{where}: evolving into {folder.path}")
            show.prefix = f"seed {seed}: "
            summary = evolve(make(seed), folder.path, workers=workers, progress=progress,
                             force=folder.exists(),  # a folder with no checkpoint holds nothing
                             backend=backend, address=address)
        show.prefix = ""
        finished[str(seed)] = _result(summary)
        _write_state(out, first.spec.name, asked, finished)
    rows = [{"seed": int(s), **finished[str(s)]} for s in asked if str(s) in finished]
    write_summary(out, first.spec.name, rows)
    return rows


def _started(folder: RunFolder) -> bool:
    """Whether a seed's folder holds a run to resume (a checkpoint), not one to start."""
    return folder.exists() and folder.checkpoints.is_dir() and any(folder.checkpoints.iterdir())


def _lockstep(make: Callable[[int], Experiment], seeds: list[int], out: Path,
              finished: dict[str, Any], workers: int, show: ProgressDisplay, backend: str,
              address: str | None) -> None:
    """The seeds not ``finished`` evolved (or resumed) in lockstep; their results added."""
    left = [s for s in seeds if str(s) not in finished]
    with set_log_to(out / LOCKSTEP_LOG):  # the set's lines; each run's go to its evolve.log
        for seed in seeds:
            if str(seed) in finished:
                show.line(f"seed {seed}: finished before, skipped")
        if not left:
            return
        jobs = []
        for seed in left:
            folder = RunFolder(seed_folder(out, seed))
            jobs.append((folder.path, None if _started(folder) else make(seed)))
        resumed = [str(s) for s, (_, e) in zip(left, jobs, strict=True) if e is None]
        show.line(f"seeds {', '.join(map(str, left))} in lockstep into {out}"
                  + (f" (resuming seed {', '.join(resumed)})" if resumed else ""))
        summaries = evolve_lockstep(jobs, workers=workers, progress=show.evolution,
                                    backend=backend, address=address)
    for seed, summary in zip(left, summaries, strict=True):
        finished[str(seed)] = _result(summary)


def _result(summary: RunSummary) -> dict[str, Any]:
    best = max((float(r["best"]) for r in summary.metrics), default=float("nan"))
    return {"generations": len(summary.metrics), "best_fitness": best,
            "champion_score": float(summary.champion_fitness),
            "champion_stage": summary.champion_stage, "seconds": float(summary.seconds)}


def _write_state(out: Path, name: str, seeds: list[int], finished: dict[str, Any]) -> None:
    body = {"kind": SWEEP_KIND, "schema_version": 1, "experiment": name, "seeds": seeds,
            "finished": finished}
    write_text(out / SWEEP_FILE, json.dumps(body, indent=1) + "\n")


def _spread(values: list[float]) -> tuple[float, float, float]:
    if not values:
        return float("nan"), float("nan"), float("nan")
    lo, med, hi = np.percentile(np.asarray(values, dtype=float), [25, 50, 75])
    return float(med), float(lo), float(hi)


def write_summary(out: Path, name: str, rows: list[dict[str, Any]]) -> list[Path]:
    """``sweep.csv``, ``sweep.md`` and ``fitness.png`` of the sweep in ``out``."""
    columns = ["seed", "generations", "best_fitness", "champion_score", "champion_stage",
               "seconds"]
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: row[k] for k in columns})
    files = [write_text(out / "sweep.csv", buf.getvalue())]
    lines = [f"# {name}: {len(rows)} seed(s)", "",
             "| seed | generations | best training fitness | champion score | champion stage |",
             "|---:|---:|---:|---:|---|"]
    lines += [f"| {r['seed']} | {r['generations']} | {r['best_fitness']:.4f} | "
              f"{r['champion_score']:.4f} | {r['champion_stage']} |" for r in rows]
    for key, label in (("best_fitness", "best training fitness"),
                       ("champion_score", "champion score")):
        med, lo, hi = _spread([r[key] for r in rows])
        lines.append("")
        lines.append(f"{label}: median {med:.4f}, interquartile range {lo:.4f} to {hi:.4f}")
    lines += ["", "The champion score is the validation score when the experiment validates "
                  "(evolution.validation), else the champion's training fitness."]
    files.append(write_text(out / "sweep.md", "\n".join(lines) + "\n"))
    files.append(plot_sweep(out))
    return files


def plot_sweep(out: str | Path, path: str | Path | None = None, title: str | None = None,
               thresholds: dict[str, float] | None = None) -> Path:
    """The sweep's fitness per generation: median over seeds, IQR shaded."""
    runs = sweep_runs(out)
    if not runs:
        raise RunError(Path(out), "no seed of this sweep has finished a generation yet")
    name = read_sweep(out)["experiment"]
    seeds = ", ".join(str(s) for s, _ in runs)
    return fitness_png(Path(out) / "fitness.png" if path is None else path,
                       [rows for _, rows in runs],
                       title=title or f"{name}: median and IQR over {len(runs)} run seeds "
                                      f"({seeds})",
                       thresholds=thresholds)
