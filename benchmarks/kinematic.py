"""Kinematic engine vs pybullet engine: robot control steps per second, side by side.

Usage: ``.venv/bin/python benchmarks/kinematic.py [--quick]``

Every row runs whole episodes (reset, then steps) of a scene with a batched numpy
8→2 tanh controller — one weight matrix per entry, one ``einsum`` for the batch — in
the loop, as evolution would: the figures include the controller, the resets and the
Python glue. Rates are given per CPU-second of this process (``time.process_time``,
what the design's table compares on a shared machine) and per wall-second. pybullet
runs at batch 1 and 32 only (one ~28 MB client per entry). First, 10,240 ``discrim``
episodes at batch 1,024 give the throughput of whole episodes and the resident memory
before and after.
"""

from __future__ import annotations

import argparse
import resource
import time
from collections.abc import Callable

import numpy as np

from evosub.spec.scenes import load_scene
from evosub.worlds.bullet import BulletWorld
from evosub.worlds.kinematic import KinematicWorld

EPISODE = {"discrim": 500, "recharge": 200, "cluttered": 80, "tmaze": 180}


def rss_mb() -> float:
    """Resident memory now (Linux ``/proc/self/statm``), MB."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * resource.getpagesize() / 2**20


def run(make: Callable[[int], object], name: str, batch: int, steps: int) -> tuple[float, float]:
    """Robot control steps per CPU-second and per wall-second over ``steps`` steps."""
    world = make(batch)
    length = EPISODE[name]
    weights = np.random.default_rng(0).normal(0.0, 1.0, (batch, 8, 2))
    seeds = iter(range(10**9))
    obs = world.reset([next(seeds) for _ in range(batch)])  # type: ignore[attr-defined]
    world.step({"wheels": np.zeros((batch, 1, 2))})  # type: ignore[attr-defined]  # compile
    cpu, wall = time.process_time(), time.perf_counter()
    for t in range(steps):
        if t and t % length == 0:
            obs = world.reset([next(seeds) for _ in range(batch)])  # type: ignore[attr-defined]
        wheels = np.tanh(np.einsum("pi,pio->po", obs["ir"][:, 0, :], weights))
        obs = world.step({"wheels": wheels[:, None, :]})  # type: ignore[attr-defined]
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    world.close()  # type: ignore[attr-defined]
    return steps * batch / cpu, steps * batch / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps (a smoke run)")
    parser.add_argument("--repeat", type=int, default=3, help="runs per row (median, range)")
    args = parser.parse_args()
    scale = 0.2 if args.quick else 1.0
    memory(2 if args.quick else 10)  # first, so no pybullet client is in the figures
    print(f"machine now: the numpy controller alone, batch 1,024: {controller_rate():,.0f} "
          "steps/s (CPU) — on this shared machine every figure moves with the others' load")
    print(f"{'scene':<10} {'engine':<10} {'batch':>6} {'steps/s (CPU), median':>22} "
          f"{'range of ' + str(args.repeat):>22} {'wall, median':>13}")
    for name in ("recharge", "cluttered", "discrim", "tmaze"):
        scene, _, _ = load_scene(name)
        engines: list[tuple[str, Callable[[int], object], tuple[int, ...]]] = [
            ("kinematic", lambda b, s=scene: KinematicWorld(s, b), (1, 32, 1024)),
            ("pybullet", lambda b, s=scene: BulletWorld(s, b), (1, 32)),
        ]
        if name == "tmaze":  # the noise row: 5 % sensor noise drawn in the kernel
            engines = engines[:1]
        for engine, make, batches in engines:
            for batch in batches:
                budget = 200_000 if engine == "kinematic" else 4_000
                steps = max(50, int(scale * budget / batch))
                if engine == "kinematic" and batch == 1024:
                    steps = max(steps, int(scale * 2 * EPISODE[name]))
                rates = np.array([run(make, name, batch, steps) for _ in range(args.repeat)])
                cpu, wall = np.median(rates, axis=0)
                span = f"{rates[:, 0].min():,.0f}–{rates[:, 0].max():,.0f}"
                print(f"{name:<10} {engine:<10} {batch:>6} {cpu:>22,.0f} {span:>22} {wall:>13,.0f}")


def controller_rate() -> float:
    """The batched 8→2 tanh controller alone: a yardstick of the machine's speed right now."""
    rng = np.random.default_rng(2)
    x, weights = rng.uniform(0, 1, (1024, 8)), rng.normal(0, 1, (1024, 8, 2))
    cpu = time.process_time()
    for _ in range(2000):
        np.tanh(np.einsum("pi,pio->po", x, weights))
    return 2000 * 1024 / (time.process_time() - cpu)


def memory(rounds: int) -> None:
    """10 rounds of 1,024 discrim episodes of 500 steps: throughput and memory."""
    scene, _, _ = load_scene("discrim")
    batch, length = 1024, EPISODE["discrim"]
    world = KinematicWorld(scene, batch)
    weights = np.random.default_rng(1).normal(0.0, 1.0, (batch, 8, 2))
    world.reset(list(range(batch)))
    world.step({"wheels": np.zeros((batch, 1, 2))})
    start = rss_mb()
    cpu, wall = time.process_time(), time.perf_counter()
    for r in range(rounds):
        obs = world.reset([r * batch + i for i in range(batch)])
        for _ in range(length):
            wheels = np.tanh(np.einsum("pi,pio->po", obs["ir"][:, 0, :], weights))
            obs = world.step({"wheels": wheels[:, None, :]})
        if r == 0:
            after_first = rss_mb()
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    steps = rounds * batch * length
    print(
        f"discrim, {rounds * batch:,} episodes of {length} steps at batch {batch}: "
        f"{steps / cpu:,.0f} robot-steps/s (CPU), {steps / wall:,.0f} (wall); "
        f"RSS {start:.1f} MB before, {after_first:.1f} MB after the first {batch} episodes, "
        f"{rss_mb():.1f} MB after all\n"
    )


if __name__ == "__main__":
    main()
