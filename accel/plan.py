"""Which controllers the compiled step serves, and the fixed tables it reads them through.

The compiled step (:mod:`evosub.accel.kernels`) knows the stock locomotion modules of the
evolution-and-learning chapter §1.5.1 — wander (scripted straight motion), follow_light,
recharge (a freeze with its charging latch) and avoid (its learner) — as plain
:class:`~evosub.behaviours.Module` objects with the default hooks, binary links and at most one
avoid learner. :func:`unsupported` says why a controller is outside that (the numpy
:class:`~evosub.arbitration.Controller` then steps it, as always); :func:`make_plan` reads what
never changes between installs — channel columns, module kinds, latch and generator settings —
from the controller's own objects.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evosub.accel.kernels import (
    AVOID,
    F_FULL,
    F_GAIN,
    F_LEVEL,
    F_MIN_LIGHT,
    F_NEAR,
    F_SPEED,
    F_TURN_SPEED,
    FREEZE,
    G_BATTERY,
    G_BETA,
    G_FLOOR,
    G_HAS_PAUSE,
    G_LOW,
    G_LR,
    G_LR_PENALTY,
    G_MODE,
    G_PAUSE,
    G_PROXIMITY_SUM,
    G_RESUME,
    G_THRESHOLD,
    G_WHEELS,
    K_DRIVES,
    K_EXCLUSIVE,
    K_KIND,
    K_LATCH,
    K_NIN,
    K_RECURRENT,
    K_SLICE,
    LIGHT,
    STRAIGHT,
)
from evosub.arbitration import Controller
from evosub.behaviours import RESOURCES, AvoidLearner, FreezeGenerator, Module
from evosub.behaviours.activation import ActivationNetwork
from evosub.behaviours.gen_motion import LightFollowerGenerator, StraightGenerator

KINDS = {StraightGenerator: STRAIGHT, LightFollowerGenerator: LIGHT, FreezeGenerator: FREEZE,
         AvoidLearner: AVOID}
"""The generators the compiled step knows, by exact class (a subclass may change anything)."""

MODES = {"on": 0, "off": 1, "auto": 2}

MAX_CHANNELS = 6
"""Channels the kernels take as separate arguments (:func:`~evosub.accel.kernels.networks`)."""


@dataclass(frozen=True, eq=False)
class Plan:
    """The fixed tables of one controller.

    Attributes:
        channels: The channels laid side by side in the step's input block, in order.
        widths: Their widths.
        starts: ``(len(channels),)`` the first column of each in the block.
        width: Columns of that block.
        cols: ``(M, N)`` the block's columns each activation network reads.
        ints: ``(M, 7)`` module integers (:mod:`evosub.accel.kernels` ``K_*``).
        floats: ``(M, 7)`` module floats (``F_*``).
        ir_cols, light_cols: The block's ``ir`` and ``light`` columns (empty if unread).
        vectors: ``(8, 2)`` the light sensors' unit vectors (the light follower's).
        avoid: Index of the avoid module, -1 for none.
        gi, gf: Global integers and floats (``G_*``): battery and floor columns, threshold,
            the avoid learner's settings.
        res: ``(3, R)`` per resource: holds its last command (1.0) or not; its range.
        targets: ``(2, 4, 4)`` the avoid learner's reward and penalty targets.
        table: ``(4, 2)`` the avoid learner's wheels per action.
        signals: The signals the step emits (the avoid learner's ``performance``).
    """

    channels: tuple[str, ...]
    widths: tuple[int, ...]
    starts: np.ndarray
    width: int
    cols: np.ndarray
    ints: np.ndarray
    floats: np.ndarray
    ir_cols: np.ndarray
    light_cols: np.ndarray
    vectors: np.ndarray
    avoid: int
    gi: np.ndarray
    gf: np.ndarray
    res: np.ndarray
    targets: np.ndarray
    table: np.ndarray
    signals: tuple[str, ...]


def _module_problem(m: Module) -> str | None:
    if type(m) is not Module:
        return f"module {m.name!r} is a {type(m).__name__}, not a plain Module"
    if type(m.network) is not ActivationNetwork:
        return f"module {m.name!r} has its own activation network"
    if type(m.generator) not in KINDS:
        return f"module {m.name!r}'s generator {type(m.generator).__name__} is not compiled"
    if m.latch is not None and (m.latch.hold != "charging" or m.latch.idle_when_done):
        return f"module {m.name!r} has a {m.latch.hold} latch"
    if not m.drives:
        return f"module {m.name!r} drives nothing"
    if m.network.n_inputs > 128:
        return f"module {m.name!r} reads more than 128 inputs"
    gen = m.generator
    settings = [getattr(gen, k) for k in ("speed", "gain", "min_light", "near", "lr",
                                           "penalty", "beta", "low") if hasattr(gen, k)]
    if m.latch is not None:
        settings += [m.latch.latch_level, m.latch.full]
    if not np.all(np.isfinite(settings)):
        return f"module {m.name!r} has a setting that is not finite"
    if isinstance(gen, AvoidLearner | LightFollowerGenerator | StraightGenerator) and set(
            m.drives) != {"wheels"}:
        return f"module {m.name!r} drives {m.drives}"
    if isinstance(gen, LightFollowerGenerator) and gen._vectors.shape != (8, 2):
        return f"module {m.name!r} steers with {gen._vectors.shape[0]} sensors"
    if isinstance(gen, AvoidLearner) and (gen.table.shape != (4, 2)
                                          or gen.initial.shape[1:] != (4, 9)):
        return f"module {m.name!r}'s learner is not 8 IR -> 4 actions"
    return None


def unsupported(controller: object) -> str | None:
    """Why the compiled step cannot step ``controller`` (``None``: it can)."""
    if not isinstance(controller, Controller) or type(controller) is not Controller:
        return f"a {type(controller).__name__}, not a Controller"
    if len(controller.modules) > 62:
        return "more than 62 modules (the kernels' bit sets)"
    if controller.weighted:
        return "weighted links"
    for r in controller.resources:
        if RESOURCES[r].width != 2:
            return f"resource {r!r} of width {RESOURCES[r].width}"
    for m in controller.modules:
        problem = _module_problem(m)
        if problem is not None:
            return problem
    if len(make_channels(controller)) > MAX_CHANNELS:
        return f"more than {MAX_CHANNELS} channels read"
    kinds = [type(m.generator) for m in controller.modules]
    if kinds.count(AvoidLearner) > 1:
        return "more than one avoid learner"
    widths = {**controller.sensors, **controller.signal_widths}
    needs = {"ir": AvoidLearner, "light": LightFollowerGenerator}
    for name, cls in needs.items():
        if cls in kinds and widths.get(name) != 8:
            return f"channel {name!r} of width {widths.get(name)} (expected 8)"
    if any(m.latch is not None for m in controller.modules) and not {"battery", "floor"} <= set(
            widths):
        return "a charging latch without battery and floor"
    vectors = [m.generator._vectors for m in controller.modules
               if isinstance(m.generator, LightFollowerGenerator)]
    if any(not np.array_equal(v, vectors[0]) for v in vectors):
        return "light followers with different sensor vectors"
    return None


def make_channels(controller: Controller) -> tuple[str, ...]:
    """The channels the kernels read, in the order they lie in the input block."""
    read: dict[str, None] = {}
    for m in controller.modules:
        for name, _ in m._parsed:
            read[name] = None
        if isinstance(m.generator, AvoidLearner):
            read["ir"] = None
        if isinstance(m.generator, LightFollowerGenerator):
            read["light"] = None
        if m.latch is not None:
            read["battery"] = read["floor"] = None
    return tuple(read)


def make_plan(controller: Controller) -> Plan:
    """The fixed tables of a controller :func:`unsupported` accepts."""
    mods = controller.modules
    widths = {**controller.sensors, **controller.signal_widths}
    channels = make_channels(controller)
    start, col = {}, 0
    for name in channels:
        start[name] = col
        col += widths[name]
    n_max = max([m.network.n_inputs for m in mods] + [1])
    cols = np.zeros((len(mods), n_max), dtype=np.int64)
    ints = np.zeros((len(mods), 7), dtype=np.int64)
    floats = np.zeros((len(mods), 7))
    avoid = -1
    gi, gf = np.zeros(6, dtype=np.int64), np.zeros(7)
    gf[G_THRESHOLD] = controller.threshold
    targets, table = np.zeros((2, 4, 4)), np.zeros((4, 2))
    vectors = np.zeros((8, 2))
    for i, m in enumerate(mods):
        k = 0
        for name, sl in m._parsed:
            for c in range(widths[name])[sl] if sl is not None else range(widths[name]):
                cols[i, k] = start[name] + c
                k += 1
        gen = m.generator
        ints[i, K_KIND] = KINDS[type(gen)]
        ints[i, K_NIN] = m.network.n_inputs
        ints[i, K_RECURRENT] = int(m.network.recurrent)
        ints[i, K_SLICE] = controller.time_slices[i]
        ints[i, K_DRIVES] = int(bool(m.drives))
        if m.latch is not None:
            ints[i, K_LATCH] = 1 if m.latch.latch else 2
            ints[i, K_EXCLUSIVE] = int(m.latch.exclusive)
            floats[i, F_LEVEL], floats[i, F_FULL] = m.latch.latch_level, m.latch.full
        if isinstance(gen, StraightGenerator | LightFollowerGenerator):
            floats[i, F_SPEED] = gen.speed
        if isinstance(gen, LightFollowerGenerator):
            floats[i, F_TURN_SPEED] = max(gen.speed, 0.3)  # geometry.steer's turn speed
            floats[i, F_GAIN], floats[i, F_MIN_LIGHT] = gen.gain, gen.min_light
            vectors = np.ascontiguousarray(gen._vectors)
        if isinstance(gen, AvoidLearner):
            avoid = i
            floats[i, F_NEAR] = gen.near
            gf[G_LR], gf[G_LR_PENALTY], gf[G_BETA] = gen.lr, gen.lr * gen.penalty, gen.beta
            gf[G_LOW], gf[G_RESUME] = gen.low, gen.switch.resume_below
            pause = gen.switch.pause_above
            gf[G_PAUSE] = 0.0 if pause is None else pause
            gi[G_PROXIMITY_SUM] = int(gen.proximity == "sum")
            gi[G_MODE], gi[G_HAS_PAUSE] = MODES[gen.switch.mode], int(pause is not None)
            gi[G_WHEELS] = controller.resources.index("wheels")
            targets[0], targets[1] = gen._reward_target, gen._penalty_target
            table[:] = gen.table
    gi[G_BATTERY], gi[G_FLOOR] = start.get("battery", 0), start.get("floor", 0)
    res = [RESOURCES[r] for r in controller.resources]
    return Plan(
        channels=channels, widths=tuple(widths[c] for c in channels),
        starts=np.array([start[c] for c in channels], dtype=np.int64), width=col, cols=cols,
        ints=ints, floats=floats,
        ir_cols=_span(start, "ir"), light_cols=_span(start, "light"),
        vectors=vectors, avoid=avoid, gi=gi, gf=gf,
        res=np.array([[float(r.default == "hold") for r in res], [r.low for r in res],
                      [r.high for r in res]]).reshape(3, len(res)),
        targets=targets, table=table,
        signals=tuple(f"{mods[avoid].name}.performance" for _ in range(avoid >= 0)),
    )


def _span(start: dict[str, int], name: str) -> np.ndarray:
    """The 8 columns of channel ``name`` in the input block (none if it is not there)."""
    if name not in start:
        return np.zeros(0, dtype=np.int64)
    return np.arange(start[name], start[name] + 8, dtype=np.int64)
