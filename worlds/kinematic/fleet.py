"""The fleet world's compiled step: steer, throttle, move, crash, reach waypoints, sense.

One call per control step (:func:`fleet_step`) advances every entry of the batch
(``FleetWorld``, ``fleet_world.py``): commands are picked, robots moved, waypoints credited and
every robot sensed entry by entry, so an entry's arrays stay in cache and no numpy temporaries
are made between the phases. Within an entry the robots move in ``substeps`` short hops, one
robot after another in index order, so a crash is found before a robot could pass through a
wall one cell thick or through another robot; a robot that would overlap a solid cell or
another robot (alive or dead) stays where it was and dies, and a living robot it ran into dies
with it (the paper: both robots involved lose). Dead robots keep their place as obstacles.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from evosub.worlds.kinematic.grid import cast, disc_hits, ray_disc

# per-robot motion state: vel[p, k]
SPEED, TURN = 0, 1
# per-robot constants: bot[k]
BTEAM, BTOP = 0, 1
# per-waypoint constants: wps[w]
WX, WY, WR, WTEAM, WNEEDS = 0, 1, 2, 3, 4


@njit(cache=True, error_model="numpy", inline="always")
def _pick(cmd: np.ndarray, p: int, k: int) -> int:
    """``argmax`` of one robot's command units, a non-finite unit counting as 0 (the first of
    equal units wins, as ``numpy.argmax``)."""
    arg, best = 0, -math.inf
    for i in range(cmd.shape[2]):
        v = cmd[p, k, i]
        if not math.isfinite(v):
            v = 0.0
        if v > best:
            arg, best = i, v
    return arg


@njit(cache=True, error_model="numpy")
def _move_entry(p: int, pose: np.ndarray, vel: np.ndarray, alive: np.ndarray, steer: np.ndarray,
                throttle: np.ndarray, bot: np.ndarray, turns: np.ndarray, speeds: np.ndarray,
                response: float, radius: float, dt: float, substeps: int, solid: np.ndarray,
                clear: np.ndarray, res: float, ox: float, oy: float, collision: np.ndarray,
                walls: np.ndarray, near: np.ndarray, heading: np.ndarray) -> None:
    """Entry ``p``: motors half-way (``response``) to the commanded turn and speed, then the
    hops (``steer``, ``throttle``: the picked choices, ``(batch, robots)``).

    Two tests are skipped where they cannot succeed, which leaves every result as it was:
    the walls for a robot whose whole step stays inside the disc of free floor around its
    cell (``walls[k]`` false: the clearance exceeds its radius plus the step's length), and a
    pair whose distance at the start of the step exceeds two radii plus both steps
    (``near[k, j]`` false). ``walls``, ``near`` and ``heading`` (cosine, sine) are scratch.
    """
    n_robots = pose.shape[1]
    gap2 = (2.0 * radius) ** 2
    for k in range(n_robots):
        collision[p, k] = False
        if not alive[p, k]:
            vel[p, k, SPEED] = 0.0
            vel[p, k, TURN] = 0.0
            continue
        target = min(speeds[throttle[p, k]], bot[k, BTOP])
        vel[p, k, SPEED] += response * (target - vel[p, k, SPEED])
        vel[p, k, TURN] += response * (turns[steer[p, k]] - vel[p, k, TURN])
        pose[p, k, 2] += vel[p, k, TURN]
    for k in range(n_robots):
        heading[k, 0], heading[k, 1] = math.cos(pose[p, k, 2]), math.sin(pose[p, k, 2])
        reach = vel[p, k, SPEED] * dt
        cx = int(math.floor((pose[p, k, 0] - ox) / res))
        cy = int(math.floor((pose[p, k, 1] - oy) / res))
        inside = 0 <= cx < solid.shape[1] and 0 <= cy < solid.shape[0]
        walls[k] = not inside or (clear[cy, cx] - 1) * res < radius + reach
        for j in range(k):
            dx, dy = pose[p, k, 0] - pose[p, j, 0], pose[p, k, 1] - pose[p, j, 1]
            span = 2.0 * radius + reach + vel[p, j, SPEED] * dt
            near[k, j] = near[j, k] = dx * dx + dy * dy < span * span
    for _ in range(substeps):
        for k in range(n_robots):
            if not alive[p, k] or vel[p, k, SPEED] == 0.0:
                continue
            hop = vel[p, k, SPEED] * dt / substeps
            x = pose[p, k, 0] + hop * heading[k, 0]
            y = pose[p, k, 1] + hop * heading[k, 1]
            crashed = walls[k] and disc_hits(solid, clear, res, ox, oy, x, y, radius)
            for j in range(n_robots):
                if j == k or not near[k, j]:
                    continue
                dx, dy = x - pose[p, j, 0], y - pose[p, j, 1]
                if dx * dx + dy * dy < gap2:
                    crashed = True
                    if alive[p, j]:
                        alive[p, j] = False
                        collision[p, j] = True
                        vel[p, j, SPEED] = 0.0
            if crashed:
                alive[p, k] = False
                collision[p, k] = True
                vel[p, k, SPEED] = 0.0
            else:
                pose[p, k, 0], pose[p, k, 1] = x, y
    for k in range(n_robots):
        if not alive[p, k]:
            vel[p, k, TURN] = 0.0


@njit(cache=True, error_model="numpy")
def fleet_move(pose: np.ndarray, vel: np.ndarray, alive: np.ndarray, steer: np.ndarray,
               throttle: np.ndarray, bot: np.ndarray, turns: np.ndarray, speeds: np.ndarray,
               response: float, radius: float, dt: float, substeps: int, solid: np.ndarray,
               clear: np.ndarray, res: float, ox: float, oy: float, collision: np.ndarray) -> None:
    """Every entry's motion (:func:`_move_entry`)."""
    n = pose.shape[1]
    walls, near = np.empty(n, np.bool_), np.empty((n, n), np.bool_)
    heading = np.empty((n, 2))
    for p in range(pose.shape[0]):
        _move_entry(p, pose, vel, alive, steer, throttle, bot, turns, speeds, response, radius,
                    dt, substeps, solid, clear, res, ox, oy, collision, walls, near, heading)


@njit(cache=True, error_model="numpy")
def _waypoints_entry(p: int, pose: np.ndarray, alive: np.ndarray, bot: np.ndarray,
                     wps: np.ndarray, active: np.ndarray, visited: np.ndarray,
                     reached: np.ndarray, completed: np.ndarray) -> None:
    for k in range(pose.shape[1]):
        reached[p, k] = False
        completed[p, k] = False
    for w in range(wps.shape[0]):
        if not active[p, w]:
            continue
        count = 0
        for k in range(pose.shape[1]):
            if (alive[p, k] and not visited[p, w, k] and bot[k, BTEAM] != wps[w, WTEAM]
                    and (pose[p, k, 0] - wps[w, WX]) ** 2 + (pose[p, k, 1] - wps[w, WY]) ** 2
                    <= wps[w, WR] ** 2):
                visited[p, w, k] = True
                reached[p, k] = True
            count += visited[p, w, k]
        if count >= wps[w, WNEEDS]:
            active[p, w] = False
            for k in range(pose.shape[1]):
                if visited[p, w, k]:
                    completed[p, k] = True


@njit(cache=True, error_model="numpy")
def fleet_waypoints(pose: np.ndarray, alive: np.ndarray, bot: np.ndarray, wps: np.ndarray,
                    active: np.ndarray, visited: np.ndarray, reached: np.ndarray,
                    completed: np.ndarray) -> None:
    """Credit each living robot's first visit to an active goal of its team; deactivate a
    waypoint once ``needs`` robots have visited it, and mark those robots ``completed``."""
    for p in range(pose.shape[0]):
        _waypoints_entry(p, pose, alive, bot, wps, active, visited, reached, completed)


@njit(cache=True, error_model="numpy", inline="always")
def _sectors(out: np.ndarray, p: int, k: int, bearing: float, dist: float,
             centres: np.ndarray, half: float) -> None:
    for i in range(centres.shape[0]):
        off = (bearing - centres[i] + math.pi) % (2.0 * math.pi) - math.pi
        if abs(off) <= half and dist < out[p, k, i]:
            out[p, k, i] = dist


@njit(cache=True, error_model="numpy", inline="always")
def _improves(out: np.ndarray, p: int, k: int, bearing: float, dist: float,
              centres: np.ndarray, half: float) -> bool:
    """Whether :func:`_sectors` would lower any reading: if not, the line of sight that
    decides whether it counts need not be traced."""
    for i in range(centres.shape[0]):
        off = (bearing - centres[i] + math.pi) % (2.0 * math.pi) - math.pi
        if abs(off) <= half and dist < out[p, k, i]:
            return True
    return False


@njit(cache=True, error_model="numpy", inline="always")
def _nearest_first(dist: np.ndarray, order: np.ndarray, n: int) -> None:
    """``order[:n]``: indices of ``dist[:n]`` from the nearest (insertion sort; n is small)."""
    for i in range(n):
        order[i] = i
    for i in range(1, n):
        cur = order[i]
        j = i - 1
        while j >= 0 and dist[order[j]] > dist[cur]:
            order[j + 1] = order[j]
            j -= 1
        order[j + 1] = cur


@njit(cache=True, error_model="numpy")
def hidden_cells(solid: np.ndarray, clear: np.ndarray, res: float, ox: float, oy: float,
                 wps: np.ndarray, reach: float) -> np.ndarray:
    """``hidden[w, iy, ix]``: every point of cell ``(ix, iy)`` is out of waypoint ``w``'s sight,
    so a robot there need not trace its line of sight to ``w``.

    Why it is safe: for a convex solid S, the points whose segment to W meets S form a convex
    set (two such segments, W-q1 and W-q2, meet S at s1 and s2; s1-s2 lies in S and crosses every
    segment from W to a point between q1 and q2). A cell is marked when the segments from W to
    its four corners are all blocked and the box spanning the four first solid cells they meet
    is solid throughout (a convex solid meeting all four): then the whole cell is in its
    shadow. Anything less certain is left unmarked, to be traced. Cells farther than ``reach``
    (plus a cell's diagonal) are left unmarked too: the range test drops them.
    """
    ny, nx = solid.shape
    n_wp = wps.shape[0]
    hidden = np.zeros((n_wp, ny, nx), np.bool_)
    hx = np.empty((ny + 1, nx + 1), np.int64)  # first solid cell met on the way to a corner
    hy = np.empty((ny + 1, nx + 1), np.int64)  # (-1: the corner is in sight)
    span = reach + 2.0 * res
    for w in range(n_wp):
        wx, wy = wps[w, WX], wps[w, WY]
        jx0 = max(0, int(math.floor((wx - span - ox) / res)))
        jx1 = min(nx, int(math.ceil((wx + span - ox) / res)))
        jy0 = max(0, int(math.floor((wy - span - oy) / res)))
        jy1 = min(ny, int(math.ceil((wy + span - oy) / res)))
        for jy in range(jy0, jy1 + 1):
            for jx in range(jx0, jx1 + 1):
                dx, dy = ox + jx * res - wx, oy + jy * res - wy
                d = math.sqrt(dx * dx + dy * dy)
                hx[jy, jx] = hy[jy, jx] = -1
                if d == 0.0:
                    continue
                c, s = dx / d, dy / d
                t = cast(solid, clear, res, ox, oy, wx, wy, c, s, d)
                if t >= d:
                    continue
                inside = t + 1e-6 * res
                hx[jy, jx] = int(math.floor((wx + inside * c - ox) / res))
                hy[jy, jx] = int(math.floor((wy + inside * s - oy) / res))
        for iy in range(jy0, jy1):
            for ix in range(jx0, jx1):
                if solid[iy, ix]:
                    continue
                lo_x, hi_x, lo_y, hi_y = nx, -1, ny, -1
                blocked = True
                for cy in (iy, iy + 1):
                    for cx in (ix, ix + 1):
                        if hx[cy, cx] < 0:
                            blocked = False
                        lo_x, hi_x = min(lo_x, hx[cy, cx]), max(hi_x, hx[cy, cx])
                        lo_y, hi_y = min(lo_y, hy[cy, cx]), max(hi_y, hy[cy, cx])
                if not blocked or lo_x < 0 or lo_y < 0 or hi_x >= nx or hi_y >= ny:
                    continue
                full = True
                for by in range(lo_y, hi_y + 1):
                    for bx in range(lo_x, hi_x + 1):
                        if not solid[by, bx]:
                            full = False
                            break
                    if not full:
                        break
                hidden[w, iy, ix] = full
    return hidden


UNKNOWN, HIDDEN, VISIBLE = 0, 1, 2  # states of a pair's line of sight within one step


@njit(cache=True, error_model="numpy")
def _sense_entry(p: int, pose: np.ndarray, vel: np.ndarray, alive: np.ndarray, bot: np.ndarray,
                 wps: np.ndarray, active: np.ndarray, beams: np.ndarray, laser_range: float,
                 centres: np.ndarray, half: float, sector_range: float, radius: float,
                 solid: np.ndarray, clear: np.ndarray, res: float, ox: float, oy: float,
                 speed: np.ndarray, laser: np.ndarray, team_r: np.ndarray, opp_r: np.ndarray,
                 team_w: np.ndarray, opp_w: np.ndarray, hidden: np.ndarray, sight: np.ndarray,
                 dist: np.ndarray, order: np.ndarray) -> None:
    """Entry ``p``'s readings (``sight``, ``dist``, ``order``: scratch).

    Things are taken nearest first and a line of sight is traced only for a thing that would
    lower a reading, so a sector's nearest visible thing is found with few rays; the readings
    are those of tracing every line; nor for a waypoint that :func:`hidden_cells` says is out
    of sight from the robot's cell. A pair's line of sight is traced once (from the robot of
    the lower index, so it does not depend on who asked first) and shared by both robots.
    """
    n_robots = pose.shape[1]
    for k in range(n_robots):
        for j in range(n_robots):
            sight[k, j] = UNKNOWN
    for k in range(n_robots):
        x, y, h = pose[p, k, 0], pose[p, k, 1], pose[p, k, 2]
        speed[p, k, 0] = vel[p, k, SPEED]
        for b in range(beams.shape[0]):
            c, s = math.cos(h + beams[b]), math.sin(h + beams[b])
            best = cast(solid, clear, res, ox, oy, x, y, c, s, laser_range)
            for j in range(n_robots):
                if j != k:
                    best = min(best, ray_disc(x, y, c, s, pose[p, j, 0], pose[p, j, 1], radius))
            laser[p, k, b] = best
        for i in range(centres.shape[0]):
            team_r[p, k, i] = opp_r[p, k, i] = sector_range
            team_w[p, k, i] = opp_w[p, k, i] = sector_range
        for j in range(n_robots):
            dx, dy = pose[p, j, 0] - x, pose[p, j, 1] - y
            dist[j] = math.sqrt(dx * dx + dy * dy) if j != k and alive[p, j] else math.inf
        _nearest_first(dist, order, n_robots)
        for i in range(n_robots):
            j = order[i]
            if dist[j] > sector_range:
                break
            out = team_r if bot[j, BTEAM] == bot[k, BTEAM] else opp_r
            bearing = math.atan2(pose[p, j, 1] - y, pose[p, j, 0] - x) - h
            if not _improves(out, p, k, bearing, dist[j], centres, half):
                continue
            if sight[k, j] == UNKNOWN:
                a, z = min(k, j), max(k, j)
                ex, ey = pose[p, z, 0] - pose[p, a, 0], pose[p, z, 1] - pose[p, a, 1]
                d = math.sqrt(ex * ex + ey * ey)
                seen = cast(solid, clear, res, ox, oy, pose[p, a, 0], pose[p, a, 1], ex / d,
                            ey / d, d) >= d
                sight[k, j] = sight[j, k] = VISIBLE if seen else HIDDEN
            if sight[k, j] == VISIBLE:
                _sectors(out, p, k, bearing, dist[j], centres, half)
        n_wp = wps.shape[0]
        cx, cy = int(math.floor((x - ox) / res)), int(math.floor((y - oy) / res))
        in_grid = 0 <= cx < solid.shape[1] and 0 <= cy < solid.shape[0]
        for w in range(n_wp):
            dx, dy = wps[w, WX] - x, wps[w, WY] - y
            dist[n_robots + w] = math.sqrt(dx * dx + dy * dy) if active[p, w] else math.inf
        _nearest_first(dist[n_robots:], order[n_robots:], n_wp)
        for i in range(n_wp):
            w = order[n_robots + i]
            d = dist[n_robots + w]
            if d > sector_range:
                break
            dx, dy = wps[w, WX] - x, wps[w, WY] - y
            out = team_w if wps[w, WTEAM] == bot[k, BTEAM] else opp_w
            bearing = math.atan2(dy, dx) - h
            if not _improves(out, p, k, bearing, d, centres, half):
                continue
            if in_grid and hidden[w, cy, cx]:
                continue
            if d > 0.0 and cast(solid, clear, res, ox, oy, x, y, dx / d, dy / d, d) < d:
                continue
            _sectors(out, p, k, bearing, d, centres, half)


@njit(cache=True, error_model="numpy")
def fleet_sense(pose: np.ndarray, vel: np.ndarray, alive: np.ndarray, bot: np.ndarray,
                wps: np.ndarray, active: np.ndarray, beams: np.ndarray, laser_range: float,
                centres: np.ndarray, half: float, sector_range: float, radius: float,
                solid: np.ndarray, clear: np.ndarray, res: float, ox: float, oy: float,
                speed: np.ndarray, laser: np.ndarray, team_r: np.ndarray, opp_r: np.ndarray,
                team_w: np.ndarray, opp_w: np.ndarray, hidden: np.ndarray) -> None:
    """Every robot's readings; a sector with nothing in it reads ``sector_range``; a wreck
    is seen by the lasers but not by the robot sensors."""
    n = pose.shape[1]
    sight = np.empty((n, n), np.int8)
    dist = np.empty(n + wps.shape[0])
    order = np.empty(n + wps.shape[0], np.int64)
    for p in range(pose.shape[0]):
        _sense_entry(p, pose, vel, alive, bot, wps, active, beams, laser_range, centres, half,
                     sector_range, radius, solid, clear, res, ox, oy, speed, laser, team_r,
                     opp_r, team_w, opp_w, hidden, sight, dist, order)


@njit(cache=True, error_model="numpy")
def fleet_step(pose: np.ndarray, vel: np.ndarray, alive: np.ndarray, memory: np.ndarray,
               steering: np.ndarray, throttle: np.ndarray, memory_out: np.ndarray,
               memory_cap: float, bot: np.ndarray, turns: np.ndarray, speeds: np.ndarray,
               response: float, radius: float, dt: float, substeps: int, solid: np.ndarray,
               clear: np.ndarray, res: float, ox: float, oy: float, collision: np.ndarray,
               wps: np.ndarray, active: np.ndarray, visited: np.ndarray, reached: np.ndarray,
               completed: np.ndarray, beams: np.ndarray, laser_range: float,
               centres: np.ndarray, half: float, sector_range: float, speed: np.ndarray,
               laser: np.ndarray, team_r: np.ndarray, opp_r: np.ndarray, team_w: np.ndarray,
               opp_w: np.ndarray, hidden: np.ndarray) -> None:
    """One control step of the whole batch: pick each robot's steering and throttle (the
    strongest unit), keep a living robot's memory outputs (non-finite as 0, capped) for the
    next reading, then move, credit waypoints and sense, entry by entry."""
    b, n = pose.shape[0], pose.shape[1]
    steer = np.empty((b, n), np.int64)
    gear = np.empty((b, n), np.int64)
    sight = np.empty((n, n), np.int8)
    dist = np.empty(n + wps.shape[0])
    order = np.empty(n + wps.shape[0], np.int64)
    walls, near = np.empty(n, np.bool_), np.empty((n, n), np.bool_)
    heading = np.empty((n, 2))
    for p in range(b):
        for k in range(n):
            steer[p, k] = _pick(steering, p, k)
            gear[p, k] = _pick(throttle, p, k)
            if alive[p, k]:
                for i in range(memory.shape[2]):
                    v = memory_out[p, k, i]
                    v = v if math.isfinite(v) else 0.0
                    memory[p, k, i] = min(max(v, -memory_cap), memory_cap)
        _move_entry(p, pose, vel, alive, steer, gear, bot, turns, speeds, response, radius, dt,
                    substeps, solid, clear, res, ox, oy, collision, walls, near, heading)
        _waypoints_entry(p, pose, alive, bot, wps, active, visited, reached, completed)
        _sense_entry(p, pose, vel, alive, bot, wps, active, beams, laser_range, centres, half,
                     sector_range, radius, solid, clear, res, ox, oy, speed, laser, team_r,
                     opp_r, team_w, opp_w, hidden, sight, dist, order)
