"""The behaviour-switching paper's generators: the 94-bit switch picks the module it should, the
Q-learner updates by its formula, the fixed avoidance network and the approach steering."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from evosub.behaviours.gen_switching import (
    SWITCH_BITS,
    GoalApproachGenerator,
    MLPGenerator,
    QLearner,
    SwitchNetwork,
)
from evosub.commands.prepare import prepare_experiment

ROOT = Path(__file__).resolve().parents[2]


def _reference_switch(bits: np.ndarray, ir: np.ndarray, goal: np.ndarray) -> float:
    """The switching network of the docstring, written out unit by unit for one entry."""
    w = np.where(bits >= 0, 1.0, -1.0)
    modules = [w[6 * i: 6 * i + 6] for i in range(11)]
    sides = [0, 0, 0, 1, 1, 1, 1, 0]

    def unit(x0: float, x1: float, m: np.ndarray) -> float:
        h0 = np.tanh(x0 * m[0] + x1 * m[1])
        h1 = np.tanh(x0 * m[2] + x1 * m[3])
        return float(np.tanh(h0 * m[4] + h1 * m[5]))

    signs = w[66:82]
    out1 = [unit(ir[i] * signs[2 * i], goal[sides[i]] * signs[2 * i + 1], modules[i])
            for i in range(8)]
    stage = w[82:90]
    out2 = []
    for k in range(2):  # g8 reads g0-g3, g9 reads g4-g7
        o = out1[4 * k: 4 * k + 4]
        s = stage[4 * k: 4 * k + 4]
        out2.append(unit(o[0] * s[0] + o[1] * s[1], o[2] * s[2] + o[3] * s[3], modules[8 + k]))
    f = w[90:94]
    final = unit(out2[0] * f[0] + out2[1] * f[1], out2[0] * f[2] + out2[1] * f[3], modules[10])
    return 1.0 if final > 0 else 0.0


def test_the_switch_network_is_the_documented_network_of_94_one_bit_weights():
    rng = np.random.default_rng(3)
    net = SwitchNetwork()
    assert net.n_params == SWITCH_BITS == 94 and net.gene_spec()[0].bits == 1
    bits = rng.choice([-1.0, 1.0], (64, SWITCH_BITS))
    ir = rng.random((64, 8)) * (rng.random((64, 8)) < 0.5)
    goal = rng.integers(0, 2, (64, 2)).astype(float)
    net.set_params(bits)
    got = net.choose(ir, goal)
    want = [_reference_switch(bits[i], ir[i], goal[i]) for i in range(64)]
    np.testing.assert_array_equal(got, want)
    assert 0 < got.sum() < 64  # both choices occur: the comparison is not vacuous
    assert net.choose(np.zeros((64, 8)), np.zeros((64, 2))).sum() == 0  # nothing sensed: avoid


def test_the_switch_picks_the_module_that_drives_the_wheels():
    experiment = prepare_experiment(str(ROOT / "experiments" / "r9_switch.yaml"))
    controller = experiment.make_controller()
    rng = np.random.default_rng(0)
    p = 200
    bits = rng.choice([-1.0, 1.0], (p, SWITCH_BITS))
    controller.set_parameters(generator_params={"switch": bits})
    controller.reset(p, [np.random.default_rng(i) for i in range(p)], scope="epoch")
    names = list(controller.names)
    previous = np.zeros(p)
    for t in range(4):
        obs = {"ir": rng.random((p, 8)) * (rng.random((p, 8)) < 0.4),
               "goal": rng.integers(0, 2, (p, 2)).astype(float),
               "light": np.zeros((p, 8)), "floor": np.zeros((p, 1)),
               "battery": np.ones((p, 1)), "goal_reached": np.zeros((p, 1)),
               "touch": np.zeros((p, 1))}
        net = controller.modules[names.index("switch")].generator
        choice = net.choose(obs["ir"], obs["goal"])
        controller.step(obs)
        if t > 0:  # a signal reaches the other modules one step later
            winner = controller.info.winners[:, 0]
            expected = np.where(previous == 1.0, names.index("approach"), names.index("avoid"))
            np.testing.assert_array_equal(winner, expected)
        previous = choice
    assert 0 < previous.sum() < p


def test_q_learning_updates_by_its_formula():
    q = QLearner(alpha=0.3, gamma=0.9, epsilon=0.0)
    q.reset(2, [np.random.default_rng(0), np.random.default_rng(1)], scope="epoch")
    table = np.random.default_rng(5).normal(size=(2, 64, 4))
    q.import_state({"q": table})
    q.reset(np.ones(2, bool), scope="epoch")
    free = {"ir": np.zeros((2, 8)), "goal": np.array([[1.0, 0.0], [0.0, 1.0]]),
            "goal_reached": np.zeros((2, 1)), "touch": np.zeros((2, 1))}
    out = q(free, np.ones(2, bool))
    s0 = q.state(free["ir"], free["goal"])
    assert s0.tolist() == [16, 32]
    a0 = np.argmax(table[np.arange(2), s0], axis=1)  # epsilon 0: greedy
    np.testing.assert_array_equal(out.commands["wheels"], q.actions[a0])
    bumped = {"ir": np.array([[0, 0, 0.5, 0.5, 0, 0, 0, 0], [0.9, 0, 0, 0, 0, 0, 0, 0]]),
              "goal": np.zeros((2, 2)), "goal_reached": np.array([[0.0], [1.0]]),
              "touch": np.array([[1.0], [0.0]])}
    s1 = q.state(bumped["ir"], bumped["goal"])
    assert s1.tolist() == [2 + 4, 1]
    q(bumped, np.ones(2, bool))
    for i, r in enumerate([-1.0, 1.0]):
        old = table[i, s0[i], a0[i]]
        want = old + 0.3 * (r + 0.9 * table[i, s1[i]].max() - old)
        assert q.q[i, s0[i], a0[i]] == pytest.approx(want, abs=1e-12)
        changed = np.argwhere(q.q[i] != table[i])
        assert changed.tolist() == [[s0[i], a0[i]]]  # nothing else moved


def test_the_q_table_lasts_the_trials_of_an_epoch_and_is_cleared_by_a_new_one():
    q = QLearner()
    q.reset(1, [np.random.default_rng(0)], scope="epoch")
    q.q[0, 3, 1] = 2.0
    q.reset(np.ones(1, bool), scope="episode")
    assert q.q[0, 3, 1] == 2.0
    q.reset(np.ones(1, bool), scope="epoch")
    assert q.q[0, 3, 1] == 0.0


def test_a_fixed_avoidance_network_has_no_genes_and_computes_its_formula():
    rng = np.random.default_rng(2)
    weights = rng.normal(size=57)
    net = MLPGenerator(weights=weights.tolist())
    assert net.n_params == 0 and net.gene_spec() == []
    assert MLPGenerator().n_params == 57
    ir = rng.random((3, 8))
    net.reset(3)
    got = net({"ir": ir}, np.ones(3, bool)).commands["wheels"]
    w1, w2 = weights[:45].reshape(5, 9), weights[45:].reshape(2, 6)
    for i in range(3):
        h = 1 / (1 + np.exp(-(w1 @ np.append(ir[i], 1.0))))
        y = 2 / (1 + np.exp(-(w2 @ np.append(h, 1.0)))) - 1
        np.testing.assert_allclose(got[i], y, atol=1e-12)
    with pytest.raises(ValueError, match="expected 57 values"):
        MLPGenerator(weights=[0.0] * 56)


def test_approach_slows_the_wheel_on_the_goals_side():
    gen = GoalApproachGenerator(speed=1.0, turn=0.8)
    goal = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [0.0, 0.0]])
    wheels = gen({"goal": goal}, np.ones(4, bool)).commands["wheels"]
    np.testing.assert_allclose(wheels, [[0.2, 1.0], [1.0, 0.2], [1.0, 1.0], [1.0, 1.0]])
