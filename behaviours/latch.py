"""Latches: what keeps a stock module's activation up (or down) besides its network.

A module's level comes from its evolved activation network; a latch then overrides it
where a behaviour under way must be allowed to finish. Plain data, so a preset (and the
JSON of a controller) can state it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np

from evosub.behaviours.generators import Generator


@dataclass(frozen=True)
class Latch:
    """What keeps a module's activation up, or down, besides its network: the stock latches.

    A behaviour started is a behaviour finished (the evolution-and-learning chapter §1.5.1:
    recharge "until full",
    a grasp not dropped halfway). Applied after the network, in this order:

    1. where *held*, the level is at least ``latch_level`` — ``hold="busy"``: the
       generator's sequence is under way (:attr:`Generator.busy`); ``hold="charging"``:
       the module has control, is on the charger (``floor`` > 0.5) and ``battery`` < ``full``;
    2. with ``idle_when_done``, the level is 0 where the generator is ``spent`` (an explored
       object, a failed grasp), so the module hands over instead of retrying forever.

    With ``exclusive``, a held module is also *locked* (:meth:`holds`): arbitration lets
    nothing inhibit it and gives it every resource it drives, so no other module can break
    it off. Recharge is exclusive: the evolution-and-learning chapter §1.5.1's Recharge "freezes
    every motor activity
    until the battery charge indicator is on the full zone" — a robot that could be pulled
    off the charger would top up in sips.

    Attributes:
        hold: ``"busy"`` or ``"charging"``.
        latch: Whether step 1 applies (the user switch of the stock modules).
        latch_level: The activation floor while held.
        full: ``"charging"``: the battery reading that ends a recharge.
        idle_when_done: Whether step 2 applies.
        exclusive: Whether a held module is locked (see above).
    """

    hold: Literal["busy", "charging"]
    latch: bool = True
    latch_level: float = 0.9
    full: float = 0.99
    idle_when_done: bool = False
    exclusive: bool = False

    def __post_init__(self) -> None:
        if self.hold not in ("busy", "charging"):
            raise ValueError(f"latch hold must be 'busy' or 'charging', got {self.hold!r}")

    @property
    def channels(self) -> tuple[str, ...]:
        """The channels the latch reads."""
        return ("battery", "floor") if self.hold == "charging" else ()

    def with_options(self, **options: Any) -> Latch:
        """A copy with some fields changed (values coerced as the constructor would)."""
        latch = replace(self, **options)
        return replace(
            latch,
            latch=bool(latch.latch),
            latch_level=float(latch.latch_level),
            full=float(latch.full),
            idle_when_done=bool(latch.idle_when_done),
            exclusive=bool(latch.exclusive),
        )

    def holds(
        self, inputs: Mapping[str, np.ndarray], generator: Generator, in_control: np.ndarray
    ) -> np.ndarray:
        """``(P,)`` bool: where step 1 holds the module (all False when ``latch`` is off)."""
        if not self.latch:
            return np.zeros(in_control.shape[0], dtype=bool)
        if self.hold == "busy":
            return np.asarray(generator.busy, dtype=bool)
        held = in_control & (inputs["battery"][:, 0] < self.full)
        return held & (inputs["floor"][:, 0] > 0.5)

    def apply(
        self,
        level: np.ndarray,
        inputs: Mapping[str, np.ndarray],
        generator: Generator,
        in_control: np.ndarray,
        held: np.ndarray | None = None,
    ) -> np.ndarray:
        """The level ``(P,)`` after the latch, for a module with ``generator`` that held a
        resource last step where ``in_control`` (``held``: :meth:`holds`, if already known)."""
        if held is None:
            held = self.holds(inputs, generator, in_control)
        level = np.where(held, np.maximum(level, self.latch_level), level)
        if self.idle_when_done:
            level = np.where(generator.spent, 0.0, level)
        return level
