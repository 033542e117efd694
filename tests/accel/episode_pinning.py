"""What an evaluated chunk leaves behind, recorded so that a faster episode loop can be held to
the very same numbers (``test_episode_pinned.py``; ``fixtures/record_episodes.py`` wrote them).

Each case evaluates one chunk of an experiment's last stage on the kinematic engine, exactly as
evolution does (:class:`~evosub.run.evaluate.ChunkEvaluator`), and returns its raw fitness and
the state the chunk's last world batch ended in: every observation channel, every event, the
poses, the object positions and the controller's last :class:`~evosub.arbitration.StepInfo`.
Together they cover the compiled controller with the Φ task and its early stop (recharge, the
whole population), the gripper's events and the collect ledger (collect) and trials with reward
and poison schedules and a CTRNN kept across trials (ctrnn_tmaze).
"""

from __future__ import annotations

import numpy as np

from evosub.commands.runs import prepare_experiment
from evosub.run.evaluate import Chunk, ChunkEvaluator
from evosub.run.optimisers import make_optimiser
from evosub.run.setup import stage_setup

CASES: dict[str, int] = {  # individuals evaluated: the first of the initial population
    "recharge": 80,  # the whole population: the benchmark's generation
    "collect": 6,
    "ctrnn_tmaze": 3,
}
GENERATION = 1


def record_case(name: str) -> dict[str, np.ndarray]:
    """``{key: array}`` of one case (see the module doc)."""
    experiment = prepare_experiment(name, ["episode.engine=kinematic"])
    setup = stage_setup(experiment, len(experiment.spec.stages) - 1)
    genes = make_optimiser(experiment, setup.gmap, 0, None).ask()[: CASES[name]]
    evaluator = ChunkEvaluator(setup)
    try:
        result = evaluator.evaluate(Chunk(GENERATION, np.arange(len(genes)), genes))
        assert not result.errors, result.errors
        world, controller = evaluator._world, evaluator._controller
        assert world is not None and controller is not None
        out = {"fitness": result.fitness, "poses": world.poses(),
               "objects": world.object_positions()}
        out.update({f"obs/{k}": v for k, v in world.observations().items()})
        out.update({f"events/{k}": v for k, v in world.events().items()})
        info = controller.info
        if info is not None:
            out.update({"info/activations": info.activations, "info/active": info.active,
                        "info/suppressed": info.suppressed, "info/winners": info.winners})
            out.update({f"info/signals/{k}": v for k, v in info.signals.items()})
    finally:
        evaluator.close()
    return {k: np.asarray(v) for k, v in out.items()}


def record_all() -> dict[str, np.ndarray]:
    """Every case, keys prefixed with the case's name."""
    return {f"{name}/{k}": v for name in CASES for k, v in record_case(name).items()}

