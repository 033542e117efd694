"""Recording one robot of one batch entry through an episode.

The recorder keeps, per control step, the pose, every sensor channel, the
commands, the world's events and any extra labels a caller adds (the winning
module of each actuator, say), and can grab top-down frames with pybullet's
tiny renderer. It writes the CSV itself; plots and GIFs are drawn by the glue
(``evosub.plots.trajectory``), which owns matplotlib and imageio.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Callable, Mapping

import numpy as np

from evosub.robots.physics import pb
from evosub.worlds.protocol import World


def view_bounds(world: World, margin: float = 0.03) -> tuple[float, float, float, float]:
    """x_min, x_max, y_min, y_max of the rendered view: every wall, obstacle and robot.

    (Not :func:`evosub.worlds.tasks.arena_bounds`, the wall box tasks judge
    "outside the arena" by.)
    """
    scene = world.scene
    points = [p for seg in scene.arena.segments() for p in seg]
    for ob in scene.solids:
        r = ob.radius if ob.radius is not None else float(np.hypot(*ob.size)) / 2  # type: ignore[misc]
        points += [
            (ob.position[0] - r, ob.position[1] - r),
            (ob.position[0] + r, ob.position[1] + r),
        ]
    points += [tuple(p) for p in world.poses()[0, :, :2]]
    xy = np.array(points, dtype=float)
    lo, hi = xy.min(0) - margin, xy.max(0) + margin
    return float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])


class EpisodeRecorder:
    """Collects the steps of batch entry ``entry``, robot ``robot``."""

    def __init__(
        self,
        world: World,
        entry: int = 0,
        robot: int = 0,
        frames_every: int = 0,
        frame_size: int = 320,
        renderer: Callable[[], np.ndarray] | None = None,
    ) -> None:
        self.world = world
        self.renderer = renderer
        self.entry = entry
        self.robot = robot
        self.frames_every = frames_every
        self.frame_size = frame_size
        self.rows: list[dict[str, float | int | str]] = []
        self.frames: list[np.ndarray] = []
        self.labels: dict[str, list[str]] = {}

    def record(
        self,
        obs: Mapping[str, np.ndarray],
        commands: Mapping[str, np.ndarray] | None = None,
        labels: Mapping[str, str] | None = None,
    ) -> None:
        """Add one step: the observation after it, the commands that led to it."""
        e, r = self.entry, self.robot
        pose = self.world.poses()[e, r]
        events = self.world.events()
        step = len(self.rows)
        row: dict[str, float | int | str] = {
            "step": step,
            "time": round(step * self.world.scene.control_dt, 6),
            "x": float(pose[0]),
            "y": float(pose[1]),
            "heading": float(np.arctan2(np.sin(pose[2]), np.cos(pose[2]))),
        }
        for name, values in obs.items():
            vec = np.asarray(values)[e, r].ravel()
            if vec.size == 1:
                row[name] = float(vec[0])
            else:
                row.update({f"{name}.{i}": float(v) for i, v in enumerate(vec)})
        for name, values in (commands or {}).items():
            vec = np.asarray(values)[e, r].ravel()
            row.update({f"{name}.{i}": float(v) for i, v in enumerate(vec)})
        row["collision"] = int(events["collision"][e, r])
        if "grasped" in events:
            row["grasped"] = int(events["grasped"][e, r])
        zone = int(events["zone"][e, r])
        row["zone"] = self.world.zones.names[zone] if zone >= 0 else ""
        for name, value in (labels or {}).items():
            row[name] = value
            self.labels.setdefault(name, []).append(value)
        self.rows.append(row)
        if self.frames_every and step % self.frames_every == 0:
            self.frames.append(self.render())

    def path(self) -> np.ndarray:
        """``(steps, 3)`` x, y, heading."""
        return np.array([[r["x"], r["y"], r["heading"]] for r in self.rows], dtype=float)

    def column(self, name: str) -> np.ndarray:
        return np.array([r[name] for r in self.rows])

    def render(self) -> np.ndarray:
        """A top-down RGB frame: the ``renderer`` given, else the entry's pybullet client
        through pybullet's tiny renderer."""
        if self.renderer is not None:
            return self.renderer()
        x0, x1, y0, y1 = view_bounds(self.world)
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        half = max(x1 - x0, y1 - y0) / 2
        height = half / np.tan(np.radians(15.0))
        view = pb.computeViewMatrix((cx, cy, height), (cx, cy, 0.0), (0.0, 1.0, 0.0))
        proj = pb.computeProjectionMatrixFOV(30.0, 1.0, height * 0.5, height * 1.5)
        cid = self.world.client_ids[self.entry]  # type: ignore[attr-defined]
        _, _, rgba, _, _ = pb.getCameraImage(
            self.frame_size,
            self.frame_size,
            view,
            proj,
            renderer=pb.ER_TINY_RENDERER,
            physicsClientId=cid,
        )
        return np.asarray(rgba, dtype=np.uint8).reshape(self.frame_size, self.frame_size, 4)[
            ..., :3
        ]

    def csv_text(self) -> str:
        """The steps as CSV text, one column per channel component and label."""
        if not self.rows:
            raise ValueError("nothing recorded")
        fields: list[str] = []
        for row in self.rows:
            fields += [k for k in row if k not in fields]
        out = io.StringIO()
        writer = csv.DictWriter(out, fieldnames=fields, lineterminator="\n")
        writer.writeheader()
        writer.writerows(self.rows)
        return out.getvalue()
