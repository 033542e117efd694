"""Evaluation: fitness independent of workers and batches, equal to a replayed episode."""

from __future__ import annotations

import logging
import signal
import threading
import time
from dataclasses import replace

import numpy as np
import pytest

from evosub.commands.episode import run_episode
from evosub.commands.runs import prepare_experiment
from evosub.errors import EvaluationsFailedError
from evosub.run.backends import InProcessBackend, ProcessPoolBackend
from evosub.run.evaluate import Chunk, ChunkEvaluator, Evaluator
from evosub.run.optimisers import make_optimiser
from evosub.run.setup import EvalSetup, episode_seed, install, stage_setup
from evosub.spec.experiment import load_experiment
from evosub.worlds.engines import make_world
from evosub.worlds.tasks import arena_bounds, make_task

STEPS = 25


def _setup(name: str, stage: int = 0, trials: int = 2, batch: int = 40) -> EvalSetup:
    e = load_experiment(name)
    setup = stage_setup(e, stage, trials=trials, batch=batch)
    return replace(setup, run_seed=7).with_steps(STEPS)


@pytest.fixture(scope="module")
def recharge_setup() -> EvalSetup:
    return _setup("recharge")


def _genes(setup: EvalSetup, n: int) -> np.ndarray:
    return setup.gmap.layout.random(np.random.default_rng(11), n)


def test_fitness_is_identical_for_one_and_two_workers(recharge_setup):
    genes = _genes(recharge_setup, 5)
    results = []
    for backend in (InProcessBackend(), ProcessPoolBackend(2)):
        evaluator = Evaluator(backend)
        try:
            evaluator.configure(recharge_setup)
            results.append(evaluator.evaluate(genes, generation=3))
        finally:
            evaluator.close()
    assert results[0].shape == (5, 2)
    np.testing.assert_array_equal(results[0], results[1])
    assert np.all(np.isfinite(results[0])) and results[0].std() > 0  # real, differing scores


def test_fitness_does_not_depend_on_the_world_batch_or_chunking(recharge_setup):
    genes = _genes(recharge_setup, 4)
    small = ChunkEvaluator(replace(recharge_setup, batch=3))  # 8 episodes in 3 batches, padded
    big = ChunkEvaluator(recharge_setup)
    try:
        whole = big.evaluate(Chunk(0, np.arange(4), genes)).fitness
        split = np.concatenate([
            small.evaluate(Chunk(0, np.array([0]), genes[:1])).fitness,
            small.evaluate(Chunk(0, np.array([1, 2, 3]), genes[1:])).fitness,
        ])
    finally:
        small.close()
        big.close()
    np.testing.assert_array_equal(whole, split)


def test_episode_seeds_depend_on_generation_individual_and_trial(recharge_setup):
    genes = np.repeat(_genes(recharge_setup, 1), 2, axis=0)  # the same genome twice
    ev = ChunkEvaluator(recharge_setup)
    try:
        f = ev.evaluate(Chunk(0, np.array([0, 1]), genes)).fitness
        again = ev.evaluate(Chunk(0, np.array([0, 1]), genes)).fitness
        later = ev.evaluate(Chunk(1, np.array([0, 1]), genes)).fitness
    finally:
        ev.close()
    np.testing.assert_array_equal(f, again)  # idempotent
    assert len({*f.ravel(), *later.ravel()}) > 2  # other starts, other scores


@pytest.mark.parametrize("engine", ["kinematic", "pybullet"])
def test_evaluator_fitness_equals_the_fitness_of_a_replayed_episode(engine):
    """What `evosub replay` shows is what evolution scored (the collect task, with objects), on
    the engine that scored it: the engines agree within tolerances (tests/worlds), not bit for
    bit, so a kinematic score is replayed on the kinematic engine."""
    setup = replace(_setup("collect", stage=1, trials=1), engine=engine)
    genes = _genes(setup, 1)
    ev = ChunkEvaluator(setup)
    try:
        scored = ev.evaluate(Chunk(2, np.array([5]), genes)).fitness[0, 0]
    finally:
        ev.close()
    task = make_task(setup.task.name, setup.task.params, life=STEPS)
    with make_world(setup.world, 1, engine) as world:
        ctl = setup.controller()
        install(ctl, setup.gmap, genes)
        task.reset(1, arena_bounds(setup.world.arena.segments()))

        def on_step(t, obs, commands):
            events = {k: v[:, 0] for k, v in world.events().items()}
            task.step({k: v[:, 0] for k, v in obs.items()}, commands, events,
                      world.object_positions())

        run_episode(world, ctl, [episode_seed(7, 2, 5, 0)], STEPS, on_step=on_step)
    assert task.fitness()[0] == scored


