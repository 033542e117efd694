"""Steps per CPU-second of the eight-robot office world (the ESP robots paper's set-up) on the
kinematic engine, at batch 64, 32 and 1, and on pybullet at batch 32 and 1 (CPU time,
``time.process_time``: the machine is shared, and wall time would count the other processes'
turns).

    python benchmarks/fleet.py [--steps 400] [--bullet-steps 100] [--scene FLEET.yaml]

The robots are driven by a hand-set wall avoider (turn away from a close side, slow down when
the way ahead is short) so that most live through the run — a world of
wrecks senses but does not move, and would flatter the figure; those that crash stay as
obstacles, as in evolution. Only ``World.step`` is timed, not the avoider; compilation is done
before timing. The load average is printed beside the figures: the machine is shared.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np

from evosub.spec.fleets import load_fleet
from evosub.worlds.engines import make_world
from evosub.worlds.kinematic.fleet_world import FleetWorld

ROOT = Path(__file__).resolve().parents[1]


def measure(scene_path: Path, batch: int, steps: int, seed: int = 0,
            engine: str = "kinematic") -> tuple[float, float]:
    """``(entry steps per second, fraction alive at the end)``."""
    scene, _ = load_fleet(scene_path)
    rng = np.random.default_rng(seed)
    with make_world(scene, batch, engine) as world:
        obs = world.reset(list(range(batch)))
        world.step(avoider(obs, rng))  # compile
        obs = world.reset(list(range(batch)))
        seconds = 0.0
        for _ in range(steps):
            command = avoider(obs, rng)
            start = time.process_time()
            obs = world.step(command)
            seconds += time.process_time() - start
        return steps * batch / seconds, float(world.events()["alive"].mean())


def avoider(obs: dict[str, np.ndarray], rng: np.random.Generator) -> dict[str, np.ndarray]:
    """Turn hard away from a close side, gently toward the roomier side; throttle by the way
    ahead (the beams are -90 ... +90 degrees, index 3 straight ahead)."""
    batch, robots = obs["laser"].shape[:2]
    laser = obs["laser"] + rng.uniform(0, 0.01, obs["laser"].shape)  # break ties
    right, left = laser[..., 0:3].min(axis=2), laser[..., 4:7].min(axis=2)
    ahead = laser[..., 2:5].min(axis=2)
    turn = np.where(right < 0.7, 4, np.where(left < 0.7, 0, np.where(
        left - right > 0.3, 3, np.where(right - left > 0.3, 1, 2))))
    turn = np.where((ahead < 1.5) & (turn == 2), 4, turn)
    steering = np.eye(5)[turn]
    throttle = np.eye(3)[np.where(ahead > 3.0, 2, np.where(ahead > 1.2, 1, 0))]
    return {"steering": steering, "throttle": throttle, "memory": np.zeros((batch, robots, 2))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--bullet-steps", type=int, default=100,
                        help="steps of the pybullet rows (batch 1: four times as many)")
    parser.add_argument("--scene", type=Path,
                        default=ROOT / "worlds" / "fleets" / "office_avoid.yaml")
    parser.add_argument("--plot", type=Path, default=None,
                        help="also draw entry 0 of a batch-1 run of --steps steps here")
    args = parser.parse_args()
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    runs = [("kinematic", b, args.steps if b > 1 else 4 * args.steps) for b in (64, 32, 1)]
    runs += [("pybullet", b, args.bullet_steps if b > 1 else 4 * args.bullet_steps)
             for b in (32, 1)]
    for engine, batch, steps in runs:
        rate, alive = measure(args.scene, batch, steps, engine=engine)
        print(f"{engine:9s} batch {batch:3d}: {rate:9.0f} world steps/CPU-s = {8 * rate:9.0f} "
              f"robot steps/CPU-s (one core; {steps} steps; {alive:.0%} of robots alive at "
              "the end)")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    if args.plot is not None:
        draw(args.scene, args.steps, args.plot)


def draw(scene_path: Path, steps: int, path: Path, seed: int = 0) -> None:
    """The hand-set avoider's episode in one entry, every robot's path (a look at the world)."""
    from evosub.plots.fleet import plot_fleet  # matplotlib only when a picture is asked for

    scene, _ = load_fleet(scene_path)
    rng = np.random.default_rng(seed)
    with FleetWorld(scene, 1) as world:
        obs = world.reset([seed])
        poses = [world.poses()[0]]
        for _ in range(steps):
            obs = world.step(avoider(obs, rng))
            poses.append(world.poses()[0])
        state = world.waypoints()
        plot_fleet(scene, np.array(poses), world.events()["alive"][0], path,
                   state["active"][0], state["visits"][0],
                   title=f"{scene.name}: the hand-set avoider of benchmarks/fleet.py, {steps} "
                         f"steps; {int(world.events()['alive'][0].sum())} of 8 alive "
                         "(hollow: wrecks)")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
