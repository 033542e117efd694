"""A scene as the flat arrays the compiled kernel reads.

``worlds/build.py`` turns a scene into pybullet bodies; this module turns the same
scene into the same geometry as numbers, so the two engines agree on what is where:
every wall (the arena's rectangle and each segment) is the same box pybullet builds —
the segment's length plus one thickness, one thickness wide — and boxes and cylinders
keep their heights, so a ray that passes over a low wall in pybullet passes over it
here too. Surface brightness for the camera comes from the same colours by the same
rule (:func:`evosub.worlds.build._shade`: the mean of the colour; robots are black).

Column layouts are named by the index constants below; the kernel uses the same names.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evosub.robots.body import CLEARANCE
from evosub.robots.model import RobotModel
from evosub.worlds.build import ROBOT_BRIGHTNESS
from evosub.worlds.scene import SceneSpec
from evosub.worlds.zones import KINDS, ZoneTable

# solids, fixed and per-entry movable alike: (N, 11); a circle's radius is in SHX
SKIND, SX, SY, SCOS, SSIN, SHX, SHY, SZLO, SZHI, SBRIGHT, SINDEX = range(11)
N_SOLID_COLUMNS = 11
BOX, CYLINDER, OBJECT, ROBOT = 1, 2, 3, 4
# fixed boxes (walls and box obstacles): (NB, 8)
BX, BY, BCOS, BSIN, BHX, BHY, BH, BBRIGHT = range(8)
# fixed cylinders: (NC, 5)
CX, CY, CR, CH, CBRIGHT = range(5)
# movable objects: (K, 3)
OR, OH, OBRIGHT = range(3)
# per-robot constants: (R, 25); RIRTAB: points in the IR response table (0: the formula)
(
    RRAD, RZLO, RZHI, RSPEED, RAXIS, RLINE, RSENSZ, RDRAIN, RSLOPE, RCHARGE, RSTILL,
    RGRIP, RREACH, ROPEN, RLIFT, RBARZ, RARMT, RFINT, RCAM, RCAMRANGE, RBULB, RAPERT,
    RIRRANGE, RIREXP, RIRTAB,
) = range(25)
N_ROBOT_COLUMNS = 25
# zones: (Z, 7)
ZX, ZY, ZEX, ZEY, ZCIRCLE, ZFLOOR, ZCHARGER = range(7)
BRIGHT_ROBOT = ROBOT_BRIGHTNESS


def _shade(rgb: tuple[float, float, float]) -> float:
    """The camera's brightness of a surface: the mean of its colour (as ``worlds.build``)."""
    return float(np.mean(rgb))


