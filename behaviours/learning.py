"""Performance indicators and learning switches for the local learners.

The evolution-and-learning chapter (fig. 1.17, 1.19): reinforcement values ±1 averaged over a
moving window of 30
are each adaptive module's performance indicator; learning can be stopped once a module is
trained and is "locally and automatically resumed ... if the performance indicators reached
a critical level". Both pieces are per batch entry and vectorised.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

LearningMode = Literal["on", "off", "auto"]
"""``on``: always learn. ``off``: never. ``auto``: start paused (pretrained) and resume
whenever the indicator falls below ``resume_below``; pause again above ``pause_above``."""


class ReinforcementWindow:
    """Moving-window average of ±1 reinforcements, one ring buffer per batch entry."""

    def __init__(self, size: int = 30) -> None:
        if size < 1:
            raise ValueError("window size must be >= 1")
        self.size = int(size)
        self.allocate(0)

    def allocate(self, batch: int) -> None:
        """Empty buffers for a batch."""
        self.buf = np.zeros((batch, self.size))
        self.pos = np.zeros(batch, dtype=np.int64)
        self.count = np.zeros(batch, dtype=np.int64)

    def reset(self, mask: np.ndarray) -> None:
        """Empty the windows of the entries in ``mask``."""
        self.buf[mask] = 0.0
        self.pos[mask] = 0
        self.count[mask] = 0

    def push(self, values: np.ndarray, mask: np.ndarray) -> None:
        """Append ``values (P,)`` for the entries in ``mask`` only."""
        rows = np.arange(self.buf.shape[0])
        cur = self.buf[rows, self.pos]
        self.buf[rows, self.pos] = np.where(mask, values, cur)
        self.pos = np.where(mask, (self.pos + 1) % self.size, self.pos)
        self.count = np.where(mask, np.minimum(self.count + 1, self.size), self.count)

    @property
    def full(self) -> np.ndarray:
        """``(P,)`` bool: the window holds ``size`` values."""
        return self.count >= self.size

    @property
    def mean(self) -> np.ndarray:
        """``(P,)`` average over the values in the window (0 when empty)."""
        return self.buf.sum(axis=1) / np.maximum(self.count, 1)


class LearningSwitch:
    """Per-entry "is learning on" flags with the automatic pause/resume policy."""

    def __init__(
        self,
        mode: LearningMode = "on",
        resume_below: float = 0.0,
        pause_above: float | None = None,
    ) -> None:
        if mode not in ("on", "off", "auto"):
            raise ValueError(f"learning mode must be 'on', 'off' or 'auto', got {mode!r}")
        self.mode = mode
        self.resume_below = float(resume_below)
        self.pause_above = None if pause_above is None else float(pause_above)
        self.learning = np.zeros(0, dtype=bool)

    def allocate(self, batch: int) -> None:
        """Flags for a batch."""
        self.learning = np.zeros(batch, dtype=bool)

    def reset(self, mask: np.ndarray) -> None:
        """``on`` learns from the start; ``auto`` and ``off`` start paused."""
        self.learning[mask] = self.mode == "on"

    def update(self, window: ReinforcementWindow) -> None:
        """Apply the auto policy once the window is full (``auto`` mode only)."""
        if self.mode != "auto":
            return
        full = window.full
        perf = window.mean
        self.learning |= full & (perf < self.resume_below)
        if self.pause_above is not None:
            self.learning &= ~(full & (perf >= self.pause_above))