def test_a_failing_evaluation_scores_nan_and_is_logged(recharge_setup, caplog):
    bad = replace(recharge_setup, task=replace(recharge_setup.task, name="collect",
                                               params={"grasp_bonus": 0.5}))
    chunk = ChunkEvaluator(bad)  # collect needs a gripper world: its events lack "holding"
    try:
        result = chunk.evaluate(Chunk(0, np.arange(2), _genes(bad, 2)))
    finally:
        chunk.close()
    assert np.isnan(result.fitness).all() and "holding" in result.errors[0]
    evaluator = Evaluator(InProcessBackend())
    evaluator.configure(bad)
    try:  # 2 genomes x 2 trials, all failed: logged, then the run cannot go on
        with caplog.at_level(logging.ERROR, logger="evosub.run.evaluate"), pytest.raises(
                EvaluationsFailedError, match="generation 0: every one of its 4 evaluations"):
            evaluator.evaluate(_genes(bad, 2), generation=0)
    finally:
        evaluator.close()
    assert "an evaluation failed" in caplog.text and "holding" in caplog.text


def test_ctrl_c_reaching_another_thread_stops_a_busy_pool_at_once():
    """A process-directed SIGINT lands on any thread; the parent must not sit in a pipe read.

    The signal is sent to a helper thread while the main thread waits for a worker deep in a
    long chunk (80 × 3 recharge episodes in pybullet, ~20 s): the wait must end in
    KeyboardInterrupt within a second or two, and the worker must be gone.
    """
    experiment = prepare_experiment("recharge", ["episode.engine=pybullet"])
    setup = stage_setup(experiment, 0)
    genes = make_optimiser(experiment, setup.gmap, 0, None).ask()
    backend = ProcessPoolBackend(1)
    procs = list(backend._procs)
    backend.configure(setup)
    sent: list[float] = []

    def interrupt() -> None:
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})  # as a terminal leaves it
        time.sleep(2.0)
        sent.append(time.monotonic())
        signal.pthread_kill(threading.get_ident(), signal.SIGINT)  # this thread, not main

    handler = signal.signal(signal.SIGINT, signal.default_int_handler)
    helper = threading.Thread(target=interrupt)
    helper.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            backend.map([Chunk(0, np.arange(len(genes)), genes)])
        stopped = time.monotonic()
    finally:
        helper.join()
        backend.close()
        signal.signal(signal.SIGINT, handler)
    assert stopped - sent[0] < 5.0
    assert not any(p.is_alive() for p in procs)


def test_a_pybullet_world_holds_at_most_its_cap_and_the_fitness_does_not_change(
        recharge_setup, monkeypatch):
    """A wide ``evolution.batch`` (a kinematic co-evolution's 2,000) on pybullet is split into
    worlds of at most ``ENGINE_MAX_BATCH`` entries (~28 MB each), with the same fitness."""
    import evosub.run.evaluate as evaluate
    import evosub.worlds.engines as engines

    setup = replace(recharge_setup, engine="pybullet", batch=40)
    genes = _genes(setup, 3)  # 6 episodes
    uncapped = ChunkEvaluator(setup)
    try:
        whole = uncapped.evaluate(Chunk(0, np.arange(3), genes)).fitness
    finally:
        uncapped.close()
    built: list[int] = []

    def spy(spec, batch=1, engine="pybullet"):
        built.append(batch)
        return engines.make_world(spec, batch, engine)

    monkeypatch.setitem(engines.ENGINE_MAX_BATCH, "pybullet", 4)
    monkeypatch.setattr(evaluate, "make_world", spy)
    capped = ChunkEvaluator(setup)
    try:
        split = capped.evaluate(Chunk(0, np.arange(3), genes)).fitness
    finally:
        capped.close()
    assert built and max(built) <= 4  # 6 episodes in two worlds of 3, not one of 6
    np.testing.assert_array_equal(split, whole)
    assert engines.world_batch("kinematic", 2000) == 2000  # the kinematic engine is not capped
