"""``evosub study FILE --out DIR``: train in each world and in all of them, test everywhere.

A study (:mod:`evosub.spec.study`) is a set of ordinary runs of one experiment — one trained in
each world alone, and combined ones trained in all worlds at once (``evolution.worlds`` with
``mean``, ``worst`` or ``random``) — in ``DIR/runs/<label>/``, each an ordinary run folder
(``evosub replay``, ``resume`` and ``assess`` take them). The runs advance in ``rounds``: in
round ``k`` each is evolved, or resumed bit-identically, up to ``k/rounds`` of its budget, so
every run is equally far when a study is stopped; running the command again continues it.

After every round the report is written: every run's champion is played once in every world
on each test engine (the worlds are the experiment's retimed scenes; the episode seed is
``SeedSequence([run seed, 0, 0, 0])``, which in a noise-free scene with a fixed start changes
nothing) and the scores go to ``table.csv`` and ``table.md`` — rows the runs, columns the
worlds, then the mean and the worst over them — with ``matrix_<engine>.png`` (the heat map),
``paths_<run>.png`` (the champion's path through every world, on the last test engine),
``worlds.png`` and ``curves.png`` (best and mean fitness per generation of every run).
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

from evosub.errors import SpecError
from evosub.files import write_text
from evosub.plots.study import curves_png, matrix_png, worlds_png
from evosub.run.backends import check_backend
from evosub.run.champion import RunChampion, load_champion
from evosub.run.evolve import evolve, resume
from evosub.run.folder import RunFolder
from evosub.run.setup import episode_seed, install
from evosub.spec.experiment import Experiment, resolve_world
from evosub.spec.layouts import write_layouts
from evosub.spec.study import Study, StudyRun, study_runs, study_scenes
from evosub.worlds.engines import make_world
from evosub.worlds.episode import SignalActuators, play
from evosub.worlds.scene import SceneSpec
from evosub.worlds.tasks import arena_bounds, scene_walls

Prepare = Callable[..., Experiment]  # commands.runs.prepare_experiment
Say = Callable[[str], None]


def _done(folder: Path) -> int:
    """Generations a run folder has finished (0 without a checkpoint)."""
    run = RunFolder(folder)
    if not (run.path / "metrics.csv").exists():
        return 0
    try:
        run.load_checkpoint()
    except SpecError:
        return 0
    return len(run.read_metrics())


def advance(run: StudyRun, study: Study, prepare: Prepare, target: int, workers: int,
            say: Say, backend: str = "process", address: str | None = None) -> None:
    """Evolve (or resume) ``run`` up to ``target`` generations, on ``workers`` of
    ``backend`` (:data:`~evosub.run.backends.BACKENDS`)."""
    done = _done(run.folder)
    if done >= target:
        return
    say(f"{run.label}: generations {done} -> {target}")
    if done == 0:
        experiment = prepare(str(study.experiment_path()), list(run.sets), generations=target)
        evolve(experiment, run.folder, workers=workers, force=True, backend=backend,
               address=address)
    else:
        resume(run.folder, workers=workers, generations=target, backend=backend,
               address=address)


def play_champion(champion: RunChampion, scene: SceneSpec, engine: str
                  ) -> tuple[float, np.ndarray]:
    """The champion's fitness in ``scene`` on ``engine`` and its path ``(T + 1, 2)``."""
    setup = replace(champion.setup, world=scene, worlds=(), engine=engine)
    world = make_world(scene, 1, engine)
    try:
        controller = setup.controller()
        install(controller, setup.gmap, champion.genes[None])
        task = setup.task.build(life=setup.plan.steps)
        task.reset(1, arena_bounds(scene.arena.segments()))
        task.see_walls(scene_walls(scene))
        path: list[np.ndarray] = []

        def start(trial: int, side: np.ndarray) -> None:
            del trial, side
            path.append(world.poses()[0, 0, :2].copy())

        def record(t: int, obs: dict, commands: dict) -> None:
            del t, obs, commands
            path.append(world.poses()[0, 0, :2].copy())

        seed = episode_seed(setup.run_seed, 0, 0, 0)
        policy = SignalActuators(controller, setup.signals) if setup.signals else controller
        play(world, policy, [seed], setup.plan, task=task, on_trial=start, on_step=record)
        return float(task.fitness()[0]), np.array(path)
    finally:
        world.close()


