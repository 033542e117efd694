"""Population vectors and differential-drive steering, shared by the stock modules.

The evolution-and-learning chapter steers several modules "in the direction of the population
vector resulting from
the activity of all sensors": the sum of the sensors' unit vectors weighted by reading.
"""

from __future__ import annotations

import numpy as np

from evosub.behaviours.channels import sensor_vectors


def population_vector(
    readings: np.ndarray, vectors: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Bearing (rad, left positive) and magnitude of the population vector of ``(P, 8)``.

    ``vectors``: the sensors' unit vectors (:func:`sensor_vectors`), which a caller stepping
    every control step computes once.
    """
    u = sensor_vectors() if vectors is None else vectors
    vx = (readings * u[:, 0]).sum(axis=1)
    vy = (readings * u[:, 1]).sum(axis=1)
    return np.arctan2(vy, vx), np.hypot(vx, vy)


def steer(bearing: np.ndarray, speed: float, gain: float = 1.0) -> np.ndarray:
    """Wheel commands ``(P, 2)`` that turn toward ``bearing`` while moving forward.

    Forward speed falls with ``cos(bearing)`` (zero for targets behind, so the robot
    turns on the spot first); the turn term saturates at 90° off the heading.
    """
    turn = np.clip(gain * bearing / (np.pi / 2), -1.0, 1.0) * max(speed, 0.3)
    forward = speed * np.clip(np.cos(bearing), 0.0, 1.0)
    wheels = np.stack([forward - turn, forward + turn], axis=1)
    return np.clip(wheels, -1.0, 1.0)
