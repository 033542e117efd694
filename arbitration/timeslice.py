"""Time slices: a winner keeps its resource for a minimum number of control steps.

The evolution-and-learning chapter: "The module winning this competition will access the motor
resources and
control the robot for a certain time slice." Rule, per entry and resource: if the current
holder is still active and has held the resource for fewer than its ``time_slice`` steps,
it keeps it — whatever the fresh arbitration says (inhibition included); otherwise the
fresh winner takes over. ``time_slice = 1`` means re-arbitrate every step.
"""

from __future__ import annotations

import numpy as np


def apply_time_slices(
    fresh: np.ndarray,
    active: np.ndarray,
    slices: np.ndarray,
    holder: np.ndarray,
    held: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Combine the fresh winners with the holders' time slices (pure function).

    Args:
        fresh: ``(P, R)`` winners of this step's arbitration (``-1`` nobody).
        active: ``(P, M)`` bool, modules active this step.
        slices: ``(M,)`` int, each module's time slice (>= 1).
        holder: ``(P, R)`` int, last step's winners (``-1`` nobody).
        held: ``(P, R)`` int, consecutive steps the holder has held the resource.

    Returns:
        ``(winners, holder, held)`` after this step; ``holder`` equals ``winners``.
    """
    has = holder >= 0
    h = np.maximum(holder, 0)
    still = has & active[np.arange(active.shape[0])[:, None], h]  # take_along_axis, inlined
    keep = still & (held < np.asarray(slices)[h])
    winners = np.where(keep, holder, fresh)
    same = (winners == holder) & (winners >= 0)
    new_held = np.where(winners < 0, 0, np.where(same, held + 1, 1))
    return winners, winners.copy(), new_held


class TimeSliceState:
    """The explicit, resettable part of the arbitration state: holders and hold counts."""

    def __init__(self, n_resources: int) -> None:
        self.n_resources = int(n_resources)
        self.allocate(0)

    def allocate(self, batch: int) -> None:
        """Nobody holds anything in a new batch."""
        self.holder = np.full((batch, self.n_resources), -1, dtype=np.int64)
        self.held = np.zeros((batch, self.n_resources), dtype=np.int64)

    def reset(self, mask: np.ndarray) -> None:
        """Release every resource of the entries in ``mask``."""
        self.holder[mask] = -1
        self.held[mask] = 0

    def apply(self, fresh: np.ndarray, active: np.ndarray, slices: np.ndarray) -> np.ndarray:
        """Update the state with this step's arbitration; return the final winners."""
        winners, self.holder, self.held = apply_time_slices(
            fresh, active, slices, self.holder, self.held
        )
        return winners
