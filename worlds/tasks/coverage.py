"""Coverage: the share of an arena's grid cells a robot has entered (the generality paper §2.4.4).

The generality paper scores its "grasping" (floor-covering) task as the explored area: the 3 × 3 m
arena is
sampled every 30 cm into 100 squares, and the fitness is the number of squares explored over
the total (its eq. 4). :class:`CoverageGrid` is that grid, batched: one row of visited cells per
batch entry, updated with numpy over the batch. The behaviour meter
(:mod:`evosub.worlds.behaviour`) counts coverage on the same grid class with its own, finer cell,
so the meter and the task cannot disagree on what "visited" means.

:class:`CoverageTask` needs the robot's position, which no sensor channel carries: it asks the
episode runner for the poses (``needs_poses``), as the collect task asks for object positions.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from evosub.worlds.tasks.base import Bounds, Task, TaskError


def _crosses(p: np.ndarray, q: np.ndarray, walls: np.ndarray) -> np.ndarray:
    """``(N,)``: whether segment ``p[i]``–``q[i]`` properly crosses any of ``walls`` ``(S, 4)``.

    The orientation test with strict signs: a segment that only touches a wall's line at an
    end, or runs along it, does not cross it."""
    a, b = walls[None, :, :2], walls[None, :, 2:]
    p, q = p[:, None, :], q[:, None, :]

    def cross(o: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return (u[..., 0] - o[..., 0]) * (v[..., 1] - o[..., 1]) - \
            (u[..., 1] - o[..., 1]) * (v[..., 0] - o[..., 0])

    return np.any((cross(a, b, p) * cross(a, b, q) < 0) & (cross(p, q, a) * cross(p, q, b) < 0),
                  axis=1)


class CoverageGrid:
    """Cells of side ``cell`` over the box ``bounds``, visited or not, for ``batch`` entries.

    Cells are counted from the box's lower-left corner; a box side that is not a whole number
    of cells gets a last, partial cell (so every point of the box is in some cell). The total
    includes cells covered by obstacles, as the generality paper's "total number of squares" does:
    the
    share is then out of the same number for every controller in a scene and needs no
    rasterising of obstacles. An unbounded box (no walls) has no cells.
    """

    def __init__(self, bounds: Bounds, cell: float, batch: int) -> None:
        if not cell > 0:
            raise ValueError(f"cell must be > 0, got {cell}")
        x0, y0, x1, y1 = bounds
        bounded = all(math.isfinite(v) for v in bounds)
        self.cell = float(cell)
        self.origin = np.array([x0, y0]) if bounded else np.zeros(2)
        # round first: 3.0 / 0.3 is 10.000000000000002 in floats, and 10 cells are meant
        self.nx = math.ceil(round((x1 - x0) / cell, 9)) if bounded else 0
        self.ny = math.ceil(round((y1 - y0) / cell, 9)) if bounded else 0
        self.visited = np.zeros((batch, self.nx * self.ny), dtype=bool)

    @property
    def total(self) -> int:
        """Cells in the box."""
        return self.nx * self.ny

    def visit(self, xy: np.ndarray, active: np.ndarray | None = None, reach: float = 0.0,
              walls: np.ndarray | None = None) -> None:
        """Mark the cells each entry's point ``xy`` ``(P, 2)`` reaches (those of ``active``).

        With ``reach`` 0 that is the one cell under the point. With a ``reach`` > 0 it is every
        cell a disc of that radius around the point overlaps whose nearest point the point
        sees: the segment to it crosses none of ``walls`` ``(S, 4)`` (``x0, y0, x1, y1``, the
        walls' centre lines). The disc is tested against the cells of the square around it
        (9 for a reach below a cell), and the line of sight only for cells not yet visited, so
        after the first steps a step costs a few segment tests per entry.
        """
        xy = np.asarray(xy, dtype=float)
        rel = (xy - self.origin) / self.cell
        rows_ok = np.ones(len(xy), dtype=bool) if active is None else np.asarray(active, bool)
        if reach <= 0.0:
            cell = np.floor(rel).astype(np.int64)
            ix, iy = cell[:, :1], cell[:, 1:]                               # (P, 1) each
            hit = np.ones((len(xy), 1), dtype=bool)
        else:
            r = reach / self.cell
            span = int(math.floor(2.0 * r)) + 2                              # cells a side, at most
            first = np.floor(rel - r).astype(np.int64)                       # (P, 2)
            idx = first[:, :, None] + np.arange(span)                         # (P, 2, span)
            # per axis, how far the centre is from each cell [i, i + 1): 0 inside it
            gap = np.clip(rel[:, :, None], idx, idx + 1.0) - rel[:, :, None]
            hit = (gap[:, 0, :, None] ** 2 + gap[:, 1, None, :] ** 2 < r * r).reshape(len(xy), -1)
            ix = np.repeat(idx[:, 0, :], span, axis=1)                        # (P, span²)
            iy = np.tile(idx[:, 1, :], (1, span))
        hit &= (ix >= 0) & (ix < self.nx) & (iy >= 0) & (iy < self.ny) & rows_ok[:, None]
        rows, k = np.nonzero(hit)
        index = iy[rows, k] * self.nx + ix[rows, k]
        if reach > 0.0 and walls is not None and len(walls):
            fresh = ~self.visited[rows, index]
            rows, k, index = rows[fresh], k[fresh], index[fresh]
            # aim at the cell's nearest point, a hair inside, so a wall on its edge hides it
            corner = np.stack([ix[rows, k], iy[rows, k]], axis=1)
            aim = np.clip(rel[rows], corner + 1e-6, corner + 1 - 1e-6)
            seen = ~_crosses(xy[rows], self.origin + aim * self.cell, walls)
            rows, index = rows[seen], index[seen]
        self.visited[rows, index] = True

    def counts(self) -> np.ndarray:
        """``(P,)`` cells visited per entry."""
        return self.visited.sum(axis=1).astype(np.int64)

    def share(self) -> np.ndarray:
        """``(P,)`` the share of the box's cells visited (0 without cells)."""
        if not self.total:
            return np.zeros(self.visited.shape[0])
        return self.counts() / self.total


@dataclass
class CoverageTask(Task):
    """The generality paper's fitness: cells of ``cell`` metres visited over all cells of the
    arena's box.

    The cell under the start pose counts (the robot is in it). With ``stop_when_stuck`` an entry
    whose pose did not change over a control step is done: the generality paper stops a jammed
    robot's
    evaluation, because its controller — a perceptron of the IR readings, with no state — in a
    noiseless world sees the same readings again, commands the same blocked motion, and can
    never move again. It only saves time (the episode runner stops once every entry is done),
    so leave it off for a controller with state or a world with noise.

    What counts as visited is the paper's open question: its "explored area" may be the cells
    the robot's centre entered, the cells its body swept, or the cells it came within sensing
    range of. ``reach`` says which (m): 0 counts the centre's cells only; a radius > 0 every
    cell that a disc of that radius around the centre overlaps and that the centre sees (no
    wall between them), at every sampled pose — the body's radius for the swept cells (the
    Type 1 robot: 0.065), the body's radius plus the IR range for the sensed ones (0.265).
    Poses come once per control step, so a step shorter than the reach leaves no gap in the
    band (the Type 1 robot at 0.1 s: 5 cm). A reach > 0 needs the arena's walls
    (:meth:`see_walls`).

    Attributes:
        cell: Side of a grid cell (m); the generality paper: 0.3 (100 cells in 3 × 3 m).
        stop_when_stuck: End an entry's trial once a step leaves its pose unchanged.
        reach: Radius around the robot's centre within which a cell in sight counts as
            visited (m); 0: the cell under the centre only.
    """

    needs_poses = True
    cell: float = 0.3
    stop_when_stuck: bool = False
    reach: float = 0.0
    _grid: CoverageGrid | None = field(default=None, init=False, repr=False)
    _walls: np.ndarray | None = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.cell > 0:
            raise TaskError(f"coverage.cell: got {self.cell} (expected a length > 0)")
        if not self.reach >= 0:
            raise TaskError(f"coverage.reach: got {self.reach} (expected a radius >= 0 m)")

    def reset(self, batch: int, bounds: Bounds | None = None) -> None:
        super().reset(batch, bounds)
        if bounds is None or not all(math.isfinite(v) for v in bounds):
            raise TaskError("the coverage task needs a walled arena (its grid covers the walls' "
                            "bounding box)")
        self._grid = CoverageGrid(bounds, self.cell, batch)
        self._pose = np.full((batch, 3), np.nan)
        self._stuck = np.zeros(batch, dtype=bool)

    def see_walls(self, walls: np.ndarray) -> None:
        self._walls = np.asarray(walls, dtype=float).reshape(-1, 4)

    def start_trial(self, trial: int, side: np.ndarray) -> None:
        del trial, side
        self._pose[:] = np.nan  # the next poses are the start poses, not a move
        self._stuck[:] = False

    def see_poses(self, poses: np.ndarray) -> None:
        """The robot's pose ``(P, 3)`` at the start of a trial and after every control step."""
        assert self._grid is not None, "reset() the task first"
        poses = np.asarray(poses, dtype=float)
        active = ~self._stuck
        if self.reach > 0 and self._walls is None:
            raise TaskError("coverage.reach > 0 needs the arena's walls: the episode runner "
                            "must call see_walls() after reset()")
        self._grid.visit(poses[:, :2], active, self.reach, self._walls)
        if self.stop_when_stuck:
            self._stuck |= np.all(poses == self._pose, axis=1)
        self._pose = np.where(active[:, None], poses, self._pose)

    def step(
        self,
        obs: Mapping[str, np.ndarray],
        commands: Mapping[str, np.ndarray],
        events: Mapping[str, np.ndarray],
        objects: np.ndarray | None = None,
    ) -> None:
        del obs, commands, events, objects  # the poses carry everything (see_poses)

    def done(self) -> np.ndarray:
        return self._stuck.copy()

    def fitness(self) -> np.ndarray:
        assert self._grid is not None, "reset() the task first"
        return self._grid.share()
