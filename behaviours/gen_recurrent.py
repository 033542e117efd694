"""The evolution-and-learning chapter §1.4's perceptron with recurrent outputs, in Table 1.1's three
synapse conditions.

"The controllers of the two robots were simple perceptrons with two sigmoid units and recurrent
connections at the output layer. The activation of each output unit was used to update the
speed value of the corresponding wheel every 100ms." Each output unit receives a synapse from
every input (the predator: 5 visual units and 8 IR; the prey: 8 IR), from a bias unit (always
1) and from both output units' previous activations; ``y = σ(Σ s·w·x)``, wheels ``2y − 1``
(as §1.3's ±0.5 of the maximum speed; the prey's doubled speed is its robot model's, not the
network's).

Every synapse has 5 bits (Table 1.1), the first its sign (1 excitatory, 0 inhibitory):

* ``synapses: genetic`` (condition 1) — 4 bits of strength in [0, 1], fixed for life;
* ``synapses: noise`` (condition 2, adaptive noise) — 2 bits of strength in [0, 1] and 2 of
  noise level {0, ±0.337, ±0.667, ±1.0}: at every activation the synapse uses
  ``clip(w + U(−n, n), 0, 1)``, a fresh draw per synapse and entry;
* ``synapses: hebb`` (condition 3, directional change) — 2 bits of Hebb rule (plain,
  postsynaptic, presynaptic, covariance) and 2 of learning rate {0, 0.337, 0.667, 1.0};
  strengths start random in [0, 0.1] at every tournament and change after every step by the
  Floreano–Urzelai rules "exactly as described above in section 1.3".

All three are :class:`~evosub.behaviours.gen_plastic.PlasticGenerator` — §1.3's network — with
no hidden neuron, driving synapses only and recurrent outputs: the decoding of Table 1.1, the
noise draws, the Hebb rules and their batch-invariant random starts are written once, there.
This class adds what §1.4's network has and §1.3's has not — the bias unit (one more
presynaptic unit, 5 bits like every synapse; the chapter does not mention one, the agreed
interface asks for it, and without it a network whose inputs are all 0 — the prey in open
floor — can only sit still or keep its last speed) — and ``invert``, for the camera.

Why ``invert``: the camera reads brightness, white walls 1 and the black prey 0, so what a
visual unit "sees" is a dip. The chapter's account of condition 3 needs visual units that are
*active* on the prey: "synapses from active sensors will be increased causing an acceleration
in the right direction" — with brightness, every synapse from a unit looking at a wall would
grow instead. ``invert: [camera]`` feeds ``1 − camera``: a unit's activity is the share of its
photoreceptors on the prey. Applied in all three conditions, so they keep one architecture.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Literal

import numpy as np

from evosub.behaviours.channels import STANDARD_WIDTHS, gather, parse_channel, spec_width
from evosub.behaviours.gen_plastic import PlasticGenerator

SYNAPSES = ("genetic", "noise", "hebb")
"""Table 1.1's conditions 1, 2 and 3."""


class RecurrentPerceptron(PlasticGenerator):
    """Two sigmoid output units with recurrent output connections and a bias, batched.

    Args:
        inputs: Channel specs of the inputs, each in [0, 1] (the predator: ``[camera, ir]``;
            the prey: ``[ir]``).
        synapses: ``"genetic"``, ``"noise"`` or ``"hebb"`` (Table 1.1; module docstring).
        bias: A bias unit (always 1) feeding both outputs through a synapse of its own.
        invert: Channel names read as ``1 − value`` (``[camera]``: active on the dark prey).
        rates: Learning rates indexed by the 2-bit rate gene (§1.4: 0, 0.337, 0.667, 1.0).
        noise_levels: Noise half-widths indexed by the 2-bit noise gene.
        initial_weights: Range of the random strengths at reset (hebb).
        reset_on: When strengths and previous outputs re-initialise (default every episode:
            a tournament).
        channel_widths: Widths of non-standard input channels (``{camera: 5}``).

    Synapses are numbered output by output (left wheel's first), each output's presynaptic
    units in the order inputs, bias, previous left output, previous right output; each
    synapse's 5 bits are together on the genome, sign first (``s<k>.sign``, ``s<k>.strength``
    …), as on the chapter's chromosome (fig. 1.12).
    """

    def __init__(
        self,
        *,
        inputs: Sequence[str] = ("ir",),
        synapses: Literal["genetic", "noise", "hebb"] = "genetic",
        bias: bool = True,
        invert: Sequence[str] = (),
        rates: Sequence[float] = (0.0, 0.337, 0.667, 1.0),
        noise_levels: Sequence[float] = (0.0, 0.337, 0.667, 1.0),
        initial_weights: Sequence[float] = (0.0, 0.1),
        reset_on: Literal["episode", "epoch"] = "episode",
        channel_widths: Mapping[str, int] | None = None,
    ) -> None:
        if synapses not in SYNAPSES:
            raise ValueError(f"synapses must be one of {', '.join(SYNAPSES)}, got {synapses!r}")
        widths = {**STANDARD_WIDTHS, **(channel_widths or {})}
        names = [parse_channel(s)[0] for s in inputs]
        unknown = sorted(set(invert) - set(names))
        if unknown:
            raise ValueError(f"invert names channel(s) {', '.join(unknown)} that are not inputs "
                             f"(inputs: {', '.join(inputs)})")
        self.bias = bool(bias)
        self.invert = tuple(invert)
        self._flip = np.concatenate(
            [np.full(spec_width(s, widths), n in self.invert) for s, n in zip(inputs, names)]
            or [np.zeros(0, dtype=bool)]
        )
        super().__init__(
            inputs=inputs,
            n_hidden=0,
            synapse=synapses,
            two_component=False,
            recurrent_outputs=True,
            rates=rates,
            noise_levels=noise_levels,
            initial_weights=initial_weights,
            reset_on=reset_on,
            gene_order="synapse",
            channel_widths=channel_widths,
        )

    def _input_width(self, widths: Mapping[str, int]) -> int:
        """The channels' units, and the bias unit."""
        return super()._input_width(widths) + int(self.bias)

    def _input_matrix(self, inputs: Mapping[str, np.ndarray], p: int) -> np.ndarray:
        """The channels (``invert``-ed ones as ``1 − x``), then the bias's constant 1."""
        x = np.asarray(gather(inputs, self.inputs, p), dtype=float)
        x = np.where(self._flip, 1.0 - x, x)
        if self.bias:
            x = np.concatenate([x, np.ones((p, 1))], axis=1)
        return x
