"""Figures of a study (:mod:`evosub.commands.study`): its worlds, the train/test matrix as a heat
map, each champion's paths through every world, and every run's fitness per generation."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.patches import Rectangle

from evosub.plots.figure import plt, save_figure
from evosub.plots.trajectory import draw_scene
from evosub.worlds.scene import SceneSpec
from evosub.worlds.tasks import CoverageGrid, arena_bounds, scene_walls


def _grid(n: int) -> tuple[int, int]:
    cols = min(n, 4)
    return math.ceil(n / cols), cols


def _cells(ax: plt.Axes, scene: SceneSpec, xy: np.ndarray, cell: float, reach: float) -> None:
    """Shade the grid cells the path visited, as the coverage task counts them (its grid, its
    ``reach`` and the scene's walls)."""
    bounds = arena_bounds(scene.arena.segments())
    grid = CoverageGrid(bounds, cell, len(xy))  # one entry per point of the path, at once
    grid.visit(xy, reach=reach, walls=scene_walls(scene))
    for k in np.flatnonzero(grid.visited.any(axis=0)):
        i, j = k % grid.nx, k // grid.nx
        ax.add_patch(Rectangle((bounds[0] + i * cell, bounds[1] + j * cell), cell, cell,
                               color="#bcd7ee", lw=0, zorder=0))


def worlds_png(
    path: str | Path,
    scenes: Sequence[SceneSpec],
    labels: Sequence[str],
    paths: Sequence[np.ndarray | None] | None = None,
    scores: Sequence[float] | None = None,
    cell: float | None = None,
    title: str = "",
    reach: float = 0.0,
) -> Path:
    """The scenes side by side, each with its robot's start — and, given ``paths`` (``(T, 2)``
    per scene), the path and (with ``cell``) the grid cells it visited (within ``reach``, as
    the coverage task's), and its ``scores``."""
    rows, cols = _grid(len(scenes))
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.2 * rows), squeeze=False)
    for k, ax in enumerate(axes.flat):
        if k >= len(scenes):
            ax.axis("off")
            continue
        scene = scenes[k]
        xy = None if paths is None else paths[k]
        if xy is not None and cell is not None:
            _cells(ax, scene, xy, cell, reach)
        # walls to scale: a panel is about 3 inches across the arena's width
        x0, _, x1, _ = arena_bounds(scene.arena.segments())
        draw_scene(ax, scene, wall_points=scene.arena.wall_thickness / (x1 - x0) * 3.0 * 72)
        if xy is not None:
            ax.plot(xy[:, 0], xy[:, 1], color="#1f4e99", lw=0.9)
            ax.plot(*xy[-1], "s", color="#d62728", ms=4)
        for robot in scene.robots:
            ax.plot(*robot.pose[:2], "o", color="#2ca02c", ms=5)
        name = labels[k] if scores is None else f"{labels[k]}: {scores[k]:.0%}"
        ax.set_title(name, fontsize=10)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
    if title:
        fig.suptitle(title)
    return save_figure(fig, path)


def matrix_png(
    path: str | Path,
    values: np.ndarray,
    rows: Sequence[str],
    columns: Sequence[str],
    title: str = "",
) -> Path:
    """A heat map of ``values`` ``(rows, columns)`` in [0, 1], each cell written as a percent;
    the best of each column outlined (the generality paper's grey cells)."""
    values = np.asarray(values, dtype=float)
    fig, ax = plt.subplots(figsize=(0.7 * len(columns) + 2.0, 0.5 * len(rows) + 1.5))
    im = ax.imshow(values, vmin=0.0, vmax=1.0, cmap="viridis", aspect="auto")
    for i in range(values.shape[0]):
        for j in range(values.shape[1]):
            v = values[i, j]
            if np.isfinite(v):
                ax.text(j, i, f"{100 * v:.0f}", ha="center", va="center", fontsize=8,
                        color="w" if v < 0.6 else "k")
    for j in range(values.shape[1]):
        col = np.where(np.isfinite(values[:, j]), values[:, j], -np.inf)
        if np.isfinite(col.max()):
            for row in np.flatnonzero(col == col.max()).tolist():
                ax.add_patch(Rectangle((j - 0.5, row - 0.5), 1, 1, fill=False, ec="#d62728",
                                       lw=1.5))
    ax.set_xticks(range(len(columns)), columns)
    ax.set_yticks(range(len(rows)), rows)
    ax.set_xlabel("tested in")
    ax.set_ylabel("trained in")
    fig.colorbar(im, ax=ax, shrink=0.8, label="coverage")
    ax.set_title(title)
    return save_figure(fig, path)


def curves_png(
    path: str | Path, metrics: Mapping[str, Sequence[Mapping[str, Any]]], title: str = ""
) -> Path:
    """Best (solid) and population mean (dotted) fitness per generation of each run
    (the generality paper's figs. 8 and 10)."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    cmap = plt.get_cmap("tab20")
    for k, (label, rows) in enumerate(metrics.items()):
        if not rows:
            continue
        g = [int(r["generation"]) for r in rows]
        colour = cmap(k % 20)
        ax.plot(g, [float(r["best"]) for r in rows], color=colour, lw=1.3, label=label)
        ax.plot(g, [float(r["mean"]) for r in rows], color=colour, lw=0.9, ls=":")
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness (solid: best, dotted: mean)")
    ax.set_ylim(0, 1)
    ax.legend(fontsize=7, ncol=2, loc="lower right")
    ax.set_title(title)
    return save_figure(fig, path)
