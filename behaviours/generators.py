"""Behaviour generators: what a module does once it has control.

A generator is batched and holds its state per batch entry. The interface is deliberately
the smallest one that the flat controllers of the seeds also fit:

* ESP network / perceptron: ``n_params`` genes, ``set_params``, stateless ``__call__``.
* CTRNN: neuron states ``(P, N)`` reset per ``"epoch"`` but kept across the trials of an
  epoch (the CTRNN paper) — ``reset(mask, rng, scope)`` lets it tell the two apart.
* Plastic Hebbian network: per-entry weights ``(P, post, pre)`` re-initialised from genes at
  ``reset`` and changed during ``__call__``.
* Local learners (avoid, identify): per-entry weights that persist through an episode,
  with ``export_state`` / ``import_state`` for pretrained weights.

``__call__(inputs, control)`` is called for the whole batch every step; ``control`` says
which entries will actually execute the commands, so learners only learn from, and state
machines only advance on, actions that were carried out.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from evosub.behaviours.activation import as_batch_params, sigmoid
from evosub.behaviours.channels import RESOURCES, STANDARD_WIDTHS, gather, spec_width
from evosub.behaviours.config import Configurable
from evosub.behaviours.genes import GeneBlock
from evosub.behaviours.streams import EntryRandom, RngLike
from evosub.errors import check_gene_count

Scope = Literal["episode", "epoch"]
"""Reset granularity: an *epoch* groups several episodes (trials); generators that keep
state across trials (the CTRNN paper's CTRNN) reset it on ``"epoch"`` only."""


@dataclass(slots=True)
class GeneratorOutput:
    """One step of a generator.

    Attributes:
        commands: resource → ``(P, width)``. A driven resource missing here is left at its
            default (wheels stop, gripper hold) for every entry that has control.
        signals: local signal name → ``(P, width)``; published as ``"<module>.<name>"``.
        defer: resource → ``(P,)`` bool, entries where the generator deliberately leaves the
            resource at its default although it has control (a state machine's idle phase
            holding the gripper).
    """

    commands: dict[str, np.ndarray]
    signals: dict[str, np.ndarray] = field(default_factory=dict)
    defer: dict[str, np.ndarray] = field(default_factory=dict)


def as_mask(mask: np.ndarray | int, batch: int) -> np.ndarray:
    """``int`` P → all-True mask of a (new) batch of P; arrays → bool ``(P,)``."""
    if isinstance(mask, int | np.integer):
        return np.ones(int(mask), dtype=bool)
    m = np.asarray(mask, dtype=bool)
    if m.ndim != 1:
        raise ValueError(f"reset mask must be 1-D (P,), got shape {m.shape}")
    return m


class Generator(Configurable):
    """Base class: batched, per-entry state, reset per episode (or epoch).

    Subclasses set ``inputs`` (channel specs read), ``drives`` (resource → width),
    ``signals`` (local name → width), ``n_params`` (before calling ``__init__``, which refuses
    more than :data:`~evosub.errors.MAX_GENES` before anything is allocated) and implement
    ``__call__``; they may
    override ``allocate`` (size per-entry state) and ``on_reset`` (re-initialise entries).
    """

    inputs: tuple[str, ...] = ()
    drives: dict[str, int]
    signals: dict[str, int]
    n_params: int = 0
    stochastic: bool = False
    """True if the generator draws random numbers; it then owns ``self.random``."""
    state_keys: tuple[str, ...] | None = None
    """The arrays :meth:`import_state` takes (a spec's ``pretrained`` keys): any other key is
    refused rather than silently ignored. ``None``: not declared, and :meth:`import_state`
    itself must refuse what it does not take (this base refuses everything)."""

    def __init__(self) -> None:
        # First, before anything is sized by it: a subclass sets n_params from its config and
        # allocates nothing that scales with it before calling this (a CTRNN with n_hidden:
        # 10000 would otherwise ask for gigabytes before any check could speak).
        check_gene_count(self.n_params, type(self).__name__)
        self.drives = {}
        self.signals = {}
        self.batch_size = 0
        self.params = np.zeros((1, self.n_params))
        self.random = EntryRandom()

    def set_params(self, params: np.ndarray) -> None:
        """Set genes ``(P, n_params)`` or shared ``(n_params,)``."""
        self.params = as_batch_params(params, self.n_params, type(self).__name__)

    def gene_spec(self) -> list[GeneBlock]:
        """What the genes mean: blocks in ``set_params`` order, totalling ``n_params``.

        The default is one block without a range of its own, so the experiment's encoding
        and generator range apply to every gene (see :mod:`evosub.behaviours.genes`).
        """
        return [GeneBlock("params", self.n_params)] if self.n_params else []

    def reset(self, mask: np.ndarray | int, rng: RngLike = None, scope: Scope = "episode") -> None:
        """Re-initialise the entries in ``mask``; an ``int`` or a new size starts a new batch.

        Raises:
            ValueError: when the batch size changes but not every entry is reset.
        """
        m = as_mask(mask, self.batch_size)
        if m.shape[0] != self.batch_size:
            if not m.all():
                raise ValueError("a new batch size needs a full reset (all-True mask)")
            self.batch_size = m.shape[0]
            self.random.allocate(self.batch_size)
            self.allocate(self.batch_size)
        if self.params.shape[0] not in (1, self.batch_size):
            raise ValueError(
                f"{type(self).__name__}: parameters for {self.params.shape[0]} entries, "
                f"batch of {self.batch_size}"
            )
        if self.stochastic:
            self.random.seed(m, rng)
        self.on_reset(m, scope)

    def allocate(self, batch: int) -> None:
        """Hook: create per-entry state arrays for a batch of ``batch``."""

    def on_reset(self, mask: np.ndarray, scope: Scope) -> None:
        """Hook: re-initialise per-entry state where ``mask``."""

    @property
    def busy(self) -> np.ndarray:
        """``(P,)`` bool: a sequence is under way that a ``busy`` latch keeps going; none here."""
        return np.zeros(self.batch_size, dtype=bool)

    def idle(self, inputs: Mapping[str, np.ndarray]) -> np.ndarray | None:
        """``(P,)`` bool where these inputs give the generator nothing to do, so its module
        stays inactive whatever its activation network says; ``None`` (the default): never.

        Why a hook and not a gene: an evolved bias could otherwise keep a module active
        where its behaviour is meaningless (avoid backing up in free space scores Φ)."""
        return None

    @property
    def spent(self) -> np.ndarray:
        """``(P,)`` bool: nothing to do with what is in front (a latch may idle the module)."""
        return np.zeros(self.batch_size, dtype=bool)

    def on_activate(self, mask: np.ndarray) -> None:
        """Hook: entries in ``mask`` just gained control."""

    def on_inhibit(self, mask: np.ndarray) -> None:
        """Hook: entries in ``mask`` just lost control."""

    def export_state(self) -> dict[str, np.ndarray]:
        """Learned per-entry arrays worth saving (pretrained weights); none by default."""
        return {}

    def import_state(self, state: Mapping[str, np.ndarray]) -> None:
        """Install saved arrays as the state every reset starts from."""
        if state:
            raise ValueError(f"{type(self).__name__} has no importable state: {sorted(state)}")

    def trace(self) -> dict[str, np.ndarray]:
        """Optional hook: internal state after the last step, for ``evosub replay --trace``.

        Evolved networks are judged by what they do, but understanding *how* needs their
        inside over time (the CTRNN paper fig. 12's neuron activities, the evolution-and-learning
        chapter fig. 1.9's synaptic
        strengths). Return copies of batch-first arrays ``(P, n)`` named by quantity
        (``"activation"``, ``"state"``, ``"weights"``, …); keep the names and widths fixed
        through an episode. ``{}`` (the default) means nothing worth tracing.
        """
        return {}

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """Commands and signals for the whole batch."""
        raise NotImplementedError


class ConstantGenerator(Generator):
    """Emits fixed commands: the simplest scripted behaviour (e.g. straight motion)."""

    def __init__(self, *, commands: Mapping[str, Sequence[float]]) -> None:
        super().__init__()
        self._values = {r: np.asarray(v, dtype=float) for r, v in commands.items()}
        self.drives = {r: v.size for r, v in self._values.items()}

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """Broadcast the constants to the batch."""
        p = control.shape[0]
        return GeneratorOutput({r: np.tile(v, (p, 1)) for r, v in self._values.items()})


class FreezeGenerator(Generator):
    """Drives resources only to keep everyone else off them: each gets its default.

    Recharge uses this: winning the wheels and the gripper while commanding nothing means
    wheels stop and the gripper holds — every motor frozen.
    """

    def __init__(
        self, *, drives: Sequence[str] = ("wheels", "gripper"), inputs: Sequence[str] = ()
    ) -> None:
        super().__init__()
        self.drives = {r: RESOURCES[r].width for r in drives}
        self.inputs = tuple(inputs)

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """No commands: every driven resource falls back to its default."""
        return GeneratorOutput({})


class FunctionGenerator(Generator):
    """Wraps a stateless scripted function ``fn(inputs) -> {resource: (P, w)}``.

    Handy for user instincts; not JSON-serialisable (a function is code, not data).
    """

    def __init__(
        self,
        *,
        fn: Callable[[Mapping[str, np.ndarray]], dict[str, np.ndarray]],
        inputs: Sequence[str],
        drives: Mapping[str, int],
    ) -> None:
        super().__init__()
        self._fn = fn
        self.inputs = tuple(inputs)
        self.drives = dict(drives)

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """Call the function."""
        return GeneratorOutput(dict(self._fn(inputs)))


class PerceptronGenerator(Generator):
    """An evolvable single-layer perceptron from input channels to resources (and signals).

    Output ``k`` is ``f(w_k · [x, y_prev, 1])`` mapped to the resource's range (wheels
    [−1, 1]; gripper and signals [0, 1]). The transfer function ``f``:

    * ``"sigmoid"`` (default): ``low + (high − low) · sigmoid(net)``;
    * ``"linear"``: the bounded (saturating) linear function of the generality paper fig. 5,
      ``clip(net, low, high)`` — the motors' mechanical limits, with no squashing inside them.

    With ``recurrent=True`` the previous outputs feed back as inputs (the evolution-and-learning
    chapter §1.4's
    perceptrons with recurrent outputs). Genes, per batch entry: weights row by row (one row
    per output), each row the inputs, then the recurrent outputs, then the bias — for seed
    002's 8 IR → 2 wheels that is its eq. 2 order, 18 weights. ``weight_range`` (the generality
    paper:
    [−1, 1]) is declared in :meth:`gene_spec`; ``None`` leaves the range to the experiment.
    """

    def __init__(
        self,
        *,
        inputs: Sequence[str] = ("ir",),
        drives: Sequence[str] = ("wheels",),
        signals: Mapping[str, int] | None = None,
        recurrent: bool = False,
        channel_widths: Mapping[str, int] | None = None,
        transfer: Literal["sigmoid", "linear"] = "sigmoid",
        weight_range: Sequence[float] | None = None,
    ) -> None:
        if transfer not in ("sigmoid", "linear"):
            raise ValueError(f"perceptron transfer must be 'sigmoid' or 'linear', got {transfer!r}")
        self.transfer = transfer
        self.weight_range = None if weight_range is None else tuple(map(float, weight_range))
        widths = {**STANDARD_WIDTHS, **(channel_widths or {})}
        self.inputs = tuple(inputs)
        self.n_in = sum(spec_width(s, widths) for s in self.inputs)
        drive_w = {r: RESOURCES[r].width for r in drives}
        sig_w = dict(signals or {})
        self.n_out = sum(drive_w.values()) + sum(sig_w.values())
        self.recurrent = bool(recurrent)
        self.n_params = self.n_out * (self.n_in + self.n_out * int(recurrent) + 1)
        super().__init__()
        self.drives = drive_w
        self.signals = sig_w
        lo, hi = [], []
        for r, w in drive_w.items():
            lo += [RESOURCES[r].low] * w
            hi += [RESOURCES[r].high] * w
        lo += [0.0] * sum(sig_w.values())
        hi += [1.0] * sum(sig_w.values())
        self._lo, self._span = np.array(lo), np.array(hi) - np.array(lo)
        self._y = np.zeros((0, self.n_out))

    def gene_spec(self) -> list[GeneBlock]:
        """One block of weights, in ``weight_range`` if given."""
        if self.weight_range is None:
            return [GeneBlock("weights", self.n_params)]
        lo, hi = self.weight_range
        return [GeneBlock("weights", self.n_params, lo, hi)]

    def allocate(self, batch: int) -> None:
        """Previous outputs for the recurrent connections."""
        self._y = np.zeros((batch, self.n_out))

    def on_reset(self, mask: np.ndarray, scope: Scope) -> None:
        """Forget the previous outputs."""
        self._y[mask] = 0.0

    def trace(self) -> dict[str, np.ndarray]:
        """The outputs of the last step ``(P, n_out)``, resource units (drives, then signals)."""
        return {"outputs": self._y.copy()}

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """One forward pass for the batch."""
        p = control.shape[0]
        x = gather(inputs, self.inputs, p)
        parts = [x, self._y] if self.recurrent else [x]
        z = np.concatenate([*parts, np.ones((p, 1))], axis=1)
        w = self.params.reshape(self.params.shape[0], self.n_out, -1)
        net = (z[:, None, :] * w).sum(axis=2)
        if self.transfer == "linear":
            y = np.clip(net, self._lo, self._lo + self._span)
        else:
            y = self._lo + self._span * sigmoid(net)
        self._y = y
        out: dict[str, Any] = {"commands": {}, "signals": {}}
        i = 0
        for r, n in self.drives.items():
            out["commands"][r] = y[:, i : i + n]
            i += n
        for s, n in self.signals.items():
            out["signals"][s] = y[:, i : i + n]
            i += n
        return GeneratorOutput(out["commands"], out["signals"])
