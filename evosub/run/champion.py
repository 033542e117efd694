"""A run folder's champion, ready to run: its experiment, genes, and a controller.

What ``evosub replay DIR`` and ``evosub graph DIR`` need, and what an analysis script needs to
put an evolved controller back into its world (``examples/tjunction_h2.py``) — for every kind of
world, robot scenes and the cart-pole alike.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from evosub.arbitration import Controller
from evosub.genomes import GenomeError, genome_from_dict
from evosub.run.evolve import load_run_experiment
from evosub.run.folder import RunError, RunFolder
from evosub.run.genome_map import GenomeMap
from evosub.run.setup import EvalSetup, genome_maps, install, stage_setup
from evosub.spec.experiment import Experiment, ExperimentSpec


@dataclass(frozen=True, eq=False)
class RunChampion:
    """The champion of a run folder, as ``champion.json`` and ``spec.yaml`` describe it.

    Attributes:
        experiment: The run's experiment, its ``world`` the champion's stage world.
        stage: Index of the champion's stage.
        gmap: That stage's genome map.
        genes: The champion's genes ``(L,)``.
        record: ``champion.json`` as read.
        setup: What the evaluator needs to score it (one episode at a time).
    """

    experiment: Experiment
    stage: int
    gmap: GenomeMap
    genes: np.ndarray
    record: dict[str, Any]
    setup: EvalSetup

    def controller(self, batch: int = 1) -> Controller:
        """A controller for the stage's world with the champion's genes in ``batch`` entries."""
        controller = self.setup.controller()
        install(controller, self.gmap, np.repeat(self.genes[None], batch, axis=0))
        return controller


def champion_genes(
    folder: RunFolder, spec: ExperimentSpec
) -> tuple[int, GenomeMap, np.ndarray, dict[str, Any]]:
    """The champion's stage index, that stage's genome map, its genes and ``champion.json``.

    A champion that does not fit the run's spec is a :class:`RunError`.
    """
    record = folder.read_champion()
    try:
        index = int(record["stage_index"])
        gmap = genome_maps(spec)[index]
        genes = genome_from_dict(record["genome"], expected_layout=gmap.layout).genes
    except (KeyError, IndexError, ValueError, TypeError, GenomeError) as exc:
        raise RunError(folder.path / "champion.json", f"does not fit spec.yaml ({exc})") from None
    return index, gmap, genes, record


def load_champion(folder_path: str | Path) -> RunChampion:
    """Read a run folder's spec and champion; a mismatch between them is a :class:`RunError`."""
    folder = RunFolder(folder_path)
    experiment = load_run_experiment(folder)
    index, gmap, genes, record = champion_genes(folder, experiment.spec)
    # a replay or an assessment plays in the stage's world, not in the training worlds
    setup = replace(stage_setup(experiment, index, gmap=gmap, trials=1, batch=1), worlds=())
    stage_experiment = replace(experiment, world=experiment.stage_worlds[index])
    return RunChampion(stage_experiment, index, gmap, genes, record, setup)
