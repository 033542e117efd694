"""Robot models as data.

A robot is a YAML file (``robots/models/*.yaml``, or a mapping inline in a
scene): body size and mass, the differential-drive kinematics, where its
infrared sensors sit and how they respond, its light sensors and its virtual
battery.  Nothing in the simulator is specific to one robot; the Khepera of
the evolution-and-learning chapter and the CTRNN paper, and the generality paper's "Type 1"
robot are two such files.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from evosub.errors import SpecValueError, bad_value


def _positive(name: str, value: float) -> None:
    if not value > 0:
        raise SpecValueError(name, f"must be > 0, got {value} (expected a positive number)")


@dataclass(frozen=True)
class IRSpec:
    """Infrared proximity sensors on the body's rim.

    Each sensor casts ``rays`` rays spread over ``aperture`` degrees and reads
    the nearest hit, so a 10 mm object between two rays is not invisible.
    ``height`` is how high above the floor the sensors sit (default: half the
    body's height).

    The response — the reading for a hit at distance ``d`` from the rim — is a
    property of the model, read by both engines (:func:`evosub.robots.sensors.
    ir_readings` and the kinematic kernel): either the formula
    ``(1 - d / range) ** exponent``, or, with ``response``, a table of
    ``[d, reading]`` points from a calibration, interpolated linearly. A table
    starts at ``d = 0``, rises in ``d`` and ends at reading 0 no farther than
    ``range`` (nothing is seen beyond it).
    """

    angles: tuple[float, ...]
    range: float = 0.045
    aperture: float = 30.0
    rays: int = 3
    exponent: float = 1.0
    height: float | None = None
    response: tuple[tuple[float, float], ...] | None = None

    def __post_init__(self) -> None:
        if not self.angles:
            raise SpecValueError("angles", "needs at least one sensor angle (expected a list "
                                           "of angles in degrees)")
        _positive("range", self.range)
        _positive("exponent", self.exponent)
        if self.response is not None:
            self._check_response(self.response)
        if self.rays < 1:
            raise bad_value("rays", self.rays, ">= 1")
        if self.height is not None and not self.height > 0:
            raise bad_value("height", self.height, "> 0")
        if not 0 <= self.aperture < 180:
            raise bad_value("aperture", self.aperture, "in [0, 180) degrees")

    def _check_response(self, table: tuple[tuple[float, float], ...]) -> None:
        gaps = [d for d, _ in table]
        readings = [r for _, r in table]
        if len(table) < 2 or gaps[0] != 0.0:
            raise SpecValueError("response", f"got {list(table)} (expected at least two "
                                             "[distance, reading] points, the first at "
                                             "distance 0)")
        if any(b <= a for a, b in zip(gaps, gaps[1:])):
            raise SpecValueError("response", f"got distances {gaps} (expected them rising)")
        if gaps[-1] > self.range:
            raise SpecValueError("response", f"the last distance {gaps[-1]} is beyond the "
                                             f"range (expected at most {self.range})")
        if any(not 0.0 <= r <= 1.0 for r in readings) or readings[-1] != 0.0:
            raise SpecValueError("response", f"got readings {readings} (expected each in "
                                             "[0, 1], the last 0)")

    @property
    def count(self) -> int:
        return len(self.angles)

    def response_table(self) -> np.ndarray:
        """``(2, n)`` distances from the rim and readings; the formula sampled if no table.

        (The formula itself is what the engines use without a table; this sampling is for
        plots and tests.)
        """
        if self.response is not None:
            return np.asarray(self.response, dtype=float).T.copy()
        d = np.linspace(0.0, self.range, 46)
        return np.stack([d, (1.0 - d / self.range) ** self.exponent])

    def ray_angles(self) -> np.ndarray:
        """Ray directions relative to the heading, radians, shape (sensors, rays)."""
        centre = np.radians(np.asarray(self.angles, dtype=float))[:, None]
        if self.rays == 1:
            return centre
        spread = np.radians(np.linspace(-self.aperture / 2, self.aperture / 2, self.rays))
        return centre + spread[None, :]


@dataclass(frozen=True)
class LightSpec:
    """Ambient-light sensors at the IR positions (the Khepera's IR in passive mode).

    A sensor sees a light with gain ``cos(angle)`` between its axis and the
    light, zero beyond ``aperture / 2`` from the axis, times the light's
    intensity falling off with distance (see ``worlds``), unless a wall is in
    the way.
    """

    aperture: float = 120.0

    def __post_init__(self) -> None:
        if not 0 < self.aperture <= 360:
            raise bad_value("aperture", self.aperture, "in (0, 360] degrees")


@dataclass(frozen=True)
class BatterySpec:
    """A virtual battery (the evolution-and-learning chapter §1.5.1): 40–60 s of life, 5 s to
    recharge.

    It drains at ``1 / life_idle`` per second standing still and at
    ``1 / life_active`` per second with both wheels at full speed, linearly in
    between by the mean absolute wheel command; on a charger zone it refills
    at ``1 / recharge`` per second while the robot stands still (mean absolute
    wheel command at most ``still``): the evolution-and-learning chapter's recharge module freezes
    the
    motors to recharge.
    """

    life_idle: float = 60.0
    life_active: float = 40.0
    recharge: float = 5.0
    still: float = 0.05

    def __post_init__(self) -> None:
        for name in ("life_idle", "life_active", "recharge"):
            _positive(name, getattr(self, name))
        if not 0 <= self.still < 1:
            raise bad_value("still", self.still, "in [0, 1)")
        if self.life_active > self.life_idle:
            raise SpecValueError(
                "life_active", f"got {self.life_active} (expected at most life_idle, "
                f"{self.life_idle}: moving drains at least as fast)"
            )

    def seconds_of_life(self, speed: float) -> float:
        """How long a full battery lasts at mean absolute wheel command ``speed`` in [0, 1]."""
        rate = 1.0 / self.life_idle + (1.0 / self.life_active - 1.0 / self.life_idle) * speed
        return 1.0 / rate


@dataclass(frozen=True)
class GripperSpec:
    """The Khepera gripper module of the evolution-and-learning chapter §1.5.1, plugged on a
    robot's front.

    Two degrees of freedom — an arm that lowers (1) and lifts (0), fingers that
    close (1) and open (0) — each moving toward its command in ``arm_time`` /
    ``finger_time`` seconds for a full stroke, and an optical barrier across
    the ``opening`` between the finger tips, ``reach`` metres beyond the rim.
    Closing the lowered fingers on an object the barrier sees grasps it; the
    object is then carried ``lift`` metres up as the arm rises, and dropped
    where the fingers open.
    """

    reach: float = 0.018
    opening: float = 0.03
    lift: float = 0.04
    barrier_height: float = 0.006
    arm_time: float = 1.0
    finger_time: float = 0.5

    def __post_init__(self) -> None:
        for name in ("reach", "opening", "lift", "barrier_height", "arm_time", "finger_time"):
            _positive(name, getattr(self, name))


@dataclass(frozen=True)
class CameraSpec:
    """The Khepera linear vision module (evolution-and-learning chapter §1.4, CTRNN paper §3.1).

    ``pixels`` photoreceptors spread evenly over a horizontal field of view of
    ``fov`` degrees, centred on the heading, each reading the brightness of
    the surface it sees (a wall's or obstacle's colour, a light's bulb, 0 for
    nothing within ``range``); the channel ``camera`` is the mean of each of
    ``sectors`` groups of neighbouring pixels, as equal as the count allows
    (the CTRNN paper: 64 pixels, 36°, 3 sectors of 22, 21 and 21).
    """

    pixels: int = 64
    fov: float = 36.0
    sectors: int = 3
    range: float = 1.0
    bulb_radius: float = 0.01

    def __post_init__(self) -> None:
        if self.pixels < 1:
            raise bad_value("pixels", self.pixels, ">= 1")
        if not 1 <= self.sectors <= self.pixels:
            raise SpecValueError(
                "sectors", f"got {self.sectors} (expected from 1 to the {self.pixels} pixels)"
            )
        if not 0 < self.fov < 180:
            raise bad_value("fov", self.fov, "in (0, 180) degrees")
        _positive("range", self.range)
        _positive("bulb_radius", self.bulb_radius)

    def sector_starts(self) -> np.ndarray:
        """Index of each sector's first pixel (``numpy.array_split``'s grouping)."""
        sizes = np.full(self.sectors, self.pixels // self.sectors)
        sizes[: self.pixels % self.sectors] += 1
        return np.concatenate([[0], np.cumsum(sizes)[:-1]])

    def pixel_angles(self) -> np.ndarray:
        """Pixel directions relative to the heading, radians, left (+) to right (−)."""
        half = np.radians(self.fov) / 2
        edges = np.linspace(half, -half, self.pixels + 1)
        return 0.5 * (edges[:-1] + edges[1:])


@dataclass(frozen=True)
class RobotModel:
    """A differential-drive cylinder robot.

    ``max_speed`` is the rim speed of a wheel commanded at 1 (m/s); ``axis``
    the distance between the wheels (m). The body is a cylinder of ``radius``
    and ``height`` that pybullet keeps out of walls and uses to push objects.
    """

    name: str
    radius: float
    height: float
    max_speed: float
    axis: float
    ir: IRSpec
    mass: float = 0.07
    light: LightSpec = field(default_factory=LightSpec)
    battery: BatterySpec = field(default_factory=BatterySpec)

    def __post_init__(self) -> None:
        for name in ("radius", "height", "max_speed", "axis", "mass"):
            _positive(name, getattr(self, name))
        if self.ir.height is not None and self.ir.height >= self.height:
            raise SpecValueError("ir", f"ir.height {self.ir.height} is not below the body "
                                       f"(expected less than its height, {self.height})")

    @property
    def sensor_height(self) -> float:
        """Height of the IR/light sensors above the floor."""
        return self.height / 2 if self.ir.height is None else self.ir.height
