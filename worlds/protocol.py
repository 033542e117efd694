"""The World protocol: what every engine and every world provides.

A world is a batch of independent copies of one environment stepping in lockstep.
Everything a controller reads is a named channel (``channels``: name → width) and
everything it writes is a named actuator (``actuators``); arrays carry the batch axis
first and the robot axis second: readings are ``(batch, robots, width)``. The pybullet
engine (``worlds/world.py``), the kinematic engine and the cart-pole (``worlds/pole.py``)
all implement it, so the episode runner, the evaluator, replay and the adapters are
written once, against this protocol.

Contract (checked by :func:`evosub.worlds.contract.check_world` for every shipped
scene and engine):

- ``reset(seeds)`` takes one seed per entry; an entry's episode depends on its seed
  alone — never on the batch it is in or its place in it — and the same seed gives
  the same readings, bit for bit;
- ``reset(seeds, mask)`` restarts only the entries of ``mask``; the others go on;
- ``step`` returns readings of exactly the declared widths, finite, and never changes
  an array it handed out earlier;
- ``events()`` are ``(batch, robots)`` arrays (``wheels`` is ``(batch, robots, 2)``)
  describing the last step: what a task needs to score it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np

Seed = int | np.random.SeedSequence
Readings = dict[str, np.ndarray]


@runtime_checkable
class World(Protocol):
    """A batch of environments in lockstep (see the module docstring for the contract)."""

    batch: int
    n_robots: int
    channels: dict[str, int]
    actuators: tuple[str, ...]
    steps: int

    def reset(self, seeds: Sequence[Seed], mask: np.ndarray | None = None) -> Readings:
        """Start an episode in every entry (or those of ``mask``); the readings."""
        ...

    def step(self, commands: Mapping[str, np.ndarray]) -> Readings:
        """Apply ``{actuator: (batch, robots, width)}`` for one control step."""
        ...

    def observations(self) -> Readings:
        """The readings of the last ``reset`` or ``step`` (copies)."""
        ...

    def poses(self) -> np.ndarray:
        """``(batch, robots, 3)``: x, y and heading — what a trajectory plot draws."""
        ...

    def events(self) -> dict[str, np.ndarray]:
        """Per-step facts of the last step, each ``(batch, robots[, k])``."""
        ...

    def close(self) -> None:
        """Release the engine's resources (idempotent)."""
        ...

    def __enter__(self) -> Any: ...

    def __exit__(self, *exc: object) -> None: ...
