"""The bare cart-pole driven by a policy function: the reference the pole world is tested against.

These used to live in ``evosub.worlds.pole``; only tests use them, so they live here.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from evosub.worlds.pole import PoleBalancing, PoleConfig

Policy = Callable[[np.ndarray], np.ndarray]


def balance(
    config: PoleConfig,
    policy: Policy,
    batch: int,
    max_steps: int | None = None,
    initial: np.ndarray | None = None,
) -> np.ndarray:
    """Steps each of ``batch`` carts stays up under ``policy(obs (P, k)) -> actions (P,)``."""
    task = PoleBalancing(config)
    obs = task.reset(batch, initial)
    limit = config.max_steps if max_steps is None else int(max_steps)
    for _ in range(limit):
        if task.failed.all():
            break
        obs = task.step(policy(obs))
    return task.steps.copy()


def evaluate_generator(
    config: PoleConfig,
    generator: Any,
    params: np.ndarray,
    max_steps: int | None = None,
    channel: str = "pole",
    output: str = "force",
) -> np.ndarray:
    """Steps balanced by each row of ``params`` installed in a behaviour generator."""
    p = np.atleast_2d(params)
    generator.set_params(p)
    generator.reset(p.shape[0], scope="epoch")
    control = np.ones(p.shape[0], dtype=bool)

    def policy(obs: np.ndarray) -> np.ndarray:
        return generator({channel: obs}, control).signals[output][:, 0]

    return balance(config, policy, p.shape[0], max_steps)
