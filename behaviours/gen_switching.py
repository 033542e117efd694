"""The behaviour-switching paper's generators: its avoidance network, goal approach, the
94-bit switching network and the Q-learning baseline.

- :class:`MLPGenerator` (``mlp``): §2.3 fig. 2's obstacle-avoidance network, 8 IR → 5
  sigmoid hidden → 2 sigmoid outputs onto the wheels; evolvable, or fixed once evolved
  (``weights``: no genes, the behaviour a switching architecture keeps fixed).
- :class:`GoalApproachGenerator` (``goal_approach``): §3.2's approach behaviour, the two
  approach sensors wired each to the motor of its own side, so the robot slows the wheel
  on the goal's side and turns toward it ("it will reduce the speed of the motor on the side
  of the sensor approaching").
- :class:`SwitchNetwork` (``switch94``): §4.1 fig. 6's switching network in the paper's own
  encoding, 94 one-bit weights; its one output, a signal, picks avoidance (0) or approach (1).
- :class:`QLearner` (``q_learning``): the §2 and §5.2 reinforcement-learning robot, tabular
  Q-learning during life over the four actions of Table 1, rewarded +1 at a goal and −1 on
  an obstacle, learning rate 0.3.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from evosub.behaviours.activation import sigmoid
from evosub.behaviours.channels import STANDARD_WIDTHS, gather, spec_width
from evosub.behaviours.gen_avoid import action_wheels
from evosub.behaviours.generators import Generator, GeneratorOutput, Scope
from evosub.behaviours.genes import GeneBlock


class MLPGenerator(Generator):
    """A one-hidden-layer network onto the wheels: ``2 sigmoid(W2 [sigmoid(W1 [x, 1]), 1]) − 1``.

    Genes, per entry: the hidden rows (each the inputs then the bias), then the two output
    rows (each the hidden units then the bias) — 57 for the paper's 8-5-2. Given ``weights``
    (that flat list: an evolved champion's), the network is fixed and has no genes.
    """

    def __init__(
        self,
        *,
        inputs: Sequence[str] = ("ir",),
        n_hidden: int = 5,
        weights: Sequence[float] | None = None,
        weight_range: Sequence[float] | None = None,
    ) -> None:
        self.inputs = tuple(inputs)
        self.n_in = sum(spec_width(s, STANDARD_WIDTHS) for s in self.inputs)
        self.n_hidden = int(n_hidden)
        if self.n_hidden < 1:
            raise ValueError(f"n_hidden must be >= 1, got {n_hidden}")
        size = self.n_hidden * (self.n_in + 1) + 2 * (self.n_hidden + 1)
        self.weight_range = None if weight_range is None else tuple(map(float, weight_range))
        self.fixed = None if weights is None else np.asarray(weights, dtype=float)
        if self.fixed is not None and self.fixed.shape != (size,):
            raise ValueError(f"weights: expected {size} values for {self.n_in}-{self.n_hidden}-2,"
                             f" got {self.fixed.size}")
        self.n_params = 0 if self.fixed is not None else size
        super().__init__()
        self.drives = {"wheels": 2}
        self.size = size

    def gene_spec(self) -> list[GeneBlock]:
        """One block of weights, in ``weight_range`` if given (none when fixed)."""
        if not self.n_params:
            return []
        if self.weight_range is None:
            return [GeneBlock("weights", self.n_params)]
        return [GeneBlock("weights", self.n_params, *self.weight_range)]

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """One forward pass for the batch (elementwise sums: batch-size invariant)."""
        p = control.shape[0]
        x = np.concatenate([gather(inputs, self.inputs, p), np.ones((p, 1))], axis=1)
        w = self.fixed[None] if self.fixed is not None else self.params
        cut = self.n_hidden * (self.n_in + 1)
        w1 = w[:, :cut].reshape(w.shape[0], self.n_hidden, self.n_in + 1)
        w2 = w[:, cut:].reshape(w.shape[0], 2, self.n_hidden + 1)
        h = sigmoid((x[:, None, :] * w1).sum(axis=2))
        h = np.concatenate([h, np.ones((p, 1))], axis=1)
        y = 2.0 * sigmoid((h[:, None, :] * w2).sum(axis=2)) - 1.0
        return GeneratorOutput({"wheels": y})


class GoalApproachGenerator(Generator):
    """Steer toward the nearest goal by the two approach sensors (``goal``: left, right).

    Each sensor slows the wheel on its own side by ``turn``: a goal on the left gives
    ``(speed − turn, speed)``, on the right ``(speed, speed − turn)``, ahead (both lit) and
    with no goal sensed straight on at ``speed``.
    """

    def __init__(self, *, speed: float = 1.0, turn: float = 1.0) -> None:
        super().__init__()
        self.inputs = ("goal",)
        self.drives = {"wheels": 2}
        self.speed, self.turn = float(speed), float(turn)

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        goal = inputs["goal"]
        left, right = goal[:, 0], goal[:, 1]
        both = left * right
        wheels = np.stack([self.speed - self.turn * (left - both),
                           self.speed - self.turn * (right - both)], axis=1)
        return GeneratorOutput({"wheels": np.clip(wheels, -1.0, 1.0)})


SWITCH_BITS = 94
"""6 × 11 module weights + 8 × 2 input signs + 4 × 2 stage links + 4 output links."""


def _module(x0: np.ndarray, x1: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``(P, M)`` outputs of ``M`` 2-2-1 modules: their two inputs ``(P, M)`` each, weights
    ``(P, M, 6)`` (four input → hidden, two hidden → output), tanh units."""
    h0 = np.tanh(x0 * w[..., 0] + x1 * w[..., 1])
    h1 = np.tanh(x0 * w[..., 2] + x1 * w[..., 3])
    return np.tanh(h0 * w[..., 4] + h1 * w[..., 5])


class SwitchNetwork(Generator):
    """The paper's switching network in its 94-bit encoding (§4.1, figs. 6 and 7; our reading).

    Eleven 2-2-1 modules ``g0``–``g10``, each six one-bit weights (±1: 66 bits). Stage one,
    ``g0``–``g7``: module ``i`` reads IR sensor ``i`` and the approach sensor of that sensor's
    side (left for the left half and the rear left, right otherwise), each through a one-bit
    sign (8 × 2 = 16 bits). Stage two, ``g8`` and ``g9``, the paper's "second cell network":
    ``g8`` reads ``g0``–``g3`` and ``g9`` reads ``g4``–``g7``, each input of theirs the signed
    sum of two stage-one outputs (4 × 2 = 8 bits). ``g10`` reads ``g8`` and ``g9``, each of
    its two inputs their signed sum (4 bits). The output is 1 (approach) where ``g10``'s is
    positive, else 0 (avoidance): with nothing sensed every unit is 0 and the robot avoids.

    It drives nothing: it publishes ``choice``, which the two behaviour modules' fixed
    activation networks read (``switch.choice``).
    """

    n_params = SWITCH_BITS

    def __init__(self, *, sides: Sequence[int] = (0, 0, 0, 1, 1, 1, 1, 0)) -> None:
        super().__init__()
        self.inputs = ("ir", "goal")
        self.drives = dict[str, int]()  # it drives nothing: its output is a signal
        self.signals = {"choice": 1}
        self.sides = np.asarray(sides, dtype=int)
        if self.sides.shape != (8,) or not np.isin(self.sides, (0, 1)).all():
            raise ValueError("sides: one 0 (left) or 1 (right) per IR sensor, 8 in all")
        self._decoded: tuple[np.ndarray, ...] | None = None

    def gene_spec(self) -> list[GeneBlock]:
        """94 one-bit weights decoded to −1 or +1."""
        return [GeneBlock("bits", SWITCH_BITS, -1.0, 1.0, bits=1)]

    def _weights(self) -> tuple[np.ndarray, ...]:
        """The ±1 weights by role, ``(P or 1, ...)`` each, decoded once per parameter set:
        the switch runs every control step, and decoding 94 bits a step cost more than the
        network itself."""
        if self._decoded is None or self._decoded[0] is not self.params:
            w = np.where(self.params >= 0.0, 1.0, -1.0)
            p = w.shape[0]
            m = w[:, :66].reshape(p, 11, 6)
            signs = w[:, 66:82].reshape(p, 8, 2)
            stage = w[:, 82:90].reshape(p, 2, 2, 2)  # module g8/g9, input slot, source
            final = w[:, 90:94].reshape(p, 2, 2)  # g10's input slot, source g8/g9
            parts = (signs[..., 0], signs[..., 1], m[:, :8], m[:, 8:10], m[:, 10],
                     stage[:, :, 0], stage[:, :, 1], final[..., 0], final[..., 1])
            self._decoded = (self.params, *(np.ascontiguousarray(a) for a in parts))
        return self._decoded[1:]

    def choose(self, ir: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """``(P,)`` 1.0 (approach) or 0.0 (avoidance).

        Two-term sums are written out (``a + b``, the order ``sum`` adds them in): the same
        numbers as the stacked form, with a third of the array operations.
        """
        s_ir, s_goal, m1, m2, m3, st0, st1, f0, f1 = self._weights()
        o1 = _module(ir * s_ir, goal[:, self.sides] * s_goal, m1)  # (P, 8)
        pairs = o1.reshape(o1.shape[0], 2, 2, 2)  # g8 reads o0-o3, g9 o4-o7: (module, slot, source)
        x2 = [pairs[:, :, k, 0] * st[..., 0] + pairs[:, :, k, 1] * st[..., 1]
              for k, st in enumerate((st0, st1))]  # g8's and g9's input slot k
        o2 = _module(x2[0], x2[1], m2)  # (P, 2)
        x3 = o2[:, None, 0] * f0 + o2[:, None, 1] * f1  # (P, 2): g10's two inputs
        o3 = _module(x3[:, 0], x3[:, 1], m3)
        return (o3 > 0.0).astype(float)

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        choice = self.choose(inputs["ir"], inputs["goal"])
        return GeneratorOutput({}, {"choice": choice[:, None]})


class QLearner(Generator):
    """Tabular Q-learning during life (the paper §2, Algorithm 1's phase 3).

    State: four bits of obstacle (the paper's Table 1: states 0–15 coded on 4 bits) — IR
    above ``near`` on the left (sensors 0–1), front left (2), front right (3), right (4–5) —
    and the two approach sensors' bits: 64 states. Actions: Table 1's forward, left, right,
    backward (the avoid module's wheel commands). Reward after each action: +1 on the step a
    goal is reached (``goal_reached``), −1 while touching an obstacle (``touch``), else 0
    (Definition 2.5). Update: ``Q(s,a) ← Q(s,a) + α [r + γ max_a' Q(s',a') − Q(s,a)]`` with
    ``α`` = 0.3 (Table 2); ε-greedy choice from the entry's own stream. The table is kept
    across the trials of an epoch (it is what is learnt) and can be exported and imported.
    """

    stochastic = True
    n_states = 64
    n_actions = 4

    def __init__(self, *, alpha: float = 0.3, gamma: float = 0.9, epsilon: float = 0.1,
                 near: float = 0.1, speed: float = 1.0, turn: float = 0.5) -> None:
        super().__init__()
        self.inputs = ("ir", "goal", "goal_reached", "touch")
        self.drives = {"wheels": 2}
        self.signals = {"reward": 1}
        for name, value in (("alpha", alpha), ("gamma", gamma), ("epsilon", epsilon)):
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{name} must be in [0, 1], got {value}")
        self.alpha, self.gamma, self.epsilon = float(alpha), float(gamma), float(epsilon)
        self.near = float(near)
        self.actions = action_wheels(float(speed), float(turn))
        self.initial = np.zeros((1, self.n_states, self.n_actions))

    def allocate(self, batch: int) -> None:
        self.q = np.zeros((batch, self.n_states, self.n_actions))
        self._s = np.zeros(batch, dtype=np.int64)
        self._a = np.zeros(batch, dtype=np.int64)
        self._pending = np.zeros(batch, dtype=bool)

    def on_reset(self, mask: np.ndarray, scope: Scope) -> None:
        """A new epoch starts from the initial (imported) table; a new trial of the same
        epoch keeps what was learnt (the paper's robot learns over its learning epochs)."""
        if scope == "epoch":
            self.q[mask] = np.broadcast_to(self.initial, self.q.shape)[mask]
        self._pending[mask] = False

    def export_state(self) -> dict[str, np.ndarray]:
        return {"q": self.q.copy()}

    def import_state(self, state: Mapping[str, np.ndarray]) -> None:
        q = np.asarray(state["q"], dtype=float)
        self.initial = q.reshape(-1, self.n_states, self.n_actions)
        if self.batch_size:
            self.q[:] = np.broadcast_to(self.initial, self.q.shape)

    def state(self, ir: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """``(P,)`` state index: obstacle bits (left, front left, front right, right), then
        goal left, goal right."""
        bits = np.stack([ir[:, 0:2].max(1), ir[:, 2], ir[:, 3], ir[:, 4:6].max(1)], 1) > self.near
        code = (bits * np.array([1, 2, 4, 8])).sum(1)
        return code + 16 * (goal[:, 0] > 0.5) + 32 * (goal[:, 1] > 0.5)

    @staticmethod
    def reward(goal_reached: np.ndarray, touch: np.ndarray) -> np.ndarray:
        """``(P,)`` +1 at a goal, −1 on an obstacle (both: 0), else 0."""
        return (goal_reached[:, 0] > 0.5).astype(float) - (touch[:, 0] > 0.5)

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """Learn from the last executed action's outcome, then choose the next action."""
        s = self.state(inputs["ir"], inputs["goal"])
        r = self.reward(inputs["goal_reached"], inputs["touch"])
        rows = np.arange(s.shape[0])
        learn = self._pending
        if learn.any():
            old = self.q[rows, self._s, self._a]
            target = r + self.gamma * self.q[rows, s].max(axis=1)
            self.q[rows, self._s, self._a] = np.where(learn, old + self.alpha * (target - old),
                                                      old)
        u = self.random.uniform(2)
        greedy = np.argmax(self.q[rows, s], axis=1)
        explore = np.minimum((u[:, 1] * self.n_actions).astype(np.int64), self.n_actions - 1)
        a = np.where(u[:, 0] < self.epsilon, explore, greedy)
        self._s, self._a, self._pending = s, a, control.copy()
        return GeneratorOutput({"wheels": self.actions[a]},
                               {"reward": np.where(learn, r, 0.0)[:, None]})


__all__ = ["GoalApproachGenerator", "MLPGenerator", "QLearner", "SwitchNetwork"]
