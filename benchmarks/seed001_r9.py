"""R9's reference figures (the behaviour-switching paper): curves, a replay, the RL comparison.

    python benchmarks/seed001_r9.py curves runs/r9_avoid_10 runs/r9_switch ... --out docs/results/r9
    python benchmarks/seed001_r9.py replay runs/r9_switch/seed-0 --out docs/results/r9
    python benchmarks/seed001_r9.py check runs/r9_switch/seed-0 --episodes 10
    python benchmarks/seed001_r9.py compare runs/r9_switch runs/r9_switch_evosub --episodes 30
    python benchmarks/seed001_r9.py rl runs/r9_switch/seed-* --out docs/results/r9

``curves``: the mean over a sweep's runs of the best and of the population's mean fitness per
generation (the paper's figs. 5 and 7), and how many runs reach a fitness (2,000: every goal).
``replay``: one pybullet episode of a champion among the moving obstacles (fig. 9): the
robot's path coloured by the module driving the wheels, the moving robots' paths, the goals.
``check``: the champion on fresh episodes on each engine (its pybullet transfer).
``compare``: every champion of each sweep on the same fresh episodes (the two encodings).
``rl``: collisions and reward per learning epoch of 100 steps (fig. 10) — Q-learning during
life (``experiments/r9_qlearning.yaml``) against the evolved switcher, in the same world,
on the same seeds, over the same 8 trials of 500 steps (robot re-placed and goals back each
trial); a collision is the step a contact starts, and the reward is the learner's (+1 at a
goal, −1 per step touching).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from evosub.commands.prepare import prepare_experiment  # noqa: E402
from evosub.plots.figure import save_figure  # noqa: E402
from evosub.plots.trajectory import draw_scene  # noqa: E402
from evosub.run.champion import load_champion  # noqa: E402
from evosub.worlds.engines import make_world  # noqa: E402
from evosub.worlds.episode import play  # noqa: E402
from evosub.worlds.tasks import GoalsTask  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
EPOCH = 100  # steps per learning epoch (fig. 10)


def _metrics(run: Path) -> list[dict[str, float]]:
    with (run / "metrics.csv").open() as f:
        return [{k: float(v) for k, v in row.items() if k != "stage"} for row in csv.DictReader(f)]


def curves(sweeps: list[Path], out: Path, reach: float, finished: bool = False,
           name: str = "curves") -> None:
    """One panel per sweep: mean best and mean population fitness per generation, over the
    runs that finished (``finished``: every run, cut to the shortest)."""
    fig, axes = plt.subplots(1, len(sweeps), figsize=(5 * len(sweeps), 3.6), squeeze=False)
    lines = []
    for ax, sweep in zip(axes[0], sweeps):
        runs = sorted(p for p in sweep.glob("seed-*") if (p / "metrics.csv").is_file()
                      and (finished or (p / "finished.json").is_file()))
        rows = [_metrics(r) for r in runs]
        n = min(len(r) for r in rows)
        best = np.array([[g["best"] for g in r[:n]] for r in rows])
        mean = np.array([[g["mean"] for g in r[:n]] for r in rows])
        gens = np.arange(n)
        ax.plot(gens, best.mean(0), label="mean of the best", color="#1f4e79")
        ax.plot(gens, mean.mean(0), label="mean of the population mean", color="#c55a11")
        if len(runs) > 1:
            ax.fill_between(gens, best.min(0), best.max(0), color="#1f4e79", alpha=0.15, lw=0)
        ax.set_title(f"{sweep.name}: {len(runs)} run(s)")
        ax.set_xlabel("generation")
        ax.set_ylabel("fitness")
        ax.legend(fontsize=8)
        champions = [json.loads((r / "champion.json").read_text()) for r in runs
                     if (r / "champion.json").is_file()]
        reached = int((best.max(1) >= reach).sum())
        checked = np.array([[g.get("validation", np.nan) for g in r[:n]] for r in rows])
        rechecked = int((np.nan_to_num(checked, nan=-np.inf).max(1) >= reach).sum())
        lines.append(f"{sweep.name}: {len(runs)} run(s) of {n} generations; final mean best "
                     f"{best[:, -1].mean():.4g}, final mean population mean "
                     f"{mean[:, -1].mean():.4g}; runs whose best reached {reach:g}: {reached} "
                     f"in training, {rechecked} on the re-check; "
                     "champions (re-check score @ generation found): "
                     + ", ".join(f"{c['fitness']:.4g} @ {c.get('found_in_generation', '?')}"
                                 for c in champions))
    out.mkdir(parents=True, exist_ok=True)
    save_figure(fig, out / f"{name}.png")
    (out / f"{name}.txt").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


def replay(run: Path, out: Path, seed: int, engine: str) -> None:
    """A champion's episode with the moving robots' paths and the goals (fig. 9)."""
    champion = load_champion(run)
    setup = champion.setup
    controller = champion.controller(batch=1)
    scene = setup.world
    task = GoalsTask(life=2250)
    task.reset(1)
    poses, winners = [], []
    with make_world(scene, 1, engine) as world:
        names = list(controller.names)

        def record(t: int, obs: dict, commands: dict) -> None:
            poses.append(world.all_poses()[0].copy())
            winners.append(int(controller.info.winners[0, 0]))

        plan = prepare_experiment(str(ROOT / "experiments" / "r9_switch.yaml")).plan()
        play(world, controller, [seed], plan, task=task, on_step=record)
        left = world.goals_left()[0]
    xy = np.array(poses)
    fig, ax = plt.subplots(figsize=(6, 6))
    draw_scene(ax, scene)
    for k, goal in enumerate(scene.goals):
        ax.add_patch(Circle(goal.position, goal.radius, fill=bool(left[k]), color="#2e7d32",
                            alpha=0.35 if left[k] else 0.9, lw=1.5,
                            label=None if k else "goals: filled left, ring reached"))
    colours = {"avoid": "#c62828", "approach": "#1565c0"}
    w = np.array(winners)
    for name, colour in colours.items():
        if name in names:
            on = w == names.index(name)
            ax.scatter(xy[on, 0, 0], xy[on, 0, 1], s=2, color=colour, label=f"robot: {name}")
    for k in range(1, xy.shape[1]):
        ax.plot(xy[:, k, 0], xy[:, k, 1], color="#888888", lw=0.8, ls="--",
                label="moving robots" if k == 1 else None)
        ax.plot(*xy[-1, k, :2], "o", color="#555555", ms=6)
    ax.plot(*xy[0, 0, :2], "k^", ms=7, label="start")
    verdict = ("collision" if task.collided[0] else "deadlock" if task.deadlocked[0] else
               f"{task.reached[0]} of {task.total[0]} goals")
    ax.set_title(f"{run.parent.name}/{run.name} on {engine}, episode seed {seed}: "
                 f"fitness {task.fitness()[0]:g} ({verdict}, {len(poses)} steps)", fontsize=9)
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="upper right")
    out.mkdir(parents=True, exist_ok=True)
    save_figure(fig, out / f"replay_{run.parent.name}_{engine}.png")
    print(f"{run}: {engine} seed {seed}: fitness {task.fitness()[0]:g} ({verdict})")


def _fresh(run: Path, episodes: int, engine: str) -> GoalsTask:
    """The run's champion on ``episodes`` fresh episodes (seeds 5000...) on ``engine``: the
    task after them (fitness, collisions, deadlocks, goals reached per episode)."""
    champion = load_champion(run)
    plan = prepare_experiment(str(ROOT / "experiments" / "r9_switch.yaml")).plan()
    task = GoalsTask(life=plan.steps)
    task.reset(episodes)
    with make_world(champion.setup.world, episodes, engine) as world:
        play(world, champion.controller(batch=episodes), [5000 + i for i in range(episodes)],
             plan, task=task)
    return task


def check(run: Path, episodes: int, engines: list[str]) -> None:
    """The champion on ``episodes`` fresh episodes (seeds 5000...) on each engine: the
    transfer of a champion chosen on the kinematic engine."""
    for engine in engines:
        task = _fresh(run, episodes, engine)
        fit = task.fitness()
        print(f"{run}: {engine}, {episodes} fresh episodes: mean {fit.mean():.0f}, all goals "
              f"{int((fit >= 2000).sum())}, collisions {int(task.collided.sum())}, deadlocks "
              f"{int(task.deadlocked.sum())}, goals {task.reached.tolist()}")


def compare(sweeps: list[Path], out: Path, episodes: int, engine: str, name: str) -> None:
    """Every champion of each sweep on the same ``episodes`` fresh episodes (seeds 5000...):
    the encodings compared on what their champions do, not on their own re-checks.

    Writes ``{name}.csv`` (a row per champion), ``{name}.png`` (each champion's mean fitness
    and its share of episodes with every goal, per sweep) and prints a two-sample t-test
    between the first two sweeps' champion means."""
    from seed003_r4 import t_test  # the R4 report's pooled-variance t-test (no scipy here)

    runs = {sweep: sorted(p for p in sweep.glob("seed-*") if (p / "champion.json").is_file())
            for sweep in sweeps}
    for sweep, found in runs.items():
        if not found:
            print(f"seed001_r9.py compare: {sweep} holds no seed-*/champion.json (expected a "
                  "sweep folder of finished runs)", file=sys.stderr)
            raise SystemExit(2)
    rows: list[dict[str, object]] = []
    for sweep, found in runs.items():
        for run in found:
            task = _fresh(run, episodes, engine)
            fit = task.fitness()
            rows.append({"sweep": sweep.name, "run": run.name, "mean": float(fit.mean()),
                         "all_goals": int((fit >= 2000).sum()),
                         "collisions": int(task.collided.sum()),
                         "deadlocks": int(task.deadlocked.sum()),
                         "goals": float(np.mean(task.reached))})
            print(f"{sweep.name}/{run.name}: mean {fit.mean():.0f}, all goals "
                  f"{rows[-1]['all_goals']}, collisions {rows[-1]['collisions']}, deadlocks "
                  f"{rows[-1]['deadlocks']}, goals per episode {rows[-1]['goals']:.2f}",
                  flush=True)
    out.mkdir(parents=True, exist_ok=True)
    with (out / f"{name}.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    names = [s.name for s in sweeps]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for ax, key, label in ((axes[0], "mean", f"champion's mean fitness ({episodes} episodes)"),
                           (axes[1], "all_goals", f"episodes with every goal (of {episodes})")):
        for k, sweep_name in enumerate(names):
            values = np.array([r[key] for r in rows if r["sweep"] == sweep_name], dtype=float)
            jitter = np.linspace(-0.12, 0.12, values.size) if values.size > 1 else [0.0]
            ax.scatter(k + np.asarray(jitter), values, color="#1f4e79", s=18)
            ax.hlines(values.mean(), k - 0.25, k + 0.25, color="#c55a11", lw=2)
        ax.set_xticks(range(len(names)), names, fontsize=8)
        ax.set_xlim(-0.6, len(names) - 0.4)
        ax.set_ylabel(label, fontsize=8)
    fig.suptitle(f"champions on the same {episodes} fresh episodes, {engine} engine "
                 "(dots: champions; bars: means)", fontsize=9)
    save_figure(fig, out / f"{name}.png")
    for sweep_name in names:
        mine = [r for r in rows if r["sweep"] == sweep_name]
        print(f"{sweep_name}: {len(mine)} champions, mean "
              f"{np.mean([r['mean'] for r in mine]):.0f} (range "
              f"{min(r['mean'] for r in mine):.0f}-{max(r['mean'] for r in mine):.0f}); every goal "
              f"in {sum(int(r['all_goals']) for r in mine)} of {len(mine) * episodes} episodes; "
              f"collisions {sum(int(r['collisions']) for r in mine)}, deadlocks "
              f"{sum(int(r['deadlocks']) for r in mine)}")
    if len(names) >= 2:
        a, b = ([float(r["mean"]) for r in rows if r["sweep"] == n] for n in names[:2])
        t, p_value = t_test(np.array(a), np.array(b))
        print(f"t-test of the champion means, {names[0]} vs {names[1]}: t {t:.2f}, "
              f"p {p_value:.3g}")


