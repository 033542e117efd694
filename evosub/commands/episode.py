"""Running an architecture in its world: one batched episode (one epoch of trials per entry).

The controller sees robot 0's channels ``(P, width)`` and its commands go to robot 0; every
batch entry steps in lockstep. The loop itself is :func:`evosub.worlds.episode.play`, shared
with the evaluator so that a replay is exactly the episode evolution scored.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from evosub.arbitration import Controller
from evosub.worlds.episode import (
    StepHook,
    TrialHook,
    TrialPlan,
    episode_streams,
    play,
    robot_view,
    single_trial,
)
from evosub.worlds.protocol import World

__all__ = ["EpisodeTrace", "episode_streams", "robot_view", "run_episode"]


@dataclass
class EpisodeTrace:
    """What the controller did, step by step (batch entry 0 unless all are kept)."""

    activations: list[np.ndarray] = field(default_factory=list)  # (P, M) per step
    winners: list[dict[str, list[str]]] = field(default_factory=list)

    def activation_matrix(self, entry: int = 0) -> np.ndarray:
        return np.array([a[entry] for a in self.activations])


def run_episode(
    world: World,
    controller: Controller,
    seeds: Sequence[int | np.random.SeedSequence],
    steps: int | None = None,
    on_step: StepHook | None = None,
    trace: EpisodeTrace | None = None,
    plan: TrialPlan | None = None,
    epochs: Sequence[int] | None = None,
    on_trial: TrialHook | None = None,
) -> dict[str, np.ndarray]:
    """Reset world and controller with ``seeds`` and play ``plan`` (or ``steps`` steps).

    ``on_step(t, obs, commands)`` sees the observation after each step and the commands that
    led to it (a recorder, a fitness); ``on_trial(trial, side)`` the start of each trial.
    ``epochs[k]`` is entry ``k``'s epoch index (it picks the reward side of a ``by_epoch``
    schedule). Returns the last observation.
    """
    if plan is None:
        if steps is None:
            raise ValueError("run_episode needs steps or a plan")
        plan = single_trial(steps)

    def record() -> None:
        if trace is not None and controller.info is not None:
            trace.activations.append(controller.info.activations.copy())
            trace.winners.append(controller.winner_names())

    return play(world, controller, seeds, plan, epochs=epochs, on_step=on_step,
                on_trial=on_trial, after_step=record if trace is not None else None)
