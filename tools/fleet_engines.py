"""Replay committed R8 champions on both fleet engines: do they do on pybullet what they did
on the kinematic engine they evolved in? (docs/fleet.md, "Engines and speed".)

    python tools/fleet_engines.py [--runs avoid waypoints] [--seeds 20] [--out DIR]

For each run folder of ``docs/results/r8/``: its eight champions (``champions.json``) play
``--seeds`` trials of the run's ``episode.steps`` on each engine, trial ``s`` from
``SeedSequence([s, 2**32 - 7])`` (trial 0 is the one ``evosub replay`` shows). Printed per
run and engine: the share of robots alive at the end, the mean fitness, the waypoints
satisfied; and how far the engines agree: trials whose paths stay the same (every pose within
1e-6 m), the first step where a trial's paths part, robots that die at the same step. Written:
``RUN_engines.png``, trial 0's paths on both engines side by side, and ``engines.csv``.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
from pathlib import Path

import numpy as np

from evosub.files import write_text
from evosub.plots.figure import plt, save_figure
from evosub.plots.fleet import draw_fleet
from evosub.run.fleet_esp import Trials, network, play
from evosub.spec.fleet_experiment import FleetExperiment, check_fleet_experiment
from evosub.spec.fleet_experiment import FleetExperimentSpec as Spec
from evosub.spec.overrides import load_with_overrides

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "docs" / "results" / "r8"
ENGINES = ("kinematic", "pybullet")
REPLAY_TAG = 2**32 - 7  # evosub replay's second seed entry (evosub/commands/fleet.py)


def load(run: Path) -> tuple[FleetExperiment, np.ndarray]:
    """The run's experiment (its fleet world by stock name: the folder's path may be another
    checkout's) and its champions' genes ``(robots, n_params)``."""
    path = run / "spec.yaml"
    text = path.read_text(encoding="utf-8")
    fleet = next(line.split(":", 1)[1].strip() for line in text.splitlines()
                 if line.startswith("fleet:"))
    spec, source = load_with_overrides(Spec, path, [f"fleet={Path(fleet).stem}"])
    experiment = check_fleet_experiment(spec, source, path)
    record = json.loads((run / "champions.json").read_text(encoding="utf-8"))
    genes = np.zeros((len(experiment.scene.robots), len(record["robots"][0]["genes"])))
    for robot in record["robots"]:
        genes[int(robot["robot"])] = robot["genes"]
    return experiment, genes


def replay(experiment: FleetExperiment, genes: np.ndarray, seeds: int,
           engine: str) -> Trials:
    spec = experiment.spec
    params = np.broadcast_to(genes, (seeds, *genes.shape)).copy()
    return play(experiment.scene, spec.task.name, spec.task.params, spec.episode.steps, params,
                [np.random.SeedSequence([s, REPLAY_TAG]) for s in range(seeds)],
                network(experiment), record=True, engine=engine)


def deaths(living: np.ndarray) -> np.ndarray:
    """``(B, R)``: the step each robot died at (``T``: alive at the end)."""
    t = living.shape[0]
    dead = ~living
    return np.where(dead.any(axis=0), dead.argmax(axis=0), t)


def compare(run: str, experiment: FleetExperiment, out: dict[str, Trials]) -> dict:
    k, p = out["kinematic"], out["pybullet"]
    assert k.poses is not None and p.poses is not None
    assert k.living is not None and p.living is not None
    assert k.active is not None and p.active is not None
    n = min(len(k.poses), len(p.poses))  # a batch stops when all its robots are dead
    gap = np.abs(k.poses[:n, ..., :2] - p.poses[:n, ..., :2]).max(axis=(2, 3))  # (T, B)
    parted = gap > 1e-6
    first = np.where(parted.any(axis=0), parted.argmax(axis=0), -1)
    row = {"run": run, "trials": k.fitness.shape[0], "steps": experiment.spec.episode.steps,
           "same_paths": float((first < 0).mean()),
           "first_parting": ";".join(str(int(f)) for f in first if f >= 0),
           "same_death_step": float((deaths(k.living[:n]) == deaths(p.living[:n])).mean())}
    for name, trials in out.items():
        assert trials.active is not None
        row[f"alive_{name}"] = float(trials.alive.mean())
        row[f"fitness_{name}"] = float(trials.fitness.mean())
        row[f"waypoints_{name}"] = float((~trials.active[-1]).sum(axis=1).mean())
    return row


def figure(run: str, experiment: FleetExperiment, out: dict[str, Trials], path: Path) -> Path:
    scene = experiment.scene
    x0, y0, x1, y1 = scene.grid.grid.bounds
    width = 9.0
    fig, axes = plt.subplots(1, 2, figsize=(2 * width, width * (y1 - y0) / (x1 - x0) + 0.8))
    for ax, (name, trials) in zip(axes, out.items(), strict=True):
        assert trials.poses is not None and trials.active is not None
        alive = trials.alive[0]
        draw_fleet(ax, scene, trials.poses[:, 0], alive, trials.active[-1, 0], None,
                   title=f"{name}: {int(alive.sum())} of {len(alive)} alive, fitness "
                         f"{trials.fitness[0].mean():.3f} (trial 0, "
                         f"{len(trials.poses) - 1} steps)")
    fig.suptitle(f"R8 {run}: the committed champions replayed on both engines (hollow: "
                 "wrecks; discs 3x the robots' size)", fontsize=11)
    return save_figure(fig, path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", nargs="+", default=["avoid", "avoid_crash0.1", "waypoints",
                                                          "team_waypoints"])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--out", type=Path, default=RESULTS / "engines")
    args = parser.parse_args()
    rows = []
    for run in args.runs:
        experiment, genes = load(RESULTS / run)
        out = {e: replay(experiment, genes, args.seeds, e) for e in ENGINES}
        row = compare(run, experiment, out)
        rows.append(row)
        print(json.dumps(row))
        print(f"  wrote {figure(run, experiment, out, args.out / f'{run}_engines.png')}")
    table = args.out / "engines.csv"  # other runs' rows stay
    if table.is_file():
        with table.open(newline="", encoding="utf-8") as f:
            rows = [r for r in csv.DictReader(f) if r["run"] not in args.runs] + rows
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[-1]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    print(f"  wrote {write_text(table, buf.getvalue())}")


if __name__ == "__main__":
    main()
