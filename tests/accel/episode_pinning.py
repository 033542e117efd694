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

import hashlib
import math

import numpy as np
from numba import njit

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


@njit(cache=False)
def _compiled_math(x: np.ndarray, out: np.ndarray) -> None:
    for i in range(x.size):
        v = x[i]
        out[0, i] = math.tanh(v)
        out[1, i] = math.exp(v)
        out[2, i] = math.sin(v)
        out[3, i] = math.cos(v)
        out[4, i] = math.atan2(v, 1.0 + v * v)
        out[5, i] = math.log(1.0 + v * v)


def numerics_fingerprint() -> str:
    """A hash of this machine's float64 transcendental functions on fixed inputs: numpy's
    ufuncs and numba's compiled ``math``.

    The same code gives last-bit differences on another CPU: numpy picks its ufunc loops by
    the CPU's SIMD extensions at run time (on AVX-512 machines, SVML-based tanh, exp, sin, …;
    on AVX2 ones, others), and glibc's libm, which compiled code calls, has CPU-specific
    variants too. A recording is bit-exact only where this fingerprint is the recorder's."""
    x = np.linspace(-7.0, 7.0, 4001)
    ufuncs = [np.tanh(x), np.exp(x), np.sin(x), np.cos(x), np.arctan2(x, 1.0 + x * x),
              np.log1p(x * x), np.hypot(x, 0.5)]
    compiled = np.empty((6, x.size))
    _compiled_math(x, compiled)
    digest = hashlib.sha256()
    for a in [*ufuncs, compiled]:
        digest.update(np.ascontiguousarray(a).tobytes())
    return digest.hexdigest()
