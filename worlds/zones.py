"""Floor zones as arrays: which zone is under each robot, in numpy.

The floor sensor and the charger need only the robot's centre and the zones'
geometry, so they are answered here for the whole batch at once, without
asking pybullet (and can be shared with a kinematic tier).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from evosub.worlds.scene import ZoneSpec

KINDS = ("charger", "reward", "poison", "plain")


@dataclass(frozen=True)
class ZoneTable:
    """Zones as parallel arrays (``Z`` zones)."""

    names: tuple[str, ...]
    kind: np.ndarray  # (Z,) index into KINDS
    circle: np.ndarray  # (Z,) bool: circle, else axis-aligned rectangle
    centre: np.ndarray  # (Z, 2)
    extent: np.ndarray  # (Z, 2): radius twice for circles, half sizes for rectangles
    floor: np.ndarray  # (Z,) the floor sensor's reading on the zone
    enabled: np.ndarray  # (Z,) enabled at the start of an episode
    # the columns of each kind, worked out once: every step's events ask for three kinds
    _columns: dict[str, np.ndarray] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        columns = {k: np.flatnonzero(self.kind == i) for i, k in enumerate(KINDS)}
        object.__setattr__(self, "_columns", columns)

    @classmethod
    def from_specs(cls, zones: tuple[ZoneSpec, ...]) -> ZoneTable:
        extent = [
            (z.radius, z.radius) if z.shape == "circle" else (z.size[0] / 2, z.size[1] / 2)  # type: ignore[index]
            for z in zones
        ]
        return cls(
            names=tuple(z.name for z in zones),
            kind=np.array([KINDS.index(z.kind) for z in zones], dtype=int),
            circle=np.array([z.shape == "circle" for z in zones], dtype=bool),
            centre=np.array([z.position for z in zones], dtype=float).reshape(-1, 2),
            extent=np.array(extent, dtype=float).reshape(-1, 2),
            floor=np.array([z.floor_reading for z in zones], dtype=float),
            enabled=np.array([z.enabled for z in zones], dtype=bool),
        )

    def index(self, name: str) -> int:
        """The column of zone ``name``; a clear error names the known zones."""
        if name not in self.names:
            raise KeyError(f"no zone named {name!r} (zones: {', '.join(self.names) or 'none'})")
        return self.names.index(name)

    def inside(self, xy: np.ndarray, enabled: np.ndarray) -> np.ndarray:
        """``(P, R, Z)``: whether each robot centre ``xy (P, R, 2)`` is in each enabled zone.

        ``enabled`` is ``(P, Z)``: zones can be switched per batch entry.
        """
        d = xy[..., None, :] - self.centre  # (P, R, Z, 2)
        in_circle = (d**2).sum(-1) <= self.extent[:, 0] ** 2
        in_rect = (np.abs(d) <= self.extent).all(-1)
        return np.where(self.circle, in_circle, in_rect) & enabled[:, None, :]

    def of_kind(self, inside: np.ndarray, kind: str) -> np.ndarray:
        """``(P, R)``: inside any enabled zone of ``kind`` (a fresh array).

        The same booleans as ``(inside & (kind == k)).any(-1)``, in one numpy call for a kind
        with no zone or one (every stock scene's charger, reward and poison).
        """
        cols = self._columns[kind]
        if cols.size == 0:
            return np.zeros(inside.shape[:-1], dtype=bool)
        if cols.size == 1:
            return inside[..., cols[0]].copy()
        return np.asarray(inside[..., cols].any(-1))

    def floor_reading(self, inside: np.ndarray) -> np.ndarray:
        """``(P, R)``: the brightest zone reading under each robot (0 outside all)."""
        if inside.shape[-1] == 0:
            return np.zeros(inside.shape[:-1])
        return np.where(inside, self.floor, 0.0).max(-1)

    def first(self, inside: np.ndarray) -> np.ndarray:
        """``(P, R)``: the index of the first zone under each robot, −1 for none."""
        if inside.shape[-1] == 0:
            return np.full(inside.shape[:-1], -1)
        if inside.shape[-1] == 1:  # one numpy call for a scene of one zone (recharge's charger)
            return np.where(inside[..., 0], 0, -1)
        return np.where(inside.any(-1), inside.argmax(-1), -1)