@dataclass(frozen=True)
class Layout:
    """Everything static the kernel needs, as arrays."""

    boxes: np.ndarray
    cylinders: np.ndarray
    solids: np.ndarray  # (NB + NC + K + R, 11): the fixed rows filled, movable ones templated
    objects: np.ndarray
    robots: np.ndarray
    ir_ends: np.ndarray  # (R, 2, S * M) ray ends in the robot frame (x row, y row)
    ir_table: np.ndarray  # (R, 2, T) IR response: gap from the rim, reading (padded)
    sensor_axes: np.ndarray  # (R, S, 2) cos, sin of each sensor's axis
    cam_angles: np.ndarray  # (R, Npix) pixel directions (padded)
    cam_ends: np.ndarray  # (R, 2, Npix) pixel ray ends in the robot frame (x row, y row)
    cam_bounds: np.ndarray  # (R, C + 1) int: sector boundaries in pixels
    lights: np.ndarray  # (L, 5)
    zones: np.ndarray  # (Z, 7)
    n_sectors: int
    substeps: int
    step_limit: float  # m: the longest move of one substep (90 % of the thinnest half)

    @classmethod
    def build(cls, scene: SceneSpec, models: list[RobotModel]) -> Layout:
        arena = scene.arena
        boxes = []
        t = arena.wall_thickness
        for (ax, ay), (bx, by) in arena.segments():
            length = float(np.hypot(bx - ax, by - ay))
            yaw = float(np.arctan2(by - ay, bx - ax))
            boxes.append(
                ((ax + bx) / 2, (ay + by) / 2, np.cos(yaw), np.sin(yaw), length / 2 + t / 2,
                 t / 2, arena.wall_height, _shade(arena.colour))
            )
        cylinders = []
        for ob in scene.solids:
            if ob.shape == "box":
                assert ob.size is not None
                yaw = float(np.radians(ob.yaw))
                boxes.append(
                    (*ob.position, np.cos(yaw), np.sin(yaw), ob.size[0] / 2, ob.size[1] / 2,
                     ob.height, _shade(ob.colour))
                )
            else:
                assert ob.radius is not None
                cylinders.append((*ob.position, ob.radius, ob.height, _shade(ob.colour)))
        objects = [(o.diameter / 2, o.height, _shade(o.colour)) for o in scene.objects]
        lights = np.array(
            [(*light.position, light.intensity, light.falloff) for light in scene.lights],
            dtype=float,
        ).reshape(-1, 5)
        boxes_a = np.array(boxes, dtype=float).reshape(-1, 8)
        cylinders_a = np.array(cylinders, dtype=float).reshape(-1, 5)
        objects_a = np.array(objects, dtype=float).reshape(-1, 3)
        robots_a = _robot_table(scene, models)
        return cls(
            boxes=boxes_a,
            cylinders=cylinders_a,
            solids=_solids(boxes_a, cylinders_a, objects_a, robots_a),
            objects=objects_a,
            robots=robots_a,
            ir_ends=_ir_ends(models),
            ir_table=_ir_tables(models),
            sensor_axes=np.stack(
                [
                    np.stack([np.cos(a), np.sin(a)], -1)
                    for a in (np.radians(np.asarray(m.ir.angles, dtype=float)) for m in models)
                ]
            ),
            **_camera_tables(scene, models),
            lights=lights,
            zones=_zone_table(ZoneTable.from_specs(scene.zones)),
            **_substeps(scene, models),
        )


def _solids(
    boxes: np.ndarray, cylinders: np.ndarray, objects: np.ndarray, robots: np.ndarray
) -> np.ndarray:
    """One row per solid: the kernel's ray casts and contacts loop over this one table.

    Objects' and robots' positions (and objects' heights) are filled in per entry.
    """
    out = np.zeros((len(boxes) + len(cylinders) + len(objects) + len(robots), N_SOLID_COLUMNS))
    n = 0
    for b in boxes:
        out[n, [SKIND, SX, SY, SCOS, SSIN, SHX, SHY, SZHI, SBRIGHT]] = (BOX, *b)
        out[n, SINDEX] = n
        n += 1
    for i, c in enumerate(cylinders):
        out[n, [SKIND, SX, SY, SHX, SZHI, SBRIGHT, SINDEX]] = (CYLINDER, *c, i)
        n += 1
    for j, o in enumerate(objects):
        out[n, [SKIND, SHX, SZHI, SBRIGHT, SINDEX]] = (OBJECT, o[OR], o[OH], o[OBRIGHT], j)
        n += 1
    for k, r in enumerate(robots):
        out[n, [SKIND, SHX, SZLO, SZHI, SBRIGHT, SINDEX]] = (
            ROBOT, r[RRAD], r[RZLO], r[RZHI], BRIGHT_ROBOT, k
        )
        n += 1
    return out


def _robot_table(scene: SceneSpec, models: list[RobotModel]) -> np.ndarray:
    table = np.zeros((len(models), N_ROBOT_COLUMNS))
    for k, (placement, m) in enumerate(zip(scene.robots, models)):
        row = table[k]
        row[[RRAD, RZLO, RZHI, RSPEED, RAXIS]] = (
            m.radius, CLEARANCE, CLEARANCE + m.height, m.max_speed, m.axis
        )
        row[RLINE] = placement.constraint == "line"
        row[RSENSZ] = m.sensor_height
        b = m.battery
        # the same three expressions as World.__init__, so the battery is bit-identical
        row[RDRAIN] = 1.0 / b.life_idle
        row[RSLOPE] = 1.0 / b.life_active - 1.0 / b.life_idle
        row[RCHARGE] = 1.0 / b.recharge
        row[RSTILL] = b.still
        g = placement.gripper
        if g is not None:
            row[[RGRIP, RREACH, ROPEN, RLIFT, RBARZ, RARMT, RFINT]] = (
                1.0, g.reach, g.opening, g.lift, g.barrier_height, g.arm_time, g.finger_time
            )
        c = placement.camera
        if c is not None:
            row[[RCAM, RCAMRANGE, RBULB]] = (1.0, c.range, c.bulb_radius)
        row[RAPERT] = max(np.cos(np.radians(m.light.aperture / 2)), 0.0)
        row[RIRRANGE], row[RIREXP] = m.ir.range, m.ir.exponent
        row[RIRTAB] = 0 if m.ir.response is None else len(m.ir.response)
    return table


