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
    # np.minimum/np.maximum rather than np.clip: the same values without clip's Python
    # wrapper, which costs more than the arithmetic at a population's batch size
    turn = np.minimum(np.maximum(gain * bearing / (np.pi / 2), -1.0), 1.0) * max(speed, 0.3)
    forward = speed * np.minimum(np.maximum(np.cos(bearing), 0.0), 1.0)
    wheels = np.empty((bearing.shape[0], 2))
    np.subtract(forward, turn, out=wheels[:, 0])
    np.add(forward, turn, out=wheels[:, 1])
    return np.minimum(np.maximum(wheels, -1.0, out=wheels), 1.0, out=wheels)
