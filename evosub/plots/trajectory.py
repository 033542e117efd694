"""Pictures of episodes: top-down trajectories, activity, trials, and GIFs."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import imageio.v3 as iio
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.patches import Circle, Rectangle
from matplotlib.transforms import Affine2D

from evosub.files import write_bytes
from evosub.plots.figure import plt, save_figure
from evosub.worlds.scene import SceneSpec

ZONE_COLOURS = {"charger": "#444444", "reward": "#9a9a9a", "poison": "#e8b4b4", "plain": "#cccccc"}


def draw_scene(ax: plt.Axes, scene: SceneSpec, objects: np.ndarray | None = None,
               wall_points: float | None = None) -> None:
    """Walls, obstacles, zones, lights and (optionally) object positions.

    Walls are drawn ``wall_points`` wide (default: a width that reads well on a 6-inch figure
    of a table-top arena; a figure of a larger arena passes its own to keep walls to scale).
    """
    for zone in scene.zones:
        colour = ZONE_COLOURS[zone.kind]
        alpha = 0.9 if zone.enabled else 0.25
        patch: Circle | Rectangle
        if zone.shape == "circle":
            patch = Circle(zone.position, zone.radius, color=colour, alpha=alpha, lw=0)
        else:
            sx, sy = zone.size  # type: ignore[misc]
            patch = Rectangle(
                (zone.position[0] - sx / 2, zone.position[1] - sy / 2),
                sx,
                sy,
                color=colour,
                alpha=alpha,
                lw=0,
            )
        ax.add_patch(patch)
        # the name just above the zone, never over the path inside it
        top = zone.radius if zone.shape == "circle" else zone.size[1] / 2  # type: ignore[index]
        ax.annotate(f"{zone.name}" if zone.name == zone.kind else f"{zone.name} ({zone.kind})",
                    (zone.position[0], zone.position[1] + top), ha="center", va="bottom",
                    fontsize=8, color="#111111", xytext=(0, 1), textcoords="offset points",
                    bbox={"facecolor": "white", "alpha": 0.75, "lw": 0, "pad": 1.0})
    t = scene.arena.wall_thickness
    for (ax0, ay0), (bx, by) in scene.arena.segments():
        lw = max(1.0, 300 * t) if wall_points is None else max(0.5, wall_points)
        ax.plot([ax0, bx], [ay0, by], color="#555555", lw=lw, solid_capstyle="butt")
    for ob in scene.solids:
        if ob.shape == "cylinder":
            ax.add_patch(Circle(ob.position, ob.radius, color="#777777"))
        else:
            sx, sy = ob.size  # type: ignore[misc]
            rect = Rectangle((-sx / 2, -sy / 2), sx, sy, color="#777777")
            rect.set_transform(Affine2D().rotate_deg(ob.yaw).translate(*ob.position) + ax.transData)
            ax.add_patch(rect)
    for k, light in enumerate(scene.lights):
        ax.plot(*light.position[:2], marker="*", ms=14, color="#f5c400", mec="#8a6d00", ls="",
                label="light" if k == 0 else None)
    if objects is not None and len(objects):
        ax.plot(objects[:, 0], objects[:, 1], "o", ms=3, color="#3a7d44", label="objects")


def trajectory_png(
    path: str | Path,
    scene: SceneSpec,
    xy: np.ndarray,
    dt: float,
    labels: Sequence[str] | None = None,
    title: str = "",
    objects: np.ndarray | None = None,
    label_order: Sequence[str] = (),
) -> Path:
    """A top-down trajectory coloured by time, or by a label per step (a winner).

    Labels take the colours of their place in ``label_order`` (the module
    order, so that they match the activity plot), others follow.
    """
    fig, ax = plt.subplots(figsize=(7.5, 6))
    draw_scene(ax, scene, objects)
    segments = np.stack([xy[:-1], xy[1:]], axis=1)
    if labels is None:
        lc = LineCollection(list(segments), cmap="viridis", lw=1.6)
        lc.set_array(np.arange(len(segments)) * dt)
        ax.add_collection(lc)
        fig.colorbar(lc, ax=ax, shrink=0.6, label="time (s)", location="bottom", pad=0.12)
    else:
        names = list(dict.fromkeys([*label_order, *labels]))
        shown = set(labels)
        cmap = plt.get_cmap("tab10")
        colours = [cmap(names.index(lab) % 10) for lab in labels[1:]]
        ax.add_collection(LineCollection(list(segments), colors=colours, lw=1.8))
        for i, name in enumerate(names):
            if name in shown:
                ax.plot([], [], color=cmap(i % 10), lw=3,
                        label=f"driven by {name}" if name else "wheels undriven")
    ax.plot(*xy[0], "o", color="white", mec="black", ms=8, ls="", label="start", zorder=5)
    ax.plot(*xy[-1], "X", color="black", ms=9, ls="", label="end", zorder=5)
    # outside the arena, on the right: the path is never hidden behind it
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title or scene.name)
    return save_figure(fig, path)


def caption_frame(frame: np.ndarray, caption: str) -> np.ndarray:
    """``frame`` ``(h, w, 3)`` with ``caption`` (time, battery, who drives) in its top-left
    corner, drawn as :func:`scene_frame` draws its own: a frame of pybullet's renderer says
    as much as a kinematic one."""
    h, w = frame.shape[:2]
    dpi = 100
    fig = plt.figure(figsize=(w / dpi, h / dpi), dpi=dpi)
    fig.figimage(frame, 0, 0, origin="upper")
    fig.text(0.01, 0.99, caption, va="top", ha="left", fontsize=7,
             bbox={"facecolor": "white", "alpha": 0.8, "lw": 0, "pad": 1.5})
    fig.canvas.draw()
    rgb = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()  # type: ignore[attr-defined]
    plt.close(fig)
    return rgb


def scene_frame(
    scene: SceneSpec,
    poses: np.ndarray,
    objects: np.ndarray | None = None,
    caption: str = "",
    size: int = 320,
) -> np.ndarray:
    """A top-down RGB frame ``(size, size, 3)``: the scene, each robot (a disc with a heading
    tick) at ``poses`` ``(robots, 3)``, the objects, and a caption (time, battery, who drives).

    Engines without a renderer of their own (the kinematic one) are drawn this way.
    """
    dpi = 100
    fig, ax = plt.subplots(figsize=(size / dpi, size / dpi), dpi=dpi)
    fig.subplots_adjust(0, 0, 1, 1)
    draw_scene(ax, scene, objects)
    for (x, y, heading), robot in zip(poses, scene.robots):
        radius = robot.model.radius  # type: ignore[union-attr]
        ax.add_patch(Circle((x, y), radius, color="#1f77b4", alpha=0.85))
        ax.plot([x, x + radius * np.cos(heading)], [y, y + radius * np.sin(heading)],
                color="white", lw=1.5)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_axis_off()
    if caption:
        ax.text(0.01, 0.99, caption, transform=ax.transAxes, va="top", ha="left", fontsize=7,
                bbox={"facecolor": "white", "alpha": 0.8, "lw": 0, "pad": 1.5})
    fig.canvas.draw()
    rgb = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()  # type: ignore[attr-defined]
    plt.close(fig)
    return rgb


def write_gif(path: str | Path, frames: Sequence[np.ndarray], fps: float) -> Path:
    """Frames as an animated GIF (imageio), written atomically."""
    if not frames:
        raise ValueError("no frames to write")
    data = iio.imwrite("<bytes>", np.stack(frames), extension=".gif", duration=1000 / fps, loop=0)
    return write_bytes(path, data)


def activity_png(
    path: str | Path,
    names: Sequence[str],
    activations: np.ndarray,
    winners: Sequence[str],
    dt: float,
    title: str = "",
    resource: str = "wheels",
) -> Path:
    """Each module's activation over time, and a strip of who held ``resource``."""
    steps = np.arange(len(activations)) * dt
    n = len(names)
    fig, axes = plt.subplots(
        n + 1, 1, figsize=(9, 1.0 + 0.9 * (n + 1)), sharex=True,
        gridspec_kw={"height_ratios": [1] * n + [0.6]},
    )
    cmap = plt.get_cmap("tab10")
    for i, (ax, name) in enumerate(zip(axes[:-1], names)):
        ax.fill_between(steps, activations[:, i], color=cmap(i % 10), alpha=0.35, lw=0)
        ax.plot(steps, activations[:, i], color=cmap(i % 10), lw=1.0)
        ax.axhline(0.5, color="#888888", lw=0.6, ls="--")
        ax.set_ylim(0, 1.02)
        ax.set_ylabel(name, rotation=0, ha="right", va="center", fontsize=8)
        ax.tick_params(labelsize=7)
    strip = axes[-1]
    index = {name: i for i, name in enumerate(names)}
    for t, winner in enumerate(winners):
        if winner in index:
            strip.axvspan(t * dt, (t + 1) * dt, color=cmap(index[winner] % 10), lw=0)
    strip.set_yticks([])
    strip.set_ylabel(f"{resource}\nwinner", rotation=0, ha="right", va="center", fontsize=8)
    strip.set_xlabel("time (s)")
    axes[0].set_title(title or "module activations (active above the dashed line)")
    return save_figure(fig, path)


