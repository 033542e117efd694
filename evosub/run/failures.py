"""A generation in which every evaluation failed.

A failed evaluation is logged with its traceback and scored NaN (the worst), so one bad episode
never ends a long run. But when *every* evaluation of a generation fails there is nothing to
select from, and carrying on would only write NaN champions and plots: the run stops, saying
so in one line (the tracebacks are above it and in ``evolve.log``), with exit status 1 — a bug
or an input the checks missed, not bad input the user can be told how to fix.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from evosub.errors import EvaluationsFailedError

__all__ = ["EvaluationsFailedError", "stop_if_all_failed"]


def stop_if_all_failed(fitness: np.ndarray, errors: Sequence[str], what: str) -> None:
    """Raise :class:`EvaluationsFailedError` if ``errors`` were logged and no value of ``fitness``
    is finite; ``what`` names the generation (``"generation 3"``)."""
    if not errors or fitness.size == 0 or np.isfinite(fitness).any():
        return
    lines = [line for line in errors[0].strip().splitlines() if line.strip()]
    first = lines[-1] if lines else "unknown error"
    raise EvaluationsFailedError(f"{what}: every one of its {fitness.size} evaluations failed, so "
                            f"there is nothing to select from; the first error: {first} (in "
                            "full above and in the run's evolve.log)")
