"""Scripted stock behaviours: wander, follow_light, recharge; geometry conventions."""

from __future__ import annotations

import numpy as np

from evosub.behaviours import FOLLOW_LIGHT, RECHARGE, WANDER, population_vector

ON = np.r_[np.zeros(9), 10.0]


def test_population_vector_bearing_convention():
    light = np.zeros((3, 8))
    light[0, 0] = 1.0  # left sensor (+90 deg)
    light[1, 5] = 1.0  # right sensor (-90 deg)
    light[2, 2:4] = 1.0  # the two centre sensors
    bearing, mag = population_vector(light)
    assert np.allclose(bearing, [np.pi / 2, -np.pi / 2, 0.0])
    assert np.allclose(mag[:2], 1.0)


def test_wander_goes_straight():
    m = WANDER(speed=0.7, activation_params=ON)
    m.reset(2)
    _, cmd, _ = m.step({"ir": np.zeros((2, 8))})
    assert cmd["wheels"].tolist() == [[0.7, 0.7]] * 2


def test_follow_light_turns_toward_the_light():
    m = FOLLOW_LIGHT(activation_params=np.r_[np.zeros(10), 10.0])
    m.reset(3)
    light = np.zeros((3, 8))
    light[0, 0:2] = 1.0  # light on the left
    light[1, 4:6] = 1.0  # on the right
    light[2, 2:4] = 1.0  # straight ahead
    _, cmd, _ = m.step({"light": light, "battery": np.zeros((3, 1))})
    left, right, ahead = cmd["wheels"]
    assert left[1] > left[0]  # right wheel faster: turns left
    assert right[0] > right[1]
    assert np.isclose(ahead[0], ahead[1]) and ahead[0] > 0


def test_recharge_freezes_everything_until_full():
    m = RECHARGE(activation_params=RECHARGE.suggested_activation_params())
    m.reset(1)
    obs = {"ir": np.zeros((1, 8)), "floor": np.ones((1, 1)), "battery": np.array([[0.3]])}
    levels = []
    for battery in [0.3, 0.6, 0.8, 0.95, 0.989, 0.995, 0.995]:
        obs["battery"] = np.array([[battery]])
        level, cmd, _ = m.step(obs)
        levels.append(float(level[0]))
        if level[0] > 0.5:
            assert cmd["wheels"].tolist() == [[0.0, 0.0]]
    # the network alone turns off above ~0.7; the latch keeps it on until 0.99
    assert [lv > 0.5 for lv in levels] == [True] * 5 + [False] * 2
    # off the charger the latch does not hold
    m.reset(1)
    obs["battery"] = np.array([[0.3]])
    m.step(obs)
    obs["floor"] = np.zeros((1, 1))
    obs["battery"] = np.array([[0.8]])
    level, _, _ = m.step(obs)
    assert level[0] < 0.5


def test_recharge_drives_all_motors_and_defers_them():
    m = RECHARGE(activation_params=ON)
    assert m.drives == ("wheels", "gripper")
    m.reset(1)
    out = m.act({"battery": np.zeros((1, 1)), "floor": np.ones((1, 1))}, np.array([True]))
    assert out.defer["wheels"].all() and out.defer["gripper"].all()


def test_avoid_is_idle_where_nothing_is_near_whatever_its_genes():
    """The evolution-and-learning chapter §1.5.1: avoid reads the proximity sensors and minimises
    their activation; with
    nothing near it has nothing to do — even genes that say "always active" leave it off."""
    from evosub.behaviours import AVOID

    m = AVOID(activation_params=ON)
    m.reset(3, [np.random.default_rng(i) for i in range(3)])
    ir = np.zeros((3, 8))
    ir[1, 2] = 0.04  # below `near` (0.05): noise, not an obstacle
    ir[2, 2] = 0.3  # a wall ahead
    level, cmd, _ = m.step({"ir": ir})
    assert level.tolist()[:2] == [0.0, 0.0]
    assert level[2] > 0.99
    # the legacy setting (a version-1 controller file) acts in free space as before
    legacy = AVOID(activation_params=ON, near=-1.0)
    legacy.reset(1, [np.random.default_rng(0)])
    assert legacy.step({"ir": np.zeros((1, 8))})[0][0] > 0.99
