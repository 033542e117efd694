"""Evolved modules and controllers as py_trees behaviours.

A subsumption module and a behaviour-tree leaf answer the same question each tick — do I
want control, and if so what do I command? — so the mapping is direct:

- :class:`ModuleBehaviour` wraps one :class:`~evosub.behaviours.Module` (an evolved
  ``avoid``, a pretrained ``identify`` …). Each tick it reads the robot's readings from the
  blackboard, computes the module's activation and, where the module is active, runs its
  behaviour generator and writes the commands: status ``RUNNING`` while active (a subsumption
  module holds control for as long as it wants it; it never "succeeds"), ``FAILURE`` when not
  (a ``Selector`` then asks its next child). The module is told it lost control when the tree
  stops ticking it (a higher-priority sibling took over, ``terminate(INVALID)``), exactly as
  arbitration tells it when it is inhibited.
- :class:`ControllerBehaviour` wraps a whole evolved :class:`~evosub.arbitration.Controller`:
  ``RUNNING`` while some module of it holds the wheels, ``FAILURE`` when nobody does.

So an evolved ``avoid`` first under a ``Selector`` subsumes the hand-written leaves after it,
as it would in an evolved architecture. Readings and commands travel on the blackboard as
numpy arrays with a batch of one: ``/evosub/readings`` (``{channel: (1, width)}``),
``/evosub/commands`` (``{actuator: (1, width)}``, written by whichever leaf drove this tick)
and each module's signals under ``/evosub/signals``. :class:`TreeDriver` runs a tree against
any world of the World protocol: readings in, one tick, commands out.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from evosub.adapters.extras import missing_extra
from evosub.arbitration import Controller
from evosub.behaviours import ACTIVE_THRESHOLD, RESOURCES, Module
from evosub.worlds.episode import robot_view
from evosub.worlds.protocol import Seed, World

try:
    import py_trees
    from py_trees.common import Access, Status
except ModuleNotFoundError as exc:
    raise missing_extra(exc, "bt") from None

NAMESPACE = "/evosub"


def _client(owner: str, write: tuple[str, ...] = ()) -> Any:
    """A blackboard client reading the readings and signals and writing ``write``."""
    client = py_trees.blackboard.Client(name=owner)
    for key in ("readings", "signals", "commands"):
        access = Access.WRITE if key in write else Access.READ
        client.register_key(key=f"{NAMESPACE}/{key}", access=access)
    return client


def _get(client: Any, key: str, default: Any) -> Any:
    try:
        return client.get(f"{NAMESPACE}/{key}")
    except KeyError:
        return default


class ModuleBehaviour(py_trees.behaviour.Behaviour):  # type: ignore[misc]
    """One evolved module as a leaf (see the module docstring for the status rule).

    Args:
        module: The module, with its genes installed (a batch of one is set up here).
        name: The leaf's name (default: the module's).
        rng: The generator of the module's random draws (wander's turns, the learners' noise).
    """

    def __init__(self, module: Module, name: str | None = None,
                 rng: np.random.Generator | None = None) -> None:
        super().__init__(name or module.name)
        self.module = module
        self.module.reset(1, [rng if rng is not None else np.random.default_rng(0)])
        self.board = _client(self.name, write=("commands", "signals"))
        self.activation = 0.0

    def restart(self, rng: np.random.Generator | None = None) -> None:
        """A new episode: the module's state starts afresh."""
        self.module.reset(np.ones(1, dtype=bool), None if rng is None else [rng])

    def update(self) -> Status:
        readings = _get(self.board, "readings", None)
        if readings is None:
            self.feedback_message = "no readings on the blackboard"
            return Status.FAILURE
        view = {**readings, **_get(self.board, "signals", {})}
        level = self.module.compute_activation(view)
        active = level > ACTIVE_THRESHOLD
        out = self.module.act(view, active)
        self.activation = float(level[0])
        signals = dict(_get(self.board, "signals", {}))
        signals.update(out.signals)
        self.board.set(f"{NAMESPACE}/signals", signals, overwrite=True)
        self.feedback_message = f"activation {self.activation:.3f}"
        if not active[0]:
            return Status.FAILURE
        commands = dict(_get(self.board, "commands", {}))
        for r in self.module.drives:
            if not out.defer[r][0]:
                commands[r] = out.commands[r].copy()
        self.board.set(f"{NAMESPACE}/commands", commands, overwrite=True)
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        """Preempted (``INVALID``) while in control: the module loses it, as when inhibited."""
        if new_status == Status.INVALID and self.module.in_control.any():
            lost = self.module.in_control.copy()
            self.module.in_control = np.zeros_like(lost)
            self.module.on_inhibit(lost)


