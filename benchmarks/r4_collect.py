"""Copy R4 run folders' results into docs/results/r4/<condition>-seed<S>/ (what gets committed).

Usage::

    python benchmarks/r4_collect.py runs/r4 --out docs/results/r4 [--ciao-every 2]
                                    [--replay-tournaments 3] [--unfinished]

For every run ``ROOT/<condition>/seed-<S>`` that is finished (``finished.json``; with
``--unfinished`` also those still going, marked so) it writes, per run: ``spec.yaml``; per role
``metrics.csv``, ``champion.json`` and ``champion.genome.json`` (the last generation's
champion); ``fitness.png`` (population mean and best of both roles, as fig. 1.13);
``ciao.png`` / ``ciao.csv`` (the master tournament, every ``--ciao-every``-th generation, as
``evosub ciao`` plays it); ``replay.png`` (the last generation's champions'
tournaments, ``benchmarks/r4_replay.py``); and ``index.json`` — the relative-performance index
(:func:`evosub.run.ciao.run_index`), the generations it covers and whether the run finished.
Checkpoints are never copied.
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

from r4_replay import draw, replay

from evosub.files import write_text
from evosub.plots.coevolution import ciao_png, population_png
from evosub.run.ciao import master_tournament, run_index
from evosub.run.coevolve import load_run_roles
from evosub.run.folder import RunFolder


def collect(run: Path, out: Path, ciao_every: int, tournaments: int) -> dict:
    names = load_run_roles(RunFolder(run)).names
    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(run / "spec.yaml", out / "spec.yaml")
    metrics = {}
    for name in names:
        (out / name).mkdir(exist_ok=True)
        for file in ("metrics.csv", "champion.json", "champion.genome.json"):
            shutil.copyfile(run / name / file, out / name / file)
        metrics[name] = RunFolder(run / name).read_metrics()
    generations = len(metrics[names[0]])
    finished = RunFolder(run).finished
    label = f"{run.parent.name} {run.name}" + ("" if finished else
                                               f" (unfinished: {generations} generations)")
    population_png(out / "fitness.png", metrics, title=f"R4 {label}: population fitness")
    t = master_tournament(run, every=ciao_every)
    ciao_png(out / "ciao.png", t.first, t.names, generations=t.generations,
             title=f"R4 {label}: master tournament, every {ciao_every} generations")
    rows = ["first_generation,second_generation,first_fitness,second_fitness"]
    for i, gi in enumerate(t.generations[0]):
        for j, gj in enumerate(t.generations[1]):
            rows.append(f"{gi},{gj},{t.first[i, j]:.6f},{t.second[i, j]:.6f}")
    write_text(out / "ciao.csv", "\n".join(rows) + "\n")
    paths, scores, g, pair = replay(run, None, tournaments, None)
    draw(out / "replay.png", run, paths, scores, g, pair)
    index = {"run": f"{run.parent.name}/{run.name}", "index": run_index(run),
             "generations": generations, "finished": finished,
             "index_note": "predator population mean above the prey's minus below, "
                           "scaled to 100 generations",
             "replay_generation": g,
             "replay_steps": [len(p) for p in paths],
             "replay_fitness": [[float(v) for v in s] for s in scores],
             "ciao_mean_first": float(t.first.mean())}
    write_text(out / "index.json", json.dumps(index, indent=1) + "\n")
    return index


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("root", type=Path)
    parser.add_argument("--out", type=Path, default=Path("docs/results/r4"))
    parser.add_argument("--ciao-every", type=int, default=2)
    parser.add_argument("--replay-tournaments", type=int, default=3)
    parser.add_argument("--unfinished", action="store_true")
    args = parser.parse_args()
    for run in sorted(args.root.glob("*/seed-*")):
        if not (run / "spec.yaml").is_file():
            continue
        if not RunFolder(run).finished and not args.unfinished:
            continue
        if not (run / load_run_roles(RunFolder(run)).names[0] / "champions.npz").is_file():
            continue
        dest = args.out / f"{run.parent.name}-{run.name.replace('seed-', 'seed')}"
        print(json.dumps(collect(run, dest, args.ciao_every, args.replay_tournaments)))


if __name__ == "__main__":
    main()
