"""The fleet world from above: the map, every robot's path, wrecks, and the waypoints' state.

What R8's replays need (the ESP robots paper's figures show all eight robots at once): red and
green paths, a filled disc for a living robot's last pose and a hollow one for a wreck, and
each waypoint in its colour — dark once satisfied, with an X while partly satisfied.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.patches import Circle

from evosub.plots.figure import plt, save_figure
from evosub.worlds.fleet import TEAMS, FleetScene

COLOURS = {"red": "#c0392b", "green": "#1e8449"}


def plot_fleet(scene: FleetScene, poses: np.ndarray, alive: np.ndarray, path: str | Path,
               active: np.ndarray | None = None, visits: np.ndarray | None = None,
               title: str = "") -> Path:
    """Draw one entry's episode: ``poses (T, robots, 3)``, ``alive (robots,)`` at the end,
    the waypoints' final ``active`` and ``visits`` ``(waypoints,)``."""
    x0, y0, x1, y1 = scene.grid.grid.bounds
    width = 12.0
    fig, ax = plt.subplots(figsize=(width, width * (y1 - y0) / (x1 - x0) + 0.6))
    draw_fleet(ax, scene, poses, alive, active, visits, title)
    return save_figure(fig, path)


def draw_fleet(ax: plt.Axes, scene: FleetScene, poses: np.ndarray, alive: np.ndarray,
               active: np.ndarray | None = None, visits: np.ndarray | None = None,
               title: str = "") -> None:
    """:func:`plot_fleet` into ``ax`` (several episodes side by side: one figure)."""
    grid = scene.grid.grid
    x0, y0, x1, y1 = grid.bounds
    ax.imshow(grid.solid, origin="lower", extent=(x0, x1, y0, y1), cmap="Greys", vmin=0,
              vmax=1.6, interpolation="nearest")
    n_wp = len(scene.waypoints)
    active = np.ones(n_wp, bool) if active is None else active
    visits = np.zeros(n_wp, int) if visits is None else visits
    for w, spec in enumerate(scene.waypoints):
        colour = COLOURS[spec.team]
        ax.add_patch(Circle(spec.position, spec.radius, facecolor=colour if active[w] else "#333",
                            alpha=0.35 if active[w] else 0.8, edgecolor=colour, lw=1))
        if active[w] and 0 < visits[w] < spec.needs:
            ax.plot(*spec.position, marker="x", color="black", ms=8)
    radius = scene.vehicle.radius
    for k, (team, _) in enumerate(scene.robots):
        colour = COLOURS[team]
        ax.plot(poses[:, k, 0], poses[:, k, 1], color=colour, lw=0.8, alpha=0.8)
        last = (float(poses[-1, k, 0]), float(poses[-1, k, 1]))
        ax.add_patch(Circle(last, radius * 3, facecolor=colour if alive[k] else "none",
                            edgecolor=colour, lw=1.5))
    handles = [plt.Line2D([], [], color=COLOURS[t], label=f"{t} team") for t in TEAMS]
    ax.legend(handles=handles, loc="upper right", fontsize=8)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title or f"{scene.name}: {int(alive.sum())} of {len(alive)} robots alive "
                          "(hollow: wrecks; discs drawn 3x the robots' size)", fontsize=10)
