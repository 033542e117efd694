"""R4's world pays what the chapter's predators learn: a hand-set predator that steers at the
darkest part of its view catches a still prey quickly and a wandering prey less quickly
(benchmarks/r4_pursuit_check.py, whose docstring has the full table on both engines)."""

from __future__ import annotations

import numpy as np
from script_loader import load_script

check = load_script("benchmarks/r4_pursuit_check.py")

N = 20


def test_a_still_prey_is_caught_quickly_and_a_wandering_one_less_quickly():
    still = check.tournaments("still", N, "kinematic")
    wandering = check.tournaments("wandering", N, "kinematic")
    # 18 cm between the bodies at 8 cm/s is 23 steps; turning to find the prey adds the rest
    assert (still < 80).all() and still.min() >= 20
    # measured (20 tournaments): 40.5 against 109.0 steps; 3 wandering prey never caught
    assert wandering.mean() > still.mean() + 30
    assert (wandering == 500).any()


def test_pybullet_catches_the_still_prey_as_the_kinematic_engine_does():
    kinematic = check.tournaments("still", N, "kinematic")
    pybullet = check.tournaments("still", N, "pybullet")
    assert np.abs(pybullet - kinematic).max() <= 2, (pybullet, kinematic)
