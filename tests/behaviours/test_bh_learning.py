"""The adaptive modules learn during life on synthetic stand-ins (the evolution-and-learning
chapter fig. 1.17-1.21)."""

from __future__ import annotations

import numpy as np
from bh_world import Box2D, Encounters, object_pattern, wall_pattern

from evosub.behaviours import AVOID, IDENTIFY, WANDER, Module

ALWAYS_ON = [0.0] * 9 + [10.0]
NEVER_IDLE = -1.0
"""``near`` for the learning rule alone: avoid acts every step, free space too, as it learns
(the stock avoid is idle where nothing is near; tested in test_bh_stock.py)."""


def run_avoid(module: Module, steps: int, seed: int, p: int = 8, size: float = 0.7):
    module.reset(p, [np.random.default_rng(seed * 100 + i) for i in range(p)])
    world = Box2D(p, np.random.default_rng(seed), size=size, sensor_range=0.3)
    perf = np.empty((steps, p))
    for t in range(steps):
        _, cmd, sig = module.step({"ir": world.ir()})
        world.apply(cmd["wheels"])
        perf[t] = sig["avoid.performance"][:, 0]
    return perf, world


def test_avoid_reinforcement_average_climbs_above_zero():
    learner = run_avoid(AVOID(activation_params=ALWAYS_ON, near=NEVER_IDLE), 600, seed=0)[0]
    frozen = run_avoid(
        AVOID(learning="off", activation_params=ALWAYS_ON, near=NEVER_IDLE), 600, seed=0)[0]
    # the untrained (uniform random) policy scores about zero in this cramped box
    assert abs(frozen[-100:].mean()) < 0.15
    assert learner[-100:].mean() > 0.4
    assert (learner[-100:].mean(axis=0) > 0.0).all()  # every entry climbed above zero
    assert learner[-100:].mean() > learner[30:60].mean()


def test_avoid_learned_policy_backs_or_turns_at_a_wall():
    m = AVOID(activation_params=ALWAYS_ON, near=NEVER_IDLE)
    run_avoid(m, 600, seed=1)
    ahead = np.zeros((8, 8))
    ahead[:, 2:4] = 0.9
    pi = m.generator.policy(ahead)
    assert (pi[:, 0] < 0.25).all()  # "forward" is unlikely with a wall dead ahead
    assert pi[:, 1:].sum(axis=1).mean() > 0.9


def test_avoid_pretrain_export_import_pause_and_auto_resume():
    trained = AVOID(activation_params=ALWAYS_ON, near=NEVER_IDLE)
    run_avoid(trained, 400, seed=2, size=1.0)
    weights = trained.generator.export_state()["weights"]
    # a pretrained module starts paused ("auto") and keeps its imported weights ...
    pre = AVOID(learning="auto", activation_params=ALWAYS_ON, near=NEVER_IDLE)
    pre.generator.import_state({"weights": weights[0]})
    pre.reset(8)
    assert not pre.generator.learning.any()
    assert np.array_equal(pre.generator.weights, np.broadcast_to(weights[0], (8, 4, 9)))
    # ... and resumes learning by itself when its indicator drops below the threshold:
    # a blank (untrained) policy in the cramped box scores below a 0.3 threshold.
    blank = AVOID(learning="auto", resume_below=0.3, activation_params=ALWAYS_ON, near=NEVER_IDLE)
    perf, _ = run_avoid(blank, 200, seed=3)
    assert blank.generator.learning.any()
    never = AVOID(learning="off", resume_below=0.3, activation_params=ALWAYS_ON, near=NEVER_IDLE)
    run_avoid(never, 200, seed=3)
    assert not never.generator.learning.any()
    assert np.array_equal(never.generator.weights, np.zeros((8, 4, 9)))


def run_identify(module: Module, env: Encounters, steps: int) -> np.ndarray:
    perf = np.empty((steps, env.batch))
    for t in range(steps):
        _, cmd, sig = module.step(env.observe())
        env.apply(cmd["gripper"], module.generator.done)
        perf[t] = sig["identify.performance"][:, 0]
    return perf