def report(study: Study, out: Path, runs: list[StudyRun], scenes: list[SceneSpec],
           engines: tuple[str, ...], say: Say) -> list[Path]:
    """Test every run's champion in every world; write the table and the figures."""
    labels = list(study.spec.world_labels)
    written = [worlds_png(out / "worlds.png", scenes, labels, title=study.spec.name)]
    rows: list[dict[str, object]] = []
    curves = {}
    cell = None
    for run in runs:
        if _done(run.folder) == 0:
            continue
        champion = load_champion(run.folder)
        cell = champion.setup.task.params.get("cell", cell)
        reach = float(champion.setup.task.params.get("reach", 0.0))
        generations = len(RunFolder(run.folder).read_metrics())
        curves[run.label] = RunFolder(run.folder).read_metrics()
        for engine in engines:
            scored = [play_champion(champion, scene, engine) for scene in scenes]
            scores = [s for s, _ in scored]
            rows.append({"engine": engine, "run": run.label, "generations": generations,
                         **dict(zip(labels, scores)),
                         "mean": float(np.mean(scores)), "worst": float(np.min(scores))})
            if engine == engines[-1]:
                written.append(worlds_png(
                    out / f"paths_{run.label}.png", scenes, labels, [p for _, p in scored],
                    scores, cell, title=f"{study.spec.name}: champion of run {run.label} "
                    f"({engine}; mean {np.mean(scores):.0%}, worst {np.min(scores):.0%})",
                    reach=reach))
        say(f"tested the champion of {run.label} ({generations} generations)")
    if not rows:
        return written
    columns = ["engine", "run", "generations", *labels, "mean", "worst"]
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: f"{v:.4f}" if isinstance(v, float) else v for k, v in row.items()})
    written.append(write_text(out / "table.csv", buf.getvalue()))
    written.append(write_text(out / "table.md", _markdown(rows, labels, engines)))
    for engine in engines:
        mine = [r for r in rows if r["engine"] == engine]
        values = np.array([[float(r[k]) for k in [*labels, "mean", "worst"]]  # type: ignore[arg-type]
                           for r in mine])
        written.append(matrix_png(out / f"matrix_{engine}.png", values,
                                  [str(r["run"]) for r in mine], [*labels, "mean", "worst"],
                                  title=f"{study.spec.name} ({engine})"))
    written.append(curves_png(out / "curves.png", curves, title=study.spec.name))
    if study.spec.held_out:
        written += held_out_report(study, out, runs, rows, engines[0], say)
    return written