def _per_epoch(world, policy, seeds: list[int], plan) -> tuple[np.ndarray, ...]:
    """``(entries, epochs)`` collisions, reward and goals, epochs of :data:`EPOCH` steps."""
    steps = plan.steps
    hits, reward, goals = (np.zeros((len(seeds), steps)) for _ in range(3))
    before = np.zeros(len(seeds), dtype=bool)

    def record(t: int, obs: dict, commands: dict) -> None:
        touch = obs["touch"][:, 0, 0] > 0.5
        hits[:, t] = touch & ~before
        goals[:, t] = obs["goal_reached"][:, 0, 0]
        reward[:, t] = goals[:, t] - touch
        before[:] = touch

    play(world, policy, seeds, plan, on_step=record)
    cut = (steps // EPOCH) * EPOCH
    return tuple(a[:, :cut].reshape(len(seeds), -1, EPOCH).sum(2) for a in (hits, reward, goals))


def rl(runs: list[Path], out: Path, entries: int) -> None:
    """Q-learning during life against the evolved switchers, per learning epoch (fig. 10).

    The learner plays once; each champion of ``runs`` plays the same seeds. ``rl.csv`` holds
    per epoch the learner's means and the champions' (the mean over champions of each one's mean
    over entries); ``rl_champions.csv`` one row per champion; the figure draws the champions'
    mean and their range (min and max of the champions' per-epoch means)."""
    learner = prepare_experiment(str(ROOT / "experiments" / "r9_qlearning.yaml"))
    plan = learner.plan()
    seeds = [1000 + i for i in range(entries)]
    with learner.make_world(entries) as world:
        rl_hits, rl_reward, rl_goals = _per_epoch(world, learner.make_controller(), seeds,
                                                  plan)
    per_run = []  # each champion's (collisions, reward, goals) per epoch, means over entries
    for run in runs:
        champion = load_champion(run)
        with make_world(champion.setup.world, entries, learner.spec.episode.engine) as world:
            hits, reward, goals = _per_epoch(world, champion.controller(batch=entries), seeds,
                                             plan)
        per_run.append((hits.mean(0), reward.mean(0), goals.mean(0), goals.sum(1).mean()))
    ev_hits, ev_reward, ev_goals = (np.array([r[k] for r in per_run]) for k in range(3))
    epochs = np.arange(1, rl_hits.shape[1] + 1)
    out.mkdir(parents=True, exist_ok=True)
    with (out / "rl.csv").open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["epoch", "q_collisions", "q_reward", "q_goals", "switch_collisions",
                         "switch_reward", "switch_goals"])
        for e in range(len(epochs)):
            writer.writerow([e + 1, rl_hits[:, e].mean(), rl_reward[:, e].mean(),
                             rl_goals[:, e].mean(), ev_hits[:, e].mean(),
                             ev_reward[:, e].mean(), ev_goals[:, e].mean()])
    with (out / "rl_champions.csv").open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["run", "collisions_per_epoch", "reward_per_epoch", "goals_per_life"])
        for run, (hits, reward, _, goals) in zip(runs, per_run, strict=True):
            writer.writerow([str(run), hits.mean(), reward.mean(), goals])
    label = (f"evolved switcher ({runs[0].parent.name})" if len(runs) == 1 else
             f"evolved switchers ({runs[0].parent.name}, {len(runs)} champions: mean, range)")
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, (q, s, what) in zip(axes, ((rl_hits, ev_hits, "collisions"),
                                       (rl_reward, ev_reward, "reward"))):
        ax.plot(epochs, q.mean(0), color="#c55a11", label="Q-learning during life")
        ax.plot(epochs, s.mean(0), color="#1f4e79", label=label)
        if len(runs) > 1:
            ax.fill_between(epochs, s.min(0), s.max(0), color="#1f4e79", alpha=0.2, lw=0)
        ax.set_xlabel(f"learning epoch ({EPOCH} steps)")
        ax.set_ylabel(f"{what} per epoch (mean of {entries})")
        ax.legend(fontsize=8)
    save_figure(fig, out / "rl.png")
    half = rl_hits.shape[1] // 2
    print(f"Q-learning: collisions per epoch {rl_hits[:, :half].mean():.2f} (first half) -> "
          f"{rl_hits[:, half:].mean():.2f} (second half); reward {rl_reward[:, :half].mean():.2f}"
          f" -> {rl_reward[:, half:].mean():.2f}; goals per life {rl_goals.sum(1).mean():.1f}")
    for run, (hits, reward, _, goals) in zip(runs, per_run, strict=True):
        print(f"{run}: collisions per epoch {hits.mean():.2f}, reward {reward.mean():.2f}; "
              f"goals per life {goals:.1f}")
    print(f"evolved switchers ({len(runs)}): collisions per epoch {ev_hits.mean():.2f}, reward "
          f"{ev_reward.mean():.2f}; goals per life {np.mean([r[3] for r in per_run]):.1f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="what", required=True)
    c = sub.add_parser("curves")
    c.add_argument("sweeps", nargs="+", type=Path)
    c.add_argument("--reach", type=float, default=2000.0)
    c.add_argument("--unfinished", action="store_true", help="also runs that did not finish")
    c.add_argument("--name", default="curves", help="the figure's file name, without .png")
    r = sub.add_parser("replay")
    r.add_argument("run", type=Path)
    r.add_argument("--seed", type=int, default=7)
    r.add_argument("--engine", default="pybullet")
    k = sub.add_parser("check")
    k.add_argument("run", type=Path)
    k.add_argument("--episodes", type=int, default=10)
    k.add_argument("--engines", nargs="+", default=["kinematic", "pybullet"])
    m = sub.add_parser("compare", help="every champion of each sweep on the same fresh episodes")
    m.add_argument("sweeps", nargs="+", type=Path)
    m.add_argument("--episodes", type=int, default=30)
    m.add_argument("--engine", default="kinematic")
    m.add_argument("--name", default="encodings", help="the files' name, without extension")
    q = sub.add_parser("rl")
    q.add_argument("runs", nargs="+", type=Path, help="switching runs whose champions play")
    q.add_argument("--entries", type=int, default=10)
    for p in (c, r, m, q):
        p.add_argument("--out", type=Path, default=ROOT / "docs" / "results" / "r9")
    args = parser.parse_args()
    if args.what == "curves":
        curves(args.sweeps, args.out, args.reach, args.unfinished, args.name)
    elif args.what == "check":
        check(args.run, args.episodes, args.engines)
    elif args.what == "compare":
        compare(args.sweeps, args.out, args.episodes, args.engine, args.name)
    elif args.what == "replay":
        replay(args.run, args.out, args.seed, args.engine)
    else:
        rl(args.runs, args.out, args.entries)


if __name__ == "__main__":
    main()
