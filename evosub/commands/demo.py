"""The default run until evolved architectures exist: a Braitenberg vehicle.

A scripted wander-and-avoid robot (each wheel driven forward and pushed back
by the proximity sensors on the opposite side, the generality paper §2.3's "moving
straight and avoiding obstacles") in the recharge arena for 60 simulated
seconds, recorded to CSV, a trajectory PNG and a GIF.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evosub.files import write_text
from evosub.plots.trajectory import trajectory_png, write_gif
from evosub.spec.scenes import load_world
from evosub.worlds.recorder import EpisodeRecorder

# Rows: left, right wheel; columns: the 8 Khepera IR sensors (left to right, then rear).
# An obstacle on the left speeds the left wheel and slows the right one, and
# the slight asymmetry between the two front sensors decides head-on cases.
AVOID_WEIGHTS = np.array(
    [
        [0.4, 0.9, 1.4, -1.6, -1.0, -0.5, 0.0, 0.0],
        [-0.5, -1.0, -1.6, 1.4, 0.9, 0.4, 0.0, 0.0],
    ]
)
CRUISE = 0.7


def braitenberg(ir: np.ndarray) -> np.ndarray:
    """Wheel commands ``(..., 2)`` from IR readings ``(..., 8)``, for any batch shape."""
    return np.clip(CRUISE + ir @ AVOID_WEIGHTS.T, -1.0, 1.0)


@dataclass(frozen=True)
class DemoResult:
    folder: Path
    files: list[Path]
    steps: int
    collisions: int
    distance: float


def run_demo(
    out: str | Path, scene: str = "recharge", seconds: float = 60.0, seed: int = 0, gif: bool = True
) -> DemoResult:
    """Drive the Braitenberg robot; write ``episode.csv``, ``trajectory.png``, ``episode.gif``."""
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    with load_world(scene, batch=1) as world:
        steps = int(round(seconds / world.scene.control_dt))
        frames_every = max(1, int(round(0.3 / world.scene.control_dt))) if gif else 0
        recorder = EpisodeRecorder(world, frames_every=frames_every)
        obs = world.reset([seed])
        for _ in range(steps):
            wheels = braitenberg(obs["ir"])
            obs = world.step({"wheels": wheels})
            recorder.record(obs, {"wheels": wheels})
        files = [write_text(folder / "episode.csv", recorder.csv_text())]
        path = recorder.path()
        files.append(
            trajectory_png(
                folder / "trajectory.png",
                world.scene,
                path[:, :2],
                world.scene.control_dt,
                title=f"Braitenberg robot, {scene}, {seconds:g} s",
            )
        )
        if gif:
            fps = 1.0 / (frames_every * world.scene.control_dt)
            files.append(write_gif(folder / "episode.gif", recorder.frames, fps=min(fps, 20)))
    collisions = int(recorder.column("collision").sum())
    distance = float(np.linalg.norm(np.diff(path[:, :2], axis=0), axis=1).sum())
    return DemoResult(folder, files, steps, collisions, distance)
