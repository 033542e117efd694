"""The scene schema: what a world YAML file may say (documented in docs/worlds.md).

Coordinates are metres in the arena's frame, headings degrees counter-clockwise
from +x. Every dataclass is frozen and rejects unknown keys; the checks that
need only one object's own fields live in ``__post_init__``, the ones that
need the whole scene (a robot starting inside a wall) in :func:`check_scene`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from evosub.errors import Source, SpecError, SpecValueError, bad_value, format_key
from evosub.robots.model import CameraSpec, GripperSpec, RobotModel
from evosub.worlds.grid import MapSpec

Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]
RGB = tuple[float, float, float]


def _positive(obj: object, *names: str) -> None:
    for name in names:
        value = getattr(obj, name)
        if value is not None and not value > 0:
            raise SpecValueError(name, f"must be > 0, got {value} (expected a positive number)")


@dataclass(frozen=True)
class WallSegment:
    """A straight wall from ``from`` to ``to``."""

    __spec_aliases__ = {"from": "start", "to": "end"}
    start: Vec2
    end: Vec2

    def __post_init__(self) -> None:
        if self.start == self.end:
            raise SpecValueError("start", "a wall needs two different end points (expected "
                                          "from and to apart)")


@dataclass(frozen=True)
class ArenaSpec:
    """The walls: a rectangle of ``size`` centred on the origin and/or segments."""

    size: Vec2 | None = None
    walls: tuple[WallSegment, ...] = ()
    wall_height: float = 0.05
    wall_thickness: float = 0.01
    colour: RGB = (0.85, 0.85, 0.85)

    def __post_init__(self) -> None:
        if self.size is not None and not (0 < self.size[0] <= MAX_ARENA
                                          and 0 < self.size[1] <= MAX_ARENA):
            raise bad_value("size", list(self.size), f"two lengths in (0, {MAX_ARENA:g}] m")
        _positive(self, "wall_height", "wall_thickness")

    def bounds(self) -> tuple[float, float, float, float] | None:
        """``(xmin, ymin, xmax, ymax)`` of the walls, or ``None`` for an open floor."""
        points = [p for seg in self.segments() for p in seg]
        if not points:
            return None
        xs, ys = [p[0] for p in points], [p[1] for p in points]
        return min(xs), min(ys), max(xs), max(ys)

    def segments(self) -> list[tuple[Vec2, Vec2]]:
        """Every wall as a pair of end points (the rectangle's four first)."""
        out: list[tuple[Vec2, Vec2]] = []
        if self.size is not None:
            hx, hy = self.size[0] / 2, self.size[1] / 2
            corners = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
            out += [(corners[i], corners[(i + 1) % 4]) for i in range(4)]
        out += [(w.start, w.end) for w in self.walls]
        return out


@dataclass(frozen=True)
class ObstacleSpec:
    """A fixed box (``size``: x and y extents) or cylinder (``radius``)."""

    shape: Literal["box", "cylinder"]
    position: Vec2
    size: Vec2 | None = None
    radius: float | None = None
    height: float = 0.05
    yaw: float = 0.0
    colour: RGB = (0.85, 0.85, 0.85)

    def __post_init__(self) -> None:
        if self.shape == "box" and self.size is None:
            raise SpecValueError("shape", "a box needs 'size: [x, y]' (expected two lengths)")
        if self.shape == "cylinder" and self.radius is None:
            raise SpecValueError("shape", "a cylinder needs 'radius' (expected a length)")
        if self.size is not None and not (self.size[0] > 0 and self.size[1] > 0):
            raise bad_value("size", list(self.size), "two positive lengths")
        _positive(self, "radius", "height")

    @property
    def half_thickness(self) -> float:
        """Half the obstacle's smallest horizontal extent (a cylinder: its radius)."""
        if self.size is not None:
            return min(self.size) / 2
        assert self.radius is not None
        return self.radius


@dataclass(frozen=True)
class LightSource:
    """A point light: readings fall as ``intensity / (1 + (d / falloff)**2)``."""

    position: Vec3
    intensity: float = 1.0
    falloff: float = 0.25

    def __post_init__(self) -> None:
        _positive(self, "intensity", "falloff")


MAX_ARENA = 1000.0  # metres: a larger arena is a typo (and its floor grid would not fit memory)
MAX_OBJECT_DT = 0.01  # measured: 10 mm cylinders sink through the floor at 0.025 s steps

ZoneKind = Literal["charger", "reward", "poison", "plain"]
_FLOOR_DEFAULT = {"charger": 1.0, "reward": 1.0, "poison": 0.0, "plain": 0.0}


@dataclass(frozen=True)
class ZoneSpec:
    """A floor zone the robot's floor sensor sees.

    ``floor`` is what the floor sensor reads on it (default 1 on chargers and
    reward zones, 0 elsewhere). A charger refills the battery; a poison zone
    is reported in the events so a task can end the episode. ``enabled``
    zones exist from the start; tasks may switch zones per batch entry.
    """

    name: str
    kind: ZoneKind
    shape: Literal["circle", "rectangle"]
    position: Vec2
    radius: float | None = None
    size: Vec2 | None = None
    floor: float | None = None
    enabled: bool = True

    def __post_init__(self) -> None:
        if self.shape == "circle" and self.radius is None:
            raise SpecValueError("shape", "a circle zone needs 'radius' (expected a length)")
        if self.shape == "rectangle" and self.size is None:
            raise SpecValueError("shape", "a rectangle zone needs 'size: [x, y]' "
                                          "(expected two lengths)")
        if self.size is not None and not (self.size[0] > 0 and self.size[1] > 0):
            raise bad_value("size", list(self.size), "two positive lengths")
        _positive(self, "radius")
        if self.floor is not None and not 0 <= self.floor <= 1:
            raise bad_value("floor", self.floor, "in [0, 1]")

    @property
    def floor_reading(self) -> float:
        return _FLOOR_DEFAULT[self.kind] if self.floor is None else self.floor


@dataclass(frozen=True)
class ObjectSpec:
    """A movable cylinder (the evolution-and-learning chapter's 10 mm objects), optionally
    scattered."""

    position: Vec2
    diameter: float = 0.01
    height: float = 0.02
    mass: float = 0.005
    scatter: float = 0.0
    colour: RGB = (0.6, 0.6, 0.6)

    def __post_init__(self) -> None:
        _positive(self, "diameter", "height", "mass")
        if self.scatter < 0:
            raise bad_value("scatter", self.scatter, ">= 0")


@dataclass(frozen=True)
class StartNoise:
    """Uniform start-pose randomisation: ± ``position`` m in x and y, ± ``heading`` deg.

    ``x`` or ``y``, when given, replace ``position`` on that axis (the CTRNN paper's
    robot starts anywhere on the middle third of its line: ``x: 0.133, y: 0``).
    """

    position: float = 0.0
    heading: float = 0.0
    x: float | None = None
    y: float | None = None

    def __post_init__(self) -> None:
        for name in ("position", "x", "y"):
            value = getattr(self, name)
            if value is not None and value < 0:
                raise bad_value(name, value, ">= 0")
        if not 0 <= self.heading <= 180:
            raise bad_value("heading", self.heading, "in [0, 180] degrees")

    @property
    def spread(self) -> tuple[float, float]:
        """± metres in x and in y."""
        return (
            self.position if self.x is None else self.x,
            self.position if self.y is None else self.y,
        )


@dataclass(frozen=True)
class MotionSpec:
    """A scripted robot: the world drives it, not the controller (the behaviour-switching
    paper §4.4's two robots that "can only detect and avoid the walls of the fence").

    ``rule: bounce`` drives straight at ``speed`` (a fraction of the model's top speed);
    within ``clearance`` m of a wall of the arena's bounding box while heading into it, it
    turns on the spot (``turn``: the wheels' fraction of top speed) to the heading
    mirrored in that wall, as a billiard ball; after touching anything else (an obstacle, a
    robot: it does not see them) it turns to the opposite heading. The rule reads the
    pose and the contact flag only, never the IR, so it is the same in every engine
    (:mod:`evosub.worlds.scripted`).
    """

    rule: Literal["bounce"] = "bounce"
    speed: float = 0.5
    turn: float = 0.5
    clearance: float = 0.03

    def __post_init__(self) -> None:
        for name in ("speed", "turn"):
            value = getattr(self, name)
            if not 0 < value <= 1:
                raise bad_value(name, value, "in (0, 1]: a fraction of the top speed")
        if self.clearance < 0:
            raise bad_value("clearance", self.clearance, ">= 0")


@dataclass(frozen=True)
class GoalSpec:
    """A goal (the behaviour-switching paper's goal sources): reached when the controlled
    robot's centre comes within ``radius`` m of it, and gone for the rest of the episode."""

    position: Vec2
    radius: float = 0.04

    def __post_init__(self) -> None:
        _positive(self, "radius")


@dataclass(frozen=True)
class GoalSensorSpec:
    """The two approach sensors (the behaviour-switching paper §4.3: "one of them marking
    goal source on the left-hand side, the other ... on the right-hand side"; of several
    goals the nearest is the one sensed). A goal within ``ahead`` degrees of the heading
    lights both; ``range`` m (``null``: any distance) is how far they see."""

    range: float | None = None
    ahead: float = 10.0

    def __post_init__(self) -> None:
        _positive(self, "range")
        if not 0 <= self.ahead < 180:
            raise bad_value("ahead", self.ahead, "in [0, 180) degrees")


@dataclass(frozen=True)
class RobotPlacement:
    """A robot: its model (a stock name, a YAML path, or inline), start pose, gripper.

    ``gripper: {}`` plugs the stock Khepera gripper module on (the evolution-and-learning chapter's
    second stage); its keys override the module's geometry and speeds.
    ``camera: {}`` plugs the linear vision module on. ``constraint: line``
    keeps the robot on the line of its start heading, one motor driving both
    wheels (the CTRNN paper §3): it moves back and forth and never turns. ``motion``
    makes it a scripted moving obstacle (:class:`MotionSpec`) that no controller drives.
    """

    model: str | RobotModel
    pose: Vec3
    randomise: StartNoise = field(default_factory=StartNoise)
    gripper: GripperSpec | None = None
    camera: CameraSpec | None = None
    constraint: Literal["free", "line"] = "free"
    motion: MotionSpec | None = None


@dataclass(frozen=True)
class SceneSpec:
    """A whole world file."""

    name: str
    arena: ArenaSpec
    robots: tuple[RobotPlacement, ...]
    obstacles: tuple[ObstacleSpec, ...] = ()
    lights: tuple[LightSource, ...] = ()
    zones: tuple[ZoneSpec, ...] = ()
    objects: tuple[ObjectSpec, ...] = ()
    goals: tuple[GoalSpec, ...] = ()
    goal_sensor: GoalSensorSpec = field(default_factory=GoalSensorSpec)
    control_dt: float = 0.1
    physics_dt: float = 0.05
    solver_iterations: int = 10
    noise: float = 0.0
    description: str = ""
    map: str | MapSpec | None = None

    def __post_init__(self) -> None:
        _positive(self, "control_dt", "physics_dt")
        if not self.robots:
            raise SpecValueError("robots", "a world needs at least one robot (expected a list "
                                           "of robots)")
        ratio = self.control_dt / self.physics_dt
        if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
            raise SpecValueError(
                "physics_dt",
                f"control_dt ({self.control_dt}) must be a whole multiple of physics_dt "
                f"({self.physics_dt}) (expected control_dt / physics_dt an integer >= 1)",
            )
        if not 1 <= self.solver_iterations <= 1000:
            raise bad_value("solver_iterations", self.solver_iterations, "an integer from 1 to "
                            "1000")
        if not 0 <= self.noise <= 1:
            raise bad_value("noise", self.noise, "in [0, 1]")
        names = [z.name for z in self.zones]
        for i, name in enumerate(names):
            if name in names[:i]:
                raise SpecValueError("zones", f"zone name {name!r} is used twice (expected "
                                              "distinct names)")
        if self.robots[0].motion is not None:
            raise SpecValueError("robots", "the first robot is the controlled one: it cannot "
                                           "have a scripted 'motion' (expected it on others)")

    @property
    def scripted(self) -> bool:
        """Whether the world drives some robots itself or has goals (:mod:`~evosub.worlds.
        scripted` then wraps the engine)."""
        return bool(self.goals) or any(r.motion is not None for r in self.robots)

    @property
    def substeps(self) -> int:
        return round(self.control_dt / self.physics_dt)

    @property
    def solids(self) -> tuple[ObstacleSpec, ...]:
        """The fixed obstacles every engine builds: ``obstacles``, then the ``map``'s occupied
        cells as merged boxes (:mod:`evosub.worlds.grid`), as tall as the arena's walls."""
        if not isinstance(self.map, MapSpec):  # a path is resolved by the spec layer
            return self.obstacles
        height, colour = self.arena.wall_height, self.arena.colour
        return self.obstacles + tuple(
            ObstacleSpec("box", (x, y), size=(sx, sy), height=height, colour=colour)
            for x, y, sx, sy in self.map.grid.boxes())


def segment_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from each of ``points (N, 2)`` to each segment ``a, b (M, 2)`` → (N, M)."""
    ab = b - a
    ap = points[:, None, :] - a[None, :, :]
    t = np.clip((ap * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-12), 0.0, 1.0)
    nearest = a[None] + t[..., None] * ab[None]
    return np.linalg.norm(points[:, None, :] - nearest, axis=-1)


def overlaps_fixed(scene: SceneSpec, xy: np.ndarray, radius: float) -> np.ndarray:
    """Whether discs of ``radius`` at ``xy (N, 2)`` overlap a wall or an obstacle."""
    hit = np.zeros(len(xy), dtype=bool)
    segs = scene.arena.segments()
    if segs:
        a = np.array([s[0] for s in segs], dtype=float)
        b = np.array([s[1] for s in segs], dtype=float)
        clearance = radius + scene.arena.wall_thickness / 2
        hit |= (segment_distance(xy, a, b) < clearance).any(axis=1)
    for ob in scene.solids:
        local = xy - np.asarray(ob.position)
        if ob.shape == "cylinder":
            assert ob.radius is not None
            hit |= np.linalg.norm(local, axis=1) < ob.radius + radius
        else:
            assert ob.size is not None
            c, s = np.cos(np.radians(-ob.yaw)), np.sin(np.radians(-ob.yaw))
            lx = np.abs(c * local[:, 0] - s * local[:, 1]) - ob.size[0] / 2
            ly = np.abs(s * local[:, 0] + c * local[:, 1]) - ob.size[1] / 2
            outside = np.hypot(np.maximum(lx, 0), np.maximum(ly, 0))
            hit |= outside < radius
    return hit


def check_scene(scene: SceneSpec, models: list[RobotModel], source: Source) -> None:
    """Whole-scene checks; raises :class:`SpecError` at the offending key's line."""
    for i, (placement, model) in enumerate(zip(scene.robots, models)):
        xy = np.array([placement.pose[:2]], dtype=float)
        if overlaps_fixed(scene, xy, model.radius)[0]:
            raise source.error(
                ("robots", i, "pose"),
                f"the robot (radius {model.radius} m) starts inside a wall or obstacle "
                f"at ({placement.pose[0]}, {placement.pose[1]}) (expected a pose at least its "
                "radius clear of them)",
            )
    halves = [scene.arena.wall_thickness / 2] if scene.arena.segments() else []
    halves += [ob.half_thickness for ob in scene.solids]
    thinnest = min(halves, default=float(np.inf))
    for i, model in enumerate(models):
        travel = model.max_speed * scene.physics_dt
        if travel > thinnest:
            raise source.error(
                ("physics_dt",),
                f"too long for robot {i} ({model.name}): at full speed it moves {travel * 1000:.1f}"
                f" mm per physics step, more than half the thinnest wall or obstacle "
                f"({thinnest * 1000:.1f} mm), and could pass through it (expected physics_dt <= "
                f"{thinnest / model.max_speed:.4g} s, or thicker walls)",
            )
    if scene.objects and scene.physics_dt > MAX_OBJECT_DT:
        raise source.error(
            ("physics_dt",),
            f"too long for movable objects (expected physics_dt <= {MAX_OBJECT_DT} s: at longer "
            "steps Bullet lets centimetre-sized bodies sink through the floor)",
        )
    for i, obj in enumerate(scene.objects):
        if overlaps_fixed(scene, np.array([obj.position], dtype=float), obj.diameter / 2)[0]:
            raise source.error(("objects", i, "position"), "the object starts inside a wall "
                               "(expected a position clear of walls and obstacles)")
    for i, light in enumerate(scene.lights):
        if light.position[2] <= 0:
            raise source.error(("lights", i, "position"), f"got z = {light.position[2]} "
                               "(expected a light above the floor: z > 0)")
    _check_inside(scene, source)
    _check_apart(scene, models, source)
    if scene.arena.bounds() is None:
        for i, placement in enumerate(scene.robots):
            if placement.motion is not None:
                raise source.error(("robots", i, "motion"), "a scripted robot bounces off the "
                                   "arena's walls: this scene has none (expected arena.size "
                                   "or arena.walls)")


def _check_inside(scene: SceneSpec, source: Source) -> None:
    """Everything placed in the scene lies within the walls' bounding box."""
    bounds = scene.arena.bounds()
    if bounds is None:
        return
    x0, y0, x1, y1 = bounds
    placed = [(("robots", i, "pose"), r.pose[:2]) for i, r in enumerate(scene.robots)]
    placed += [(("lights", i, "position"), light.position[:2])
               for i, light in enumerate(scene.lights)]
    placed += [(("objects", i, "position"), o.position) for i, o in enumerate(scene.objects)]
    placed += [(("zones", i, "position"), z.position) for i, z in enumerate(scene.zones)]
    placed += [(("obstacles", i, "position"), o.position) for i, o in enumerate(scene.obstacles)]
    placed += [(("goals", i, "position"), g.position) for i, g in enumerate(scene.goals)]
    for key, (x, y) in placed:
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            raise source.error(key, f"({x}, {y}) is outside the arena (expected x in [{x0}, "
                                    f"{x1}] and y in [{y0}, {y1}])")


def _check_apart(scene: SceneSpec, models: list[RobotModel], source: Source) -> None:
    """No two robots or movable objects start overlapping (pybullet would push them apart at
    the first step, the kinematic engine never: the engines would disagree)."""
    discs = [(("robots", i, "pose"), r.pose[:2], m.radius)
             for i, (r, m) in enumerate(zip(scene.robots, models))]
    discs += [(("objects", i, "position"), o.position, o.diameter / 2)
              for i, o in enumerate(scene.objects)]
    for j, (key, (x, y), radius) in enumerate(discs):
        for other, (ox, oy), other_radius in discs[:j]:
            if np.hypot(x - ox, y - oy) < radius + other_radius:
                raise source.error(key, f"overlaps {format_key(other)} at ({ox}, {oy}) (expected "
                                        f"at least {radius + other_radius:.4g} m between centres)")


__all__ = [
    "ArenaSpec",
    "GoalSensorSpec",
    "GoalSpec",
    "LightSource",
    "MotionSpec",
    "ObjectSpec",
    "ObstacleSpec",
    "RobotPlacement",
    "SceneSpec",
    "SpecError",
    "StartNoise",
    "WallSegment",
    "ZoneSpec",
    "check_scene",
    "overlaps_fixed",
]
