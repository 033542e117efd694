"""An evolved controller from what evosub writes: a run folder, its ``champion.json``, or a
``controller.json`` from ``evosub export`` — the one way in for the adapters (the ROS 2 node
in particular), with what the file says about the body it evolved for.

A run folder (or its champion) knows its world: the control period it evolved at and the
robot model (top speed, wheel axis) that turns wheel commands into velocities; an exported
controller knows neither, and the caller supplies them.
"""

from __future__ import annotations

import json
import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from evosub.arbitration import Controller
from evosub.robots.model import RobotModel
from evosub.run.champion import load_champion
from evosub.run.folder import CHAMPION_KIND, RunError
from evosub.worlds.episode import SignalActuators
from evosub.worlds.scene import SceneSpec

logger = logging.getLogger(__name__)


@dataclass(frozen=True, eq=False)
class LoadedController:
    """A controller (batch of one, genes installed) and what its file says about its body.

    Attributes:
        policy: What steps: the controller, or the controller with signal-driven actuators.
        controller: The controller itself.
        control_dt: Seconds per control step it evolved at, or ``None`` (exported file).
        model: The robot model of its world, or ``None``.
        source: The file or folder read.
    """

    policy: Any
    controller: Controller
    control_dt: float | None
    model: RobotModel | None
    source: Path

    def period_warning(self, control_dt: float) -> str | None:
        """Why stepping every ``control_dt`` s is not what the controller evolved at (its
        time slices, recurrent and learned state are tuned to that clock), or ``None``."""
        if self.control_dt is None or math.isclose(control_dt, self.control_dt, rel_tol=1e-6):
            return None
        return (f"{self.source} evolved at a control period of {self.control_dt:g} s, "
                f"stepped every {control_dt:g} s: its timing (time slices, recurrent and "
                "learned state) will differ")

    def check_period(self, control_dt: float) -> None:
        """Log :meth:`period_warning` as a warning, if there is one."""
        message = self.period_warning(control_dt)
        if message is not None:
            logger.warning(message)


def _from_run(folder: Path) -> LoadedController:
    champion = load_champion(folder)
    controller = champion.controller(batch=1)
    world = champion.setup.world
    scene = world if isinstance(world, SceneSpec) else None
    signals = champion.setup.signals
    return LoadedController(
        policy=SignalActuators(controller, signals) if signals else controller,
        controller=controller,
        control_dt=getattr(world, "control_dt", None),
        model=scene.robots[0].model if scene is not None else None,  # type: ignore[arg-type]
        source=folder,
    )


def load_controller(path: str | Path) -> LoadedController:
    """The controller at ``path``: a run folder, a run's ``champion.json``, or an exported
    ``controller.json``. A bad path or file is a :class:`~evosub.run.folder.RunError`
    (a :class:`~evosub.errors.SpecError`: the CLI prints it as one line, exit status 2)."""
    path = Path(path)
    if path.is_dir():
        return _from_run(path)
    if not path.is_file():
        raise RunError(path, "no such file or folder (expected a run folder, a "
                       "champion.json or a controller.json)")
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise RunError(path, f"not a JSON controller ({exc})") from None
    if isinstance(data, dict) and data.get("kind") == CHAMPION_KIND:
        return _from_run(path.parent)
    try:
        controller = Controller.from_dict(data)
    except (KeyError, TypeError, ValueError) as exc:
        raise RunError(path, f"not an evosub controller file ({exc})") from None
    return LoadedController(controller, controller, None, None, path)