class ControllerBehaviour(py_trees.behaviour.Behaviour):  # type: ignore[misc]
    """A whole evolved controller as one leaf: ``RUNNING`` while a module of it holds the
    wheels (its commands are written), ``FAILURE`` when none does."""

    def __init__(self, controller: Controller, name: str = "evolved controller",
                 rng: np.random.Generator | None = None) -> None:
        super().__init__(name)
        self.controller = controller
        self.controller.reset(1, [rng if rng is not None else np.random.default_rng(0)],
                              scope="epoch")
        self.board = _client(self.name, write=("commands",))

    def update(self) -> Status:
        readings = _get(self.board, "readings", None)
        if readings is None:
            self.feedback_message = "no readings on the blackboard"
            return Status.FAILURE
        commands = self.controller.step(readings)
        winners = self.controller.winner_names()
        holder = winners.get("wheels", [None])[0]
        self.feedback_message = f"wheels held by {holder or 'nobody'}"
        if holder is None:
            return Status.FAILURE
        merged = dict(_get(self.board, "commands", {}))
        merged.update({r: c.copy() for r, c in commands.items()})
        self.board.set(f"{NAMESPACE}/commands", merged, overwrite=True)
        return Status.RUNNING


class Scripted(py_trees.behaviour.Behaviour):  # type: ignore[misc]
    """A hand-written leaf from a function ``readings -> commands or None`` (``None``:
    ``FAILURE``, it does not want control; commands: written, ``RUNNING``)."""

    def __init__(self, name: str,
                 rule: Callable[[Mapping[str, np.ndarray]], dict[str, np.ndarray] | None]) -> None:
        super().__init__(name)
        self.rule = rule
        self.board = _client(self.name, write=("commands",))

    def update(self) -> Status:
        readings = _get(self.board, "readings", None)
        out = None if readings is None else self.rule(readings)
        if out is None:
            return Status.FAILURE
        commands = dict(_get(self.board, "commands", {}))
        commands.update({r: np.atleast_2d(np.asarray(c, dtype=float)) for r, c in out.items()})
        self.board.set(f"{NAMESPACE}/commands", commands, overwrite=True)
        return Status.RUNNING


class TreeDriver:
    """Runs a behaviour tree against a world (batch 1, robot 0): each control step the
    readings go on the blackboard, the tree ticks once, and the commands the leaves wrote
    drive the world (an actuator no leaf wrote takes its default: wheels stop, gripper
    holds)."""

    def __init__(self, root: Any, world: World) -> None:
        if world.batch != 1:
            raise ValueError(f"a behaviour tree drives one robot: world batch {world.batch}")
        self.tree = py_trees.trees.BehaviourTree(root)
        self.world = world
        self.board = _client("evosub.TreeDriver", write=("readings", "signals", "commands"))
        self._last = {a: RESOURCES[a].initial_array(1) for a in world.actuators
                      if a in RESOURCES}

    def reset(self, seed: Seed) -> dict[str, np.ndarray]:
        obs = robot_view(self.world.reset([seed]))
        self.board.set(f"{NAMESPACE}/readings", obs, overwrite=True)
        self.board.set(f"{NAMESPACE}/signals", {}, overwrite=True)
        self._last = {a: RESOURCES[a].initial_array(1) for a in self._last}
        return obs

    def step(self) -> dict[str, np.ndarray]:
        """One tick and one world step; the commands applied ``{actuator: (1, width)}``."""
        self.board.set(f"{NAMESPACE}/commands", {}, overwrite=True)
        self.tree.tick()
        wrote = _get(self.board, "commands", {})
        commands = {}
        for a, last in self._last.items():
            default = last if RESOURCES[a].default == "hold" else np.zeros_like(last)
            commands[a] = np.asarray(wrote.get(a, default), dtype=float).reshape(last.shape)
        self._last = commands
        obs = robot_view(self.world.step({a: c[:, None] for a, c in commands.items()}))
        self.board.set(f"{NAMESPACE}/readings", obs, overwrite=True)
        return commands
