"""``Controller``: a whole architecture — modules, inhibition graph, time slices — stepped
as one batched computation.

One control step (``step(obs)``):

1. channels = the sensors in ``obs`` + every module's signals *from the previous step*
   (signals are visible one step later, whatever the declaration order; zeros after reset);
2. phase 1: every module computes its activation (weighted variant: plus the link input);
3. the rule of :mod:`~evosub.arbitration.arbitrate` picks fresh winners (an
   :class:`~evosub.arbitration.arbiter.Arbiter` built for the installed links), then the
   time slices (:mod:`~evosub.arbitration.timeslice`) let current holders keep resources;
4. phase 2: every module runs ``act`` knowing what it won (``on_activate`` /
   ``on_inhibit`` fire on changes of control); a resource takes its winner's command unless
   the winner deferred or produced a non-finite row, else its default (wheels stop, gripper
   hold).

Weighted links (the evolution-and-learning chapter, footnote 8): with ``weighted=True`` the link
matrix is float,
``w[a, b]`` the strength of a's influence on b (negative inhibits, positive excites); b's
activation becomes ``sigmoid(logit(level_b) + Σ_a w[a, b] · active_a(t−1))`` — the
architecture is then a recurrent network — and arbitration uses no suppression edges:
per resource, the most active candidate wins.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import networkx as nx
import numpy as np

from evosub.arbitration.arbiter import Arbiter
from evosub.arbitration.controller_json import controller_to_dict, decode_controller
from evosub.arbitration.graph import LinkSpec, links_to_matrix, matrix_to_graph
from evosub.arbitration.stack import NetworkStack
from evosub.arbitration.timeslice import TimeSliceState
from evosub.behaviours import (
    ACTIVE_THRESHOLD,
    KHEPERA_SENSORS,
    RESOURCES,
    SENSOR_WIDTHS,
    Module,
    RngLike,
)
from evosub.behaviours.channels import parse_channel
from evosub.behaviours.generators import Scope, as_mask


class ChannelError(ValueError):
    """A module reads a channel that no sensor or module provides (or with a wrong width).

    Attributes:
        module: The reading module's name.
        channel: The missing or mismatched channel.
    """

    def __init__(self, message: str, module: str, channel: str) -> None:
        super().__init__(message)
        self.module, self.channel = module, channel


@dataclass(frozen=True, slots=True)
class StepInfo:
    """What happened in the last step (for episode logs, plots and the ``winner`` columns).

    Attributes:
        activations: ``(P, M)`` final activation levels.
        active: ``(P, M)`` bool.
        suppressed: ``(P, M)`` bool.
        arbitrated: ``(P, R)`` fresh winners, before time slices.
        winners: ``(P, R)`` module index holding each resource, ``-1`` for nobody.
        signals: the signals emitted this step (visible to modules next step).
    """

    activations: np.ndarray
    active: np.ndarray
    suppressed: np.ndarray
    arbitrated: np.ndarray
    winners: np.ndarray
    signals: dict[str, np.ndarray]


def _sensor_table(sensors: Mapping[str, int] | Iterable[str]) -> dict[str, int]:
    if isinstance(sensors, Mapping):
        return {str(k): int(v) for k, v in sensors.items()}
    out = {}
    for name in sensors:
        if name not in SENSOR_WIDTHS:
            raise ValueError(f"unknown sensor {name!r}: give sensors as a name -> width mapping")
        out[name] = SENSOR_WIDTHS[name]
    return out


class Controller:
    """Owns ordered modules, the inhibition graph, time slices and per-resource defaults.

    Args:
        modules: The modules in declaration order (the order breaks ties).
        links: The inhibition graph (see :data:`~evosub.arbitration.graph.LinkSpec`).
        sensors: Sensor channels the body provides, name → width (or names of standard ones;
            default the gripper Khepera's, :data:`~evosub.behaviours.KHEPERA_SENSORS`).
        resources: Actuator resources the body has, a subset of ``RESOURCES``.
        weighted: Use the weighted-link variant.
        threshold: Activity threshold.

    Raises:
        ChannelError: a module reads a channel nobody provides (message names both).
        ValueError: duplicate module names, unknown resources or link endpoints.
    """

    def __init__(
        self,
        modules: Sequence[Module],
        links: LinkSpec | None = None,
        *,
        sensors: Mapping[str, int] | Iterable[str] = KHEPERA_SENSORS,
        resources: Sequence[str] = ("wheels", "gripper"),
        weighted: bool = False,
        threshold: float = ACTIVE_THRESHOLD,
    ) -> None:
        self.modules = tuple(modules)
        self.names = tuple(m.name for m in self.modules)
        if len(set(self.names)) != len(self.names):
            dup = sorted({n for n in self.names if self.names.count(n) > 1})
            raise ValueError(f"duplicate module names: {', '.join(dup)}")
        for r in resources:
            if r not in RESOURCES:
                raise ValueError(f"unknown resource {r!r}; known: {', '.join(RESOURCES)}")
        self.resources = tuple(resources)
        self.sensors = _sensor_table(sensors)
        self.weighted, self.threshold = bool(weighted), float(threshold)
        self.drives = np.zeros((len(self.modules), len(self.resources)), dtype=bool)
        for i, m in enumerate(self.modules):
            for r in m.drives:
                if r not in self.resources:
                    raise ValueError(
                        f"module {m.name!r} drives {r!r}, which this body does not have "
                        f"(expected one of its resources: {', '.join(self.resources) or 'none'})"
                    )
                self.drives[i, self.resources.index(r)] = True
        self.signal_widths = self._check_channels()
        self.time_slices = np.array([m.time_slice for m in self.modules], dtype=np.int64)
        self._links = links_to_matrix(links, self.names, self.weighted)
        self._reads = [m.channels for m in self.modules]
        # modules an exclusive latch can lock (recharge): only these are gathered each step
        self._exclusive = [
            i for i, m in enumerate(self.modules) if m.latch is not None and m.latch.exclusive
        ]
        # (resource, its column in the winners) of each module's drives, looked up once
        self._drive_columns = [[(r, self.resources.index(r)) for r in m.drives]
                               for m in self.modules]
        self._stack = NetworkStack(self.modules)
        self._slices = TimeSliceState(len(self.resources))
        self._arbiter: Arbiter | None = None  # built for the installed links on first step
        self.batch_size = 0
        self.info: StepInfo | None = None

    # ------------------------------------------------------------------ build checks
    def _check_channels(self) -> dict[str, int]:
        signals: dict[str, int] = {}
        for m in self.modules:
            for s, w in m.signals.items():
                if s in self.sensors:
                    raise ValueError(f"module {m.name!r} emits {s!r}, which is a sensor name "
                                     "(expected a signal name of its own)")
                signals[s] = w
        available = {**self.sensors, **signals}
        for m in self.modules:
            for spec in (*m.inputs, *m.activation_inputs):
                name, sl = parse_channel(spec)
                if name not in available:
                    raise ChannelError(
                        f"module {m.name!r} reads channel {name!r}, which no sensor or module "
                        f"provides (expected a sensor: {', '.join(self.sensors) or '-'}; or a "
                        f"signal: {', '.join(signals) or '-'})",
                        m.name,
                        name,
                    )
                assumed = m.channel_widths.get(name)
                if assumed is not None and assumed != available[name]:
                    raise ChannelError(
                        f"module {m.name!r} assumes channel {name!r} has width {assumed} "
                        f"(expected its real width {available[name]})",
                        m.name,
                        name,
                    )
                if sl is not None and len(range(available[name])[sl]) == 0:
                    raise ChannelError(
                        f"module {m.name!r}: {spec!r} selects nothing (expected a slice "
                        f"within the channel's {available[name]} values)", m.name, name
                    )
        return signals

    # ------------------------------------------------------------------ parameters
    @property
    def links(self) -> np.ndarray:
        """The link matrix, ``(M, M)`` shared or ``(P, M, M)`` per entry."""
        return self._links

    def parameter_sizes(self) -> dict[str, int]:
        """Activation genes per module name (what a genome allocates), plus ``"links"``."""
        sizes = {m.name: m.n_params for m in self.modules}
        sizes["links"] = len(self.modules) ** 2
        return sizes

    def generator_parameter_sizes(self) -> dict[str, int]:
        """Genes of the evolvable generators (modules whose generator has ``n_params > 0``)."""
        return {m.name: m.generator.n_params for m in self.modules if m.generator.n_params}

    def set_parameters(
        self,
        activation_params: Mapping[str, np.ndarray] | None = None,
        links: np.ndarray | None = None,
        generator_params: Mapping[str, np.ndarray] | None = None,
    ) -> None:
        """Install genes: per-module activation params ``(P, n)``, links ``(P, M, M)``.

        Binary controllers read links as "nonzero = inhibits"; weighted ones as strengths.
        Modules not named keep their parameters.

        Raises:
            KeyError: naming an unknown module.
        """
        by_name = dict(zip(self.names, self.modules, strict=True))
        for group, setter in ((activation_params, "set_params"), (generator_params, "gen")):
            for name, params in (group or {}).items():
                if name not in by_name:
                    raise KeyError(f"no module named {name!r}; modules: {', '.join(self.names)}")
                if setter == "set_params":
                    by_name[name].set_params(params)
                else:
                    by_name[name].set_generator_params(params)
        if links is not None:
            self._links = links_to_matrix(np.asarray(links), self.names, self.weighted)
            self._arbiter = None
            self._check_link_batch()

    def graph(self, entry: int = 0) -> nx.DiGraph:
        """The inhibition graph of one batch entry (edges carry ``weight`` when weighted)."""
        mat = self._links if self._links.ndim == 2 else self._links[entry]
        return matrix_to_graph(mat, self.names, self.weighted)

    def _check_link_batch(self) -> None:
        if self._links.ndim == 3 and self.batch_size and self._links.shape[0] != self.batch_size:
            raise ValueError(
                f"links for {self._links.shape[0]} entries, batch of {self.batch_size}"
            )

    # ------------------------------------------------------------------ lifecycle
    def reset(self, mask: np.ndarray | int, rng: RngLike = None, scope: Scope = "episode") -> None:
        """Reset arbitration state and modules for the entries in ``mask``.

        Args:
            mask: ``(P,)`` bool, or an ``int`` P to start a new batch of P.
            rng: One generator per entry (batch-invariant), one for all, or ``None``.
            scope: ``"episode"`` or ``"epoch"`` (passed to the generators).
        """
        m = as_mask(mask, self.batch_size)
        p = m.shape[0]
        if p != self.batch_size:
            if not m.all():
                raise ValueError("a new batch size needs a full reset (all-True mask)")
            self.batch_size = p
            self._slices.allocate(p)
            self._last = {r: RESOURCES[r].initial_array(p) for r in self.resources}
            self._signals = {s: np.zeros((p, w)) for s, w in self.signal_widths.items()}
            self._prev_active = np.zeros((p, len(self.modules)), dtype=bool)
        self._check_link_batch()
        self._slices.reset(m)
        for r in self.resources:
            self._last[r][m] = RESOURCES[r].initial
        for arr in self._signals.values():
            arr[m] = 0.0
        self._prev_active[m] = False
        for mod in self.modules:
            mod.reset(m, rng, scope)

    def nonfinite(self) -> np.ndarray:
        """``(P,)`` non-finite outputs replaced since each entry's reset, all modules."""
        total = np.zeros(self.batch_size, dtype=np.int64)
        for mod in self.modules:
            total += mod.nonfinite
        return total

    # ------------------------------------------------------------------ stepping
    def step(self, obs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """One control step for the batch; the details go to :attr:`info`.

        Args:
            obs: sensor name → ``(P, width)`` float array.

        Returns:
            resource → ``(P, width)`` commands, finite and in range.
        """
        if self.batch_size == 0:
            raise RuntimeError("call reset(P) before step()")
        missing = [s for s in self.sensors if s not in obs]
        if missing:
            raise KeyError(f"observation lacks sensor channel(s): {', '.join(missing)}")
        with np.errstate(all="ignore"):
            return self._step(obs)

    def _step(self, obs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        p, n = self.batch_size, len(self.modules)
        channels: dict[str, Any] = {**obs, **self._signals}
        views = [{k: channels[k] for k in reads} for reads in self._reads]
        extra = None
        if self.weighted:
            w = np.broadcast_to(self._links, (p, n, n)) * ~np.eye(n, dtype=bool)
            extra = (self._prev_active[:, :, None] * w).sum(axis=1)
        levels = np.empty((p, n))
        nets: dict[int, np.ndarray] = {}
        if self._stack:  # the stackable modules' networks in one computation
            nets = dict(zip(self._stack.members, self._stack(channels, p), strict=True))
        for i, mod in enumerate(self.modules):
            levels[:, i] = mod.compute_activation(
                views[i], None if extra is None else extra[:, i], nets.get(i))
        locked = None
        if len(self._exclusive) == 1:  # recharge's: no stack for one column
            locked = self.modules[self._exclusive[0]].locked[:, None]
        elif self._exclusive:
            locked = np.stack([self.modules[i].locked for i in self._exclusive], axis=1)
        if self._arbiter is None:
            links = np.zeros((n, n), dtype=bool) if self.weighted else self._links
            self._arbiter = Arbiter(links, self.drives, self.threshold, self._exclusive)
        det = self._arbiter(levels, locked)
        winners = self._slices.apply(det.winners, det.active, self.time_slices)
        commands = {
            r: last.copy() if RESOURCES[r].default == "hold" else np.zeros(last.shape)
            for r, last in self._last.items()
        }
        signals: dict[str, np.ndarray] = {}
        for i, mod in enumerate(self.modules):
            won = {r: winners[:, k] == i for r, k in self._drive_columns[i]}
            out = mod.act(views[i], won)
            for r in mod.drives:
                use = (won[r] & ~out.defer[r])[:, None]
                commands[r] = np.where(use, out.commands[r], commands[r])
            signals.update(out.signals)
        self._last = commands
        self._signals = signals
        self._prev_active = det.active
        self.info = StepInfo(levels, det.active, det.suppressed, det.winners, winners, signals)
        return {r: c.copy() for r, c in commands.items()}

    def winner_names(self, winners: np.ndarray | None = None) -> dict[str, list[str]]:
        """resource → winning module name per entry (``""`` for nobody), for episode logs.

        Defaults to the last step's winners.
        """
        if winners is None:
            if self.info is None:
                raise RuntimeError("no step taken yet")
            winners = self.info.winners
        names = np.array([*self.names, ""], dtype=object)
        return {r: names[winners[:, i]].tolist() for i, r in enumerate(self.resources)}

    # ------------------------------------------------------------------ serialisation
    def to_dict(self, entry: int = 0) -> dict[str, Any]:
        """JSON-able description of the architecture, parameters of batch entry ``entry``
        (:mod:`evosub.arbitration.controller_json`)."""
        return controller_to_dict(self, entry)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Controller:
        """Rebuild a controller saved by :meth:`to_dict` (numpy + networkx only).

        ``data`` may also be a whole ``champion.json`` of a run folder, which holds the
        champion's controller under ``"controller"`` beside its genome and scores: a user who
        loads the file they were told holds the champion gets the champion.

        Raises:
            ValueError: for an unknown schema version.
        """
        if "schema" not in data and isinstance(data.get("controller"), Mapping):
            data = data["controller"]
        parts = decode_controller(data)
        return cls(
            parts.modules,
            parts.links,
            sensors=parts.sensors,
            resources=parts.resources,
            weighted=parts.weighted,
            threshold=parts.threshold,
        )


def controller_from_dict(data: Mapping[str, Any]) -> Controller:
    """A controller saved by :meth:`Controller.to_dict`; same as ``Controller.from_dict``."""
    return Controller.from_dict(data)
