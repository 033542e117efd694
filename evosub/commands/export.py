"""``evosub export``: an architecture, or a run's champion, as a JSON file that numpy alone
can run.

The JSON is :meth:`Controller.to_dict`: module classes and their configuration,
activation genes, the links, and each adaptive module's learned (or
pretrained) state. ``Controller.from_dict(json.load(f))`` rebuilds it with
numpy and networkx only — no pybullet, matplotlib or yaml — for a ROS node, a
robot's own computer, or any other simulator.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from evosub.arbitration import Controller
from evosub.files import write_text
from evosub.run.folder import RunError, RunFolder
from evosub.spec.experiment import Experiment


def export_controller(controller: Controller, path: str | Path, entry: int = 0) -> Path:
    """Write batch entry ``entry`` of ``controller`` (reset first) as JSON."""
    return write_text(path, json.dumps(controller.to_dict(entry), indent=1) + "\n")


def export_experiment(experiment: Experiment, path: str | Path) -> Path:
    """The experiment's hand-set architecture, as it starts an episode."""
    controller = experiment.make_controller()
    controller.reset(1, [np.random.default_rng(0)])  # allocate state: pretrained, if any
    return export_controller(controller, path)


def export_run(folder: str | Path, path: str | Path) -> Path:
    """A run folder's champion controller: ``champion.json``'s ``controller`` entry alone."""
    record = RunFolder(folder).read_champion()
    if "controller" not in record:
        raise RunError(Path(folder) / "champion.json", "has no controller entry")
    return write_text(path, json.dumps(record["controller"], indent=1) + "\n")
