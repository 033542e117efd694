"""Generators of the stage-1 locomotion presets of the evolution-and-learning chapter §1.5.1
(wander, follow_light).

Recharge needs no generator of its own: it is :class:`~evosub.behaviours.FreezeGenerator`
with a charging latch (see :mod:`evosub.behaviours.presets`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from evosub.behaviours.channels import sensor_vectors
from evosub.behaviours.generators import Generator, GeneratorOutput, Scope
from evosub.behaviours.geometry import population_vector, steer
from evosub.behaviours.learning import LearningMode, LearningSwitch, ReinforcementWindow


class StraightGenerator(Generator):
    """Scripted straight motion: both wheels at ``speed`` (what the seed's wander learned)."""

    def __init__(self, *, speed: float = 0.8) -> None:
        super().__init__()
        self.speed = float(speed)
        self.drives = {"wheels": 2}

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """``[speed, speed]`` for every entry."""
        return GeneratorOutput({"wheels": np.full((control.shape[0], 2), self.speed)})


class AdaptiveWanderGenerator(Generator):
    """A small ir → wheels network that learns during life to go straight and fast.

    Local reinforcement from information the module has: the reward of the last executed
    command is ``V (1 − √Δv) (1 − max ir)`` measured on the next step (the evolution-and-learning
    chapter §1.3's
    fitness as a local signal), with ``V = (l + r)/2`` and ``Δv = |l − r| / 2``. The
    policy is Gaussian around ``tanh(W·[ir, 1])``; learning is REINFORCE with a running
    baseline. Exploration noise comes from the per-entry streams.
    """

    stochastic = True
    state_keys = ("weights",)

    def __init__(
        self,
        *,
        learning_rate: float = 0.05,
        noise: float = 0.3,
        learning: LearningMode = "on",
        resume_below: float = 0.0,
        window: int = 30,
    ) -> None:
        super().__init__()
        self.inputs = ("ir",)
        self.drives = {"wheels": 2}
        self.lr, self.sigma = float(learning_rate), float(noise)
        self.window = ReinforcementWindow(window)
        self.switch = LearningSwitch(learning, resume_below)
        self.initial = np.zeros((1, 2, 9))

    def allocate(self, batch: int) -> None:
        """Per-entry weights and the memory of the last action."""
        self.weights = np.zeros((batch, 2, 9))
        self.baseline = np.zeros(batch)
        self._x = np.zeros((batch, 9))
        self._a = np.zeros((batch, 2))
        self._mu = np.zeros((batch, 2))
        self._pending = np.zeros(batch, dtype=bool)
        self.window.allocate(batch)
        self.switch.allocate(batch)

    def on_reset(self, mask: np.ndarray, scope: Scope) -> None:
        """Restore the initial (imported) weights."""
        self.weights[mask] = np.broadcast_to(self.initial, self.weights.shape)[mask]
        self.baseline[mask] = 0.0
        self._pending[mask] = False
        self.window.reset(mask)
        self.switch.reset(mask)

    def export_state(self) -> dict[str, np.ndarray]:
        """Current weights ``(P, 2, 9)``."""
        return {"weights": self.weights.copy()}

    def import_state(self, state: Mapping[str, np.ndarray]) -> None:
        """Pretrained weights ``(2, 9)`` or ``(P, 2, 9)`` that every reset restores."""
        w = np.asarray(state["weights"], dtype=float)
        self.initial = w.reshape(-1, 2, 9)
        if self.batch_size:
            self.weights[:] = np.broadcast_to(self.initial, self.weights.shape)

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """Learn from the last executed command, then sample the next one."""
        ir = inputs["ir"]
        p = ir.shape[0]
        x = np.concatenate([ir, np.ones((p, 1))], axis=1)
        a = self._a
        v = 0.5 * (a[:, 0] + a[:, 1])
        dv = 0.5 * np.abs(a[:, 0] - a[:, 1])
        reward = v * (1.0 - np.sqrt(dv)) * (1.0 - ir.max(axis=1))
        had = self._pending
        self.window.push(np.where(reward > self.baseline, 1.0, -1.0), had)
        learn = had & self.switch.learning
        if learn.any():
            g = (a - self._mu) / self.sigma**2 * (1.0 - self._mu**2)
            adv = np.where(learn, reward - self.baseline, 0.0)
            self.weights += self.lr * adv[:, None, None] * g[:, :, None] * self._x[:, None, :]
        self.baseline = np.where(had, self.baseline + 0.1 * (reward - self.baseline), self.baseline)
        self.switch.update(self.window)
        mu = np.tanh((self.weights * x[:, None, :]).sum(axis=2))
        act = np.clip(mu + self.sigma * self.random.normal(2), -1.0, 1.0)
        self._x, self._a, self._mu, self._pending = x, act, mu, control.copy()
        return GeneratorOutput({"wheels": act})


class LightFollowerGenerator(Generator):
    """Turns toward the population vector of the light sensors and goes there."""

    def __init__(self, *, speed: float = 0.6, gain: float = 1.5, min_light: float = 0.05) -> None:
        super().__init__()
        self.inputs = ("light",)
        self.drives = {"wheels": 2}
        self.speed, self.gain, self.min_light = float(speed), float(gain), float(min_light)
        self._vectors = sensor_vectors()

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """Steer along the light bearing; straight ahead when there is no light gradient."""
        bearing, mag = population_vector(inputs["light"], self._vectors)
        wheels = steer(bearing, self.speed, self.gain)
        wheels = np.where((mag < self.min_light)[:, None], self.speed, wheels)
        return GeneratorOutput({"wheels": wheels})
