"""Recharge's latch is exclusive: once recharge has control on the charger nothing breaks it
off before the battery is full (the evolution-and-learning chapter §1.5.1, "freezes every motor
activity until the
battery charge indicator is on the full zone")."""

from __future__ import annotations

import numpy as np
from arb_stock import ORDER

from evosub.arbitration import Controller
from evosub.behaviours import STOCK_MODULES

ON = 10.0  # a bias that keeps a module's activation near 1


def always_on(name: str):
    cls = STOCK_MODULES[name]
    n = cls().n_params
    return cls(activation_params=np.r_[np.zeros(n - 1), ON])


def everyone_inhibits_recharge(**recharge_config) -> Controller:
    """All seven stock modules, each always active, each linked to recharge (and recharge to
    nobody): without the lock, recharge is suppressed at every step."""
    mods = [always_on(n) for n in ORDER if n != "recharge"]
    n = STOCK_MODULES["recharge"]().n_params
    # recharge itself: active only when the battery is low (weight -20 on battery, bias 10)
    rc_params = np.zeros(n)
    rc_params[6], rc_params[-1] = -20.0, 10.0
    mods.insert(0, STOCK_MODULES["recharge"](activation_params=rc_params, **recharge_config))
    links = [(m.name, "recharge") for m in mods[1:]]
    return Controller(mods, links)


def obs(battery: float, floor: float = 1.0) -> dict[str, np.ndarray]:
    ir = np.zeros((1, 8))
    ir[0, 2:4] = 0.5  # something ahead, so avoid, identify, grasp have a reason to act
    return {"ir": ir, "light": np.full((1, 8), 0.5), "floor": np.array([[floor]]),
            "battery": np.array([[battery]]), "barrier": np.ones((1, 1)),
            "gripper_state": np.array([[1.0, 1.0]])}


def recharge_wins(ctl: Controller) -> bool:
    return bool((ctl.info.winners[0] == 0).all())  # wheels and gripper


def test_a_recharge_started_holds_every_motor_until_full_against_every_module():
    ctl = everyone_inhibits_recharge()
    ctl.reset(1, [np.random.default_rng(0)])
    # without control yet, recharge is inhibited by everyone: it cannot start
    ctl.step(obs(0.2))
    assert not recharge_wins(ctl)
    # give it control once (as an uninhibited recharge would take it) ...
    ctl.modules[0].in_control[:] = True
    held = []
    for battery in [0.2, 0.5, 0.8, 0.95, 0.98, 0.995, 0.995]:
        cmd = ctl.step(obs(battery))
        held.append(recharge_wins(ctl))
        if held[-1]:
            assert cmd["wheels"].tolist() == [[0.0, 0.0]]
    # ... then it keeps the wheels and the gripper until the battery reads full (0.99)
    assert held == [True] * 5 + [False] * 2


def test_the_lock_never_holds_off_the_charger():
    ctl = everyone_inhibits_recharge()
    ctl.reset(1, [np.random.default_rng(0)])
    ctl.modules[0].in_control[:] = True
    ctl.step(obs(0.2, floor=0.0))
    assert not recharge_wins(ctl)


def test_a_non_exclusive_latch_is_broken_off_as_in_version_1_files():
    ctl = everyone_inhibits_recharge(exclusive=False)
    ctl.reset(1, [np.random.default_rng(0)])
    ctl.modules[0].in_control[:] = True
    ctl.step(obs(0.5))
    assert not recharge_wins(ctl)