def test_identify_learns_objects_from_walls_and_readapts_to_bigger_objects():
    p = 8
    m = IDENTIFY(activation_params=[0.0] * 10 + [10.0])
    m.reset(p)
    env = Encounters(p, np.random.default_rng(0), object_width=1)
    perf = run_identify(m, env, 800)
    rng = np.random.default_rng(9)
    assert (m.generator.classify(object_pattern(1, rng, p)) > 0.7).all()
    assert (m.generator.classify(wall_pattern(rng, p)) < 0.3).all()
    assert perf[-1].mean() > 0.8 and perf[-1].mean() > perf[60].mean()
    # bigger objects (three sensors lit) are at first mostly taken for walls ...
    before = m.generator.classify(object_pattern(3, rng, p))
    assert before.mean() < 0.45 and (before < 0.5).sum() >= p - 1
    env.object_width = 3
    run_identify(m, env, 800)
    # ... and the module re-adapts on its own, without forgetting walls
    assert (m.generator.classify(object_pattern(3, rng, p)) > 0.5).all()
    assert (m.generator.classify(wall_pattern(rng, p)) < 0.5).all()


def test_identify_emits_object_class_only_for_detected_things():
    m = IDENTIFY(activation_params=[0.0] * 10 + [10.0])
    m.generator.import_state({"weights": np.r_[np.zeros(8), 2.0]})
    m.reset(2)
    ir = np.zeros((2, 8))
    ir[1, 2] = 0.9
    _, _, sig = m.step({"ir": ir, "barrier": np.zeros((2, 1)), "gripper_state": np.zeros((2, 2))})
    cls = sig["identify.object_class"]
    assert cls[0].tolist() == [0.0, 0.0]
    assert cls[1, 0] > 0.8 and np.isclose(cls[1].sum(), 1.0)


def test_adaptive_wander_learns_to_go_straight_and_fast():
    p = 4
    m = WANDER(adaptive=True, activation_params=ALWAYS_ON)
    m.reset(p, [np.random.default_rng(i) for i in range(p)])
    speeds = []
    for _ in range(1500):
        _, cmd, _ = m.step({"ir": np.zeros((p, 8))})
        speeds.append(cmd["wheels"].mean(axis=1))
    speeds = np.array(speeds)
    assert abs(speeds[:5].mean()) < 0.3  # starts at zero weights: noise around 0
    assert speeds[-200:].mean() > 0.5
    assert speeds[-200:].mean() > speeds[:50].mean() + 0.2


def test_identify_with_hypothesis_near_says_graspable_only_close_up_and_wall_at_any_distance():
    m = IDENTIFY(activation_params=[0.0] * 10 + [-10.0], hypothesis_near=True)  # never active
    m.reset(3)
    ir = np.zeros((3, 8))
    ir[0, 2] = 0.3  # something far: weak readings
    ir[1, 2] = 0.9  # something at the hypothesis distance (near, 0.5 by default)
    for graspable in (True, False):
        m.generator.import_state({"weights": np.r_[np.zeros(8), 2.0 if graspable else -2.0]})
        _, _, sig = m.step({"ir": ir, "barrier": np.zeros((3, 1)),
                            "gripper_state": np.zeros((3, 2))})
        cls = sig["identify.object_class"]
        assert cls[2].tolist() == [0.0, 0.0]  # nothing there
        assert cls[0, 0] == 0.0  # far: no graspable evidence, whatever the classifier says
        assert np.isclose(cls[0, 1], 1.0 - sigmoid_of(2.0 if graspable else -2.0))
        assert np.isclose(cls[1].sum(), 1.0) and (cls[1, 0] > 0.8) == graspable


def sigmoid_of(x: float) -> float:
    return float(1.0 / (1.0 + np.exp(-x)))


