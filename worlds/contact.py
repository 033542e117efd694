"""Robots touching robots: the ``contact`` event, one rule for every engine.

A pursuit ends "when the predator touched the prey" (the evolution-and-learning chapter §1.4).
Both engines already report ``collision`` (the body touches anything, walls included), but each
in its own way — pybullet from its contact points, the kinematic kernel from its gaps — and a
wall is no prey. ``contact`` is computed here, after the step, from the robots' centres alone:
two robots touch when their centres are no farther apart than the sum of their radii plus
:data:`TOLERANCE`. The same numbers in, the same answer out, whichever engine moved them; and
the kinematic kernel's hot loop is left as it is.
"""

from __future__ import annotations

import numpy as np

TOLERANCE = 0.001
"""m: the gap still counted as touching. pybullet reports a contact from a gap of about
0.8 mm (measured for the kinematic kernel's ``CONTACT``); two bodies pressed together by
pybullet's solver rest within a fraction of a millimetre of each other, so 1 mm catches them
without counting a robot that merely passes close."""


def robot_contact(xy: np.ndarray, radii: np.ndarray, tolerance: float = TOLERANCE) -> np.ndarray:
    """``(batch, robots)`` bool: the robot touches at least one other robot.

    Args:
        xy: ``(batch, robots, 2)`` centres.
        radii: ``(robots,)`` body radii.
        tolerance: Gap (m) still counted as touching.
    """
    n = xy.shape[1]
    if n < 2:
        return np.zeros(xy.shape[:2], dtype=bool)
    d = np.linalg.norm(xy[:, :, None, :] - xy[:, None, :, :], axis=-1)  # (P, R, R)
    reach = radii[:, None] + radii[None, :] + tolerance
    touching = (d <= reach) & ~np.eye(n, dtype=bool)
    return touching.any(axis=2)