def held_out_report(study: Study, out: Path, runs: list[StudyRun],
                    rows: list[dict[str, object]], engine: str, say: Say) -> list[Path]:
    """Every champion on generated layouts no run trained in: the generality gap.

    Writes ``held_out/held_out_NN.yaml`` (the layouts), ``held_out.csv`` and
    ``held_out.md`` (per run: the mean over the study's worlds, the mean and the worst over the
    held-out layouts, and the gap between the two means) and ``held_out.png``.
    """
    base = load_champion(next(r.folder for r in runs if _done(r.folder))).experiment
    files = write_layouts(out / "held_out", study.spec.held_out, study.spec.held_out_seed)
    scenes = []
    for path in files:
        scene = resolve_world(base.spec, path.parent, study.source, str(path.resolve()),
                              ("held_out",))
        assert isinstance(scene, SceneSpec)
        scenes.append(scene)
    table: list[dict[str, float | str]] = []
    for run in runs:
        if _done(run.folder) == 0:
            continue
        champion = load_champion(run.folder)
        scores = [play_champion(champion, scene, engine)[0] for scene in scenes]
        trained = next(float(r["mean"]) for r in rows  # type: ignore[arg-type]
                       if r["run"] == run.label and r["engine"] == engine)
        table.append({"run": run.label, "study_mean": trained,
                      "held_out_mean": float(np.mean(scores)),
                      "held_out_worst": float(np.min(scores)),
                      "gap": trained - float(np.mean(scores)),
                      **{p.stem: s for p, s in zip(files, scores)}})
        say(f"tested the champion of {run.label} on {len(scenes)} held-out layouts")
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(table[0]), lineterminator="\n")
    writer.writeheader()
    for row in table:
        writer.writerow({k: f"{v:.4f}" if isinstance(v, float) else v for k, v in row.items()})
    lines = [f"**held out** ({engine}; {len(scenes)} generated layouts, coverage %)\n",
             "| trained | study worlds, mean | held out, mean | held out, worst | gap |",
             "|---|---:|---:|---:|---:|"]
    for row in table:
        pct = [100 * float(row[k]) for k in ("study_mean", "held_out_mean", "held_out_worst")]
        lines.append(f"| {row['run']} | {pct[0]:.0f} | {pct[1]:.0f} | {pct[2]:.0f} | "
                     f"{round(100 * float(row['gap'])):+d} |")  # +0, never -0
    return [write_text(out / "held_out.csv", buf.getvalue()),
            write_text(out / "held_out.md", "\n".join(lines) + "\n"),
            worlds_png(out / "held_out.png", scenes, [p.stem for p in files],
                       title=f"{study.spec.name}: held-out layouts")]


def _markdown(rows: list[dict[str, object]], labels: list[str], engines: tuple[str, ...]) -> str:
    """One table per engine: coverage in percent, the best of each column in bold."""
    out = []
    keys = [*labels, "mean", "worst"]
    for engine in engines:
        mine = [r for r in rows if r["engine"] == engine]
        best = {k: max(float(r[k]) for r in mine) for k in keys}  # type: ignore[arg-type]
        out.append(f"**{engine}** (coverage, %; rows: trained in; the best of each column "
                   "in bold)\n")
        out.append("| trained | gens | " + " | ".join(keys) + " |")
        out.append("|---|---:|" + "---:|" * len(keys))
        for r in mine:
            cells = []
            for k in keys:
                v = float(r[k])  # type: ignore[arg-type]
                text = f"{100 * v:.0f}" if math.isfinite(v) else "–"
                cells.append(f"**{text}**" if v == best[k] else text)
            out.append(f"| {r['run']} | {r['generations']} | " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out)


def run_study(study: Study, out: str | Path, prepare: Prepare, workers: int = 1,
              report_only: bool = False, say: Say = print, backend: str = "process",
              address: str | None = None) -> list[Path]:
    """Run (or continue) the study into ``out`` round by round, reporting after each round;
    with ``report_only`` just test the champions so far. Every run evaluates on ``workers``
    of ``backend`` (checked before anything is written)."""
    check_backend(backend, address)
    out = Path(out)
    base = prepare(str(study.experiment_path()), list(study.spec.sets))
    scenes = study_scenes(study, base)
    runs = study_runs(study, out)
    for run in runs:  # every run's experiment checks before anything is evaluated
        prepare(str(study.experiment_path()), list(run.sets))
    engines = study.spec.test_engines
    if report_only:
        return report(study, out, runs, scenes, engines, say)
    budget = int(base.spec.evolution.generations)
    rounds = study.spec.rounds
    written: list[Path] = []
    for k in range(1, rounds + 1):
        target = math.ceil(budget * k / rounds)
        for run in runs:
            advance(run, study, prepare, target, workers, say, backend, address)
        # the slow test engines only once every run has its whole budget
        written = report(study, out, runs, scenes, engines if k == rounds else engines[:1], say)
        say(f"round {k}/{rounds}: every run at {target} generation(s); report in {out}")
    return written
