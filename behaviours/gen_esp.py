"""The ESP network of the ESP robots paper as a behaviour generator.

Inputs (sensors, plus the memory outputs of the previous step) and a bias of 1 feed ``H``
hidden neurons; each hidden neuron "combines these values through simple summation" (the ESP robots
paper;
``hidden_activation="linear"``) and its output, times its output weights, reaches every output
unit; a hidden-layer bias unit (constant 1) has output weights too. The outputs form *heads*:

* a choice head ``{"name": "steer", "choices": [-15, -5, 0, 5, 15]}`` has one output unit per
  choice and is decoded by argmax into the chosen value (the ESP robots paper: 5 steering angles, 3
  speeds);
* a continuous head ``{"name": "force", "size": 1}`` passes its units through
  ``output_activation`` (pole balancing: one force output in [−1, 1] with ``"tanh"``);

followed by ``n_memory`` memory outputs, capped to ±``memory_cap`` (seed: 10) and fed back as
inputs at the next step. The decoded head values are the commanded *motor state*; the actual
state moves ``motor_response`` of the way toward it each step (the ESP robots paper: half-way, 0.5;
1.0 is
instantaneous). Every head's current state is published as a signal of the same name.

``wheels`` maps the head states to the wheels resource: ``"direct"`` (the heads' values are
the two wheel commands), ``"steer_speed"`` (heads ``steer`` and ``speed``: with
``v = speed / max speed`` and ``s = steer / max |steer|``, left = ``v (1 − g s)``, right =
``v (1 + g s)``, ``g = turn_gain`` — our mapping of the seed's steered robot onto a
differential drive; positive steer turns left) or ``None`` (signals only, e.g. for a task that
reads ``force``).

Genes: one chromosome per hidden neuron — its input weights (sensors, then memory), its
input-bias weight, its output weights (heads' units in order, then memory) — then the hidden
bias unit's output weights (the ESP robots paper: 6 × 37 + 10). :meth:`ESPGenerator.esp_segments`
gives
the chromosome lengths for :class:`evosub.evolution.esp.ESP`. State (memory and motor state)
resets every episode.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Literal

import numpy as np

from evosub.behaviours.activation import sigmoid
from evosub.behaviours.channels import STANDARD_WIDTHS, gather, spec_width
from evosub.behaviours.generators import Generator, GeneratorOutput, Scope
from evosub.behaviours.genes import GeneBlock

Activation = Literal["linear", "sigmoid", "tanh"]

SEED000_HEADS: tuple[dict[str, Any], ...] = (
    {"name": "steer", "choices": [-15.0, -5.0, 0.0, 5.0, 15.0]},
    {"name": "speed", "choices": [0.02, 0.1, 0.5]},
)
"""The ESP robots paper's output commands: steering angles (degrees, + left) and speeds (m/s)."""


def _activate(x: np.ndarray, kind: str) -> np.ndarray:
    if kind == "linear":
        return x
    if kind == "sigmoid":
        return sigmoid(x)
    return np.tanh(x)


_HEAD_KEYS = ("name", "choices", "size")


def _check_head(head: Mapping[str, Any]) -> dict[str, Any]:
    unknown = sorted(set(head) - set(_HEAD_KEYS))
    if unknown:
        raise ValueError(f"ESP head {dict(head)}: unknown key {unknown[0]!r} (expected "
                         "name, and choices or size)")
    if "name" not in head or ("choices" in head) == ("size" in head):
        raise ValueError(f"ESP head {dict(head)} needs a name and either choices or size "
                         "(expected {name: N, choices: [...]} or {name: N, size: K})")
    if "choices" in head:
        choices = [float(c) for c in head["choices"]]
        if not choices:
            raise ValueError(f"ESP head {head['name']!r} has no choices")
        return {"name": str(head["name"]), "choices": choices}
    return {"name": str(head["name"]), "size": int(head["size"])}


