"""Rays and discs against an occupancy grid, compiled: what a map of thousands of cells needs.

The box kernel (``kernel.py``) tests every ray against every solid, which is right for a few
walls and obstacles and hopeless for a scanned floor of 300,000 cells. Here a ray walks the
grid cell by cell (Amanatides & Woo's digital differential analyser), so its cost is the
number of cells it crosses, whatever the size of the map; a disc tests only the cells under
its bounding box. Outside the grid counts as solid (:mod:`evosub.worlds.grid`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy", inline="always")
def _solid(solid: np.ndarray, ix: int, iy: int) -> bool:
    if ix < 0 or iy < 0 or iy >= solid.shape[0] or ix >= solid.shape[1]:
        return True
    return bool(solid[iy, ix])


@njit(cache=True, error_model="numpy")
def clearance(solid: np.ndarray) -> np.ndarray:
    """``clear[iy, ix]``: the chessboard distance, in cells, from each cell to the nearest solid
    cell (outside the grid counts): 0 on solid cells, and every cell closer than ``n`` to a cell
    of clearance ``n`` is free — so a disc of radius ``(n - 1)`` cells around any point of that
    cell is free space, which rays and discs use to skip open floor (two-pass chamfer
    transform, exact for the chessboard metric)."""
    ny, nx = solid.shape
    clear = np.zeros((ny, nx), np.int32)
    for iy in range(ny):
        for ix in range(nx):
            if solid[iy, ix]:
                continue
            m = 1 << 30
            for dy, dx in ((-1, -1), (-1, 0), (-1, 1), (0, -1)):
                jy, jx = iy + dy, ix + dx
                m = min(m, clear[jy, jx] if 0 <= jy < ny and 0 <= jx < nx else 0)
            clear[iy, ix] = m + 1
    for iy in range(ny - 1, -1, -1):
        for ix in range(nx - 1, -1, -1):
            if solid[iy, ix]:
                continue
            m = clear[iy, ix] - 1
            for dy, dx in ((1, 1), (1, 0), (1, -1), (0, 1)):
                jy, jx = iy + dy, ix + dx
                m = min(m, clear[jy, jx] if 0 <= jy < ny and 0 <= jx < nx else 0)
            clear[iy, ix] = m + 1
    return clear


JUMP = 3
"""Cells of clearance from which a ray leaps instead of stepping cell by cell."""


@njit(cache=True, error_model="numpy")
def cast(solid: np.ndarray, clear: np.ndarray, res: float, ox: float, oy: float, x: float,
         y: float, c: float, s: float, reach: float) -> float:
    """Distance from ``(x, y)`` along ``(c, s)`` (a unit vector) to the first solid cell's
    edge, or ``reach`` if there is none that close; 0 from inside a solid cell.

    Cell by cell near walls (Amanatides and Woo); across open floor it leaps by the
    clearance (:func:`clearance`) — only over free space, so it finds the same first solid
    cell as the plain traversal."""
    big = 1e30
    t = 0.0
    while True:  # from the point at t: leap while the floor is open, then traverse
        gx, gy = (x + t * c - ox) / res, (y + t * s - oy) / res
        ix, iy = int(math.floor(gx)), int(math.floor(gy))
        if _solid(solid, ix, iy):
            return t
        n = clear[iy, ix]
        if n >= JUMP:
            t += (n - 1) * res
            if t >= reach:
                return reach
            continue
        if c > 0.0:
            step_x, t_x, d_x = 1, t + (ix + 1 - gx) * res / c, res / c
        elif c < 0.0:
            step_x, t_x, d_x = -1, t + (gx - ix) * res / -c, res / -c
        else:
            step_x, t_x, d_x = 0, big, big
        if s > 0.0:
            step_y, t_y, d_y = 1, t + (iy + 1 - gy) * res / s, res / s
        elif s < 0.0:
            step_y, t_y, d_y = -1, t + (gy - iy) * res / -s, res / -s
        else:
            step_y, t_y, d_y = 0, big, big
        while True:
            if t_x < t_y:
                hit = t_x
                ix += step_x
                t_x += d_x
            else:
                hit = t_y
                iy += step_y
                t_y += d_y
            if hit >= reach:
                return reach
            if _solid(solid, ix, iy):
                return hit
            n = clear[iy, ix]
            if n >= JUMP:  # open floor again: leap from this cell's edge
                t = hit + (n - 1) * res
                if t >= reach:
                    return reach
                break


@njit(cache=True, error_model="numpy")
def disc_hits(solid: np.ndarray, clear: np.ndarray, res: float, ox: float, oy: float, x: float,
              y: float, r: float) -> bool:
    """Whether a disc of radius ``r`` at ``(x, y)`` overlaps a solid cell (or leaves the grid);
    at once ``False`` where the clearance alone rules it out."""
    cx, cy = int(math.floor((x - ox) / res)), int(math.floor((y - oy) / res))
    if not _solid(solid, cx, cy) and (clear[cy, cx] - 1) * res >= r:
        return False
    ix0 = int(math.floor((x - r - ox) / res))
    ix1 = int(math.floor((x + r - ox) / res))
    iy0 = int(math.floor((y - r - oy) / res))
    iy1 = int(math.floor((y + r - oy) / res))
    r2 = r * r
    for iy in range(iy0, iy1 + 1):
        cy0 = oy + iy * res
        ny = min(max(y, cy0), cy0 + res) - y
        for ix in range(ix0, ix1 + 1):
            if not _solid(solid, ix, iy):
                continue
            cx0 = ox + ix * res
            nx = min(max(x, cx0), cx0 + res) - x
            if nx * nx + ny * ny < r2:
                return True
    return False


@njit(cache=True, error_model="numpy", inline="always")
def ray_disc(x: float, y: float, c: float, s: float, cx: float, cy: float, r: float) -> float:
    """Distance along the ray to a disc's edge, or infinity if the ray misses it (a ray
    starting inside the disc: 0)."""
    dx, dy = cx - x, cy - y
    along = dx * c + dy * s
    d2 = dx * dx + dy * dy
    if d2 <= r * r:
        return 0.0
    if along <= 0.0:
        return math.inf
    gap2 = d2 - along * along
    if gap2 > r * r:
        return math.inf
    return along - math.sqrt(r * r - gap2)
