"""``Module`` = activation network + behaviour generator (the evolution-and-learning chapter fig.
1.15).

The step protocol is split in two phases because arbitration sits between them:

1. ``compute_activation(inputs, extra_net=None) -> (P,)`` — every module says how much it
   wants control (calls the ``activation`` hook; ``extra_net`` carries weighted-link input
   in the recurrent variant).
2. ``act(inputs, won) -> ModuleOutput`` — after arbitration the controller tells the module
   which resources it won per entry; the module fires ``on_activate`` / ``on_inhibit`` for
   entries that just gained / lost control, then calls ``generate`` for the whole batch.

``step(inputs)`` runs both phases for a module on its own (it controls its resources
wherever it is active). Subclasses override hooks only: ``activation``, ``generate``,
``on_activate``, ``on_inhibit``, ``on_reset``. Non-finite activations, commands and signals
are replaced (0 / the resource default) and counted per entry in ``nonfinite``.

The seven stock modules are not subclasses but *presets* of this class
(:mod:`evosub.behaviours.presets`): a generator, activation inputs, a :class:`Latch` and
defaults. A module built by a preset remembers it in ``made_by`` (how it is saved).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from evosub.behaviours.activation import ACTIVE_THRESHOLD, ActivationNetwork, logit, sigmoid
from evosub.behaviours.channels import RESOURCES, STANDARD_WIDTHS, gather, parse_channel, spec_width
from evosub.behaviours.config import Configurable
from evosub.behaviours.generators import Generator, GeneratorOutput, Scope, as_mask
from evosub.behaviours.latch import Latch
from evosub.behaviours.streams import RngLike


@dataclass(slots=True)
class ModuleOutput:
    """Phase-2 result of a module.

    Attributes:
        commands: resource → ``(P, width)``, finite and clipped to the resource range.
        signals: full signal name (``"identify.object_class"``) → ``(P, width)``, finite.
        defer: resource → ``(P,)`` bool: entries where the resource must take its default
            (the generator deferred, omitted the resource, or produced a non-finite row).
        control: ``(P,)`` bool, entries where the module held at least one resource.
    """

    commands: dict[str, np.ndarray]
    signals: dict[str, np.ndarray]
    defer: dict[str, np.ndarray]
    control: np.ndarray


class Module(Configurable):
    """A behaviour module; see the module docstring for the two-phase protocol.

    Args:
        generator: The behaviour generator (stock subclasses build their own).
        name: Module name, the prefix of its signals and its node in the inhibition graph.
        activation_inputs: Channel specs (``"ir"``, ``"ir[0:6]"``, ``"identify.object_class"``)
            the activation network reads; defaults to the class's, else the generator inputs.
        time_slice: Minimum control steps it keeps a resource once it wins it.
        recurrent: Whether the activation network sees its previous activation.
        activation_params: Initial activation genes, ``(n_params,)`` or ``(P, n_params)``.
        channel_widths: Widths of non-standard channels the module reads.
        latch: A :class:`Latch` (or its fields as a mapping) applied after the network.

    Attributes:
        made_by: ``(preset, config)`` when a preset built the module: the preset's own
            keyword config, which is how the module is saved (``None`` otherwise).
    """

    default_name: ClassVar[str] = "module"
    default_activation_inputs: ClassVar[tuple[str, ...] | None] = None
    default_time_slice: ClassVar[int] = 1

    def __init__(
        self,
        *,
        generator: Generator,
        name: str | None = None,
        activation_inputs: Sequence[str] | None = None,
        time_slice: int | None = None,
        recurrent: bool = True,
        activation_params: Sequence[float] | np.ndarray | None = None,
        channel_widths: Mapping[str, int] | None = None,
        latch: Latch | Mapping[str, Any] | None = None,
    ) -> None:
        self.name = name or self.default_name
        if "." in self.name:
            raise ValueError(f"module name {self.name!r} must not contain '.'")
        self.generator = generator
        if activation_inputs is None:
            activation_inputs = self.default_activation_inputs or generator.inputs
        self.activation_inputs = tuple(activation_inputs)
        self._parsed = tuple(parse_channel(s) for s in self.activation_inputs)
        self.latch: Latch | None = Latch(**latch) if isinstance(latch, Mapping) else latch
        latch_reads = () if self.latch is None else self.latch.channels
        self.inputs = tuple(dict.fromkeys((*generator.inputs, *latch_reads)))
        self.drives = tuple(generator.drives)
        self.signals = {f"{self.name}.{k}": w for k, w in generator.signals.items()}
        self.time_slice = int(self.default_time_slice if time_slice is None else time_slice)
        if self.time_slice < 1:
            raise ValueError(f"module {self.name!r}: time_slice must be >= 1")
        for r in self.drives:
            if r not in RESOURCES:
                raise ValueError(f"module {self.name!r} drives unknown resource {r!r}")
        self.channel_widths = {**STANDARD_WIDTHS, **(channel_widths or {})}
        n_in = 0
        for spec in self.activation_inputs:
            try:
                n_in += spec_width(spec, self.channel_widths)
            except KeyError as exc:
                raise ValueError(
                    f"module {self.name!r}: unknown width of channel {exc.args[0]!r}; "
                    "pass channel_widths"
                ) from None
        self.network = ActivationNetwork(n_in, recurrent=recurrent)
        if activation_params is not None:
            self.network.set_params(np.asarray(activation_params, dtype=float))
        self.batch_size = 0
        self.nonfinite = np.zeros(0, dtype=np.int64)
        self.level = np.zeros(0)
        self.in_control = np.zeros(0, dtype=bool)
        # (P,) bool: an exclusive latch holds the module this step (see Latch); arbitration
        # then lets nothing inhibit it. Set by the default activation hook.
        self.locked = np.zeros(0, dtype=bool)
        self._standalone: dict[str, np.ndarray] = {}
        self.made_by: tuple[Callable[..., Module], dict[str, Any]] | None = None

    # ----------------------------------------------------------------- declarations
    @property
    def n_params(self) -> int:
        """Number of activation-network genes per batch entry."""
        return self.network.n_params

    @property
    def channels(self) -> tuple[str, ...]:
        """Base names of every channel the module reads (generator + activation)."""
        names = [parse_channel(s)[0] for s in (*self.inputs, *self.activation_inputs)]
        return tuple(dict.fromkeys(names))

    @property
    def nonfinite_total(self) -> int:
        """Non-finite outputs replaced since the last reset, over the batch."""
        return int(self.nonfinite.sum())

    def suggested_activation_params(self) -> np.ndarray | None:
        """Hand-set activation genes for the default inputs (a preset's), if there are any."""
        if self.made_by is None:
            return None
        suggest = getattr(self.made_by[0], "suggested_activation_params", None)
        return None if suggest is None else np.asarray(suggest(), dtype=float)

    def set_params(self, params: np.ndarray) -> None:
        """Set the activation-network genes ``(P, n_params)`` or ``(n_params,)``."""
        self.network.set_params(params)

    def set_generator_params(self, params: np.ndarray) -> None:
        """Set the generator's genes (evolvable generators only)."""
        self.generator.set_params(params)

    # ----------------------------------------------------------------- lifecycle
    def reset(self, mask: np.ndarray | int, rng: RngLike = None, scope: Scope = "episode") -> None:
        """Reset the entries in ``mask`` (an ``int`` P starts a new batch of P)."""
        m = as_mask(mask, self.batch_size)
        if m.shape[0] != self.batch_size:
            if not m.all():
                raise ValueError("a new batch size needs a full reset (all-True mask)")
            p = self.batch_size = m.shape[0]
            self.nonfinite = np.zeros(p, dtype=np.int64)
            self.level = np.zeros(p)
            self.in_control = np.zeros(p, dtype=bool)
            self.locked = np.zeros(p, dtype=bool)
            self._standalone = {r: RESOURCES[r].initial_array(p) for r in self.drives}
        if self.network.params.shape[0] not in (1, self.batch_size):
            raise ValueError(
                f"module {self.name!r}: activation parameters for "
                f"{self.network.params.shape[0]} entries, batch of {self.batch_size}"
            )
        self.nonfinite[m] = 0
        self.level[m] = 0.0
        self.in_control[m] = False
        self.locked[m] = False
        for r, arr in self._standalone.items():
            arr[m] = RESOURCES[r].initial
        self.generator.reset(m, rng, scope)
        self.on_reset(m, scope)

    # ----------------------------------------------------------------- hooks
    def activation(self, inputs: Mapping[str, np.ndarray]) -> np.ndarray:
        """Hook: activation level ``(P,)`` in [0, 1]; default: the network, then the latch,
        then 0 wherever the generator is :meth:`~Generator.idle` (nothing to do)."""
        x = gather(inputs, self._parsed, self.batch_size)
        return self.gate(self.network(x, self.level), inputs)

    def gate(self, level: np.ndarray, inputs: Mapping[str, np.ndarray]) -> np.ndarray:
        """The default :meth:`activation` after its network's ``level``: the latch, then 0
        where the generator is idle. Separate so that a controller which computes all its
        modules' networks as one stacked computation (:mod:`evosub.arbitration.stack`) can
        hand each module its network's output."""
        if self.latch is not None:
            held = self.latch.holds(inputs, self.generator, self.in_control)
            self.locked = held & self.latch.exclusive
            level = self.latch.apply(level, inputs, self.generator, self.in_control, held)
        idle = self.generator.idle(inputs)
        return level if idle is None else np.where(idle, 0.0, level)

    def generate(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """Hook: commands and signals for the batch; default: the generator."""
        return self.generator(inputs, control)

    def on_activate(self, mask: np.ndarray) -> None:
        """Hook: entries in ``mask`` just gained control; default: tell the generator."""
        self.generator.on_activate(mask)

    def on_inhibit(self, mask: np.ndarray) -> None:
        """Hook: entries in ``mask`` just lost control; default: tell the generator."""
        self.generator.on_inhibit(mask)

    def on_reset(self, mask: np.ndarray, scope: Scope) -> None:
        """Hook: extra per-entry state to reset (the generator is already reset)."""

    # ----------------------------------------------------------------- fixed protocol
    def compute_activation(
        self, inputs: Mapping[str, np.ndarray], extra_net: np.ndarray | None = None,
        network: np.ndarray | None = None,
    ) -> np.ndarray:
        """Phase 1: the activation level ``(P,)``, finite, in [0, 1].

        ``extra_net`` is added to the level's logit (weighted links, the evolution-and-learning
        chapter footnote 8). ``network``: the output of this module's activation network for
        these inputs, already computed (only for a module with the default :meth:`activation`
        hook; it then goes through :meth:`gate`).
        The result is also remembered as the "previous activation" for the next step.
        """
        self._require_batch()
        raw = self.activation(inputs) if network is None else self.gate(network, inputs)
        level = np.asarray(raw, dtype=float)
        if extra_net is not None:
            level = sigmoid(logit(level) + extra_net)
        finite = np.isfinite(level)
        if not finite.all():
            self.nonfinite += ~finite
            level = np.where(finite, level, 0.0)
        self.level = np.minimum(np.maximum(level, 0.0), 1.0)  # np.clip, without its wrapper
        return self.level

    def act(
        self, inputs: Mapping[str, np.ndarray], won: Mapping[str, np.ndarray] | np.ndarray
    ) -> ModuleOutput:
        """Phase 2: run the generator given which resources the module won per entry.

        Args:
            inputs: The channels (sensors and previous-step signals).
            won: resource → ``(P,)`` bool, or one ``(P,)`` bool for all driven resources.
        """
        p = self.batch_size
        if isinstance(won, np.ndarray):
            won = {r: won for r in self.drives}
        if self.drives:
            control = np.zeros(p, dtype=bool)
            for r in self.drives:
                control |= won[r]
        else:
            control = self.level > ACTIVE_THRESHOLD
        gained = control & ~self.in_control
        lost = self.in_control & ~control
        self.in_control = control
        if gained.any():
            self.on_activate(gained)
        if lost.any():
            self.on_inhibit(lost)
        out = self.generate(inputs, control)
        return self._sanitise(out, control)

    def step(
        self, inputs: Mapping[str, np.ndarray]
    ) -> tuple[np.ndarray, dict[str, np.ndarray], dict[str, np.ndarray]]:
        """Both phases for a module alone: it controls its resources wherever it is active.

        Returns:
            ``(activation (P,), commands, signals)``; where the module is inactive or
            deferred, a resource takes its default (wheels 0, gripper the last command).
        """
        with np.errstate(all="ignore"):
            level = self.compute_activation(inputs)
            out = self.act(inputs, level > ACTIVE_THRESHOLD)
        commands = {}
        for r in self.drives:
            res = RESOURCES[r]
            use = (out.control & ~out.defer[r])[:, None]
            fallback = self._standalone[r] if res.default == "hold" else 0.0
            commands[r] = np.where(use, out.commands[r], fallback)
            self._standalone[r] = commands[r]
        return level, commands, out.signals

    # ----------------------------------------------------------------- helpers
    def _require_batch(self) -> None:
        if self.batch_size == 0:
            raise RuntimeError(f"module {self.name!r}: call reset(P) before stepping")

    def _sanitise(self, out: GeneratorOutput, control: np.ndarray) -> ModuleOutput:
        p = self.batch_size
        commands: dict[str, np.ndarray] = {}
        defer: dict[str, np.ndarray] = {}
        for r in self.drives:
            res = RESOURCES[r]
            cmd = out.commands.get(r)
            d = out.defer.get(r)
            d = np.zeros(p, dtype=bool) if d is None else np.asarray(d, dtype=bool)
            if cmd is None:
                commands[r] = np.zeros((p, res.width))
                defer[r] = np.ones(p, dtype=bool)
                continue
            cmd = np.asarray(cmd, dtype=float)
            if cmd.shape != (p, res.width):
                raise ValueError(
                    f"module {self.name!r}: command {r!r} has shape {cmd.shape}, "
                    f"expected {(p, res.width)}"
                )
            finite = np.isfinite(cmd)
            if finite.all():
                defer[r] = d
            else:
                bad = ~finite.all(axis=1)
                self.nonfinite += bad
                cmd = np.where(bad[:, None], 0.0, cmd)
                defer[r] = d | bad
            commands[r] = np.minimum(np.maximum(cmd, res.low), res.high)
        signals: dict[str, np.ndarray] = {}
        for local, w in self.generator.signals.items():
            full = f"{self.name}.{local}"
            val = out.signals.get(local)
            if val is None:
                signals[full] = np.zeros((p, w))
                continue
            val = np.asarray(val, dtype=float).reshape(p, w)
            bad = ~np.isfinite(val)
            if bad.any():
                self.nonfinite += bad.any(axis=1)
                val = np.where(bad, 0.0, val)
            signals[full] = val
        return ModuleOutput(commands, signals, defer, control)
