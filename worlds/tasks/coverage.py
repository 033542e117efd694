"""Coverage: the share of an arena's grid cells a robot's centre has entered (the generality paper
§2.4.4).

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

    def visit(self, xy: np.ndarray, active: np.ndarray | None = None) -> None:
        """Mark the cell under each entry's point ``xy`` ``(P, 2)`` (those of ``active``)."""
        xy = np.asarray(xy, dtype=float)
        cell = np.floor((xy - self.origin) / self.cell).astype(np.int64)
        ix, iy = cell[:, 0], cell[:, 1]
        ok = (ix >= 0) & (ix < self.nx) & (iy >= 0) & (iy < self.ny)
        if active is not None:
            ok &= np.asarray(active, dtype=bool)
        rows = np.flatnonzero(ok)
        self.visited[rows, iy[rows] * self.nx + ix[rows]] = True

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

    Attributes:
        cell: Side of a grid cell (m); the generality paper: 0.3 (100 cells in 3 × 3 m).
        stop_when_stuck: End an entry's trial once a step leaves its pose unchanged.
    """

    needs_poses = True
    cell: float = 0.3
    stop_when_stuck: bool = False
    _grid: CoverageGrid | None = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.cell > 0:
            raise TaskError(f"coverage.cell: got {self.cell} (expected a length > 0)")

    def reset(self, batch: int, bounds: Bounds | None = None) -> None:
        super().reset(batch, bounds)
        if bounds is None or not all(math.isfinite(v) for v in bounds):
            raise TaskError("the coverage task needs a walled arena (its grid covers the walls' "
                            "bounding box)")
        self._grid = CoverageGrid(bounds, self.cell, batch)
        self._pose = np.full((batch, 3), np.nan)
        self._stuck = np.zeros(batch, dtype=bool)

    def start_trial(self, trial: int, side: np.ndarray) -> None:
        del trial, side
        self._pose[:] = np.nan  # the next poses are the start poses, not a move
        self._stuck[:] = False

    def see_poses(self, poses: np.ndarray) -> None:
        """The robot's pose ``(P, 3)`` at the start of a trial and after every control step."""
        assert self._grid is not None, "reset() the task first"
        poses = np.asarray(poses, dtype=float)
        active = ~self._stuck
        self._grid.visit(poses[:, :2], active)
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
