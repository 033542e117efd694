"""The IR response is the robot model's: a formula or a calibration table, read the same way
by both engines (``robots.sensors.ir_readings`` and the kinematic kernel)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from kinematic_helpers import noiseless, place_kinematic, place_pybullet

from evosub.errors import SpecValueError
from evosub.robots.model import IRSpec, RobotModel
from evosub.robots.sensors import ir_readings
from evosub.spec.reader import load
from evosub.spec.scenes import load_scene
from evosub.spec.stock import stock_path
from evosub.worlds.bullet import BulletWorld
from evosub.worlds.kinematic import KinematicWorld
from evosub.worlds.kinematic.layout import _ir_tables
from evosub.worlds.kinematic.sensing import ir_response


def khepera():
    """The Khepera with its calibrated IR response (``khepera_calibrated``)."""
    return load(RobotModel, stock_path("robot model", "khepera_calibrated"))[0]


def calibrated(scene):
    """The scene with every robot the calibrated Khepera."""
    return replace(scene, robots=tuple(replace(r, model=khepera()) for r in scene.robots))


@pytest.mark.parametrize("response", ["table", 1.0, 2.0, 0.5])
def test_the_kernels_response_is_the_models(response):
    """Exact for the table and the linear formula; C pow against numpy's: an ulp or two."""
    model = khepera()
    if response != "table":
        model = replace(model, ir=replace(model.ir, response=None, exponent=response))
    table = _ir_tables([model])
    points = 0 if model.ir.response is None else len(model.ir.response)
    fractions = np.linspace(0.0, 1.0, 1001)
    reach = model.radius + model.ir.range
    ours = [ir_response(f, model.radius, reach, model.ir.range, model.ir.exponent, table, 0,
                        points) for f in fractions]
    theirs = ir_readings(fractions[:, None], model)
    if response in ("table", 1.0):
        np.testing.assert_array_equal(ours, theirs)
    else:
        np.testing.assert_allclose(ours, theirs, rtol=1e-15, atol=0)


def test_the_khepera_reads_its_calibration_steep_and_saturated():
    model = khepera()
    gaps, readings = model.ir.response_table()
    near = ir_readings(np.array([[(model.radius + 0.010) / (model.radius + model.ir.range)]]),
                       model)
    assert near[0] == 1.0  # saturated within 15 mm
    assert readings[0] == 1.0 and readings[-1] == 0.0 and gaps[-1] == model.ir.range
    assert np.all(np.diff(readings) <= 0)
    # steep: from 0.9 to 0.1 within ~15 mm, where the linear formula takes 36 mm
    hi, lo = np.interp(0.9, readings[::-1], gaps[::-1]), np.interp(0.1, readings[::-1], gaps[::-1])
    assert 0.010 < lo - hi < 0.016


@pytest.mark.parametrize("engine", [BulletWorld, KinematicWorld])
def test_a_wall_at_known_distances_reads_the_table_in_both_engines(engine):
    """A robot facing the discrim arena's right wall (inner face x = 0.195) at known gaps.

    Its front sensors (±10°) cast rays at ±5° off the wall's normal among others: the
    nearest hit lies ``(radius + gap) / cos 5° − radius`` from the rim; the ±45° sensors'
    nearest rays are 30° off it.
    """
    scene = calibrated(noiseless(load_scene("discrim")[0]))
    model = scene.robots[0].model
    gaps = np.array([0.002, 0.012, 0.018, 0.022, 0.026, 0.032, 0.040, 0.050])
    poses = np.zeros((len(gaps), 1, 3))
    poses[:, 0, 0] = 0.195 - model.radius - gaps
    poses[:, 0, 1] = -0.1
    with engine(scene, len(gaps)) as world:
        world.reset(list(range(len(gaps))))
        place = place_pybullet if engine is BulletWorld else place_kinematic
        ir = place(world, poses)["ir"][:, 0]
    for sensors, off in (([2, 3], 5.0), ([1, 4], 30.0)):
        along = (model.radius + gaps) / np.cos(np.radians(off)) - model.radius
        expected = np.interp(along, *model.ir.response_table())
        for i in sensors:
            np.testing.assert_allclose(ir[:, i], expected, atol=1e-9, err_msg=f"sensor {i}")
    assert ir[0, 2] == 1.0 and ir[-1, 2] == 0.0 and 0.0 < ir[3, 2] < 1.0
    np.testing.assert_array_equal(ir[:, [0, 5, 6, 7]], 0.0)  # the side and rear: nothing


@pytest.mark.parametrize("table, message", [
    ([[0.0, 1.0]], "at least two"),
    ([[0.001, 1.0], [0.045, 0.0]], "first at distance 0"),
    ([[0.0, 1.0], [0.02, 0.5], [0.02, 0.0]], "expected them rising"),
    ([[0.0, 1.0], [0.05, 0.0]], "beyond the range"),
    ([[0.0, 1.2], [0.045, 0.0]], "in [0, 1]"),
    ([[0.0, 1.0], [0.045, 0.1]], "the last 0"),
])
def test_a_bad_table_is_refused_with_the_reason(table, message):
    with pytest.raises(SpecValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        IRSpec(angles=(0.0,), range=0.045, response=tuple(map(tuple, table)))