def trials_png(
    path: str | Path,
    scene: SceneSpec,
    xy: np.ndarray,
    trial: Sequence[int],
    rewards: Sequence[str],
    dt: float,
    title: str,
) -> Path:
    """An epoch of trials: x over time with the reward side per trial (the CTRNN paper fig. 6), and
    the
    path of every trial drawn over the world (fig. 10), one colour per trial."""
    trial_arr = np.asarray(trial, dtype=int)
    n = int(trial_arr.max()) + 1
    colours = plt.get_cmap("viridis")(np.linspace(0.0, 0.9, n))
    fig, (top, world) = plt.subplots(2, 1, figsize=(8, 7.5), height_ratios=(1, 1.3))
    t = np.arange(len(trial_arr)) * dt
    zones = {z.name: z for z in scene.zones}
    for k in range(n):
        rows = np.flatnonzero(trial_arr == k)
        top.plot(t[rows], xy[rows, 0], color=colours[k], lw=1.5)
        zone = zones.get(rewards[rows[0]])
        if zone is not None:  # where this trial's reward is: a tick at its x
            top.hlines(zone.position[0], t[rows[0]], t[rows[-1]], color="#9a9a9a", lw=6,
                       alpha=0.6)
        top.axvline(t[rows[0]], color="#bbbbbb", lw=0.8)
        top.annotate(f"{k + 1}", (t[rows[0]], 1.0), xycoords=("data", "axes fraction"),
                     xytext=(3, -12), textcoords="offset points", fontsize=8)
        world.plot(xy[rows, 0], xy[rows, 1], color=colours[k], lw=1.2, label=f"trial {k + 1}")
        world.plot(xy[rows[0], 0], xy[rows[0], 1], "o", color=colours[k], ms=4)
    top.set_xlabel("time (s)")
    top.set_ylabel("x (m)")
    top.set_title(f"{title}\nx per trial; grey bar: the reward zone's x in that trial",
                  fontsize=10)
    draw_scene(world, scene)
    world.set_aspect("equal")
    world.set_xlabel("x (m)")
    world.set_ylabel("y (m)")
    world.legend(fontsize=7, loc="best", ncol=2)
    fig.tight_layout()
    return save_figure(fig, path)
