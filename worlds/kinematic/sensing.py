"""Compiled sensors of one batch entry, on the pybullet engine's ray layout.

Rays start and end where ``worlds.sensing.RayLayout`` puts them (IR: from the body's
centre at sensor height to the rim plus the range; one ray per light from the centre
to the light; camera pixels from the centre; the gripper's barrier across the finger
tips), the robot's own body is invisible to its own rays as pybullet's collision mask
makes it, and the hit fractions go through the same response formulas as
``robots.sensors`` (``ir_readings``, ``light_readings``) and ``RayLayout.camera_readings``
— written out here, because compiled code cannot call numpy-level functions; the
tests hold the two to the same numbers.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from evosub.worlds.kinematic.geometry import MISS, near, ray_hit
from evosub.worlds.kinematic.layout import (
    BOX,
    OBJECT,
    RAPERT,
    RBARZ,
    RBULB,
    RCAM,
    RGRIP,
    RIREXP,
    RIRRANGE,
    RIRTAB,
    RLIFT,
    ROPEN,
    RRAD,
    RREACH,
    RSENSZ,
    RZHI,
    RZLO,
    SBRIGHT,
    SCOS,
    SHX,
    SHY,
    SINDEX,
    SKIND,
    SSIN,
    SX,
    SY,
    SZHI,
    SZLO,
)
from evosub.worlds.kinematic.motion import raised

LIT = 1.0 - 1e-6  # as worlds.sensing: a light ray reaching this fraction met nothing


@njit(cache=True, error_model="numpy")
def first_hit(sol: np.ndarray, rows: np.ndarray, n: int, x0: float, y0: float, z0: float,
              x1: float, y1: float, z1: float) -> tuple[float, int]:
    """The first hit among solids ``rows[:n]``: its fraction and row (``MISS``, -1: none)."""
    dx, dy, dz = x1 - x0, y1 - y0, z1 - z0
    best, row = MISS, -1
    for c in range(n):
        t = ray_hit(sol, rows[c], x0, y0, z0, dx, dy, dz)
        if t < best:
            best, row = t, rows[c]
    return best, row


@njit(cache=True, error_model="numpy")
def ir_response(fraction: float, radius: float, reach: float, ir_range: float, exponent: float,
                table: np.ndarray, k: int, points: int) -> float:
    """``robots.sensors.ir_readings`` for one sensor's nearest hit fraction.

    With a response table (``points`` > 0: ``table[k]``'s gaps and readings), the
    interpolation ``numpy.interp`` does, written out; else the formula.
    """
    if points > 0:
        gap = fraction * reach - radius
        if gap <= table[k, 0, 0]:
            return table[k, 1, 0]
        for j in range(1, points):
            if gap < table[k, 0, j]:
                rise = table[k, 1, j] - table[k, 1, j - 1]
                slope = rise / (table[k, 0, j] - table[k, 0, j - 1])
                return slope * (gap - table[k, 0, j - 1]) + table[k, 1, j - 1]
        return table[k, 1, points - 1]
    closeness = min(max((1.0 - fraction) * (reach / ir_range), 0.0), 1.0)
    if exponent != 1.0:
        closeness = closeness**exponent
    return closeness


@njit(cache=True, error_model="numpy")
def _ir_solid(sol: np.ndarray, i: int, x: float, y: float, z: float, c: float, s: float,
              ends: np.ndarray, k: int, fr: np.ndarray) -> None:
    """Lower each IR ray's fraction ``fr (S * M,)`` to its hit on solid ``i``, if nearer.

    The IR rays are horizontal and start together, so everything that depends only on
    the solid and the robot is worked out once here, and the loop over the rays
    (``ends[k]``: their end points, x row then y row) has no branch, so that it runs on
    the CPU's vector units (a ray parallel to a slab divides by zero: ±inf, as wanted).
    """
    if not (sol[i, SZLO] <= z <= sol[i, SZHI]):
        return
    px, py = x - sol[i, SX], y - sol[i, SY]
    n = ends.shape[2]
    if sol[i, SKIND] == BOX:
        cb, sb, hx, hy = sol[i, SCOS], sol[i, SSIN], sol[i, SHX], sol[i, SHY]
        lx, ly = cb * px + sb * py, -sb * px + cb * py
        cr, sr = c * cb + s * sb, s * cb - c * sb  # the robot's heading in the box frame
        for j in range(n):
            ex, ey = ends[k, 0, j], ends[k, 1, j]
            ix = 1.0 / (cr * ex - sr * ey)
            iy = 1.0 / (sr * ex + cr * ey)
            t1, t2 = (-hx - lx) * ix, (hx - lx) * ix
            t3, t4 = (-hy - ly) * iy, (hy - ly) * iy
            t_in = max(max(min(t1, t2), min(t3, t4)), 0.0)
            t_out = min(min(max(t1, t2), max(t3, t4)), 1.0)
            fr[j] = min(fr[j], t_in if t_in <= t_out else 1.0)
        return
    cc = px * px + py * py - sol[i, SHX] * sol[i, SHX]
    for j in range(n):
        ex, ey = ends[k, 0, j], ends[k, 1, j]
        dx, dy = c * ex - s * ey, s * ex + c * ey
        b = px * dx + py * dy
        aa = dx * dx + dy * dy
        disc = b * b - aa * cc
        sq = math.sqrt(max(disc, 0.0))
        t1, t2 = (-b - sq) / aa, (-b + sq) / aa
        hit = (disc >= 0.0) & (t2 >= 0.0) & (t1 <= 1.0) & ((cc <= 0.0) | (b < 0.0))
        fr[j] = min(fr[j], max(t1, 0.0) if hit else 1.0)


@njit(cache=True, error_model="numpy", inline="always")
def sense_robot(sol: np.ndarray, own: int, skip: int, heading: float, c: float, s: float,
                margin: float, k: int,
                robots: np.ndarray, ir_ends: np.ndarray, ir_table: np.ndarray, axes: np.ndarray,
                cam_angles: np.ndarray, cam_ends: np.ndarray, cam_bounds: np.ndarray,
                lights: np.ndarray, arm: float, rows: np.ndarray, fr: np.ndarray,
                lit: np.ndarray, p: int, out_ir: np.ndarray, out_light: np.ndarray,
                out_cam: np.ndarray, contact: float) -> tuple[int, bool, bool]:
    """One robot's IR, light and camera readings (noise-free), in place.

    Returns the object its barrier sees (-1: none); whether its rim is within
    ``contact`` of a solid but ``skip`` (its carried object); and whether a solid but
    ``skip`` lies within ``margin`` of its rim (the next step's broad phase; always
    true if ``margin`` exceeds the IR range). ``own`` is
    robot ``k``'s row in ``sol`` (its own rays do not see it); ``c, s`` the cosine and
    sine of its heading; ``rows`` and ``fr`` are scratch; readings go to
    ``out_*[p, k]``. (Whole arrays and
    indices, not slices, are passed: a slice is a new reference-counted array, and
    their atomic counts cost more than the free-space sensing itself.)
    """
    x, y = sol[own, SX], sol[own, SY]
    r, z = robots[k, RRAD], robots[k, RSENSZ]
    reach = r + robots[k, RIRRANGE]
    for j in range(fr.shape[0]):
        fr[j] = 1.0
    touching = False
    busy = margin > robots[k, RIRRANGE]
    for i in range(sol.shape[0]):
        if i != own and near(sol, i, x, y, reach):
            _ir_solid(sol, i, x, y, z, c, s, ir_ends, k, fr)
            if i != skip:
                busy = busy or near(sol, i, x, y, r + margin)
                if sol[i, SZLO] <= robots[k, RZHI] and sol[i, SZHI] >= robots[k, RZLO]:
                    touching = touching or near(sol, i, x, y, r + contact)
    rays = ir_ends.shape[2] // out_ir.shape[2]
    for i in range(out_ir.shape[2]):
        fmin = 1.0
        for m in range(rays):
            fmin = min(fmin, fr[i * rays + m])
        out_ir[p, k, i] = ir_response(fmin, r, reach, robots[k, RIRRANGE], robots[k, RIREXP],
                                      ir_table, k, int(robots[k, RIRTAB]))
    if lights.shape[0] == 0 and not robots[k, RCAM] and not robots[k, RGRIP]:
        for i in range(out_light.shape[2]):
            out_light[p, k, i] = 0.0
        return -1, touching, busy
    n = 0  # long rays: every solid but the robot itself
    for i in range(sol.shape[0]):
        if i != own:
            rows[n] = i
            n += 1
    for li in range(lights.shape[0]):
        t, _ = first_hit(sol, rows, n, x, y, z, lights[li, 0], lights[li, 1], lights[li, 2])
        lit[li] = t >= LIT
    _light(x, y, z, c, s, r, robots[k, RAPERT], axes, k, lights, lit, p, out_light)
    if robots[k, RCAM]:
        _camera(sol, rows, n, x, y, z, c, s, heading, robots[k, RBULB], cam_angles[k],
                cam_ends[k], cam_bounds[k], lights, lit, out_cam[p, k])
    if not robots[k, RGRIP]:
        return -1, touching, busy
    bx = r + robots[k, RREACH]
    bz = robots[k, RBARZ] + raised(arm) * robots[k, RLIFT]
    half = 0.5 * robots[k, ROPEN]
    _, row = first_hit(sol, rows, n, x + c * bx + s * half, y + s * bx - c * half, bz,
                       x + c * bx - s * half, y + s * bx + c * half, bz)
    if row >= 0 and sol[row, SKIND] == OBJECT:
        return int(sol[row, SINDEX]), touching, busy
    return -1, touching, busy


@njit(cache=True, error_model="numpy")
def _light(x: float, y: float, z: float, c: float, s: float, r: float, threshold: float,
           axes: np.ndarray, k: int, lights: np.ndarray, lit: np.ndarray, p: int,
           out: np.ndarray) -> None:
    """``robots.sensors.light_readings`` for one robot (sensors on the rim)."""
    for i in range(axes.shape[1]):
        ax = c * axes[k, i, 0] - s * axes[k, i, 1]
        ay = s * axes[k, i, 0] + c * axes[k, i, 1]
        sx, sy = x + r * ax, y + r * ay
        total = 0.0
        for li in range(lights.shape[0]):
            dx, dy = lights[li, 0] - sx, lights[li, 1] - sy
            dist2 = dx * dx + dy * dy + (lights[li, 2] - z) ** 2
            cos_angle = (dx * ax + dy * ay) / math.sqrt(max(dist2, 1e-18))
            falloff = lights[li, 3] / (1.0 + dist2 / lights[li, 4] ** 2)
            if lit[li] and cos_angle >= threshold:
                total += cos_angle * falloff
        out[p, k, i] = min(total, 1.0)


@njit(cache=True, error_model="numpy")
def _fan_solid(sol: np.ndarray, i: int, x: float, y: float, z: float, c: float, s: float,
               ends: np.ndarray, n: int, t: np.ndarray, fr: np.ndarray, who: np.ndarray) -> None:
    """Lower each camera ray's fraction ``fr[:n]`` to its hit on solid ``i``, noting ``who``.

    The camera's pixel rays are horizontal and start together, as the IR rays: the
    solid's frame is worked out once, then every ray's fraction goes into ``t`` in a
    loop without branches (the CPU's vector units run it), and a second pass keeps the
    nearer hit — the first solid (lowest row) among equal fractions, as ``first_hit``.
    """
    if not (sol[i, SZLO] <= z <= sol[i, SZHI]):
        return
    px, py = x - sol[i, SX], y - sol[i, SY]
    if sol[i, SKIND] == BOX:
        cb, sb, hx, hy = sol[i, SCOS], sol[i, SSIN], sol[i, SHX], sol[i, SHY]
        lx, ly = cb * px + sb * py, -sb * px + cb * py
        cr, sr = c * cb + s * sb, s * cb - c * sb  # the robot's heading in the box frame
        for j in range(n):
            ex, ey = ends[0, j], ends[1, j]
            ix = 1.0 / (cr * ex - sr * ey)
            iy = 1.0 / (sr * ex + cr * ey)
            t1, t2 = (-hx - lx) * ix, (hx - lx) * ix
            t3, t4 = (-hy - ly) * iy, (hy - ly) * iy
            t_in = max(max(min(t1, t2), min(t3, t4)), 0.0)
            t_out = min(min(max(t1, t2), max(t3, t4)), 1.0)
            t[j] = t_in if t_in <= t_out else MISS
    else:
        cc = px * px + py * py - sol[i, SHX] * sol[i, SHX]
        for j in range(n):
            ex, ey = ends[0, j], ends[1, j]
            dx, dy = c * ex - s * ey, s * ex + c * ey
            b = px * dx + py * dy
            aa = dx * dx + dy * dy
            disc = b * b - aa * cc
            sq = math.sqrt(max(disc, 0.0))
            t1, t2 = (-b - sq) / aa, (-b + sq) / aa
            hit = (disc >= 0.0) & (t2 >= 0.0) & (t1 <= 1.0) & ((cc <= 0.0) | (b < 0.0))
            t[j] = max(t1, 0.0) if hit else MISS
    for j in range(n):
        nearer = t[j] < fr[j]
        fr[j] = t[j] if nearer else fr[j]
        who[j] = i if nearer else who[j]


@njit(cache=True, error_model="numpy")
def _camera(sol: np.ndarray, rows: np.ndarray, n: int, x: float, y: float, z: float,
            c: float, s: float, h: float, bulb: float, angles: np.ndarray, ends: np.ndarray,
            bounds: np.ndarray, lights: np.ndarray, lit: np.ndarray, out: np.ndarray) -> None:
    """``RayLayout.camera_readings``: pixel brightness (bulbs read 1), sector means.

    All pixels are cast together, solid by solid (``_fan_solid``); each light's bearing
    and apparent half width are worked out once, not once per pixel.
    """
    pixels = bounds[bounds.shape[0] - 1]
    t, fr = np.empty(pixels), np.full(pixels, MISS)
    who = np.full(pixels, -1, np.int64)
    for m in range(n):
        _fan_solid(sol, rows[m], x, y, z, c, s, ends, pixels, t, fr, who)
    bearings = np.empty(lights.shape[0])
    widths = np.empty(lights.shape[0])
    for li in range(lights.shape[0]):
        dx, dy = lights[li, 0] - x, lights[li, 1] - y
        bearing = math.atan2(dy, dx) - h
        bearings[li] = (bearing + math.pi) % (2 * math.pi) - math.pi
        widths[li] = math.atan2(bulb, math.hypot(dx, dy)) if lit[li] else -1.0
    for sector in range(bounds.shape[0] - 1):
        total = 0.0
        for px in range(bounds[sector], bounds[sector + 1]):
            value = 0.0 if who[px] < 0 else sol[who[px], SBRIGHT]
            for li in range(lights.shape[0]):
                if abs(angles[px] - bearings[li]) <= widths[li]:
                    value = 1.0
            total += value
        out[sector] = total / (bounds[sector + 1] - bounds[sector])
