"""Occupancy-grid maps in ROS ``map_server``'s format: a YAML file beside a PGM or PNG image.

Users have maps of real buildings as ROS maps (``image``, ``resolution``, ``origin``,
``occupied_thresh``, ``free_thresh``, ``negate``, ``mode``), so a scene can name one
(``map: office.yaml``) instead of spelling out its walls. The image is read as ROS reads it
(``map_server``'s ``trinary`` and ``scale`` modes classify a pixel the same way):
``p`` the pixel's shade in [0, 1] (colour channels averaged, alpha ignored), its occupancy is
``1 - p`` (``p`` with ``negate: 1``); above ``occupied_thresh`` the cell is occupied, below
``free_thresh`` free, in between unknown. A simulated robot must not drive into what the map
does not know, so **unknown cells are solid**, and so is everything outside the image.

The grid serves two ways: the fleet world's kinematic kernel traverses it cell by cell
(:mod:`evosub.worlds.kinematic.grid`), and box-based engines (pybullet; the kinematic engine's
Khepera scenes) get it as a few merged boxes — :func:`rectangles` covers the occupied cells
with run-length rectangles, exactly, so both see the same walls.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import imageio.v3 as iio
import numpy as np

from evosub.errors import SpecValueError, bad_value

Vec3 = tuple[float, float, float]

MAX_CELLS = 4096 * 4096
"""A larger map is a typo in ``resolution`` or an aerial photograph: it would not fit memory
per batch entry in pybullet, and nothing here needs it."""


@dataclass(frozen=True)
class MapSpec:
    """A ROS ``map_server`` map file (its keys; ``image`` relative to the file).

    Only an unrotated map (origin yaw 0) is supported: the ROS navigation stack ignores the
    yaw too, and a rotated grid would no longer be axis-aligned cells.
    """

    image: str
    resolution: float
    origin: Vec3
    occupied_thresh: float = 0.65
    free_thresh: float = 0.196
    negate: int = 0
    mode: Literal["trinary", "scale"] = "trinary"

    def __post_init__(self) -> None:
        if not 0 < self.resolution <= 100:
            raise bad_value("resolution", self.resolution, "metres per pixel, in (0, 100]")
        if self.origin[2] != 0:
            raise bad_value("origin", list(self.origin), "[x, y, 0]: rotated maps are not "
                            "supported")
        if not 0 <= self.occupied_thresh <= 1:
            raise bad_value("occupied_thresh", self.occupied_thresh, "in [0, 1]")
        if not 0 <= self.free_thresh <= 1:
            raise bad_value("free_thresh", self.free_thresh, "in [0, 1]")
        if not self.free_thresh < self.occupied_thresh:
            raise SpecValueError(
                "free_thresh", f"{self.free_thresh} is not below occupied_thresh "
                f"{self.occupied_thresh} (expected free_thresh < occupied_thresh)")
        if self.negate not in (0, 1):
            raise bad_value("negate", self.negate, "0 or 1")

    @functools.cached_property
    def grid(self) -> OccupancyGrid:
        """The map's cells (read once per spec; ``image`` must be an absolute path by now)."""
        return read_grid(self)


