"""The Ray backend: on a local Ray cluster the test starts itself, the fitness is the
in-process fitness bit for bit, and a worker killed mid-generation changes nothing."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from dataclasses import replace

import numpy as np
import pytest
import ray

from evosub.adapters.ray_backend import RayBackend
from evosub.run.backends import InProcessBackend, make_backend
from evosub.run.evaluate import Evaluator
from evosub.run.setup import stage_setup
from evosub.spec.experiment import load_experiment


@pytest.fixture(scope="module")
def local_ray():
    """One local Ray instance for the module's tests (starting one takes seconds)."""
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
             configure_logging=False)
    yield
    ray.shutdown()


def _fitness(backend, setup, genes, generation=3):
    evaluator = Evaluator(backend)
    try:
        evaluator.configure(setup)
        return evaluator.evaluate(genes, generation=generation)
    finally:
        evaluator.close()


def _setup(steps: int):
    setup = stage_setup(load_experiment("recharge"), 0, trials=2, batch=40)
    return replace(setup, run_seed=7).with_steps(steps)


def test_ray_fitness_is_the_in_process_fitness(local_ray):
    setup = _setup(25)
    genes = setup.gmap.layout.random(np.random.default_rng(11), 5)
    expected = _fitness(InProcessBackend(), setup, genes)
    got = _fitness(make_backend(2, "ray"), setup, genes)
    assert got.shape == (5, 2) and expected.std() > 0
    np.testing.assert_array_equal(got, expected)


def test_a_worker_killed_mid_generation_is_retried_and_changes_nothing(local_ray):
    setup = _setup(200)
    genes = setup.gmap.layout.random(np.random.default_rng(12), 6)
    expected = _fitness(InProcessBackend(), setup, genes)
    backend = RayBackend(2)
    evaluator = Evaluator(backend)
    try:
        evaluator.configure(setup)
        evaluator.evaluate(genes[:2], generation=0)  # the actors are up and compiled
        victim = backend.actors[0]
        pid = ray.get(victim.pid.remote())
        out: dict = {}
        worker = threading.Thread(target=lambda: out.update(f=evaluator.evaluate(genes, 3)))
        worker.start()
        time.sleep(0.5)  # the generation is under way
        os.kill(pid, signal.SIGKILL)
        worker.join(timeout=120)
        assert not worker.is_alive()
        assert ray.get(victim.pid.remote()) != pid  # Ray restarted the killed worker
    finally:
        evaluator.close()
    np.testing.assert_array_equal(out["f"], expected)


def test_an_unknown_backend_is_one_line_before_anything_is_written(tmp_path):
    out = tmp_path / "run"
    done = subprocess.run(
        [sys.executable, "-m", "evosub.cli", "evolve", "recharge", "--out", str(out),
         "--backend", "rya", "--generations", "1"],
        capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [
        "--backend: unknown backend 'rya' (did you mean 'ray'? expected one of: process, ray)"]
    assert not out.exists()
