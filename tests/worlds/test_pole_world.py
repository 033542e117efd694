"""Cart-pole world: physics sanity, failure bounds, batch invariance, numpy only."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
from pole_helpers import balance

from evosub.worlds.pole import PoleBalancing, double_pole, single_pole


def test_unforced_pole_falls_away_from_upright_and_failure_is_counted():
    task = PoleBalancing(single_pole())
    task.reset(1)
    for _ in range(10):
        task.step(np.zeros(1))
    assert task.state[0, 2] > math.radians(4.5) and task.state[0, 3] > 0  # gravity wins
    steps = balance(single_pole(), lambda o: np.zeros(o.shape[0]), 1, 10_000)
    assert 10 < steps[0] < 200 and task.config.fail_angle_deg == 12.0


def test_upright_double_pole_at_rest_stays_at_rest():
    task = PoleBalancing(double_pole())
    task.reset(1, np.zeros((1, 6)))
    for _ in range(100):
        task.step(np.zeros(1))
    assert np.abs(task.state).max() < 1e-12 and not task.failed[0]


def test_pushing_the_cart_tilts_the_poles_back():
    task = PoleBalancing(double_pole())
    task.reset(1, np.zeros((1, 6)))
    task.step(np.ones(1))
    x, xd, t1, w1, t2, w2 = task.state[0]
    assert xd > 0 and x > 0 and w1 < 0 and w2 < 0  # the poles lag behind the cart


def test_a_linear_controller_balances_the_single_pole():
    gains = np.array([1.0, 1.0, 5.0, 1.0])
    steps = balance(single_pole(), lambda o: np.tanh(o @ gains), 1, 2_000)
    assert steps[0] == 2_000


def test_batch_equals_one_by_one_and_observations():
    rng = np.random.default_rng(0)
    init = rng.normal(0, 0.02, (5, 6))
    w = rng.normal(0, 1, (5, 6))

    def policy(o: np.ndarray, rows: slice) -> np.ndarray:
        return np.tanh((o * w[rows]).sum(axis=1))

    batch = balance(double_pole(), lambda o: policy(o, slice(None)), 5, 300, init)
    for i in range(5):
        one = balance(double_pole(), lambda o, i=i: policy(o, slice(i, i + 1)), 1, 300,
                      init[i : i + 1])
        assert one[0] == batch[i]
    assert double_pole().n_obs == 6 and double_pole(velocities=False).n_obs == 3
    task = PoleBalancing(double_pole(velocities=False))
    assert task.reset(2).shape == (2, 3)


def test_the_pole_world_runs_without_pybullet():
    """The cart-pole, its task and the episode runner need numpy only."""
    code = (
        "import sys; sys.modules['pybullet'] = None\n"
        "import numpy as np\n"
        "from evosub.worlds.pole import PoleWorld, single_pole\n"
        "from evosub.worlds.tasks import make_task\n"
        "world = PoleWorld(single_pole(max_steps=50), 2)\n"
        "task = make_task('single_pole', {'max_steps': 50}, life=50)\n"
        "task.reset(2)\n"
        "world.reset([0, 1])\n"
        "for _ in range(50):\n"
        "    world.step({'force': np.zeros((2, 1, 1))})\n"
        "    task.step({}, {}, {k: v[:, 0] for k, v in world.events().items()})\n"
        "print(task.fitness().tolist(), 'pybullet' in sys.modules and sys.modules['pybullet'])\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    steps, loaded = res.stdout.split("]")
    assert 0 < float(steps.strip("[").split(",")[0]) < 50 and loaded.strip() == "None"

