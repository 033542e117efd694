"""Channel names, widths, actuator resources and the Khepera sensor geometry.

Everything a controller reads or writes is a named float channel of shape ``(P, width)``
(docs/architecture.md, "Concepts"). The simulator side produces and consumes exactly these names,
so they live in
one place. Tables are read-only mappings: nothing here is module-level mutable state.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal

import numpy as np

SENSOR_WIDTHS: Mapping[str, int] = MappingProxyType(
    {"ir": 8, "light": 8, "floor": 1, "battery": 1, "barrier": 1, "gripper_state": 2,
     "goal": 2, "goal_reached": 1, "touch": 1}
)
"""Sensor channels the simulator provides, each in [0, 1]."""

KHEPERA_SENSORS: tuple[str, ...] = ("ir", "light", "floor", "battery", "barrier", "gripper_state")
"""The gripper Khepera's channels: a :class:`~evosub.arbitration.Controller`'s body unless it is
given another (scenes with goals add ``goal``, ``goal_reached`` and ``touch``)."""

SIGNAL_WIDTHS: Mapping[str, int] = MappingProxyType(
    {"identify.object_class": 2, "avoid.performance": 1, "identify.performance": 1,
     "switch.choice": 1}
)
"""Widths of the stock modules' signals, so readers can size their networks before the
architecture is assembled (a Controller re-checks them against the emitters)."""

STANDARD_WIDTHS: Mapping[str, int] = MappingProxyType({**SENSOR_WIDTHS, **SIGNAL_WIDTHS})

SENSOR_ANGLES_DEG: tuple[float, ...] = (90.0, 45.0, 10.0, -10.0, -45.0, -90.0, -170.0, 170.0)
"""Khepera IR/light sensor bearings relative to the heading, counter-clockwise positive:
indices 0-5 sweep the front from left to right, 6 and 7 are the rear pair."""

FRONT = slice(0, 6)
"""The six front sensors, the ones that see what the robot is about to touch."""


@dataclass(frozen=True, slots=True)
class Resource:
    """An actuator resource that exactly one module may drive per control step.

    Attributes:
        name: Channel name (``wheels``, ``gripper``).
        width: Number of command components.
        low: Lower bound of every component; commands are clipped into range so a module
            can never ask the body for something it cannot do.
        high: Upper bound.
        default: What the resource does when nobody wins it: ``"zero"`` (wheels stop) or
            ``"hold"`` (the gripper keeps its previous command, so an object is not dropped
            just because no module is interested in the gripper this step).
        initial: Command before anyone ever drove it (gripper: arm up, fingers open).
    """

    name: str
    width: int
    low: float
    high: float
    default: Literal["zero", "hold"]
    initial: tuple[float, ...]

    def initial_array(self, batch: int) -> np.ndarray:
        """The initial command broadcast to a batch."""
        return np.tile(np.asarray(self.initial, dtype=float), (batch, 1))


RESOURCES: Mapping[str, Resource] = MappingProxyType(
    {
        "wheels": Resource("wheels", 2, -1.0, 1.0, "zero", (0.0, 0.0)),
        "gripper": Resource("gripper", 2, 0.0, 1.0, "hold", (0.0, 0.0)),
    }
)
"""``wheels``: left, right speed as a fraction of max speed. ``gripper``: arm target
(0 up … 1 lowered) and finger target (0 open … 1 closed)."""

_SPEC = re.compile(r"^(?P<name>[A-Za-z_][\w.]*)(?:\[(?P<a>-?\d*)(?P<colon>:)?(?P<b>-?\d*)\])?$")


def parse_channel(spec: str) -> tuple[str, slice | None]:
    """Split ``"ir[0:6]"`` into ``("ir", slice(0, 6))``; a bare name gives ``None``.

    Slices let an activation network read part of a channel (recharge reads the front IR
    only) without inventing derived channels on the simulator side.

    Raises:
        ValueError: if the spec is not ``name``, ``name[i]`` or ``name[a:b]``.
    """
    m = _SPEC.match(spec)
    if m is None:
        raise ValueError(f"bad channel spec {spec!r}: expected 'name', 'name[i]' or 'name[a:b]'")
    name = m.group("name")
    if m.group("a") is None:
        return name, None
    a, b = m.group("a"), m.group("b")
    if m.group("colon") is None:
        if a == "":
            raise ValueError(f"bad channel spec {spec!r}: empty index")
        i = int(a)
        return name, slice(i, i + 1 if i != -1 else None)
    return name, slice(int(a) if a else None, int(b) if b else None)


def spec_width(spec: str, widths: Mapping[str, int]) -> int:
    """Width of a channel spec given the base channel widths.

    Raises:
        KeyError: naming the channel when its width is unknown.
    """
    name, sl = parse_channel(spec)
    if name not in widths:
        raise KeyError(name)
    n = widths[name]
    return n if sl is None else len(range(n)[sl])


def gather(
    inputs: Mapping[str, np.ndarray],
    specs: tuple[str, ...] | tuple[tuple[str, slice | None], ...],
    batch: int,
) -> np.ndarray:
    """Concatenate channel specs (strings or pre-parsed pairs) into a ``(P, n)`` matrix."""
    if not specs:
        return np.zeros((batch, 0))
    parts = []
    for spec in specs:
        name, sl = parse_channel(spec) if isinstance(spec, str) else spec
        x = inputs[name]
        parts.append(x if sl is None else x[:, sl])
    return np.concatenate(parts, axis=1) if len(parts) > 1 else np.asarray(parts[0], dtype=float)


def sensor_vectors() -> np.ndarray:
    """Unit vectors ``(8, 2)`` (forward x, left y) of the sensor bearings; a fresh array."""
    rad = [math.radians(a) for a in SENSOR_ANGLES_DEG]
    return np.array([[math.cos(r), math.sin(r)] for r in rad])