class ESPGenerator(Generator):
    """Three-layer ESP network with argmax heads, memory outputs and lagged motors.

    Args:
        inputs: Channel specs of the sensors.
        n_hidden: Hidden neurons, one ESP sub-population each (the ESP robots paper: 6).
        heads: Output heads (see the module docstring); default the ESP robots paper's steer and
        speed.
        n_memory: Memory outputs fed back as inputs (the ESP robots paper: 2).
        memory_cap: Memory outputs are clipped to ±this (the ESP robots paper: 10).
        hidden_activation: ``"linear"`` (the ESP robots paper's summation), ``"sigmoid"`` or
        ``"tanh"``.
        output_activation: Applied to continuous heads' units.
        hidden_bias: Whether a bias unit feeds the outputs (the ESP robots paper's seventh
        sub-population).
        wheels: ``"steer_speed"``, ``"direct"`` or ``None``.
        turn_gain: ``g`` of the ``steer_speed`` mapping.
        motor_response: Fraction of the way to the command the motor state moves per step.
        weight_range: Range of every weight (the ESP robots paper: capped to [−1, 1]).
        channel_widths: Widths of non-standard input channels.
    """

    def __init__(
        self,
        *,
        inputs: Sequence[str] = ("ir",),
        n_hidden: int = 6,
        heads: Sequence[Mapping[str, Any]] = SEED000_HEADS,
        n_memory: int = 2,
        memory_cap: float = 10.0,
        hidden_activation: Activation = "linear",
        output_activation: Activation = "linear",
        hidden_bias: bool = True,
        wheels: Literal["steer_speed", "direct"] | None = "steer_speed",
        turn_gain: float = 0.5,
        motor_response: float = 0.5,
        weight_range: Sequence[float] = (-1.0, 1.0),
        channel_widths: Mapping[str, int] | None = None,
    ) -> None:
        for act in (hidden_activation, output_activation):
            if act not in ("linear", "sigmoid", "tanh"):
                raise ValueError(f"unknown ESP activation {act!r}")
        widths = {**STANDARD_WIDTHS, **(channel_widths or {})}
        self.inputs = tuple(inputs)
        self.n_sensors = sum(spec_width(s, widths) for s in self.inputs)
        self.heads = [_check_head(h) for h in heads]
        self.n_memory = int(n_memory)
        self.memory_cap = float(memory_cap)
        self.n_hidden = int(n_hidden)
        self.hidden_activation = hidden_activation
        self.output_activation = output_activation
        self.hidden_bias = bool(hidden_bias)
        self.head_units = [len(h["choices"]) if "choices" in h else h["size"] for h in self.heads]
        self.head_widths = [1 if "choices" in h else h["size"] for h in self.heads]
        self.n_out = sum(self.head_units) + self.n_memory
        self.n_x = self.n_sensors + self.n_memory
        self.neuron_size = self.n_x + 1 + self.n_out
        self.n_params = self.n_hidden * self.neuron_size + self.n_out * int(self.hidden_bias)
        if not 0.0 < float(motor_response) <= 1.0:
            raise ValueError("ESP motor_response must be in (0, 1]")
        self.motor_response = float(motor_response)
        self.turn_gain = float(turn_gain)
        self.weight_range = (float(weight_range[0]), float(weight_range[1]))
        self.wheels = wheels
        super().__init__()
        self.signals = {h["name"]: w for h, w in zip(self.heads, self.head_widths, strict=True)}
        self._check_wheels()
        if wheels is not None:
            self.drives = {"wheels": 2}
        self.memory = np.zeros((0, self.n_memory))
        self.motor = np.zeros((0, sum(self.head_widths)))

    def _check_wheels(self) -> None:
        names = [h["name"] for h in self.heads]
        if self.wheels == "direct" and sum(self.head_widths) != 2:
            raise ValueError("ESP wheels='direct' needs heads totalling 2 values")
        if self.wheels == "steer_speed":
            if "steer" not in names or "speed" not in names:
                raise ValueError("ESP wheels='steer_speed' needs choice heads 'steer' and 'speed'")
            for n in ("steer", "speed"):
                if "choices" not in self.heads[names.index(n)]:
                    raise ValueError(f"ESP head {n!r} must be a choice head for 'steer_speed'")
        elif self.wheels not in (None, "direct"):
            raise ValueError(f"unknown ESP wheels mapping {self.wheels!r}")

    # ------------------------------------------------------------------ genes
    def esp_segments(self) -> list[int]:
        """Chromosome lengths, one per ESP sub-population, in parameter order."""
        return [self.neuron_size] * self.n_hidden + ([self.n_out] if self.hidden_bias else [])

    def gene_spec(self) -> list[GeneBlock]:
        """One block per chromosome (``h<i>``, then ``bias``), all in ``weight_range``."""
        lo, hi = self.weight_range
        out = [GeneBlock(f"h{i}", self.neuron_size, lo, hi) for i in range(self.n_hidden)]
        if self.hidden_bias:
            out.append(GeneBlock("bias", self.n_out, lo, hi))
        return out

    def _weights(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        b = self.params.shape[0]
        hid = self.params[:, : self.n_hidden * self.neuron_size].reshape(
            b, self.n_hidden, self.neuron_size
        )
        w_in = hid[:, :, : self.n_x + 1]  # (B, H, n_x + 1): inputs then input bias
        w_out = np.swapaxes(hid[:, :, self.n_x + 1 :], 1, 2)  # (B, n_out, H)
        if self.hidden_bias:
            bias = self.params[:, self.n_hidden * self.neuron_size :]
        else:
            bias = np.zeros((b, self.n_out))
        return w_in, w_out, bias

    # ------------------------------------------------------------------ state
    def allocate(self, batch: int) -> None:
        """Memory outputs and motor states per entry."""
        self.memory = np.zeros((batch, self.n_memory))
        self.motor = np.zeros((batch, sum(self.head_widths)))

    def on_reset(self, mask: np.ndarray, scope: Scope) -> None:
        """Memory and motors start at 0 every episode."""
        self.memory[mask] = 0.0
        self.motor[mask] = 0.0

    def trace(self) -> dict[str, np.ndarray]:
        """Copies of the memory outputs and the motor (head) states."""
        return {"memory": self.memory.copy(), "motor": self.motor.copy()}

    # ------------------------------------------------------------------ step
    def forward(self, x: np.ndarray) -> np.ndarray:
        """Raw output units ``(P, n_out)`` for network inputs ``x (P, n_x)``."""
        w_in, w_out, bias = self._weights()
        z = np.concatenate([x, np.ones((x.shape[0], 1))], axis=1)
        h = _activate((w_in * z[:, None, :]).sum(axis=2), self.hidden_activation)
        return (w_out * h[:, None, :]).sum(axis=2) + bias

    def decode(self, out: np.ndarray) -> np.ndarray:
        """Head values ``(P, Σ widths)`` from raw output units."""
        vals, i = [], 0
        for head, units in zip(self.heads, self.head_units, strict=True):
            block = out[:, i : i + units]
            if "choices" in head:
                choices = np.asarray(head["choices"])
                vals.append(choices[np.argmax(block, axis=1)][:, None])
            else:
                vals.append(_activate(block, self.output_activation))
            i += units
        return np.concatenate(vals, axis=1) if vals else np.zeros((out.shape[0], 0))

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """Forward pass, memory feedback, motor lag, wheel mapping."""
        p = control.shape[0]
        sensors = np.asarray(gather(inputs, self.inputs, p), dtype=float)
        out = self.forward(np.concatenate([sensors, self.memory], axis=1))
        self.memory = np.clip(out[:, out.shape[1] - self.n_memory :], -self.memory_cap,
                              self.memory_cap)
        target = self.decode(out)
        self.motor = self.motor + self.motor_response * (target - self.motor)
        signals, i = {}, 0
        for head, w in zip(self.heads, self.head_widths, strict=True):
            signals[head["name"]] = self.motor[:, i : i + w].copy()
            i += w
        commands = {}
        if self.wheels == "direct":
            commands["wheels"] = self.motor.copy()
        elif self.wheels == "steer_speed":
            commands["wheels"] = self._steer_speed(signals["steer"], signals["speed"])
        return GeneratorOutput(commands, signals)

    def _steer_speed(self, steer: np.ndarray, speed: np.ndarray) -> np.ndarray:
        names = [h["name"] for h in self.heads]
        max_steer = max(abs(c) for c in self.heads[names.index("steer")]["choices"]) or 1.0
        max_speed = max(abs(c) for c in self.heads[names.index("speed")]["choices"]) or 1.0
        v, s = speed / max_speed, steer / max_steer
        g = self.turn_gain
        return np.clip(np.concatenate([v * (1 - g * s), v * (1 + g * s)], axis=1), -1.0, 1.0)
