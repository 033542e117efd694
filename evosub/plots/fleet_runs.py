"""Pictures of a fleet run (R8): per-robot fitness curves, the share alive, and a GIF replay.

The ESP robots paper shows, per scenario, "a quantitative comparison of each robot's fitness
score" over the generations: one curve per robot, coloured by team. The GIF draws the map as
the occupancy grid's pixels and the robots as discs (filled alive, hollow wrecked) with their
recent trail, straight from the arrays, so that a replay of thousands of steps renders in
seconds without a figure per frame.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.colors import to_rgb

from evosub.plots.figure import plt, save_figure
from evosub.plots.fleet import COLOURS
from evosub.plots.trajectory import write_gif
from evosub.worlds.fleet import FleetScene

RGB = {"red": (192, 57, 43), "green": (30, 132, 73)}


def fleet_fitness_png(rows: Sequence[dict[str, Any]], path: str | Path, title: str = "") -> Path:
    """Best and mean fitness of every robot per generation, and the share of robots alive at
    the end of a trial (``rows``: a fleet run's metrics)."""
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(9, 7), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1]})
    roles = list(dict.fromkeys(r["role"] for r in rows))
    shades = np.linspace(0.55, 1.0, 4)
    for i, role in enumerate(roles):
        mine = [r for r in rows if r["role"] == role]
        gens = [int(r["generation"]) for r in mine]
        team = mine[0]["team"]
        colour = np.array(to_rgb(COLOURS[team])) * shades[i % 4]
        ax.plot(gens, [float(r["mean"]) for r in mine], color=colour, lw=1.2,
                label=f"{role} ({team})")
        ax.plot(gens, [float(r["best"]) for r in mine], color=colour, lw=0.6, ls=":")
    ax.set_ylabel("fitness (solid: mean of the robot's networks; dotted: best)")
    ax.legend(fontsize=7, ncol=2)
    first = [r for r in rows if r["role"] == roles[0]]
    ax2.plot([int(r["generation"]) for r in first], [float(r["fleet_alive"]) for r in first],
             color="black")
    ax2.set_ylim(0, 1.02)
    ax2.set_ylabel("alive at the end")
    ax2.set_xlabel("generation")
    ax.set_title(title, fontsize=10)
    return save_figure(fig, path)


def fleet_gif(scene: FleetScene, poses: np.ndarray, alive: np.ndarray, path: str | Path,
              every: int = 10, trail: int = 60, scale: int = 2, fps: float = 12.0) -> Path:
    """An animated GIF of one trial: ``poses (T, robots, 3)``, ``alive (T, robots)``; one frame
    per ``every`` steps, each robot's last ``trail`` steps drawn as dots, ``scale`` pixels per
    map cell."""
    grid = scene.grid.grid
    solid = grid.solid[::-1]  # image rows: top first
    base = np.where(solid[..., None], 60, 235).astype(np.uint8).repeat(3, axis=2)
    base = base.repeat(scale, axis=0).repeat(scale, axis=1)
    h = base.shape[0]
    res, (ox, oy) = grid.resolution, grid.origin

    def pixel(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        col = ((xy[..., 0] - ox) / res * scale).astype(int)
        row = h - 1 - ((xy[..., 1] - oy) / res * scale).astype(int)
        return np.clip(row, 0, h - 1), np.clip(col, 0, base.shape[1] - 1)

    r_px = max(2, int(round(scene.vehicle.radius / res * scale * 2)))
    dy, dx = np.mgrid[-r_px:r_px + 1, -r_px:r_px + 1]
    disc = dx**2 + dy**2 <= r_px**2
    ring = disc & (dx**2 + dy**2 >= (r_px - 1.5) ** 2)
    for w in scene.waypoints:
        row, col = pixel(np.array(w.position))
        rr = max(2, int(round(w.radius / res * scale)))
        wy, wx = np.mgrid[-rr:rr + 1, -rr:rr + 1]
        mask = wx**2 + wy**2 <= rr**2
        ys, xs = np.clip(row + wy[mask], 0, h - 1), np.clip(col + wx[mask], 0, base.shape[1] - 1)
        base[ys, xs] = (np.array(RGB[w.team]) * 0.4 + 150).astype(np.uint8)
    teams = [t for t, _ in scene.robots]
    frames = []
    for t in range(0, len(poses), every):
        frame = base.copy()
        for k, team in enumerate(teams):
            colour = np.array(RGB[team], dtype=np.uint8)
            rows, cols = pixel(poses[max(0, t - trail):t + 1, k, :2])
            frame[rows, cols] = colour
            row, col = pixel(poses[t, k, :2])
            shape = disc if alive[t, k] else ring
            ys = np.clip(row + dy[shape], 0, h - 1)
            xs = np.clip(col + dx[shape], 0, base.shape[1] - 1)
            frame[ys, xs] = colour
        frames.append(frame)
    return write_gif(path, frames, fps)
