"""Sensor response models, in numpy, apart from pybullet.

pybullet answers the geometric questions (how far along each ray is the first
hit? is the light behind a wall?); everything that turns those answers into
readings lives here, vectorised over any leading batch axes, so that a second,
kinematic simulation tier can share the very same models (docs/architecture.md, "Performance").
"""

from __future__ import annotations

import numpy as np

from evosub.robots.model import RobotModel


def ir_readings(fractions: np.ndarray, model: RobotModel) -> np.ndarray:
    """Proximity readings in [0, 1] from ray hit fractions.

    Args:
        fractions: ``(..., sensors, rays)`` hit fractions of rays cast from the
            body's centre to the rim plus the IR range (1 = no hit).
        model: the robot model (radius, range, response).

    Returns:
        ``(..., sensors)``: each sensor reads its nearest ray. With
        ``L = radius + range`` a hit at fraction ``f`` lies ``f L - radius``
        from the rim; the model's response table maps that gap to the reading
        (linear interpolation), or, without a table, the closeness
        ``1 - gap / range = L (1 - f) / range`` raised to the model's exponent
        is the reading: 0 beyond the range, 1 at the rim.
    """
    reach = model.radius + model.ir.range
    if model.ir.response is not None:
        gaps, readings = model.ir.response_table()
        return np.interp(fractions.min(axis=-1) * reach - model.radius, gaps, readings)
    closeness = np.clip((1.0 - fractions.min(axis=-1)) * (reach / model.ir.range), 0.0, 1.0)
    if model.ir.exponent != 1.0:
        closeness = closeness**model.ir.exponent
    return closeness


def light_readings(
    sensor_x: np.ndarray,
    sensor_y: np.ndarray,
    sensor_z: float,
    axis_x: np.ndarray,
    axis_y: np.ndarray,
    lights: np.ndarray,
    visible: np.ndarray,
    aperture_deg: float,
) -> np.ndarray:
    """Ambient-light readings in [0, 1].

    Args:
        sensor_x, sensor_y: ``(..., S)`` sensor positions; ``sensor_z`` their height.
        axis_x, axis_y: ``(..., S)`` the unit vector each sensor faces.
        lights: ``(L, 5)`` rows of x, y, z, intensity, falloff distance.
        visible: ``(..., S or 1, L)`` whether the line to the light is free of walls.
        aperture_deg: the sensor's field of view.

    Returns:
        ``(..., S)``: the sum over visible lights of
        ``intensity * cos(angle) / (1 + (distance / falloff)**2)`` for lights
        within half the aperture of the sensor's axis, clipped to [0, 1].
    """
    dx = lights[:, 0] - sensor_x[..., None]  # (..., S, L)
    dy = lights[:, 1] - sensor_y[..., None]
    dz2 = (lights[:, 2] - sensor_z) ** 2
    dist2 = dx * dx + dy * dy + dz2
    cos_angle = (dx * axis_x[..., None] + dy * axis_y[..., None]) / np.sqrt(
        np.maximum(dist2, 1e-18)
    )
    threshold = max(np.cos(np.radians(aperture_deg / 2)), 0.0)
    falloff = lights[:, 3] / (1.0 + dist2 / lights[:, 4] ** 2)
    received = np.where(visible & (cos_angle >= threshold), cos_angle * falloff, 0.0)
    return np.minimum(received.sum(-1), 1.0)


def add_noise(values: np.ndarray, amplitude: float, rng: np.random.Generator) -> np.ndarray:
    """Uniform noise of ± ``amplitude`` (the CTRNN paper uses 5 %), clipped to [0, 1]."""
    noise = rng.uniform(-amplitude, amplitude, size=values.shape)
    return np.clip(values + noise, 0.0, 1.0)