@dataclass(frozen=True, eq=False)
class OccupancyGrid:
    """``solid[iy, ix]``: row 0 is the map's bottom edge (``origin``'s y), unlike the image."""

    solid: np.ndarray
    resolution: float
    origin: tuple[float, float]

    @property
    def shape(self) -> tuple[int, int]:
        return self.solid.shape  # type: ignore[return-value]

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the image in metres."""
        ny, nx = self.solid.shape
        x0, y0 = self.origin
        return x0, y0, x0 + nx * self.resolution, y0 + ny * self.resolution

    def boxes(self) -> list[tuple[float, float, float, float]]:
        """The occupied cells as merged boxes ``(centre x, centre y, size x, size y)``."""
        return list(self._boxes)

    @functools.cached_property
    def _boxes(self) -> tuple[tuple[float, float, float, float], ...]:
        # merged once per grid: every engine build, placement table and plot asks for them
        res, (x0, y0) = self.resolution, self.origin
        return tuple((x0 + (c0 + c1) * res / 2, y0 + (r0 + r1) * res / 2, (c1 - c0) * res,
                      (r1 - r0) * res) for r0, r1, c0, c1 in rectangles(self.solid))


def read_grid(spec: MapSpec) -> OccupancyGrid:
    """Read ``spec.image`` and classify its pixels (see the module docstring).

    Raises:
        ValueError: the image cannot be read or is too large (the spec layer turns this into
            a one-line error at the ``image`` key).
    """
    try:
        pixels = np.asarray(iio.imread(Path(spec.image)))
    except Exception as exc:  # imageio raises many kinds for a bad file; all mean "unreadable"
        raise ValueError(f"cannot read image {spec.image!r}: {exc}") from None
    if pixels.ndim == 3:
        channels = pixels.shape[2]
        pixels = pixels[..., : 3 if channels >= 3 else 1].mean(axis=2)
    if pixels.ndim != 2 or pixels.size == 0 or pixels.size > MAX_CELLS:
        raise ValueError(f"image {spec.image!r} has shape {pixels.shape} (expected a grey or "
                         f"colour image of at most {MAX_CELLS} pixels)")
    top = 65535.0 if pixels.dtype == np.uint16 else 255.0
    shade = pixels.astype(float) / top
    occupancy = shade if spec.negate else 1.0 - shade
    free = occupancy < spec.free_thresh
    return OccupancyGrid(np.ascontiguousarray(~free[::-1]), spec.resolution,
                         (spec.origin[0], spec.origin[1]))


def rectangles(solid: np.ndarray) -> list[tuple[int, int, int, int]]:
    """Cover the true cells of ``solid`` exactly with ``(row0, row1, col0, col1)`` rectangles.

    Each row's runs of solid cells are merged with the identical run of the row below, so a
    wall one cell thick and a hundred long is one box, not a hundred (pybullet builds one
    body per box). Half-open ranges; rows and columns of ``solid``.
    """
    open_runs: dict[tuple[int, int], int] = {}  # (col0, col1) -> first row
    out: list[tuple[int, int, int, int]] = []
    for r in range(solid.shape[0] + 1):
        runs: set[tuple[int, int]] = set()
        if r < solid.shape[0]:
            row = np.concatenate(([False], solid[r], [False])).astype(np.int8)
            edges = np.flatnonzero(np.diff(row))
            runs = {(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2])}
        for run in sorted(set(open_runs) - runs):
            out.append((open_runs.pop(run), r, *run))
        for run in runs - set(open_runs):
            open_runs[run] = r
    return sorted(out)


def disc_overlaps_solid(solid: np.ndarray, resolution: float, origin: tuple[float, float],
                        xy: tuple[float, float], radius: float) -> bool:
    """Whether a disc at ``xy`` overlaps a solid cell of ``solid[iy, ix]`` (outside the grid
    counts as solid) — in numpy, for the spec layer's checks; the compiled kernel has its own
    (:func:`evosub.worlds.kinematic.grid.disc_hits`), which a test holds this to."""
    ox, oy = origin
    x, y = xy
    ix = np.arange(int(np.floor((x - radius - ox) / resolution)),
                   int(np.floor((x + radius - ox) / resolution)) + 1)
    iy = np.arange(int(np.floor((y - radius - oy) / resolution)),
                   int(np.floor((y + radius - oy) / resolution)) + 1)
    h, w = solid.shape
    inside = ((iy >= 0) & (iy < h))[:, None] & ((ix >= 0) & (ix < w))[None, :]
    cells = np.ones((len(iy), len(ix)), dtype=bool)
    cells[inside] = solid[np.clip(iy, 0, h - 1)][:, np.clip(ix, 0, w - 1)][inside]
    x0, y0 = ox + ix * resolution, oy + iy * resolution
    nx = np.clip(x, x0, x0 + resolution) - x
    ny = np.clip(y, y0, y0 + resolution) - y
    return bool((cells & (nx[None, :] ** 2 + ny[:, None] ** 2 < radius * radius)).any())
