"""A compiled control step (numba) for the stock locomotion modules.

The numpy :class:`~evosub.arbitration.Controller` is the definition of a control step, and it
stays numba-free so that an evolved controller runs anywhere numpy does. This package compiles
the same step for the controllers of the evolution-and-learning chapter §1.5.1's stage 1
(wander, follow_light, recharge, avoid: :mod:`evosub.accel.plan` says exactly which), bit for
bit, for the evaluator's batched episodes: :func:`compiled` returns a controller's compiled
stepper, or the controller itself when anything in it is outside what the kernels know.
"""

from evosub.accel.compiled import CompiledController, accelerate
from evosub.accel.plan import unsupported

__all__ = ["CompiledController", "accelerate", "unsupported"]
