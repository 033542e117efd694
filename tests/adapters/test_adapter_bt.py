"""py_trees behaviours: an evolved module's status follows its activation, and what it
commands is what the module commands on its own; a controller leaf commands what the
controller does; the example tree runs against a world."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import py_trees
import pytest
from py_trees.common import Status
from script_loader import load_script

from evosub.adapters.bt import ControllerBehaviour, ModuleBehaviour, Scripted, TreeDriver
from evosub.arbitration import Controller
from evosub.spec.scenes import load_world
from evosub.worlds.episode import robot_view

ROOT = Path(__file__).resolve().parents[2]
CONTROLLER = ROOT / "examples" / "recharge_controller.json"


@pytest.fixture(autouse=True)
def clean_blackboard():
    """py_trees keeps one blackboard per process: every test starts with an empty one."""
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()


def _controller() -> Controller:
    return Controller.from_dict(json.loads(CONTROLLER.read_text()))


def _module(name: str):
    return next(m for m in _controller().modules if m.name == name)


def _readings_walk(steps: int, seed: int = 3):
    """Readings of a robot driven by random wheel commands in the recharge arena: it meets
    the walls (and the avoid module's activation crosses 0.5) several times."""
    rng = np.random.default_rng(seed)
    out = []
    with load_world("recharge", batch=1, engine="kinematic") as world:
        obs = world.reset([seed])
        for _ in range(steps):
            out.append(robot_view(obs))
            wheels = rng.uniform(-0.2, 1.0, (1, 1, 2))
            obs = world.step({"wheels": wheels})
    return out


def test_a_module_leaf_runs_exactly_while_the_module_is_active_and_commands_what_it_does():
    leaf = ModuleBehaviour(_module("avoid"), rng=np.random.default_rng(1))
    twin = _module("avoid")
    twin.reset(1, [np.random.default_rng(1)])
    board = py_trees.blackboard.Client(name="test")
    for key in ("readings", "commands"):
        board.register_key(key=f"/evosub/{key}", access=py_trees.common.Access.WRITE)
    statuses = []
    for readings in _readings_walk(150):
        board.set("/evosub/readings", readings, overwrite=True)
        board.set("/evosub/commands", {}, overwrite=True)
        leaf.tick_once()
        level, commands, _ = twin.step(readings)
        assert leaf.activation == level[0]
        active = level[0] > 0.5
        assert leaf.status == (Status.RUNNING if active else Status.FAILURE)
        wrote = board.get("/evosub/commands")
        if active:
            np.testing.assert_array_equal(wrote["wheels"], commands["wheels"])
        else:
            assert "wheels" not in wrote
        statuses.append(leaf.status)
    assert statuses.count(Status.RUNNING) > 5 and statuses.count(Status.FAILURE) > 5


def test_a_preempted_module_is_told_it_lost_control():
    leaf = ModuleBehaviour(_module("avoid"))
    always = Scripted("always", lambda r: {"wheels": np.array([[0.3, 0.3]])})
    first = {"on": False}
    gate = Scripted("gate", lambda r: {"wheels": np.zeros((1, 2))} if first["on"] else None)
    root = py_trees.composites.Selector("root", memory=False, children=[gate, leaf, always])
    board = py_trees.blackboard.Client(name="test")
    board.register_key(key="/evosub/readings", access=py_trees.common.Access.WRITE)
    near_wall = {"ir": np.full((1, 8), 0.9), "light": np.zeros((1, 8)),
                 "floor": np.zeros((1, 1)), "battery": np.ones((1, 1))}
    board.set("/evosub/readings", near_wall, overwrite=True)
    root.tick_once()
    assert leaf.status == Status.RUNNING and leaf.module.in_control[0]
    first["on"] = True  # a higher-priority leaf takes over
    root.tick_once()
    assert leaf.status == Status.INVALID and not leaf.module.in_control[0]


def test_a_controller_leaf_commands_what_the_controller_commands():
    leaf = ControllerBehaviour(_controller(), rng=np.random.default_rng(4))
    twin = _controller()
    twin.reset(1, [np.random.default_rng(4)], scope="epoch")
    board = py_trees.blackboard.Client(name="test")
    for key in ("readings", "commands"):
        board.register_key(key=f"/evosub/{key}", access=py_trees.common.Access.WRITE)
    held = 0
    for readings in _readings_walk(60):
        board.set("/evosub/readings", readings, overwrite=True)
        board.set("/evosub/commands", {}, overwrite=True)
        leaf.tick_once()
        commands = twin.step(readings)
        holder = twin.winner_names()["wheels"][0]
        assert leaf.status == (Status.RUNNING if holder else Status.FAILURE)
        if holder:
            held += 1
            np.testing.assert_array_equal(board.get("/evosub/commands")["wheels"],
                                          commands["wheels"])
    assert held > 0


def test_the_example_tree_mixes_the_evolved_module_with_hand_written_leaves():
    example = load_script("examples/bt_avoid.py")
    root, evolved = example.patrol_tree(CONTROLLER)
    drove = {}
    with load_world("recharge", batch=1, engine="kinematic") as world:
        driver = TreeDriver(root, world)
        driver.reset(1)
        for _ in range(80):
            commands = driver.step()
            tip = root.tip()
            drove[tip.name] = drove.get(tip.name, 0) + 1
            if tip is evolved:  # the evolved leaf drove: its activation is above 0.5
                assert evolved.activation > 0.5
            else:
                assert tip.status == Status.RUNNING and evolved.status == Status.FAILURE
            assert commands["wheels"].shape == (1, 2)
    assert drove.get("avoid (evolved)", 0) > 0 and len(drove) >= 2
