"""R5's report (the CTRNN paper §3): fitness over generations and memory-or-clock per champion.

Usage::

    python benchmarks/seed004_r5.py RUN_DIR [RUN_DIR ...] --out docs/results [--epochs N]

For the runs of ``experiments/ctrnn_line.yaml`` given, it prints and writes:

- ``r5_fitness.png``: the best individual's and the population's mean fitness per generation,
  mean ± sd over the runs (the paper's fig. 5 draws the same two curves, averaged over its 10
  replications), every run's best as a thin line, and the validation scores (pybullet) of the
  generations that were re-checked;
- a table (Markdown, to paste in ``docs/results/README.md``) of every run: best ever in
  training, its champion (the best by validation score), wall time, and the champion re-scored
  in pybullet on ``N`` fresh epochs that start with the reward on the left and ``N`` that start
  on the right.

**Memory or clock.** The reward stays 3 trials on its first side, then moves to the other for
3. A *clock* — go one way in trials 1–3 and the other in 4–6, whatever the floor says — scores
well in epochs that start on the side it goes first and 0 in the others (its f1 or f2 is 0). A
robot that *remembers* where the floor sensor lit up scores in both. The paper says nothing
numeric about it; the rule here (chosen): **memory** when the champion's mean on both starting
sides is at least 0.25 and the weaker side reaches half the stronger; **clock** when one side is
below 0.1 and the other above 0.25; **neither** otherwise (it finds little either way).
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np

from evosub.run.champion import load_champion
from evosub.run.evaluate import ChunkEvaluator
from evosub.run.folder import RunFolder

FRESH = 2000  # first episode seed: never one evolution or validation used
MEMORY_FLOOR, CLOCK_CEILING = 0.25, 0.1


def side_scores(folder: Path, epochs: int, engine: str) -> tuple[np.ndarray, np.ndarray]:
    """The champion's fitness on ``epochs`` fresh epochs starting left, and as many right."""
    champion = load_champion(folder)
    setup = champion.setup
    plan = setup.plan
    assert plan.reward is not None, "R5's line world has a reward schedule"
    # two epochs 'by_epoch': epoch index 0 starts on the first zone (left), 1 on the second
    plan = replace(plan, epochs=2, reward=replace(plan.reward, first="by_epoch"))
    evaluator = ChunkEvaluator(replace(setup, plan=plan, engine=engine, batch=2 * epochs))
    try:
        seeds = [FRESH + k for k in range(epochs)] * 2
        index = [0] * epochs + [1] * epochs
        fit, errors = evaluator.fitness_for_seeds(np.tile(champion.genes, (2 * epochs, 1)),
                                                  seeds, index)
    finally:
        evaluator.close()
    if errors:
        raise RuntimeError(errors[0])
    return fit[:epochs], fit[epochs:]


def verdict(left: float, right: float) -> str:
    low, high = sorted((left, right))
    if low >= MEMORY_FLOOR and low >= 0.5 * high:
        return "memory"
    if low < CLOCK_CEILING and high > MEMORY_FLOOR:
        return "clock"
    return "neither"


def plot(runs: list[list[dict]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    length = min(len(rows) for rows in runs)
    best = np.array([[r["best"] for r in rows[:length]] for rows in runs])
    mean = np.array([[r["mean"] for r in rows[:length]] for rows in runs])
    x = np.arange(length)
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    for row in best:
        ax.plot(x, row, color="#1f77b4", lw=0.5, alpha=0.35)
    for values, colour, label in ((best, "#1f77b4", "best"), (mean, "#ff7f0e", "population mean")):
        m, s = values.mean(0), values.std(0)
        ax.plot(x, m, color=colour, lw=1.8, label=f"{label} (mean of {len(runs)} runs)")
        ax.fill_between(x, m - s, m + s, color=colour, alpha=0.2, lw=0)
    checked = [(r["generation"], r["validation"]) for rows in runs for r in rows[:length]
               if "validation" in r and np.isfinite(r["validation"])]
    if checked:
        g, v = np.array(checked).T
        ax.scatter(g, v, s=6, color="#2ca02c", label="generation's best in pybullet (validation)")
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness")
    ax.set_ylim(0, 1)
    ax.set_title("R5: CTRNN on the line (ctrnn_line.yaml), kinematic engine; cf. the "
                 "paper's fig. 5")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, default=Path("docs/results"))
    parser.add_argument("--epochs", type=int, default=10, help="fresh epochs per starting side")
    parser.add_argument("--engine", default="pybullet")
    args = parser.parse_args(argv)
    metrics = [RunFolder(r).read_metrics() for r in args.runs]
    args.out.mkdir(parents=True, exist_ok=True)
    plot(metrics, args.out / "r5_fitness.png")
    print(f"wrote {args.out / 'r5_fitness.png'}")
    print("| run | best ever (gen) | last best / mean | champion: gen, validation | "
          f"left-first | right-first ({args.epochs} fresh epochs each, {args.engine}) | "
          "verdict | wall |")
    print("|---|---|---|---|---|---|---|---|")
    verdicts = []
    for folder, rows in zip(args.runs, metrics):
        left, right = side_scores(folder, args.epochs, args.engine)
        record = load_champion(folder).record
        best = max(rows, key=lambda r: r["best"])
        v = verdict(left.mean(), right.mean())
        verdicts.append(v)
        print(f"| {folder.name} | {best['best']:.3f} ({best['generation']}) | "
              f"{rows[-1]['best']:.3f} / {rows[-1]['mean']:.3f} | "
              f"{record.get('found_in_generation', '?')}, {record['fitness']:.3f} | "
              f"{left.mean():.3f} ± {left.std():.3f} | {right.mean():.3f} ± {right.std():.3f} | "
              f"{v} | {sum(r['seconds'] for r in rows):,.0f} s |")
    final_best = np.array([rows[-1]["best"] for rows in metrics])
    final_mean = np.array([rows[-1]["mean"] for rows in metrics])
    print(f"\nlast generation over {len(metrics)} runs: best {final_best.mean():.3f} ± "
          f"{final_best.std():.3f}, population mean {final_mean.mean():.3f} ± "
          f"{final_mean.std():.3f}; " + ", ".join(
              f"{verdicts.count(k)} {k}" for k in ("memory", "clock", "neither")))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