def _ir_ends(models: list[RobotModel]) -> np.ndarray:
    """``(R, 2, S * M)`` as ``RayLayout``; a model with fewer rays repeats its last one.

    (A repeated ray leaves each sensor's minimum fraction, hence its reading, unchanged.)
    """
    angles = [m.ir.ray_angles() for m in models]
    width = max(a.shape[1] for a in angles)
    out = []
    for m, a in zip(models, angles):
        reach = m.radius + m.ir.range
        a = np.pad(a, ((0, 0), (0, width - a.shape[1])), mode="edge").ravel()
        out.append(np.stack([reach * np.cos(a), reach * np.sin(a)]))
    return np.ascontiguousarray(np.stack(out))


def _ir_tables(models: list[RobotModel]) -> np.ndarray:
    """``(R, 2, T)``: each model's response table (``IRSpec.response``), padded with its last
    point; a model without one (the formula) has a row of zeros it never reads."""
    tables = [np.asarray(m.ir.response, dtype=float).T if m.ir.response else np.zeros((2, 1))
              for m in models]
    width = max(t.shape[1] for t in tables)
    return np.ascontiguousarray(
        np.stack([np.pad(t, ((0, 0), (0, width - t.shape[1])), mode="edge") for t in tables]))


def _camera_tables(scene: SceneSpec, models: list[RobotModel]) -> dict:
    cams = [r.camera for r in scene.robots]
    sectors = {c.sectors for c in cams if c is not None}
    n_sectors = sectors.pop() if sectors else 0
    width = max([c.pixels for c in cams if c is not None], default=0)
    angles = np.zeros((len(cams), width))
    ends = np.zeros((len(cams), 2, width))
    bounds = np.zeros((len(cams), n_sectors + 1), dtype=np.int64)
    for k, c in enumerate(cams):
        if c is None:
            continue
        angles[k, : c.pixels] = c.pixel_angles()
        sight = models[k].radius + c.range
        ends[k, :, : c.pixels] = sight * np.stack([np.cos(angles[k]), np.sin(angles[k])])[
            :, : c.pixels
        ]
        bounds[k] = np.append(c.sector_starts(), c.pixels)
    ends = np.ascontiguousarray(ends)
    return {"cam_angles": angles, "cam_ends": ends, "cam_bounds": bounds, "n_sectors": n_sectors}


def _zone_table(zones: ZoneTable) -> np.ndarray:
    table = np.zeros((len(zones.names), 7))
    table[:, [ZX, ZY]] = zones.centre
    table[:, [ZEX, ZEY]] = zones.extent
    table[:, ZCIRCLE] = zones.circle
    table[:, ZFLOOR] = zones.floor
    table[:, ZCHARGER] = zones.kind == KINDS.index("charger")
    return table


def _substeps(scene: SceneSpec, models: list[RobotModel]) -> dict:
    """Enough motion substeps that nothing moves more than 90 % of the thinnest thing's half.

    A robot's centre then never crosses the mid-plane of a wall, obstacle, object or
    other robot within one substep, so pushing it out along the nearest normal always
    pushes it back to the side it came from (no tunnelling at any speed or step).
    """
    halves = [scene.arena.wall_thickness / 2] if scene.arena.segments() else []
    halves += [ob.half_thickness for ob in scene.solids]
    halves += [o.diameter / 2 for o in scene.objects]
    halves += [m.radius for m in models]
    travel = max(m.max_speed for m in models) * scene.control_dt
    limit = 0.9 * min(halves)
    return {"substeps": max(1, int(np.ceil(travel / limit))), "step_limit": limit}
