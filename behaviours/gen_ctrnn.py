"""Continuous-time recurrent neural network (the CTRNN paper §2, eq. 1–2) as a behaviour generator.

``N`` fully interconnected neurons (hidden first, then the motor neurons) plus sensory synapses:

    γ_i(n+1) = γ_i(n) + Δt/τ_i · (−γ_i(n) + Σ_j w_ij A_j(n) + Σ_k w_ik I_k),
    A_j = σ(γ_j − θ_j),  σ(x) = 1/(1 + e^−x),

integrated by forward Euler (seed: Δt = 1, γ(0) = 0). Each control step first advances the
states with the current sensor values, then reads the motor neurons' new activations, scaled
linearly from [0, 1] to ``motor_range``.

Reset semantics (the CTRNN paper: "re-initialized between epochs but *not* between trials"): with
the
default ``reset_on="epoch"`` the states return to their initial values on a ``reset(…,
scope="epoch")`` only; a ``reset(…, scope="episode")`` at a trial start keeps them, except for
entries whose genes were replaced since their last reset (a new individual). The episode runner
calls ``scope="epoch"`` at the start of every epoch (its first trial included) and
``scope="episode"`` at every other trial start. ``reset_on="episode"`` resets at every trial.

Stability: forward Euler of ``dγ/dt = (−γ + u)/τ`` gives ``γ ← (1 − Δt/τ)·γ + (Δt/τ)·u``. For
``Δt/τ ≤ 1`` that is a convex combination of the old state and the input — no overshoot, no
sign flipping; for ``1 < Δt/τ < 2`` it oscillates, for ``≥ 2`` it diverges. The seed's
T-maze quotes τ ∈ [0, 50], where τ < Δt would break this, so the time constants actually used
are ``max(τ, Δt)``: a neuron can at most be fully reactive (γ = u each step), never unstable.
The default τ range is [1, 70] (the CTRNN paper §2); pass ``tau_range=(1, 50)`` for the T-maze.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Literal

import numpy as np

from evosub.behaviours.activation import as_batch_params, sigmoid
from evosub.behaviours.channels import RESOURCES, STANDARD_WIDTHS, gather, spec_width
from evosub.behaviours.generators import Generator, GeneratorOutput, Scope
from evosub.behaviours.genes import GeneBlock, check_reset_on, reset_entries


class CTRNNGenerator(Generator):
    """A batched CTRNN with per-entry neuron states.

    Args:
        inputs: Channel specs of the sensory receptors, concatenated (the CTRNN paper §3:
            ``["light[6:8]", "camera", "floor"]``; T-maze: ``["ir", "floor"]`` with pairs).
        input_groups: Optional receptor definition: each receptor is the mean of these column
            indices of the concatenated inputs (T-maze: the 8 IR "paired two by two").
        n_hidden: Hidden neurons (seed: 4).
        drives: The resource the motor neurons command (``"wheels"``).
        shared_motor: One motor neuron driving every component (the CTRNN paper §3's robot on a
            line); else one motor neuron per component (T-maze: 2).
        motor_range: Linear image of the motor activation's [0, 1] (seed: [−10, 10] speed
            units for the line robot; commands are clipped to the resource range afterwards,
            so use the body's speed scale to map them to wheel fractions).
        dt: Euler step Δt (seed: 1).
        tau_range, theta_range, weight_range: Decoded ranges of τ, θ and w (the CTRNN paper §2).
        bits: Bits per parameter (seed: 5, linear in range); ``None`` = experiment default.
        reset_on: ``"epoch"`` (the CTRNN paper) or ``"episode"``; see the module docstring.
        initial_state: Initial γ of every neuron (default all 0, as in the seed).
        channel_widths: Widths of non-standard input channels (e.g. ``camera``).

    Genes per neuron, neuron by neuron (the CTRNN paper fig. 3): ``τ, θ, w_i1 … w_iN`` (from the
    neurons), ``w_i(N+1) … w_i(N+S)`` (from the receptors) — 13 per neuron for 5 neurons and
    6 receptors, 325 bits at 5 bits each.
    """

    def __init__(
        self,
        *,
        inputs: Sequence[str] = ("ir",),
        input_groups: Sequence[Sequence[int]] | None = None,
        n_hidden: int = 4,
        drives: str = "wheels",
        shared_motor: bool = False,
        motor_range: Sequence[float] = (-1.0, 1.0),
        dt: float = 1.0,
        tau_range: Sequence[float] = (1.0, 70.0),
        theta_range: Sequence[float] = (-1.0, 1.0),
        weight_range: Sequence[float] = (-5.0, 5.0),
        bits: int | None = 5,
        reset_on: Literal["episode", "epoch"] = "epoch",
        initial_state: Sequence[float] | None = None,
        channel_widths: Mapping[str, int] | None = None,
    ) -> None:
        widths = {**STANDARD_WIDTHS, **(channel_widths or {})}
        self.inputs = tuple(inputs)
        n_cols = sum(spec_width(s, widths) for s in self.inputs)
        self.input_groups = None if input_groups is None else [list(g) for g in input_groups]
        if self.input_groups is not None:
            for g in self.input_groups:
                if not g or any(not 0 <= i < n_cols for i in g):
                    raise ValueError(f"CTRNN input group {g} is empty or outside 0..{n_cols - 1}")
        self.n_sensors = n_cols if self.input_groups is None else len(self.input_groups)
        self.resource = drives
        width = RESOURCES[drives].width
        self.n_hidden = int(n_hidden)
        self.n_motor = 1 if shared_motor else width
        self.shared_motor = bool(shared_motor)
        self.n_neurons = self.n_hidden + self.n_motor
        self.per_neuron = 2 + self.n_neurons + self.n_sensors
        self.n_params = self.n_neurons * self.per_neuron
        if float(dt) <= 0:
            raise ValueError("CTRNN dt must be > 0")
        self.dt = float(dt)
        self.motor_range = (float(motor_range[0]), float(motor_range[1]))
        self.ranges = {
            "tau": tuple(map(float, tau_range)),
            "theta": tuple(map(float, theta_range)),
            "w": tuple(map(float, weight_range)),
        }
        self.bits = bits
        self.reset_on = check_reset_on(reset_on, "CTRNNGenerator")
        super().__init__()
        self.drives = {drives: width}
        n = self.n_neurons
        init = np.zeros(n) if initial_state is None else np.asarray(initial_state, dtype=float)
        if init.shape != (n,):
            raise ValueError(f"CTRNN initial_state must have {n} values, got {init.shape}")
        self._init = init[None, :]
        self.state = np.zeros((0, n))
        self.activation = np.zeros((0, n))
        self._fresh = np.zeros(0, dtype=bool)
        self._unpack()

    # ------------------------------------------------------------------ genes
    def gene_spec(self) -> list[GeneBlock]:
        """Per neuron: ``n<i>.tau``, ``n<i>.theta``, ``n<i>.w`` (neurons, then receptors)."""
        out = []
        for i in range(self.n_neurons):
            for key, count in (("tau", 1), ("theta", 1), ("w", self.n_neurons + self.n_sensors)):
                lo, hi = self.ranges[key]
                out.append(GeneBlock(f"n{i}.{key}", count, lo, hi, self.bits))
        return out

    def set_params(self, params: np.ndarray) -> None:
        """Install decoded genes; entries get a fresh state at their next reset."""
        super().set_params(params)
        self._unpack()
        self._fresh[:] = True

    def _unpack(self) -> None:
        p = self.params.reshape(self.params.shape[0], self.n_neurons, self.per_neuron)
        self.tau = np.maximum(p[:, :, 0], self.dt)  # Δt/τ ≤ 1: see the module docstring
        self.theta = p[:, :, 1]
        self.w = p[:, :, 2 : 2 + self.n_neurons]
        self.w_in = p[:, :, 2 + self.n_neurons :]

    # ------------------------------------------------------------------ state
    def set_initial_state(self, values: np.ndarray | float, neuron: int | None = None) -> None:
        """Set the state every later reset starts from.

        Args:
            values: ``(N,)`` or ``(P, N)`` initial states; with ``neuron`` given, ``()`` or
                ``(P,)`` values for that neuron only (the others keep theirs) — the CTRNN paper
                §4.1 analysis sweeps H2's initial state from −2.5 to 2.5 this way.
            neuron: Index of the neuron (hidden neurons first, then the motors).
        """
        v = np.asarray(values, dtype=float)
        if neuron is None:
            self._init = as_batch_params(v, self.n_neurons, "CTRNN initial state").copy()
            return
        if not 0 <= neuron < self.n_neurons:
            raise ValueError(f"no neuron {neuron}; the CTRNN has {self.n_neurons}")
        rows = max(v.size, self._init.shape[0])
        init = np.broadcast_to(self._init, (rows, self.n_neurons)).copy()
        init[:, neuron] = v.reshape(-1) if v.size > 1 else float(v)
        self._init = init

    def allocate(self, batch: int) -> None:
        """Per-entry neuron states and activations."""
        self.state = np.zeros((batch, self.n_neurons))
        self.activation = np.zeros((batch, self.n_neurons))
        self._fresh = np.ones(batch, dtype=bool)

    def on_reset(self, mask: np.ndarray, scope: Scope) -> None:
        """Initial state on an epoch reset (every trial with ``reset_on="episode"``)."""
        if self._init.shape[0] not in (1, self.batch_size):
            raise ValueError(
                f"CTRNN initial state for {self._init.shape[0]} entries, batch {self.batch_size}"
            )
        m = reset_entries(mask, scope, self.reset_on, self._fresh)
        init = np.broadcast_to(self._init, self.state.shape)
        self.state[m] = init[m]
        self.activation[m] = sigmoid(self.state[m] - self._theta_rows(m))
        self._fresh[mask] = False

    def _theta_rows(self, m: np.ndarray) -> np.ndarray:
        return np.broadcast_to(self.theta, self.state.shape)[m]

    def trace(self) -> dict[str, np.ndarray]:
        """Copies of the neuron states γ and activations A, ``(P, N)`` each (the CTRNN paper fig.
        12)."""
        return {"state": self.state.copy(), "activation": self.activation.copy()}

    # ------------------------------------------------------------------ step
    def receptors(self, inputs: Mapping[str, np.ndarray], batch: int) -> np.ndarray:
        """The ``(P, S)`` sensory receptor activations ``I_k``."""
        x = np.asarray(gather(inputs, self.inputs, batch), dtype=float)
        if self.input_groups is None:
            return x
        return np.stack([x[:, g].mean(axis=1) for g in self.input_groups], axis=1)

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """One Euler step for the batch, then the motor commands."""
        p = control.shape[0]
        x = self.receptors(inputs, p)
        a = sigmoid(self.state - self.theta)
        net = (self.w * a[:, None, :]).sum(axis=2) + (self.w_in * x[:, None, :]).sum(axis=2)
        self.state = self.state + (self.dt / self.tau) * (net - self.state)
        self.activation = sigmoid(self.state - self.theta)
        lo, hi = self.motor_range
        motors = lo + (hi - lo) * self.activation[:, self.n_hidden :]
        width = self.drives[self.resource]
        cmd = np.repeat(motors, width, axis=1) if self.shared_motor else motors
        return GeneratorOutput({self.resource: cmd})
