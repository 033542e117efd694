"""An evolved module inside a hand-written behaviour tree (py_trees), run against a world.

The tree is a priority ``Selector``:

    patrol (Selector)
    ├── avoid        the evolved obstacle-avoidance module of a controller file
    ├── go to light  hand-written: steer towards the brightest light sensor
    └── cruise       hand-written: straight ahead

Each tick the first child that wants control (``RUNNING``) drives the wheels; the evolved
``avoid`` is RUNNING exactly while its activation is above 0.5, so it subsumes the two
hand-written leaves near walls, as it would in an evolved architecture.

    python examples/bt_avoid.py [CONTROLLER.json] [--steps N] [--engine pybullet]

CONTROLLER.json defaults to ``examples/recharge_controller.json`` (``evosub export``); the
``avoid`` module is taken from it. Needs ``pip install 'evosub[bt]'``.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from pathlib import Path

import numpy as np
import py_trees

from evosub import load_world
from evosub.adapters.bt import ModuleBehaviour, Scripted, TreeDriver
from evosub.arbitration import Controller

HERE = Path(__file__).parent


def go_to_light(readings: dict[str, np.ndarray]) -> dict[str, np.ndarray] | None:
    """Turn towards the brightest of the 8 light sensors (0–1 left to right of the front)."""
    light = readings["light"][0]
    if light.max() < 0.1:
        return None  # no light in view: let the next leaf drive
    side = light[:3].sum() - light[3:6].sum()  # left minus right, front sensors
    turn = float(np.clip(2.0 * side, -0.5, 0.5))
    return {"wheels": np.array([[0.5 - turn, 0.5 + turn]])}


def cruise(readings: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    del readings
    return {"wheels": np.array([[0.6, 0.6]])}


def patrol_tree(controller_file: Path) -> tuple[py_trees.composites.Selector, ModuleBehaviour]:
    """The tree above, with the ``avoid`` module of ``controller_file``."""
    controller = Controller.from_dict(json.loads(controller_file.read_text()))
    avoid = next(m for m in controller.modules if m.name == "avoid")
    evolved = ModuleBehaviour(avoid, name="avoid (evolved)", rng=np.random.default_rng(0))
    root = py_trees.composites.Selector("patrol", memory=False, children=[
        evolved, Scripted("go to light", go_to_light), Scripted("cruise", cruise),
    ])
    return root, evolved


def run(controller_file: Path, steps: int, engine: str, seed: int = 1) -> Counter[str]:
    """Run the tree for ``steps``; how many steps each leaf drove."""
    root, _ = patrol_tree(controller_file)
    drove: Counter[str] = Counter()
    with load_world("recharge", batch=1, engine=engine) as world:
        driver = TreeDriver(root, world)
        obs = driver.reset(seed)
        for t in range(steps):
            driver.step()
            obs = driver.board.get("/evosub/readings")
            leaf = root.tip()
            name = leaf.name if leaf is not None else "nobody"
            drove[name] += 1
            if t % 20 == 0:
                x, y, _ = world.poses()[0, 0]
                print(f"t={t:4d}  x={x:+.3f} y={y:+.3f}  battery {obs['battery'][0, 0]:.2f}  "
                      f"ir {obs['ir'][0].max():.2f}  driving: {name}")
    return drove


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("controller", nargs="?", type=Path,
                        default=HERE / "recharge_controller.json")
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--engine", default="kinematic")
    args = parser.parse_args()
    drove = run(args.controller, args.steps, args.engine)
    print("steps driven by each leaf:", dict(drove))


if __name__ == "__main__":
    main()
