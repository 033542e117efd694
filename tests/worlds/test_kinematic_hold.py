"""``KinematicWorld.hold``: settled entries are left unstepped, and nothing else changes.

Co-evolution's meetings end at contact while the rest of the batch plays on; the kinematic
world skips the settled ones (``worlds.meeting.play_meeting`` tells it which). A held entry
must stay exactly as it was — pose, readings, events, noise stream — and every other entry
must be bit for bit what it would have been without the hold.
"""

from __future__ import annotations

import numpy as np
import pytest

from evosub.spec.scenes import load_scene
from evosub.worlds.kinematic import KinematicWorld


def _commands(rng: np.random.Generator, world: KinematicWorld) -> dict[str, np.ndarray]:
    return {"wheels": rng.uniform(-1, 1, (world.batch, world.n_robots, 2))}


def test_a_held_entry_stands_still_and_the_others_are_untouched():
    scene = load_scene("predator_prey")[0]
    seeds = [3, 4, 5]
    runs = []
    for hold_at in (None, 5):
        rng = np.random.default_rng(0)
        with KinematicWorld(scene, len(seeds)) as world:
            world.reset(seeds)
            trace = []
            for t in range(15):
                if t == hold_at:
                    world.hold(np.array([False, True, False]))
                    frozen = (world.poses(), world.observations(), world.events())
                trace.append((world.step(_commands(rng, world)), world.poses(), world.events()))
            runs.append(trace)
            if hold_at is not None:
                for obs, poses, events in trace[hold_at:]:
                    np.testing.assert_array_equal(poses[1], frozen[0][1])
                    for key, value in obs.items():
                        np.testing.assert_array_equal(value[1], frozen[1][key][1], err_msg=key)
                    for key, value in events.items():
                        np.testing.assert_array_equal(value[1], frozen[2][key][1], err_msg=key)
                # a reset releases the entry: it moves again, and as a fresh one would
                world.reset([0, 9, 0], mask=np.array([False, True, False]))
                before = world.poses()[1]
                world.step(_commands(rng, world))
                assert not np.array_equal(world.poses()[1], before)
    free, held = runs
    for (o_free, p_free, e_free), (o_held, p_held, e_held) in zip(free, held):
        for entry in (0, 2):
            np.testing.assert_array_equal(p_held[entry], p_free[entry])
            for key in o_free:
                np.testing.assert_array_equal(o_held[key][entry], o_free[key][entry], err_msg=key)
            for key in e_free:
                np.testing.assert_array_equal(e_held[key][entry], e_free[key][entry], err_msg=key)
    # before the hold, the held entry was the free run's too
    np.testing.assert_array_equal(held[4][1][1], free[4][1][1])


def test_a_hold_mask_of_the_wrong_shape_is_refused():
    with KinematicWorld(load_scene("predator_prey")[0], 2) as world:
        world.reset([0, 1])
        with pytest.raises(ValueError, match=r"hold mask must be \(2,\)"):
            world.hold(np.array([True]))
