"""Replay tournaments of two co-evolved champions and draw both robots' paths (R4, fig. 1.14).

Usage::

    python benchmarks/r4_replay.py RUN [--generation G] [--tournaments 3] [--engine E]
                                       [--out PNG]

The chapter on evolution and learning (§1.4, fig. 1.14) shows what co-evolved predators and prey
do at chosen generations: wall following, a prey that waits and dodges, the predator's
"spider" waiting against a wall, protean escapes, straight pursuit. This plays the first
role's champion of generation ``G`` (default: the last) against the second role's champion of
the same generation, ``--tournaments`` times, each with the seed of that pair's cell of the
master tournament (``SeedSequence([run seed, CIAO_TAG, G, G, trial])``, as ``evosub ciao``
plays it), and draws one panel per tournament: the arena, the predator's path (black), the
prey's (grey, hollow start marker as the chapter's white disk), and the step of contact. It
prints each tournament's time to contact.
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
from evosub.run.ciao import CIAO_TAG, read_champions, two_roles  # noqa: E402
from evosub.run.coevolve import load_run_roles  # noqa: E402
from evosub.run.folder import RunFolder  # noqa: E402
from evosub.run.meetings import meeting_setup  # noqa: E402
from evosub.run.setup import install  # noqa: E402
from evosub.worlds.engines import make_world  # noqa: E402
from evosub.worlds.meeting import MeetingScore, play_meeting  # noqa: E402
from evosub.worlds.tasks import arena_bounds  # noqa: E402


def replay(run: Path, generation: int | None, tournaments: int,
           engine: str | None) -> tuple[list[np.ndarray], list[np.ndarray], int, tuple[str, str]]:
    """Per tournament the poses ``(steps + 1, robots, 3)`` and the roles' fitness."""
    experiment = load_run_roles(RunFolder(run))
    names = two_roles(experiment, run)
    setup = meeting_setup(experiment)
    if engine is not None:
        setup = setup.with_engine(engine)
    champs = [read_champions(run, n) for n in names]
    g = int(champs[0].generations[-1]) if generation is None else generation
    rows = [int(np.flatnonzero(c.generations == g)[0]) for c in champs]
    seed = experiment.spec.evolution.seed
    task = setup.roles[0].task
    paths, scores = [], []
    for trial in range(tournaments):
        world = make_world(setup.world, 1, setup.engine)
        controllers = [r.controller() for r in setup.roles]
        for controller, role, champ, row in zip(controllers, setup.roles, champs, rows):
            install(controller, role.gmap, champ.genes[row][None].astype(np.float64))
        score = MeetingScore(lambda: task.build(life=setup.plan.steps), setup.robots, 1,
                             arena_bounds(setup.world.arena.segments()))
        poses: list[np.ndarray] = []

        def record(world=world, poses=poses) -> None:
            poses.append(world.poses()[0])

        world_seed = np.random.SeedSequence([seed, CIAO_TAG, g, g, trial])
        play_meeting(world, list(zip(setup.robots, controllers)), [world_seed], setup.plan,
                     score, after_step=record)
        world.close()
        paths.append(np.array(poses))
        scores.append(score.fitness()[0])
    return paths, scores, g, names


def draw(out: Path, run: Path, paths: list[np.ndarray], scores: list[np.ndarray], g: int,
         names: tuple[str, str]) -> Path:
    scene = load_run_roles(RunFolder(run)).world
    fig, axes = plt.subplots(1, len(paths), figsize=(3.6 * len(paths), 3.8), squeeze=False)
    life = None
    for ax, path, fit in zip(axes[0], paths, scores):
        draw_scene(ax, scene)
        steps = len(path)
        for k, (colour, face) in enumerate((("black", "black"), ("0.55", "white"))):
            ax.plot(path[:, k, 0], path[:, k, 1], color=colour, lw=1.0)
            ax.plot(path[0, k, 0], path[0, k, 1], "o", ms=8, mec=colour, mfc=face)
        caught = fit[0] > 0.0
        if caught:
            ax.plot(*path[-1, 0, :2], "x", color="red", ms=9, mew=2)
        life = steps if life is None else life
        ax.set_title(f"{'contact at step ' + str(steps) if caught else 'no contact'}\n"
                     f"{names[0]} {fit[0]:.3f}, {names[1]} {fit[1]:.3f}", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(f"{run.name}: generation {g} champions ({names[0]} black, {names[1]} grey; "
                 "circles: starts)", fontsize=10)
    return save_figure(fig, out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("--generation", type=int, default=None)
    parser.add_argument("--tournaments", type=int, default=3)
    parser.add_argument("--engine", default=None)
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    paths, scores, g, names = replay(args.run, args.generation, args.tournaments, args.engine)
    for k, (path, fit) in enumerate(zip(paths, scores)):
        print(f"tournament {k}: {len(path)} steps, {names[0]} {fit[0]:.4f}, "
              f"{names[1]} {fit[1]:.4f}")
    out = args.out or args.run / f"replay_g{g}.png"
    print(draw(out, args.run, paths, scores, g, names))


if __name__ == "__main__":
    main()
