"""Hand-set strategies in R1's world (the paper on evolution and learning, §1.5.1, stage 1).

Usage::

    python benchmarks/seed003_strategies.py [--episodes 20] [--engines kinematic pybullet]
                                            [--out docs/results]

Before evolving anything, the world must reward what the paper shows — a robot that explores
the arena and comes back to recharge — over the degenerate strategies a Φ fitness also pays for.
Three architectures, each ``experiments/recharge.yaml`` with its activation genes set by hand
(:data:`STRATEGIES`, as ``--set`` overrides), are scored on the same seeded fresh episodes with
the experiment's task and the behaviour meter (share of the 0.1 m cells visited, full
recharges, share of the life on the charger):

- **explore-and-return**: the experiment's own hand-set genes — wander always mildly active,
  follow the light when the battery is below about 0.4, recharge on the charger below about 0.7;
- **camper**: follow the light at every battery level (it stays by the charger);
- **sprinter**: never follow the light, never recharge (it runs until the battery is empty).

It prints a Markdown table per engine and, with ``--out``, writes ``r1_strategies.md`` and
``r1_strategies.png`` (one episode's path per strategy, coloured by the module driving).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from evosub.plots.figure import save_figure  # noqa: E402
from evosub.plots.trajectory import draw_scene  # noqa: E402
from evosub.run.handset import hand_set_genome, load_hand_set, score_hand_set  # noqa: E402
from evosub.run.setup import install, stage_setup  # noqa: E402
from evosub.worlds.episode import robot_view  # noqa: E402

EXPERIMENT = "recharge"
FOLLOW = "architecture.modules.follow_light.activation.params"
RECHARGE = "architecture.modules.recharge.activation.params"
# follow_light reads light[8], battery, its previous activation, bias; recharge reads
# ir[0:6], battery, floor, its previous activation, bias
STRATEGIES: dict[str, tuple[str, ...]] = {
    "explore-and-return": (),
    "camper": (f"{FOLLOW}=[0,0,0,0,0,0,0,0,0,0,4]",),
    "sprinter": (f"{FOLLOW}=[0,0,0,0,0,0,0,0,0,0,-10]", f"{RECHARGE}=[0,0,0,0,0,0,0,0,0,-10]"),
}
NO_RECHARGE = (
    f"architecture.modules.follow_light.activation={{evolve: false, params: {[0] * 10 + [-10]}}}",
    f"architecture.modules.recharge.activation={{evolve: false, params: {[0] * 9 + [-10]}}}",
)
"""``--set`` overrides that hold follow_light and recharge off, for evolution: the same
architecture, budget and task, for the best a robot that never recharges finds — R1's measured
no-recharge ceiling (``phi_ceiling_without_recharge`` is the bound in a world without walls)."""
COLUMNS = ("fitness", "coverage", "full_recharges", "charger_share")
FIRST_SEED = 1000


def score(name: str, episodes: int, engine: str) -> dict[str, np.ndarray]:
    """``{column: (episodes,)}`` of strategy ``name`` on ``engine``."""
    result = score_hand_set(load_hand_set(EXPERIMENT, STRATEGIES[name]), episodes, engine,
                            FIRST_SEED)
    assert result.behaviour is not None  # a scene: it has an arena
    return {"fitness": result.fitness, **result.behaviour.table()}


def table(rows: dict[str, dict[str, np.ndarray]], engine: str, episodes: int) -> list[str]:
    """Markdown: one row per strategy, mean ± sd over the episodes."""
    out = [f"{engine}, {episodes} episodes (seeds {FIRST_SEED}–{FIRST_SEED + episodes - 1}):", "",
           "| strategy | Φ | share of cells visited | full recharges | share of life on "
           "the charger |", "|---|---|---|---|---|"]
    for name, cols in rows.items():
        cells = " | ".join(f"{cols[c].mean():.3f} ± {cols[c].std():.3f}" if c == "fitness"
                           else f"{cols[c].mean():.2f}" for c in COLUMNS)
        out.append(f"| {name} | {cells} |")
    return out


def paths_png(path: Path, engine: str) -> Path:
    """One episode (seed ``FIRST_SEED``) of each strategy, coloured by the wheels' winner."""
    fig, axes = plt.subplots(1, len(STRATEGIES), figsize=(5 * len(STRATEGIES), 4.4))
    cmap = plt.get_cmap("tab10")
    for ax, name in zip(axes, STRATEGIES, strict=True):
        experiment = load_hand_set(EXPERIMENT, STRATEGIES[name])
        setup = stage_setup(experiment, 0, trials=1, batch=1)
        world = experiment.make_world(1, engine)
        controller = setup.controller()
        install(controller, setup.gmap, hand_set_genome(setup)[None])
        obs = world.reset([np.random.SeedSequence(FIRST_SEED)])
        controller.reset(1, [np.random.default_rng(FIRST_SEED)])
        xy, who = [world.poses()[0, 0, :2].copy()], []
        for _ in range(experiment.plan().steps):
            commands = controller.step(robot_view(obs, 0))
            who.append(int(controller.info.winners[0, 0]))
            obs = world.step({k: v[:, None] for k, v in commands.items()})
            xy.append(world.poses()[0, 0, :2].copy())
        world.close()
        pts = np.array(xy)
        draw_scene(ax, experiment.world)
        for i, module in enumerate(controller.names):
            mask = np.array(who) == i
            ax.scatter(pts[1:][mask, 0], pts[1:][mask, 1], s=5, color=cmap(i), label=module)
        ax.plot(*pts[0], "o", color="k", ms=6, label="start")
        ax.set_title(name)
        ax.set_aspect("equal")
    axes[0].legend(loc="upper left", bbox_to_anchor=(0.0, -0.08), ncol=3, fontsize=8)
    fig.suptitle(f"R1 world, hand-set strategies: one episode each ({engine}; dots every "
                 "0.3 s, coloured by the module driving the wheels)")
    return save_figure(fig, path)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--engines", nargs="+", default=["kinematic", "pybullet"])
    ap.add_argument("--out", type=Path, help="write r1_strategies.md and .png here")
    args = ap.parse_args(argv)
    lines: list[str] = []
    for engine in args.engines:
        rows = {name: score(name, args.episodes, engine) for name in STRATEGIES}
        lines += [*table(rows, engine, args.episodes), ""]
    print("\n".join(lines))
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "r1_strategies.md").write_text("\n".join(lines))
        print(f"wrote {paths_png(args.out / 'r1_strategies.png', args.engines[-1])}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