def test_identify_with_scale_to_near_classifies_the_pattern_seen_from_afar_by_its_shape():
    # a classifier that learned close up (front max at near = 0.8): the two central sensors
    # say "small object", their neighbours "wall"
    weights = np.r_[0.0, -4.0, 2.0, 2.0, -4.0, 0.0, 0.0, 0.0, 1.0]
    ir = np.zeros((3, 8))
    ir[0, 1:5] = 0.2  # a wall from afar: four sensors, weakly
    ir[1, 2:4] = 0.2  # a small object from afar: the central two, weakly
    ir[2, 1:5] = 0.8  # the wall at the distance the classifier learned at
    walls = {}
    for scale in (True, False):
        m = IDENTIFY(activation_params=[0.0] * 10 + [-10.0], hypothesis_near=True,
                     near=0.8, scale_to_near=scale)  # never active: only its signal is read
        m.reset(3)
        m.generator.import_state({"weights": weights})
        _, _, sig = m.step({"ir": ir, "barrier": np.zeros((3, 1)),
                            "gripper_state": np.zeros((3, 2))})
        walls[scale] = sig["identify.object_class"][:, 1]
    assert walls[True][0] > 0.85 and walls[False][0] < 0.5  # unscaled the far wall is unsure
    assert walls[True][1] < 0.05 and walls[False][1] < 0.2  # the object is no wall either way
    assert walls[True][2] == walls[False][2] > 0.85  # close up nothing changes


def test_identify_with_keep_lowered_leaves_the_arm_down_on_a_graspable_object():
    from test_bh_gripper import Bench, drive, order

    for keep in (True, False):
        m = IDENTIFY(activation_params=[0.0] * 10 + [10.0], near=0.5, keep_lowered=keep)
        m.reset(1)
        bench = Bench(1, d=0.07, arm=0.0, fingers=0.0, barrier=False)
        phases, _ = drive(m, bench, [0.0, 0.0], 20, grasp=True)
        assert order(phases)[:3] == ["approach", "lower", "probe"] and phases[-1] == "done"
        assert m.generator.probes[0].tolist() == [1, 0]  # one object explored, no wall
        if keep:  # the object stays between the lowered, open fingers for grasp to close on
            assert "retract" not in phases
            assert bench.barrier.all() and bench.state[0].tolist() == [1.0, 0.0]
        else:
            assert "retract" in phases and bench.state[0, 0] == 0.0


def test_identify_with_idle_when_clear_stays_inactive_with_nothing_in_front():
    ir = np.zeros((2, 8))
    ir[1, 2] = 0.5  # something in front of entry 1 only
    obs = {"ir": ir, "barrier": np.zeros((2, 1)), "gripper_state": np.zeros((2, 2))}
    for flag in (True, False):
        m = IDENTIFY(activation_params=[0.0] * 10 + [10.0], idle_when_clear=flag)  # always on
        m.reset(2)
        level = m.compute_activation(obs)
        assert level[1] > 0.9  # something to explore: active either way
        assert (level[0] < 0.1) == flag  # nothing in front: idle with the hook only


def test_identify_with_idle_when_holding_never_probes_with_an_object_held():
    """Holding an object before a wall, an always-on identify opens its fingers to probe and
    drops the object where it stands; with the hook it stays idle, the object stays held,
    and it still tells release that the thing in front is a wall."""
    from test_bh_gripper import Bench

    for flag in (True, False):
        m = IDENTIFY(activation_params=[0.0] * 10 + [10.0], near=0.5, idle_when_holding=flag)
        m.reset(1)
        m.generator.import_state({"weights": np.r_[np.zeros(8), -5.0]})  # says "wall"
        bench = Bench(1, d=0.07, arm=0.0, fingers=1.0, barrier=True)  # arm up, object held
        phases, levels = [], []
        for _ in range(20):
            obs = {k: v for k, v in bench.obs([0.0, 0.0]).items() if k in m.channels}
            level, cmd, sig = m.step(obs)
            active = (level > 0.5)[:, None]  # the gripper holds its command where inactive
            bench.apply(np.where(active, cmd["wheels"], 0.0),
                        np.where(active, cmd["gripper"], bench.state), grasp=False)
            phases.append(m.generator.phase_names()[0])
            levels.append(level[0])
        if flag:
            assert set(phases) == {"idle"} and max(levels) < 0.1
            assert bench.barrier.all() and bench.state[0].tolist() == [0.0, 1.0]
            assert sig["identify.object_class"][0, 1] > 0.9  # the wall, for release
        else:  # the probe lowers the arm and opens the fingers: the object is dropped
            assert "probe" in phases and not bench.barrier.any()
