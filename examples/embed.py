"""Embedding an evosub controller in another robot stack, with numpy alone.

The controller below was written by

    evosub export experiments/recharge.yaml -o examples/recharge_controller.json

(a run's champion is exported the same way, to ``champion.json``). Loading it
needs numpy and networkx, never pybullet, matplotlib or yaml; this script even
makes sure of that by refusing to import them. A control loop gives the
controller one dict of sensor arrays per step, shaped (1, width) — a batch of
one robot — and gets back one array per actuator.

Here the "robot" is a toy stand-in: a point in a 0.6 × 0.45 m box whose IR
readings rise near the walls and whose battery drains. On a real robot the
same loop sits in its driver. A ROS 2 node would do exactly this in a timer
callback: subscribe to the IR, light, floor and battery topics and keep the
latest values in the dict, call ``controller.step(obs)`` every 500 ms (the action time the
controller was designed and evolved at, `episode.control_dt`), and
publish ``commands["wheels"]`` (left, right in [-1, 1] of the top speed) as
its wheel command message; ``controller.reset(1)`` on (re)start.

Run it with ``python examples/embed.py [CONTROLLER]``: CONTROLLER is an exported
``controller.json`` (default: the one above) or a run's ``champion.json``, which carries the
same controller under ``"controller"``. Channels the toy robot does not have (a camera) read 0.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

for heavy in ("pybullet", "matplotlib", "yaml"):
    sys.modules[heavy] = None  # type: ignore[assignment]  # importing them now fails

import numpy as np  # noqa: E402

from evosub.arbitration import Controller  # noqa: E402

HERE = Path(__file__).parent
IR_ANGLES = np.radians([90, 45, 10, -10, -45, -90, -170, 170])  # the Khepera's IR ring


def toy_sensors(x: float, y: float, heading: float, battery: float) -> dict[str, np.ndarray]:
    """IR that rises within 4.5 cm of the box's walls, no light, no charger."""
    ir = np.zeros(8)
    for i, angle in enumerate(IR_ANGLES):
        dx, dy = math.cos(heading + angle), math.sin(heading + angle)
        gaps = [
            (0.3 - x) / dx if dx > 0 else (x + 0.3) / -dx if dx < 0 else math.inf,
            (0.225 - y) / dy if dy > 0 else (y + 0.225) / -dy if dy < 0 else math.inf,
        ]
        gap = min(gaps) - 0.0275  # from the rim
        ir[i] = max(0.0, 1.0 - gap / 0.045)
    return {
        "ir": ir[None, :],
        "light": np.zeros((1, 8)),
        "floor": np.zeros((1, 1)),
        "battery": np.array([[battery]]),
    }


def read_controller(path: Path) -> Controller:
    """An exported controller, or the one a run's champion.json carries."""
    data = json.loads(path.read_text())
    if data.get("kind") == "evosub.champion":
        data = data["controller"]
    return Controller.from_dict(data)


def main(path: Path = HERE / "recharge_controller.json", steps: int = 200) -> None:
    controller = read_controller(path)
    controller.reset(1, [np.random.default_rng(0)])
    x, y, heading, battery, dt = 0.0, 0.0, 0.3, 1.0, 0.5
    for t in range(steps):
        sensors = toy_sensors(x, y, heading, battery)
        for name, width in controller.sensors.items():
            sensors.setdefault(name, np.zeros((1, width)))
        commands = controller.step(sensors)
        left, right = commands["wheels"][0] * 0.08  # m/s
        heading += (right - left) / 0.053 * dt
        x = float(np.clip(x + 0.5 * (left + right) * math.cos(heading) * dt, -0.27, 0.27))
        y = float(np.clip(y + 0.5 * (left + right) * math.sin(heading) * dt, -0.2, 0.2))
        battery = max(0.0, battery - dt / 50.0)
        if t % 40 == 0:
            winner = controller.winner_names()["wheels"][0] or "nobody"
            print(
                f"t={t * dt:5.1f} s  x={x:+.3f} y={y:+.3f}  wheels={commands['wheels'][0]}"
                f"  held by {winner}"
            )
    print(
        "ran",
        steps,
        "steps with numpy alone:",
        not any(m in sys.modules and sys.modules[m] for m in ("pybullet", "matplotlib", "yaml")),
    )


if __name__ == "__main__":
    main(*(Path(a) for a in sys.argv[1:2]))
