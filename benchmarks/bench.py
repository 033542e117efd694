"""``make bench``: the framework's loop against the bare pybullet loop.

Both run the recharge arena at 10 Hz control in the same process. The bare
loop makes exactly the pybullet calls ``BulletWorld.step`` makes per robot — servo
the three planar joints, step the physics ``substeps`` times, read the joint
states, cast the same rays, list the contacts — with the ray end points
computed in plain Python, and nothing else. The ratio of the two rates is the
price of the framework (sensor models, zones, battery, batching); it must be
at least 0.75. Memory is the resident set size before and after
1,000 episode resets, which must stay flat.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time

import numpy as np

from evosub import load_world
from evosub.robots.physics import pb
from evosub.worlds.build import build_client
from evosub.worlds.bullet import BulletWorld


def _rss_mib() -> float:
    with open(f"/proc/{os.getpid()}/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def bare_loop_rate(world: BulletWorld, steps: int) -> float:
    """Control steps per second (summed over the batch) of the bare loop."""
    scene = world.scene
    clients = [build_client(scene) for _ in range(world.batch)]
    world.reset(list(range(world.batch)))  # the same start poses as world_rate's
    for client, pose in zip(clients, world.poses()[:, 0]):
        client.bodies[0].set_pose(*pose)
    geo = world._layouts[0]
    model = world.models[0]
    ray_local = list(zip(geo.ends_x.tolist(), geo.ends_y.tolist()))
    light_ends = [tuple(p) for p in world.lights[:, :3].tolist()]
    z = model.sensor_height
    mask = world._masks[0]
    substeps = scene.substeps
    speed = 0.5 * model.max_speed
    yaw_rate = 0.3 * model.max_speed / model.axis
    heading = world.poses()[:, 0, 2].tolist()
    start = time.perf_counter()
    for _ in range(steps):
        for i, client in enumerate(clients):
            cid = client.cid
            body = client.bodies[0]
            h = heading[i]
            body.drive(speed * math.cos(h), speed * math.sin(h), yaw_rate)
            for _ in range(substeps):
                pb.stepSimulation(physicsClientId=cid)
            js = pb.getJointStates(body.uid, body.joints, physicsClientId=cid)
            x, y, h = js[0][0], js[1][0], js[2][0]
            heading[i] = h
            c, s = math.cos(h), math.sin(h)
            ends = [(x + c * rx - s * ry, y + s * rx + c * ry, z) for rx, ry in ray_local]
            ends += light_ends
            starts = [(x, y, z)] * len(ends)
            hits = pb.rayTestBatch(starts, ends, collisionFilterMask=mask, physicsClientId=cid)
            _ = [hit[2] for hit in hits]
            _ = len(pb.getContactPoints(bodyA=body.uid, physicsClientId=cid)) > 0
    elapsed = time.perf_counter() - start
    for client in clients:
        pb.disconnect(physicsClientId=client.cid)
    return steps * len(clients) / elapsed


def world_rate(world: BulletWorld, steps: int) -> float:
    """Control steps per second (summed over the batch) of ``BulletWorld.step``."""
    world.reset(list(range(world.batch)))
    wheels = np.tile([0.5 - 0.15, 0.5 + 0.15], (world.batch, world.n_robots, 1))
    start = time.perf_counter()
    for _ in range(steps):
        world.step({"wheels": wheels})
    return steps * world.batch / (time.perf_counter() - start)


def memory_over_resets(resets: int = 1000, steps_per_episode: int = 5) -> tuple[float, float]:
    """RSS (MiB) after a warm-up of 100 resets and after ``resets`` more."""
    world = load_world("recharge", batch=1)
    wheels = np.full((1, 1, 2), 0.7)

    def episodes(n: int, offset: int) -> None:
        for e in range(n):
            world.reset([offset + e])
            for _ in range(steps_per_episode):
                world.step({"wheels": wheels})

    episodes(100, 0)
    before = _rss_mib()
    episodes(resets, 100)
    after = _rss_mib()
    world.close()
    return before, after


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python benchmarks/bench.py", description=__doc__)
    parser.add_argument("--steps", type=int, default=3000, help="control steps at batch 1")
    parser.add_argument("--repeats", type=int, default=5, help="runs per figure (median)")
    parser.add_argument("--resets", type=int, default=1000, help="episodes in the memory check")
    args = parser.parse_args(argv)
    print("evosub bench: recharge arena, 10 Hz control, pybullet DIRECT")
    # memory first: pybullet keeps what closed clients used, so later figures would hide a leak
    before, after = memory_over_resets(args.resets)
    print(
        f"  memory: RSS {before:.1f} MiB after 100 resets, {after:.1f} MiB after "
        f"{args.resets:,} more ({after - before:+.1f} MiB)"
    )
    for batch in (1, 32):
        steps = max(args.steps // batch, 20)
        world = load_world("recharge", batch=batch)
        bare = statistics.median(bare_loop_rate(world, steps) for _ in range(args.repeats))
        ours = statistics.median(world_rate(world, steps) for _ in range(args.repeats))
        world.close()
        print(
            f"  batch {batch:>2}: bare pybullet loop {bare:9.0f} steps/s   "
            f"world.step {ours:9.0f} steps/s   ratio {ours / bare:.2f}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
