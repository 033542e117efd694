"""R2 by hand: the collect architecture (the paper on evolution and learning, §1.5.1, stage 2).

Usage::

    python benchmarks/seed003_collect.py [--episodes 20] [--engines kinematic pybullet]
                                         [--readapt] [--out docs/results]

Before evolving stage 2, the world and the modules must let the architecture the paper
describes do the task: fitness above 1.5 ("at least one object has been picked up and
correctly released outside the arena", fig. 1.20). ``experiments/collect.yaml``'s second stage
— all seven modules with the file's hand-set activation genes and links, encoded as evolution
would encode them — is scored on seeded fresh episodes with the collect task and the behaviour
meter: objects grasped, grasped objects released outside the arena, full recharges, share of
the arena's 0.1 m cells visited.

``--readapt`` also plays ``experiments/readapt_identify.yaml`` (identify trained on 10 mm
objects among 25 mm ones, fig. 1.21) with learning on and frozen, and plots the performance
indicator over the life (``r2_identify_readapt.png``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from evosub.commands.episode import run_episode  # noqa: E402
from evosub.plots.figure import save_figure  # noqa: E402
from evosub.run.handset import load_hand_set, score_hand_set  # noqa: E402
from evosub.spec.experiment import load_experiment  # noqa: E402

EXPERIMENT = "collect"
STAGE = 1  # the collect stage: stage 1's four modules, then identify, grasp and release
COLUMNS = ("fitness", "objects_grasped", "objects_outside", "full_recharges", "coverage")
FIRST_SEED = 1000


def score(episodes: int, engine: str, overrides: tuple[str, ...] = ()) -> dict[str, np.ndarray]:
    """``{column: (episodes,)}`` of the hand-set collect architecture on ``engine``."""
    result = score_hand_set(load_hand_set(EXPERIMENT, overrides), episodes, engine, FIRST_SEED,
                            stage=STAGE)
    assert result.behaviour is not None  # a scene: it has an arena and objects
    return {"fitness": result.fitness, **result.behaviour.table()}


def table(rows: dict[str, dict[str, np.ndarray]], episodes: int) -> list[str]:
    """Markdown: one row per engine, means over the episodes."""
    out = [f"{episodes} episodes (seeds {FIRST_SEED}–{FIRST_SEED + episodes - 1}):", "",
           "| engine | fitness | episodes above 1.5 | objects grasped | released outside | "
           "full recharges | share of cells visited |", "|---|---|---|---|---|---|---|"]
    for engine, cols in rows.items():
        f = cols["fitness"]
        rest = " | ".join(f"{cols[c].mean():.2f}" for c in COLUMNS[1:])
        out.append(f"| {engine} | {f.mean():.3f} ± {f.std():.3f} | {(f > 1.5).sum()} of "
                   f"{len(f)} | {rest} |")
    return out


def readapt_curves(batch: int = 8) -> dict[str, np.ndarray]:
    """identify's performance indicator ``(steps,)`` (mean over ``batch`` robots) among 25 mm
    objects, learning on and frozen (the battery held full: identify is what is measured)."""
    curves = {}
    for learning in ("on", "off"):
        experiment = load_hand_set(
            "readapt_identify", (f"architecture.modules.identify.config.learning='{learning}'",))
        with experiment.make_world(batch) as world:
            controller = experiment.make_controller()
            learner = next(m for m in controller.modules if m.name == "identify").generator
            indicator: list[float] = []

            def watch(t: int, obs: dict, commands: dict, learner=learner,
                      indicator=indicator, world=world) -> None:
                world.set_battery(1.0)
                indicator.append(float(learner.window.mean.mean()))

            run_episode(world, controller, list(range(batch)), experiment.plan().steps,
                        on_step=watch)
        curves[learning] = np.array(indicator)
    return curves


def readapt_png(curves: dict[str, np.ndarray], path: Path) -> Path:
    """Fig. 1.21's curve: the performance indicator over the life, learning on and frozen."""
    dt = load_experiment("readapt_identify").spec.episode.control_dt or 0.0
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for learning, curve in curves.items():
        label = "learning during life" if learning == "on" else "learning frozen"
        ax.plot(np.arange(len(curve)) * dt / 60.0, curve, label=label)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("simulated minutes")
    ax.set_ylabel("performance indicator (±1, window 30)")
    ax.set_ylim(-1.05, 1.05)
    ax.legend(loc="lower right")
    ax.set_title("identify, trained on 10 mm objects, among 25 mm ones (8 robots)")
    return save_figure(fig, path)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--engines", nargs="+", default=["kinematic", "pybullet"])
    ap.add_argument("--readapt", action="store_true", help="also identify's re-adaptation")
    ap.add_argument("--out", type=Path, help="write r2_handset.md (and the figure) here")
    args = ap.parse_args(argv)
    rows = {engine: score(args.episodes, engine) for engine in args.engines}
    lines = [*table(rows, args.episodes), ""]
    if args.readapt:
        curves = readapt_curves()
        lines += ["identify's performance indicator among 25 mm objects (8 robots, mean over "
                  "the robots):", ""]
        for learning, curve in curves.items():
            n = len(curve)
            lines.append(f"- learning {learning}: first tenth {curve[: n // 10].mean():+.2f}, "
                         f"last half {curve[n // 2:].mean():+.2f}")
        lines.append("")
    print("\n".join(lines))
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "r2_handset.md").write_text("\n".join(lines))
        if args.readapt:
            print(f"wrote {readapt_png(curves, args.out / 'r2_identify_readapt.png')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
