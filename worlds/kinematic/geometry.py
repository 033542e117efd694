"""Compiled 2.5-D geometry on the solids table: ray hits, gaps, push-out normals.

Every solid (``layout``: wall or box, cylinder, movable object, robot) is a footprint
— an oriented box or a circle — extruded over ``[z_lo, z_hi]``. Rays are 3-D segments
parametrised by the fraction ``t`` in [0, 1], exactly as pybullet's ``rayTestBatch``
reports its hit fraction, so a sloped ray to a light passes over a low wall and a
horizontal IR ray at 12 mm hits a 20 mm object. A miss is ``MISS`` (> 1).

The functions take the table and a row, not the shape's numbers, and reject the
common cases (a ray pointing away, a disc far off) before any division or root: the
kernel makes tens of these calls per robot per step.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from evosub.worlds.kinematic.layout import BOX, SCOS, SHX, SHY, SKIND, SSIN, SX, SY, SZHI, SZLO

MISS = 2.0


@njit(cache=True, error_model="numpy", inline="always")
def _z_window(t_in: float, t_out: float, z0: float, dz: float, z_lo: float,
              z_hi: float) -> float:
    """The first ``t`` in ``[t_in, t_out]`` where the ray's height is within the solid's."""
    if dz == 0.0:
        return t_in if z_lo <= z0 <= z_hi else MISS
    ta = (z_lo - z0) / dz
    tb = (z_hi - z0) / dz
    if ta > tb:
        ta, tb = tb, ta
    lo = max(t_in, ta)
    return lo if lo <= min(t_out, tb) else MISS


@njit(cache=True, error_model="numpy")
def ray_hit(sol: np.ndarray, i: int, x0: float, y0: float, z0: float, dx: float, dy: float,
            dz: float) -> float:
    """Hit fraction of the ray ``p0 + t d`` on solid ``i``, or ``MISS``."""
    px, py = x0 - sol[i, SX], y0 - sol[i, SY]
    if sol[i, SKIND] == BOX:
        c, s, hx, hy = sol[i, SCOS], sol[i, SSIN], sol[i, SHX], sol[i, SHY]
        lx, ly = c * px + s * py, -s * px + c * py
        ldx, ldy = c * dx + s * dy, -s * dx + c * dy
        ex, ey = lx + ldx, ly + ldy
        # both ends beyond the same face: no hit (most rays that point away)
        if (lx > hx and ex > hx) or (lx < -hx and ex < -hx):
            return MISS
        if (ly > hy and ey > hy) or (ly < -hy and ey < -hy):
            return MISS
        t_in, t_out = 0.0, 1.0
        if ldx != 0.0:
            inv = 1.0 / ldx
            t1, t2 = (-hx - lx) * inv, (hx - lx) * inv
            if t1 > t2:
                t1, t2 = t2, t1
            t_in, t_out = max(t_in, t1), min(t_out, t2)
        if ldy != 0.0:
            inv = 1.0 / ldy
            t1, t2 = (-hy - ly) * inv, (hy - ly) * inv
            if t1 > t2:
                t1, t2 = t2, t1
            t_in, t_out = max(t_in, t1), min(t_out, t2)
        if t_in > t_out:
            return MISS
        return _z_window(t_in, t_out, z0, dz, sol[i, SZLO], sol[i, SZHI])
    r = sol[i, SHX]
    b = px * dx + py * dy
    cc = px * px + py * py - r * r
    if cc > 0.0 and b >= 0.0:  # starts outside, points away
        return MISS
    a = dx * dx + dy * dy
    if a == 0.0:
        return _z_window(0.0, 1.0, z0, dz, sol[i, SZLO], sol[i, SZHI]) if cc <= 0.0 else MISS
    disc = b * b - a * cc
    if disc < 0.0:
        return MISS
    sq = math.sqrt(disc)
    t1, t2 = (-b - sq) / a, (-b + sq) / a
    if t2 < 0.0 or t1 > 1.0:
        return MISS
    return _z_window(max(t1, 0.0), min(t2, 1.0), z0, dz, sol[i, SZLO], sol[i, SZHI])


@njit(cache=True, error_model="numpy")
def near(sol: np.ndarray, i: int, x: float, y: float, reach: float) -> bool:
    """Whether solid ``i``'s footprint comes within ``reach`` of ``(x, y)`` (no root taken)."""
    px, py = x - sol[i, SX], y - sol[i, SY]
    if sol[i, SKIND] == BOX:
        c, s = sol[i, SCOS], sol[i, SSIN]
        ox = abs(c * px + s * py) - sol[i, SHX]
        oy = abs(-s * px + c * py) - sol[i, SHY]
        ox, oy = max(ox, 0.0), max(oy, 0.0)
        return ox * ox + oy * oy <= reach * reach
    rr = reach + sol[i, SHX]
    return px * px + py * py <= rr * rr


@njit(cache=True, error_model="numpy")
def gap(sol: np.ndarray, i: int, x: float, y: float) -> tuple[float, float, float]:
    """Distance from a point to solid ``i``'s footprint (negative inside) and the outward normal."""
    px, py = x - sol[i, SX], y - sol[i, SY]
    if sol[i, SKIND] == BOX:
        c, s, hx, hy = sol[i, SCOS], sol[i, SSIN], sol[i, SHX], sol[i, SHY]
        lx, ly = c * px + s * py, -s * px + c * py
        ox, oy = abs(lx) - hx, abs(ly) - hy
        if ox <= 0.0 and oy <= 0.0:  # inside: leave by the nearest face
            if ox > oy:
                nx, ny, d = math.copysign(1.0, lx), 0.0, ox
            else:
                nx, ny, d = 0.0, math.copysign(1.0, ly), oy
        else:
            ex, ey = lx - min(max(lx, -hx), hx), ly - min(max(ly, -hy), hy)
            d = math.sqrt(ex * ex + ey * ey)
            nx, ny = ex / d, ey / d
        return d, c * nx - s * ny, s * nx + c * ny
    d = math.sqrt(px * px + py * py)
    if d < 1e-15:
        return -sol[i, SHX], 1.0, 0.0
    return d - sol[i, SHX], px / d, py / d


@njit(cache=True, error_model="numpy", inline="always")
def overlaps_z(sol: np.ndarray, i: int, z_lo: float, z_hi: float) -> bool:
    """Whether solid ``i`` spans any height in ``[z_lo, z_hi]``."""
    return z_lo <= sol[i, SZHI] and z_hi >= sol[i, SZLO]
