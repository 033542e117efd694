"""A compiled control step (numba) for the stock locomotion modules.

The numpy :class:`~evosub.arbitration.Controller` is the definition of a control step, and it
stays numba-free so that an evolved controller runs anywhere numpy does. This package compiles
the same step for the controllers of the evolution-and-learning chapter §1.5.1's stage 1
(wander, follow_light, recharge, avoid: :mod:`evosub.accel.plan` says exactly which), bit for
bit, for the evaluator's batched episodes: :func:`compiled` returns a controller's compiled
stepper, or the controller itself when anything in it is outside what the kernels know.

The kernels are cached on disk with the helpers of :mod:`evosub.accel.exact` compiled into
them; :func:`~evosub.numba_cache.drop_stale_cache` discards the package's cache entries older
than its newest source file before anything compiled is imported, so an edit to a helper is
never run from a stale entry.
"""

from pathlib import Path

from evosub.numba_cache import drop_stale_cache

drop_stale_cache(Path(__file__).parent)

from evosub.accel.compiled import CompiledController, accelerate  # noqa: E402
from evosub.accel.plan import unsupported  # noqa: E402

__all__ = ["CompiledController", "accelerate", "unsupported"]
