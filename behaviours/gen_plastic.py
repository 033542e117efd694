"""Plastic, noisy and genetically fixed synapses: the evolution-and-learning chapter §1.3 and Table
1.1 as a generator.

Architecture (the evolution-and-learning chapter §1.3, fig. 1.7): ``n_hidden`` hidden neurons
(seed: 1) and two motor
neurons; every neuron receives a synapse from every input, and from every hidden neuron (a
hidden neuron sees the hidden layer's previous output, a motor neuron its current one) — 3 × 9
= 27 synapses for 8 IR. ``recurrent_outputs`` adds synapses from the previous motor outputs to
the motor neurons (the evolution-and-learning chapter §1.4's perceptrons, ``n_hidden=0``).

Activation. Every synapse has a sign ``s`` (excitatory +1 / inhibitory −1) and a strength
``w ∈ [0, 1]``. With ``two_component=True`` (the evolution-and-learning chapter §1.3) a synapse
is *driving* or
*modulatory*; per neuron ``D = Σ_driving s·w·x`` and ``M = Σ_modulatory s·w·x`` combine as

    y = σ(A),  A = ½ · D · (1 + exp(2·D·M))

— the Phillips–Kay form of the two-component activation the seed cites ([41]: Phillips, Kay
& Smyth 1995), implemented from the seed's description rather than the original paper: ``A``
has the sign of ``D``, so driving inputs alone decide the direction of rotation, and ``M`` only
scales ``|A|`` (enhances speed when it agrees with ``D``, halves it at most when it opposes),
never flipping it; with no modulatory input ``A = D``. Without two components ``y = σ(D)``.
Motor outputs ``y ∈ [0, 1]`` become wheel commands ``2y − 1`` (the seed's ±0.5 of max speed).

Synapse conditions (``synapse``):

* ``"hebb"`` (§1.3; Table 1.1 condition 3): genes rule (2 bits) and rate (2 bits → ``rates``,
  §1.3: {0, 0.3, 0.7, 1.0}; §1.4: {0, 0.337, 0.667, 1.0}); strengths drawn uniformly in
  ``initial_weights`` ([0, 0.1]) at every reset from the entry's own random stream, then after
  each step ``w ← clip(w + η Δw, 0, 1)`` with x the presynaptic and y the postsynaptic
  activity of that step and Floreano and Urzelai's Hebbian rules, which the
  evolution-and-learning chapter uses:
  plain ``(1−w)xy``; postsynaptic ``w(−1+x)y + (1−w)xy``; presynaptic ``wx(−1+y) + (1−w)xy``;
  covariance ``(1−w)F`` if ``F > 0`` else ``wF``, ``F = tanh(4(1−|x−y|) − 2)``.
* ``"genetic"`` (condition 1): strength from 4 bits in [0, 1]; nothing changes during life.
* ``"noise"`` (condition 2): strength from 2 bits in [0, 1] and a noise level (2 bits →
  ``noise_levels``, {0, ±0.337, ±0.667, ±1.0}); at every activation each synapse uses
  ``clip(w + U(−n, n), 0, 1)`` with fresh per-entry, per-synapse noise.

Genes, synapse by synapse (postsynaptic neuron order: hidden, then motors; presynaptic order:
inputs, hidden, previous motors): ``[mode,] sign, rule, rate`` / ``[mode,] sign, strength`` /
``[mode,] sign, strength, noise`` — mode 0 = driving, 1 = modulatory; sign 1 = excitatory,
0 = inhibitory. ``gene_order="field"`` groups all synapses' modes, then all signs, and so on.
Reset: strengths (hebb) and previous outputs re-initialise per episode (``reset_on``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Literal

import numpy as np

from evosub.behaviours.activation import sigmoid
from evosub.behaviours.channels import STANDARD_WIDTHS, gather, spec_width
from evosub.behaviours.generators import Generator, GeneratorOutput, Scope
from evosub.behaviours.genes import GeneBlock, as_index, check_reset_on, reset_entries

HEBB_RULES = ("plain", "postsynaptic", "presynaptic", "covariance")


def hebb_delta(rule: np.ndarray, w: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Δw of the four Floreano–Urzelai rules, elementwise; ``rule`` indexes :data:`HEBB_RULES`."""
    plain = (1.0 - w) * x * y
    post = w * (-1.0 + x) * y + plain
    pre = w * x * (-1.0 + y) + plain
    f = np.tanh(4.0 * (1.0 - np.abs(x - y)) - 2.0)
    cov = np.where(f > 0, (1.0 - w) * f, w * f)
    return np.choose(rule, [plain, post, pre, cov])


