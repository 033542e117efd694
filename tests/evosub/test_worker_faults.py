"""A pool worker that dies (``kill -9``) or stops answering (``SIGSTOP``) is replaced and its
chunk evaluated again: the fitness is the same as with no fault, and a stopped worker is found
within a bounded time — real processes, real signals."""

from __future__ import annotations

import os
import signal
import time
from dataclasses import replace

import numpy as np
import pytest

from evosub.run.backends import STOPPED_SECONDS, InProcessBackend, ProcessPoolBackend
from evosub.run.evaluate import Evaluator
from evosub.run.setup import stage_setup
from evosub.spec.experiment import load_experiment


@pytest.fixture(scope="module")
def setup():
    experiment = load_experiment("recharge")
    return replace(stage_setup(experiment, 0, trials=2, batch=40), run_seed=7).with_steps(25)


def _evaluate(backend, setup, genes, fault=None):
    evaluator = Evaluator(backend)
    try:
        evaluator.configure(setup)
        victim = None
        if fault is not None:
            victim = backend._procs[1].pid
            os.kill(victim, fault)  # after configure, before the chunk is sent
        start = time.monotonic()
        result = evaluator.evaluate(genes, generation=3)
        took = time.monotonic() - start
        replaced = victim is not None and backend._procs[1].pid != victim
        return result, took, replaced
    finally:
        evaluator.close()


@pytest.mark.parametrize("fault", [signal.SIGKILL, signal.SIGSTOP], ids=["kill", "stop"])
def test_a_lost_worker_is_replaced_and_the_fitness_is_unchanged(setup, fault, caplog):
    genes = setup.gmap.layout.random(np.random.default_rng(11), 5)
    reference, _, _ = _evaluate(InProcessBackend(), setup, genes)
    result, took, replaced = _evaluate(ProcessPoolBackend(2), setup, genes, fault)
    np.testing.assert_array_equal(result, reference)
    assert replaced
    assert any("replacing it" in r.message for r in caplog.records)
    if fault == signal.SIGSTOP:  # found within the bound, plus a new worker's start-up
        assert STOPPED_SECONDS <= took < STOPPED_SECONDS + 60
