"""Obstacle avoidance that learns during life (the evolution-and-learning chapter §1.5.1, fig.
1.17).

An adaptive network maps the 8 IR activations to one of four actions (forward, turn
left, turn right, back). Its local policy is to minimise the proximity activation: after an
executed action the reinforcement is +1 if the proximity (max, or sum, of IR) decreased or
stayed low, −1 otherwise. Learning is associative reward–penalty on a softmax policy
(Barto's A_R-P, multi-action form): a reward pulls the policy toward the chosen action, a
penalty pulls it, by a smaller step, toward the uniform mix of the *other* actions — so a
penalised action loses probability even when the policy has saturated on it. A moving
window of the reinforcements is the performance indicator.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Literal

import numpy as np

from evosub.behaviours.generators import Generator, GeneratorOutput, Scope
from evosub.behaviours.learning import LearningMode, LearningSwitch, ReinforcementWindow

ACTIONS = ("forward", "left", "right", "back")


def action_wheels(speed: float, turn: float) -> np.ndarray:
    """Wheel commands ``(4, 2)`` of the four actions, in :data:`ACTIONS` order."""
    return np.array([[speed, speed], [-turn, turn], [turn, -turn], [-speed, -speed]])


class AvoidLearner(Generator):
    """Softmax policy over 4 actions with per-entry weights ``(P, 4, 9)``.

    Args:
        learning_rate: Step on a reward.
        penalty: Step on a penalty, as a fraction of ``learning_rate`` (A_R-P's λ).
        beta: Inverse temperature of the softmax.
        proximity: ``"max"`` or ``"sum"`` of the IR readings.
        low: Proximity at or below which "stayed low" counts as success.
        learning: ``on`` / ``off`` / ``auto`` (see :mod:`evosub.behaviours.learning`).
        resume_below: ``auto``: learning resumes when the indicator falls below this.
        pause_above: ``auto``: learning pauses when the indicator reaches this.
        window: Moving-window size of the performance indicator (seed: 30).
        speed: Wheel speed of forward/back; ``turn``: wheel speed of the turns.
        near: The module is idle (inactive, :meth:`idle`) where no IR reading exceeds
            this: the evolution-and-learning chapter §1.5.1's Obstacle-Avoidance reads only the
            "proximity sensors"
            and its policy is "the minimization of the activation level of the proximity
            sensors" — with nothing near there is nothing to minimise, so it has no
            free-space behaviour. 0.05: above the IR noise, about 4 cm from a wall on the
            calibrated Khepera response (our choice; the paper gives no number).
    """

    stochastic = True
    state_keys = ("weights",)

    def __init__(
        self,
        *,
        learning_rate: float = 1.0,
        penalty: float = 0.5,
        beta: float = 1.0,
        proximity: Literal["max", "sum"] = "max",
        low: float = 0.1,
        learning: LearningMode = "on",
        resume_below: float = 0.0,
        pause_above: float | None = None,
        window: int = 30,
        speed: float = 0.5,
        turn: float = 0.5,
        near: float = 0.05,
    ) -> None:
        super().__init__()
        if proximity not in ("max", "sum"):
            raise ValueError(f"proximity must be 'max' or 'sum', got {proximity!r}")
        self.inputs = ("ir",)
        self.drives = {"wheels": 2}
        self.signals = {"performance": 1}
        self.lr, self.penalty, self.beta = float(learning_rate), float(penalty), float(beta)
        self.proximity, self.low = proximity, float(low)
        self.window = ReinforcementWindow(window)
        self.switch = LearningSwitch(learning, resume_below, pause_above)
        self.table = action_wheels(speed, turn)
        # a reward's and a penalty's target distribution per executed action (A_R-P)
        self._reward_target = np.eye(4)
        self._penalty_target = (1.0 - np.eye(4)) / 3.0
        self.near = float(near)
        self.initial = np.zeros((1, 4, 9))

    def allocate(self, batch: int) -> None:
        """Per-entry weights, window and memory of the last action."""
        self.weights = np.zeros((batch, 4, 9))
        self.action = np.zeros(batch, dtype=np.int64)
        self.reinforcement = np.zeros(batch)
        self._x = np.zeros((batch, 9))
        self._pi = np.full((batch, 4), 0.25)
        self._prox = np.zeros(batch)
        self._pending = np.zeros(batch, dtype=bool)
        self.window.allocate(batch)
        self.switch.allocate(batch)

    def on_reset(self, mask: np.ndarray, scope: Scope) -> None:
        """Back to the initial (pretrained, if imported) weights; empty window."""
        self.weights[mask] = np.broadcast_to(self.initial, self.weights.shape)[mask]
        self.action[mask] = 0
        self.reinforcement[mask] = 0.0
        self._pending[mask] = False
        self.window.reset(mask)
        self.switch.reset(mask)

    def idle(self, inputs: Mapping[str, np.ndarray]) -> np.ndarray:
        """``(P,)`` bool: nothing within reach (every IR reading at or below ``near``)."""
        return inputs["ir"].max(axis=1) <= self.near

    @property
    def performance(self) -> np.ndarray:
        """``(P,)`` moving-window average of the reinforcements, in [−1, 1]."""
        return self.window.mean

    @property
    def learning(self) -> np.ndarray:
        """``(P,)`` bool, entries currently learning."""
        return self.switch.learning

    def pause(self, mask: np.ndarray | None = None) -> None:
        """Stop learning (e.g. after pretraining); ``auto`` mode may resume it."""
        self.switch.learning[slice(None) if mask is None else mask] = False

    def export_state(self) -> dict[str, np.ndarray]:
        """Current weights ``(P, 4, 9)``."""
        return {"weights": self.weights.copy()}

    def import_state(self, state: Mapping[str, np.ndarray]) -> None:
        """Pretrained weights ``(4, 9)`` or ``(P, 4, 9)``; every reset restores them."""
        w = np.asarray(state["weights"], dtype=float)
        self.initial = w.reshape(-1, 4, 9)
        if self.batch_size:
            self.weights[:] = np.broadcast_to(self.initial, self.weights.shape)

    def policy(self, ir: np.ndarray) -> np.ndarray:
        """Action probabilities ``(P, 4)`` for IR readings ``(P, 8)``."""
        return self._softmax(self._features(ir))

    @staticmethod
    def _features(ir: np.ndarray) -> np.ndarray:
        x = np.empty((ir.shape[0], ir.shape[1] + 1))
        x[:, :-1] = ir
        x[:, -1] = 1.0
        return x

    def _softmax(self, x: np.ndarray, rows: np.ndarray | None = None) -> np.ndarray:
        """The policy for features ``x`` of every entry, or of the entries ``rows`` only."""
        w = self.weights if rows is None else self.weights[rows]
        z = (w * x[:, None, :]).sum(axis=2)
        if self.beta != 1.0:
            z *= self.beta
        z -= z.max(axis=1, keepdims=True)
        e = np.exp(z)
        e /= e.sum(axis=1, keepdims=True)
        return e

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """Reinforce the last executed action from the new IR, then sample the next."""
        ir = inputs["ir"]
        prox = ir.max(axis=1) if self.proximity == "max" else ir.sum(axis=1)
        had = self._pending
        r = np.where((prox < self._prox) | (prox <= self.low), 1.0, -1.0)
        self.reinforcement = np.where(had, r, 0.0)
        self.window.push(r, had)
        # only the entries that executed an action while learning change their weights
        rows = np.flatnonzero(had & self.switch.learning)
        if rows.size:
            a, good = self.action[rows], r[rows] > 0
            target = np.where(good[:, None], self._reward_target[a], self._penalty_target[a])
            step = np.where(good, self.lr, self.lr * self.penalty)
            grad = (target - self._pi[rows])[:, :, None] * self._x[rows][:, None, :]
            self.weights[rows] += step[:, None, None] * grad
        self.switch.update(self.window)
        # Only an executed action is ever used (its wheels, and next step its reinforcement),
        # so the policy is computed and sampled for the entries with control alone: every
        # stream still advances by one draw, and each entry's numbers are those it would get
        # with the whole batch sampled. Entries without control get wheels 0 (not executed).
        act = np.flatnonzero(control)
        u = self.random.uniform(1, rows=act)
        wheels = np.zeros((ir.shape[0], 2))
        if act.size:
            x = self._features(ir[act])
            pi = self._softmax(x, act)
            a = np.minimum((u > np.cumsum(pi, axis=1)).sum(axis=1), 3)
            self.action[act], self._x[act], self._pi[act] = a, x, pi
            wheels[act] = self.table[a]
        self._prox = prox
        self._pending = control.copy()
        return GeneratorOutput({"wheels": wheels}, {"performance": self.window.mean[:, None]})