class PlasticGenerator(Generator):
    """The evolution-and-learning chapter's three-neuron plastic network (and its Table 1.1
    variants), batched.

    Args:
        inputs: Channel specs of the inputs (seed: ``["ir"]``), each in [0, 1].
        n_hidden: Hidden neurons (the evolution-and-learning chapter §1.3: 1; §1.4: 0).
        synapse: ``"hebb"``, ``"genetic"`` or ``"noise"`` (see the module docstring).
        two_component: Driving/modulatory synapses (§1.3) or driving only (§1.4).
        recurrent_outputs: Previous motor outputs feed the motor neurons (§1.4).
        rates: Learning rates indexed by the 2-bit rate gene.
        noise_levels: Noise half-widths indexed by the 2-bit noise gene.
        initial_weights: Range of the random strengths at reset (hebb).
        gain: Slope of every neuron's sigmoid, ``y = σ(gain · A)`` (default 1). With strengths
            in [0, 1] and one hidden neuron, a motor neuron's input in open space is at most 1,
            so at gain 1 a wheel never turns faster than 0.46 of full speed; the chapter's robot
            ran its corridor at the Khepera's speed (see ``docs/results/README.md``, R3).
        reset_on: When strengths and previous outputs re-initialise (default every episode).
        gene_order: ``"synapse"`` (each synapse's genes together, as on the evolution-and-learning
        chapter's
            chromosome) or ``"field"``.
        channel_widths: Widths of non-standard input channels.
    """

    def __init__(
        self,
        *,
        inputs: Sequence[str] = ("ir",),
        n_hidden: int = 1,
        synapse: Literal["hebb", "genetic", "noise"] = "hebb",
        two_component: bool = True,
        recurrent_outputs: bool = False,
        rates: Sequence[float] = (0.0, 0.3, 0.7, 1.0),
        noise_levels: Sequence[float] = (0.0, 0.337, 0.667, 1.0),
        initial_weights: Sequence[float] = (0.0, 0.1),
        gain: float = 1.0,
        reset_on: Literal["episode", "epoch"] = "episode",
        gene_order: Literal["synapse", "field"] = "synapse",
        channel_widths: Mapping[str, int] | None = None,
    ) -> None:
        if synapse not in ("hebb", "genetic", "noise"):
            raise ValueError(f"unknown synapse condition {synapse!r}")
        if gene_order not in ("synapse", "field"):
            raise ValueError(f"gene_order must be 'synapse' or 'field', got {gene_order!r}")
        if len(rates) != 4 or len(noise_levels) != 4:
            raise ValueError("rates and noise_levels need 4 values (2-bit genes)")
        widths = {**STANDARD_WIDTHS, **(channel_widths or {})}
        self.inputs = tuple(inputs)
        self.n_in = self._input_width(widths)
        self.n_hidden = int(n_hidden)
        self.synapse = synapse
        self.two_component = bool(two_component)
        self.recurrent_outputs = bool(recurrent_outputs)
        self.rates = np.asarray(rates, dtype=float)
        self.noise_levels = np.asarray(noise_levels, dtype=float)
        self.initial_weights = (float(initial_weights[0]), float(initial_weights[1]))
        if not gain > 0:
            raise ValueError(f"gain must be > 0, got {gain}")
        self.gain = float(gain)
        self.reset_on = check_reset_on(reset_on, "PlasticGenerator")
        self.gene_order = gene_order
        self.n_post = self.n_hidden + 2
        self.n_pre = self.n_in + self.n_hidden + 2 * int(self.recurrent_outputs)
        # Counted before the synapse matrix is allocated, so that Generator.__init__ refuses a
        # network too large (n_hidden: 10**7) before it takes memory: every post-synaptic
        # neuron reads every pre-synaptic unit, except the hidden ones the motor outputs.
        motor_inputs = self.n_pre - self.n_in - self.n_hidden
        self.n_syn = self.n_post * self.n_pre - self.n_hidden * motor_inputs
        self.fields = self._fields()
        self.n_params = self.n_syn * len(self.fields)
        self.stochastic = synapse in ("hebb", "noise")
        super().__init__()
        present = np.ones((self.n_post, self.n_pre), dtype=bool)
        present[: self.n_hidden, self.n_in + self.n_hidden :] = False  # hidden: no motor inputs
        self.present = present
        self._dense = bool(present.all())
        self.drives = {"wheels": 2}
        self._decode()
        self.weights = np.zeros((0, self.n_syn))
        self.effective = np.zeros((0, self.n_syn))
        self.outputs = np.zeros((0, self.n_post))
        self._fresh = np.zeros(0, dtype=bool)

    # ------------------------------------------------------------------ inputs
    def _input_width(self, widths: Mapping[str, int]) -> int:
        """Presynaptic units fed by the world (a subclass may add its own, e.g. a bias)."""
        return sum(spec_width(s, widths) for s in self.inputs)

    def _input_matrix(self, inputs: Mapping[str, np.ndarray], p: int) -> np.ndarray:
        """``(P, n_in)`` the activity of those units this step."""
        return np.asarray(gather(inputs, self.inputs, p), dtype=float)

    # ------------------------------------------------------------------ genes
    def _fields(self) -> list[GeneBlock]:
        f = [GeneBlock("mode", 1, 0, 1, 1, True)] if self.two_component else []
        f.append(GeneBlock("sign", 1, 0, 1, 1, True))
        if self.synapse == "hebb":
            f += [GeneBlock("rule", 1, 0, 3, 2, True), GeneBlock("rate", 1, 0, 3, 2, True)]
        elif self.synapse == "genetic":
            f.append(GeneBlock("strength", 1, 0.0, 1.0, 4))
        else:
            f += [GeneBlock("strength", 1, 0.0, 1.0, 2), GeneBlock("noise", 1, 0, 3, 2, True)]
        return f

    def gene_spec(self) -> list[GeneBlock]:
        """``s<k>.<field>`` per synapse (``"synapse"`` order) or ``<field>`` × n_syn."""
        if self.gene_order == "field":
            return [GeneBlock(f.name, self.n_syn, f.low, f.high, f.bits, f.integer)
                    for f in self.fields]
        return [
            GeneBlock(f"s{k:02d}.{f.name}", 1, f.low, f.high, f.bits, f.integer)
            for k in range(self.n_syn)
            for f in self.fields
        ]

    def set_params(self, params: np.ndarray) -> None:
        """Install decoded genes; entries are re-born at their next reset."""
        super().set_params(params)
        self._decode()
        self._fresh[:] = True

    def _decode(self) -> None:
        b, nf = self.params.shape[0], len(self.fields)
        if self.gene_order == "field":
            g = self.params.reshape(b, nf, self.n_syn)
        else:
            g = np.swapaxes(self.params.reshape(b, self.n_syn, nf), 1, 2)
        col = {f.name: g[:, i, :] for i, f in enumerate(self.fields)}
        self.modulatory = (
            as_index(col["mode"], 0, 1).astype(bool) if self.two_component
            else np.zeros((b, self.n_syn), dtype=bool)
        )
        self.sign = np.where(as_index(col["sign"], 0, 1) == 1, 1.0, -1.0)
        if self.synapse == "hebb":
            self.rule = as_index(col["rule"], 0, 3)
            self.rate = self.rates[as_index(col["rate"], 0, 3)]
        else:
            self.strength = np.clip(col["strength"], 0.0, 1.0)
        if self.synapse == "noise":
            self.noise = self.noise_levels[as_index(col["noise"], 0, 3)]

    # ------------------------------------------------------------------ state
    def allocate(self, batch: int) -> None:
        """Strengths, effective strengths and previous outputs per entry."""
        self.weights = np.zeros((batch, self.n_syn))
        self.effective = np.zeros((batch, self.n_syn))
        self.outputs = np.zeros((batch, self.n_post))
        self._fresh = np.ones(batch, dtype=bool)

    def on_reset(self, mask: np.ndarray, scope: Scope) -> None:
        """Birth: fresh random strengths (hebb) or the genetic ones; outputs at rest."""
        m = reset_entries(mask, scope, self.reset_on, self._fresh)
        self._fresh[mask] = False
        if self.synapse == "hebb":
            # Draw without advancing the other entries' streams: an entry's numbers depend
            # only on its own key and its own steps (batch invariance).
            saved = self.random.counter.copy()
            u = self.random.uniform(self.n_syn)
            self.random.counter[~mask] = saved[~mask]
            lo, hi = self.initial_weights
            self.weights[m] = (lo + (hi - lo) * u)[m]
        else:
            self.weights[m] = np.broadcast_to(self.strength, self.weights.shape)[m]
        self.effective[m] = self.weights[m]
        self.outputs[m] = 0.5  # σ(0): a neuron at rest, wheels still

    def trace(self) -> dict[str, np.ndarray]:
        """Strengths ``w ∈ [0, 1]`` used in the last step ``(P, n_syn)``; outputs ``(P, post)``.

        Unsigned, as the evolution-and-learning chapter fig. 1.9 plots them: the sign is a gene
        (``self.sign``) and never
        changes, so per-step columns of it would say nothing.
        """
        return {"weights": self.effective.copy(), "outputs": self.outputs.copy()}

    # ------------------------------------------------------------------ step
    def _activate(self, d: np.ndarray, m: np.ndarray) -> np.ndarray:
        if not self.two_component:
            return sigmoid(self.gain * d)
        return sigmoid(self.gain * 0.5 * d * (1.0 + np.exp(np.minimum(2.0 * d * m, 50.0))))

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """Propagate hidden then motors, then let the synapses change.

        A network whose every (post, pre) pair has a synapse (``_dense``: no hidden layer)
        lays its synapses out as a reshape, not a masked scatter, and one without modulatory
        synapses skips their all-zero sums: the same numbers in the same order, less work per
        step (the co-evolution runs step this every 100 ms for thousands of meetings).
        """
        p = control.shape[0]
        x_in = self._input_matrix(inputs, p)
        w = self.weights
        if self.synapse != "hebb":
            w = np.broadcast_to(self.strength, (p, self.n_syn))
        if self.synapse == "noise":
            u = self.random.uniform(self.n_syn)
            w = np.clip(w + self.noise * (2.0 * u - 1.0), 0.0, 1.0)
        self.effective = np.broadcast_to(w, (p, self.n_syn)).copy()
        sw = self._layout(self.sign * self.effective, p)
        mod = None
        if self.two_component:
            mod = self._layout(np.broadcast_to(self.modulatory, (p, self.n_syn)), p)
        prev_m = self.outputs[:, self.n_hidden :]
        tail = [prev_m] if self.recurrent_outputs else []
        if self.n_hidden:
            pre_h = np.concatenate([x_in, self.outputs[:, : self.n_hidden], *tail], axis=1)
            h = self._neurons(sw[:, : self.n_hidden],
                              None if mod is None else mod[:, : self.n_hidden], pre_h)
            pre_m = np.concatenate([x_in, h, *tail], axis=1)
        else:
            h = np.empty((p, 0))
            pre_m = pre_h = np.concatenate([x_in, *tail], axis=1)
        motors = self._neurons(sw[:, self.n_hidden :],
                               None if mod is None else mod[:, self.n_hidden :], pre_m)
        self.outputs = np.concatenate([h, motors], axis=1)
        if self.synapse == "hebb":
            pre = np.concatenate(
                [np.broadcast_to(pre_h[:, None, :], (p, self.n_hidden, self.n_pre)),
                 np.broadcast_to(pre_m[:, None, :], (p, 2, self.n_pre))], axis=1
            )
            post = np.broadcast_to(self.outputs[:, :, None], (p, self.n_post, self.n_pre))
            pre, post = self._synapses(pre, p), self._synapses(post, p)
            dw = hebb_delta(np.broadcast_to(self.rule, (p, self.n_syn)), self.weights, pre, post)
            self.weights = np.clip(self.weights + self.rate * dw, 0.0, 1.0)
        return GeneratorOutput({"wheels": 2.0 * motors - 1.0})

    def _layout(self, per_synapse: np.ndarray, p: int) -> np.ndarray:
        """``(P, n_syn)`` -> ``(P, n_post, n_pre)``, absent pairs 0 (False)."""
        if self._dense:
            return per_synapse.reshape(p, self.n_post, self.n_pre)
        out = np.zeros((p, self.n_post, self.n_pre), dtype=per_synapse.dtype)
        out[:, self.present] = per_synapse
        return out

    def _synapses(self, per_pair: np.ndarray, p: int) -> np.ndarray:
        """``(P, n_post, n_pre)`` -> ``(P, n_syn)``: the pairs that have a synapse."""
        if self._dense:
            return per_pair.reshape(p, self.n_syn)
        return per_pair[:, self.present]

    def _neurons(self, sw: np.ndarray, mod: np.ndarray | None, pre: np.ndarray) -> np.ndarray:
        contrib = sw * pre[:, None, :]
        if mod is None:  # driving synapses only: the modulatory sum is 0 and never read
            d = contrib.sum(axis=2)
            return self._activate(d, np.zeros_like(d))
        d = np.where(mod, 0.0, contrib).sum(axis=2)
        m = np.where(mod, contrib, 0.0).sum(axis=2)
        return self._activate(d, m)
