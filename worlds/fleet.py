"""The fleet world's schema: eight steering robots of two teams on an occupancy-grid map.

This is the world of the ESP robots paper (docs/references.md; docs/fleet.md): robots
that steer and throttle rather than drive two wheels, see with seven range beams and four
direction-only sensors per kind of thing (team robot, opponent robot, team waypoint, opponent
waypoint), and die on any collision. It shares no sensor or motor with the Khepera scenes, so
it is its own scene kind, recognised by its ``teams:`` key, with its own channels
(:data:`CHANNELS`) and actuators (:data:`ACTUATORS`).

Colours follow the paper: a waypoint's colour is its team's, and a waypoint is a **goal of the
other team** ("red waypoints are goals to green robots"), so a red robot's *team-waypoint*
sensors see red waypoints, which green robots try to reach.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from evosub.errors import SpecValueError, bad_value, check_counts
from evosub.worlds.grid import MapSpec
from evosub.worlds.scene import StartNoise

Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]
Team = Literal["red", "green"]
TEAMS: tuple[Team, Team] = ("red", "green")

CHANNELS = {"speed": 1, "laser": 7, "team_robots": 4, "opponent_robots": 4,
            "team_waypoints": 4, "opponent_waypoints": 4, "memory": 2}
"""The paper's 26 inputs, in its order: own speed (m/s); range beams (m); the nearest thing of
each kind per sector (m; the range when there is none); the memory outputs of the last step."""
ACTUATORS = {"steering": 5, "throttle": 3, "memory": 2}
"""The paper's 10 outputs: the strongest steering output picks a turn, the strongest throttle
output a speed; the memory outputs come back as the ``memory`` channel at the next step."""


@dataclass(frozen=True)
class VehicleSpec:
    """The robot, its sensors and motors; every default is the paper's but ``radius`` (not
    given there: 0.2 m, a small indoor base on a 0.125 m grid) and the step (``control_dt``).

    ``steering`` are turns in degrees per control step (positive: left); ``speeds`` m/s.
    ``response`` is how far the motors move toward a command each step (the paper: half-way).
    """

    radius: float = 0.2
    steering: tuple[float, float, float, float, float] = (-15.0, -5.0, 0.0, 5.0, 15.0)
    speeds: tuple[float, float, float] = (0.02, 0.1, 0.5)
    response: float = 0.5
    laser_range: float = 8.0
    sector_range: float = 24.0
    sector_width: float = 120.0
    memory_cap: float = 10.0

    def __post_init__(self) -> None:
        for name in ("radius", "laser_range", "sector_range", "memory_cap"):
            if not getattr(self, name) > 0:
                raise bad_value(name, getattr(self, name), "> 0")
        if not 0 < self.response <= 1:
            raise bad_value("response", self.response, "in (0, 1]")
        if not 0 < self.sector_width <= 360:
            raise bad_value("sector_width", self.sector_width, "degrees in (0, 360]")
        if not all(0 <= s <= 10 for s in self.speeds):
            raise bad_value("speeds", list(self.speeds), "three speeds in [0, 10] m/s")
        if not all(abs(a) <= 90 for a in self.steering):
            raise bad_value("steering", list(self.steering), "five turns in [-90, 90] degrees")


@dataclass(frozen=True)
class TeamSpec:
    """One team's robots (start poses ``[x, y, heading in degrees]``) and its top speed.

    ``max_speed`` caps every speed command of the team: the paper's "one group slightly
    slower" variant (``None``: the vehicle's fastest speed).
    """

    robots: tuple[Vec3, ...] = ()
    max_speed: float | None = None

    def __post_init__(self) -> None:
        if self.max_speed is not None and not self.max_speed > 0:
            raise bad_value("max_speed", self.max_speed, "> 0 m/s")


@dataclass(frozen=True)
class Teams:
    red: TeamSpec = field(default_factory=TeamSpec)
    green: TeamSpec = field(default_factory=TeamSpec)


@dataclass(frozen=True)
class WaypointSpec:
    """A goal of the *other* team: reached within ``radius`` m of its centre; deactivated once
    ``needs`` different robots of that team have reached it (the paper's complex goals)."""

    team: Team
    position: Vec2
    radius: float = 1.0
    needs: int = 1

    def __post_init__(self) -> None:
        if not self.radius > 0:
            raise bad_value("radius", self.radius, "> 0 m")
        check_counts(self, ("needs",))


@dataclass(frozen=True)
class FleetScene:
    """A fleet world file (docs/fleet.md)."""

    name: str
    map: str | MapSpec
    teams: Teams
    waypoints: tuple[WaypointSpec, ...] = ()
    vehicle: VehicleSpec = field(default_factory=VehicleSpec)
    randomise: StartNoise = field(default_factory=StartNoise)
    control_dt: float = 1.0
    description: str = ""

    def __post_init__(self) -> None:
        if not 0 < self.control_dt <= 10:
            raise bad_value("control_dt", self.control_dt, "seconds in (0, 10]")
        if not self.teams.red.robots and not self.teams.green.robots:
            raise SpecValueError("teams", "a fleet world needs at least one robot")

    @property
    def robots(self) -> tuple[tuple[Team, Vec3], ...]:
        """Every robot as ``(team, pose)``: the red team's first, in file order."""
        return tuple((t, pose) for t in TEAMS for pose in getattr(self.teams, t).robots)

    def top_speed(self, team: Team) -> float:
        cap = getattr(self.teams, team).max_speed
        fastest = max(self.vehicle.speeds)
        return fastest if cap is None else min(cap, fastest)

    @property
    def grid(self) -> MapSpec:
        if not isinstance(self.map, MapSpec):
            raise ValueError(f"map {self.map!r} not resolved (load the scene with "
                             "evosub.spec.fleets.load_fleet)")
        return self.map
