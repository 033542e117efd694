"""What a fleet task pays hand-written policies at several trial lengths: the yardsticks that
say whether a scenario's fitness ranks the behaviour it asks for above the degenerate ones.

    python benchmarks/fleet_yardsticks.py [--fleet office_avoid] [--task fleet_avoid]
                                          [--steps 400 1500 7500] [--trials 16]

Four policies drive all eight robots (kinematic engine, trials seeded ``SeedSequence([0, k])``):
``straight`` (full speed straight ahead from the start pose), ``crawl`` (0.02 m/s straight
ahead), ``avoider`` (benchmarks/fleet.py's hand-set wall avoider: turn away from a close side,
throttle by the way ahead) and ``fast avoider`` (the same, at top speed until 2 m from a
wall). Printed per policy and trial length: the mean fitness over robots and trials, the best
and worst robot's mean, and the share of robots alive at the end. An evolved controller that
scores like ``crawl`` or ``straight`` has found a degenerate strategy; one that scores like the
avoiders has found the scenario's behaviour.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

import numpy as np
from fleet import avoider

from evosub.spec.fleet_experiment import fleet_path
from evosub.spec.fleets import load_fleet
from evosub.worlds.engines import make_world
from evosub.worlds.fleet import ACTUATORS
from evosub.worlds.tasks import task_class

Policy = Callable[[dict[str, np.ndarray], np.random.Generator], dict[str, np.ndarray]]


def _constant(steering: int, throttle: int) -> Policy:
    def policy(obs: dict[str, np.ndarray], rng: np.random.Generator) -> dict[str, np.ndarray]:
        b, r = obs["laser"].shape[:2]
        return {"steering": np.eye(ACTUATORS["steering"])[np.full((b, r), steering)],
                "throttle": np.eye(ACTUATORS["throttle"])[np.full((b, r), throttle)],
                "memory": np.zeros((b, r, ACTUATORS["memory"]))}
    return policy


def fast_avoider(obs: dict[str, np.ndarray], rng: np.random.Generator) -> dict[str, np.ndarray]:
    """The hand-set avoider's steering at top speed until the way ahead is under 2 m."""
    command = avoider(obs, rng)
    ahead = obs["laser"][..., 2:5].min(axis=2)
    speed = np.where(ahead > 2.0, 2, np.where(ahead > 0.8, 1, 0))
    command["throttle"] = np.eye(ACTUATORS["throttle"])[speed]
    return command


POLICIES: dict[str, Policy] = {"straight": _constant(2, 2), "crawl": _constant(2, 0),
                               "avoider": avoider, "fast avoider": fast_avoider}


def score(fleet: str, task_name: str, policy: Policy, steps: int,
          trials: int) -> tuple[np.ndarray, np.ndarray]:
    """``(fitness (trials, robots), alive at the end (trials, robots))``."""
    scene, _ = load_fleet(fleet_path(fleet, Path.cwd()))
    rng = np.random.default_rng(0)
    task = task_class(task_name)(life=steps)
    task.reset(trials, scene.grid.grid.bounds)
    with make_world(scene, trials, "kinematic") as world:
        obs = world.reset([np.random.SeedSequence([0, k]) for k in range(trials)])
        task.see_poses(world.poses())
        for _ in range(steps):
            command = policy(obs, rng)
            obs = world.step(command)
            task.step(obs, command, world.events())
            task.see_poses(world.poses())
            if task.done().all():
                break
        alive = world.events()["alive"]
    return np.asarray(task.fitness()), np.asarray(alive)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fleet", default="office_avoid")
    parser.add_argument("--task", default="fleet_avoid")
    parser.add_argument("--steps", type=int, nargs="+", default=[400, 1500, 7500])
    parser.add_argument("--trials", type=int, default=16)
    args = parser.parse_args()
    print(f"{args.task} in {args.fleet}, {args.trials} trials each (kinematic)\n")
    print("| steps | policy | mean fitness | best robot | worst robot | alive at the end |")
    print("|---:|---|---:|---:|---:|---:|")
    for steps in args.steps:
        for name, policy in POLICIES.items():
            fitness, alive = score(args.fleet, args.task, policy, steps, args.trials)
            per_robot = fitness.mean(axis=0)
            print(f"| {steps} | {name} | {fitness.mean():.3f} | {per_robot.max():.3f} | "
                  f"{per_robot.min():.3f} | {alive.mean():.0%} |", flush=True)


if __name__ == "__main__":
    main()
