"""Every check a run needs that the spec reader cannot make alone — made before any evaluation.

The spec layer checks each file and each section; what needs the genome layout or a built
controller is checked here: the optimiser's requirements (ESP's modules and weight ranges) and
each stage's evaluation setup (its controller for the stage's body, the signals a task drives
actuators with). ``evosub validate``, ``evosub evolve`` and :func:`evosub.run.evolve.evolve`
all call :func:`check_runnable`, so a mistake fails in a second, not after a generation.
"""

from __future__ import annotations

from evosub.run.esp import check_optimiser
from evosub.run.setup import genome_maps, stage_setup
from evosub.spec.experiment import Experiment
from evosub.spec.footprint import check_footprint


def check_runnable(experiment: Experiment) -> None:
    """Raise the first problem that would stop ``experiment`` from running (a SpecError)."""
    experiment.make_controller()  # a bad module config is reported at its line, first
    check_optimiser(experiment)
    check_footprint(experiment, genome_maps(experiment.spec))  # before any population exists
    for stage in range(len(experiment.spec.stages)):
        stage_setup(experiment, stage)
