"""The fleet world's compiled step: steer, throttle, move, crash, reach waypoints, sense.

One call per control step advances every entry of the batch (``FleetWorld``,
``fleet_world.py``). Within an entry the robots move in ``substeps`` short hops, one robot after
another in index order, so a crash is found before a robot could pass through a wall one cell
thick or through another robot; a robot that would overlap a solid cell or another robot (alive
or dead) stays where it was and dies, and a living robot it ran into dies with it (the paper:
both robots involved lose). Dead robots keep their place as obstacles.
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


@njit(cache=True, error_model="numpy")
def fleet_move(pose: np.ndarray, vel: np.ndarray, alive: np.ndarray, steer: np.ndarray,
               throttle: np.ndarray, bot: np.ndarray, turns: np.ndarray, speeds: np.ndarray,
               response: float, radius: float, dt: float, substeps: int, solid: np.ndarray,
               clear: np.ndarray, res: float, ox: float, oy: float, collision: np.ndarray) -> None:
    """Motors half-way (``response``) to the commanded turn and speed, then the hops."""
    n_robots = pose.shape[1]
    gap2 = (2.0 * radius) ** 2
    for p in range(pose.shape[0]):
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
        for _ in range(substeps):
            for k in range(n_robots):
                if not alive[p, k] or vel[p, k, SPEED] == 0.0:
                    continue
                hop = vel[p, k, SPEED] * dt / substeps
                x = pose[p, k, 0] + hop * math.cos(pose[p, k, 2])
                y = pose[p, k, 1] + hop * math.sin(pose[p, k, 2])
                crashed = disc_hits(solid, clear, res, ox, oy, x, y, radius)
                for j in range(n_robots):
                    if j == k:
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
def fleet_waypoints(pose: np.ndarray, alive: np.ndarray, bot: np.ndarray, wps: np.ndarray,
                    active: np.ndarray, visited: np.ndarray, reached: np.ndarray,
                    completed: np.ndarray) -> None:
    """Credit each living robot's first visit to an active goal of its team; deactivate a
    waypoint once ``needs`` robots have visited it, and mark those robots ``completed``."""
    for p in range(pose.shape[0]):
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


@njit(cache=True, error_model="numpy", inline="always")
def _sectors(out: np.ndarray, p: int, k: int, bearing: float, dist: float,
             centres: np.ndarray, half: float) -> None:
    for i in range(centres.shape[0]):
        off = (bearing - centres[i] + math.pi) % (2.0 * math.pi) - math.pi
        if abs(off) <= half and dist < out[p, k, i]:
            out[p, k, i] = dist


@njit(cache=True, error_model="numpy")
def fleet_sense(pose: np.ndarray, vel: np.ndarray, alive: np.ndarray, bot: np.ndarray,
                wps: np.ndarray, active: np.ndarray, beams: np.ndarray, laser_range: float,
                centres: np.ndarray, half: float, sector_range: float, radius: float,
                solid: np.ndarray, clear: np.ndarray, res: float, ox: float, oy: float,
                speed: np.ndarray, laser: np.ndarray, team_r: np.ndarray, opp_r: np.ndarray,
                team_w: np.ndarray, opp_w: np.ndarray) -> None:
    """Every robot's readings; a sector with nothing in it reads ``sector_range``.

    Line of sight between two robots is symmetric: each pair is traversed once per step (and
    not at all between two wrecks, which sense nobody that counts).
    """
    n_robots = pose.shape[1]
    seen = np.empty((n_robots, n_robots), np.float64)  # distance if in sight, else -1
    for p in range(pose.shape[0]):
        for k in range(n_robots):
            seen[k, k] = -1.0
            for j in range(k + 1, n_robots):
                dx, dy = pose[p, j, 0] - pose[p, k, 0], pose[p, j, 1] - pose[p, k, 1]
                dist = math.sqrt(dx * dx + dy * dy)
                if not (alive[p, j] or alive[p, k]) or dist > sector_range:
                    seen[k, j] = seen[j, k] = -1.0
                    continue
                sight = cast(solid, clear, res, ox, oy, pose[p, k, 0], pose[p, k, 1], dx / dist,
                             dy / dist, dist) >= dist
                seen[k, j] = seen[j, k] = dist if sight else -1.0
        for k in range(n_robots):
            x, y, h = pose[p, k, 0], pose[p, k, 1], pose[p, k, 2]
            speed[p, k, 0] = vel[p, k, SPEED]
            for b in range(beams.shape[0]):
                c, s = math.cos(h + beams[b]), math.sin(h + beams[b])
                best = cast(solid, clear, res, ox, oy, x, y, c, s, laser_range)
                for j in range(n_robots):
                    if j != k:
                        best = min(best, ray_disc(x, y, c, s, pose[p, j, 0], pose[p, j, 1],
                                                  radius))
                laser[p, k, b] = best
            for i in range(centres.shape[0]):
                team_r[p, k, i] = opp_r[p, k, i] = sector_range
                team_w[p, k, i] = opp_w[p, k, i] = sector_range
            for j in range(n_robots):
                if seen[k, j] < 0.0 or not alive[p, j]:
                    continue
                dx, dy = pose[p, j, 0] - x, pose[p, j, 1] - y
                out = team_r if bot[j, BTEAM] == bot[k, BTEAM] else opp_r
                _sectors(out, p, k, math.atan2(dy, dx) - h, seen[k, j], centres, half)
            for w in range(wps.shape[0]):
                if not active[p, w]:
                    continue
                dx, dy = wps[w, WX] - x, wps[w, WY] - y
                dist = math.sqrt(dx * dx + dy * dy)
                if dist > sector_range or (dist > 0.0 and cast(
                        solid, clear, res, ox, oy, x, y, dx / dist, dy / dist, dist) < dist):
                    continue
                out = team_w if wps[w, WTEAM] == bot[k, BTEAM] else opp_w
                _sectors(out, p, k, math.atan2(dy, dx) - h, dist, centres, half)
