"""Batched state machines for the multi-step behaviours (identify, grasp, release).

The phase of every batch entry is an ``int`` array ``(P,)``; transitions are rules
``(from_phase, condition (P,) bool, to_phase)`` applied with ``np.where``, at most one per
entry per step (the first matching rule wins), and only where the module has control —
a state machine advances on actions that were executed, never on someone else's.

A sequence started must be allowed to finish: a module with a ``busy`` latch
(:class:`~evosub.behaviours.module.Latch`) stays active (level at least ``latch_level``)
while the machine is ``busy`` — inhibition by another active module and stronger
competitors can still take the resources away, but the module's own activation network
cannot drop it halfway through a grasp. ``spent`` phases (an explored object, a failed
grasp) are where the latch can instead hold the module idle.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from evosub.behaviours.generators import Generator, Scope


class PhaseMachine(Generator):
    """Generator base with per-entry ``phase`` and ``timer`` (steps spent in the phase).

    Subclasses set ``phases`` (names, index 0 = idle), ``busy_phases``, ``spent_phases`` and call
    :meth:`transition` from ``__call__``. Losing control aborts to idle.
    """

    phases: tuple[str, ...] = ("idle",)
    busy_phases: tuple[int, ...] = ()
    spent_phases: tuple[int, ...] = ()

    def allocate(self, batch: int) -> None:
        """Phase and timer arrays."""
        self.phase = np.zeros(batch, dtype=np.int64)
        self.timer = np.zeros(batch, dtype=np.int64)

    def on_reset(self, mask: np.ndarray, scope: Scope) -> None:
        """Back to idle."""
        self.phase[mask] = 0
        self.timer[mask] = 0

    def on_inhibit(self, mask: np.ndarray) -> None:
        """Abort the sequence where control was lost."""
        self.phase[mask] = 0
        self.timer[mask] = 0

    @property
    def busy(self) -> np.ndarray:
        """``(P,)`` bool: a sequence is under way."""
        return self._in(self.busy_phases)

    @property
    def spent(self) -> np.ndarray:
        """``(P,)`` bool: the machine is done with what is in front (nothing to do yet)."""
        return self._in(self.spent_phases)

    def _in(self, phases: tuple[int, ...]) -> np.ndarray:
        table = np.zeros(len(self.phases), dtype=bool)
        table[list(phases)] = True
        return table[self.phase]

    def phase_names(self) -> list[str]:
        """Current phase name of every entry (for logs and tests, not for stepping)."""
        return [self.phases[i] for i in self.phase]

    def transition(
        self,
        rules: Sequence[tuple[int, np.ndarray, int]],
        control: np.ndarray,
        free: Sequence[tuple[int, np.ndarray, int]] = (),
    ) -> np.ndarray:
        """Apply ``rules`` where ``control`` (and ``free`` rules everywhere).

        Returns:
            ``(P,)`` bool, the entries that changed phase this step.
        """
        old = self.phase
        new = old.copy()
        taken = np.zeros(old.shape[0], dtype=bool)
        for gate, group in ((control, rules), (None, free)):
            for src, cond, dst in group:
                hit = (old == src) & cond & ~taken
                if gate is not None:
                    hit &= gate
                new = np.where(hit, dst, new)
                taken |= hit
        self.timer = np.where(taken, 0, np.where(control, self.timer + 1, self.timer))
        self.phase = new
        return taken
