"""Controller: channel checks, signal timing, time slices, defaults, non-finite, weighted."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
from arb_helpers import Broken, Counter, Echo, Scripted, levels, sensors

from evosub.arbitration import ChannelError, Controller
from evosub.behaviours import AVOID, GRASP, WANDER, Module


def test_missing_channel_error_names_module_and_channel():
    with pytest.raises(ChannelError) as exc:
        Controller([WANDER(), GRASP()], sensors=["ir", "barrier", "gripper_state"])
    assert exc.value.module == "grasp"
    assert exc.value.channel == "identify.object_class"
    assert "grasp" in str(exc.value) and "identify.object_class" in str(exc.value)


def test_missing_sensor_error():
    with pytest.raises(ChannelError, match="'avoid' reads channel 'ir'"):
        Controller([AVOID()], sensors={"light": 8})


def test_width_mismatch_is_an_error():
    with pytest.raises(ChannelError, match="width 8.*width 6"):
        Controller([AVOID()], sensors={"ir": 6})


def test_link_to_unknown_module_is_an_error():
    with pytest.raises(ValueError, match="unknown module 'ghost'"):
        Controller([WANDER(), AVOID()], [("avoid", "ghost")], sensors=["ir"])
    g = nx.DiGraph([("avoid", "wander"), ("ghost", "wander")])
    with pytest.raises(ValueError, match="ghost"):
        Controller([WANDER(), AVOID()], g, sensors=["ir"])


def test_duplicate_names_and_unknown_resources():
    with pytest.raises(ValueError, match="duplicate"):
        Controller([WANDER(), WANDER()], sensors=["ir"])
    with pytest.raises(ValueError, match="gripper"):
        Controller([GRASP()], resources=["wheels"])


def test_signals_are_visible_one_step_later():
    ctl = Controller(
        [
            Module(generator=Echo(), name="echo", activation_inputs=[]),
            Module(generator=Counter(), name="counter", activation_inputs=[]),
        ],
        sensors={},
    )
    ctl.reset(2)
    seen = []
    for _ in range(3):
        ctl.step({})
        seen.append(ctl.info.signals["echo.seen"][0, 0])
    # the echo (declared first) sees the counter's previous value: 0, 1, 2
    assert seen == [0.0, 1.0, 2.0]


def test_inhibition_and_winner_commands():
    mods = [Scripted(name="a", wheels=0.2), Scripted(name="b", wheels=0.7)]
    ctl = Controller(mods, [("a", "b")], sensors=sensors("a", "b"), resources=["wheels"])
    ctl.reset(3)
    cmd = ctl.step(levels(3, a=[0.9, 0.1, 0.1], b=[0.9, 0.9, 0.1]))
    assert ctl.info.winners[:, 0].tolist() == [0, 1, -1]
    assert cmd["wheels"][:, 0].tolist() == [0.2, 0.7, 0.0]
    assert ctl.winner_names() == {"wheels": ["a", "b", ""]}


def test_time_slice_in_controller():
    mods = [Scripted(name="a", wheels=0.2, time_slice=3), Scripted(name="b", wheels=0.7)]
    ctl = Controller(mods, sensors=sensors("a", "b"), resources=["wheels"])
    ctl.reset(1)
    seq = [(0.6, 0.1), (0.6, 0.9), (0.6, 0.9), (0.6, 0.9), (0.6, 0.1), (0.6, 0.9), (0.1, 0.9)]
    got = []
    for a, b in seq:
        ctl.step(levels(1, a=a, b=b))
        got.append(int(ctl.info.winners[0, 0]))
    # a holds from t0 for 3 steps, b takes over at t3; a regains at t4 (b inactive),
    # holds t5 by its new slice, loses at t6 when it goes inactive.
    assert got == [0, 0, 0, 1, 0, 0, 1]
    ctl.reset(np.array([True]))
    ctl.step(levels(1, a=0.1, b=0.9))
    assert ctl.info.winners[0, 0] == 1


def test_defaults_wheels_stop_gripper_holds():
    mods = [Scripted(name="g", wheels=0.5, gripper=(1.0, 1.0))]
    ctl = Controller(mods, sensors=sensors("g"))
    ctl.reset(1)
    c0 = ctl.step(levels(1, g=0.1))
    assert c0["wheels"].tolist() == [[0.0, 0.0]] and c0["gripper"].tolist() == [[0.0, 0.0]]
    ctl.step(levels(1, g=0.9))
    c2 = ctl.step(levels(1, g=0.1))
    assert c2["wheels"].tolist() == [[0.0, 0.0]]
    assert c2["gripper"].tolist() == [[1.0, 1.0]]  # held


def test_non_finite_commands_replaced_and_counted():
    mod = Module(generator=Broken(), name="broken", activation_inputs=[], activation_params=[0, 5])
    ctl = Controller([mod], sensors={}, resources=["wheels"])
    ctl.reset(4)
    cmd = ctl.step({})
    assert np.isfinite(cmd["wheels"]).all()
    assert cmd["wheels"][:, 0].tolist() == [0.5, 0.0, 0.5, 0.0]
    assert ctl.nonfinite().tolist() == [0, 1, 0, 1]
    ctl.step({})
    assert mod.nonfinite.tolist() == [0, 2, 0, 2]
    ctl.reset(np.array([False, True, False, False]))
    assert ctl.nonfinite().tolist() == [0, 0, 0, 2]


def test_non_finite_activation_is_inactive_and_counted():
    ctl = Controller([Scripted(name="a", wheels=0.3)], sensors=sensors("a"), resources=["wheels"])
    ctl.reset(2)
    cmd = ctl.step(levels(2, a=[np.nan, 0.9]))
    assert ctl.info.winners[:, 0].tolist() == [-1, 0]
    assert cmd["wheels"][:, 0].tolist() == [0.0, 0.3]
    assert ctl.nonfinite().tolist() == [1, 0]


def test_per_entry_links_from_genes():
    mods = [Scripted(name="a", wheels=0.2), Scripted(name="b", wheels=0.7)]
    ctl = Controller(mods, sensors=sensors("a", "b"), resources=["wheels"])
    links = np.zeros((2, 2, 2), dtype=bool)
    links[0, 1, 0] = True  # entry 0: b inhibits a
    links[1, 0, 1] = True  # entry 1: a inhibits b
    ctl.set_parameters(links=links)
    ctl.reset(2)
    ctl.step(levels(2, a=0.9, b=0.8))
    assert ctl.info.winners[:, 0].tolist() == [1, 0]
    assert list(ctl.graph(1).edges) == [("a", "b")]
    with pytest.raises(ValueError, match="entries"):
        ctl.reset(3)


def test_set_parameters_activation_and_unknown_name():
    ctl = Controller([WANDER(), AVOID()], [("avoid", "wander")], sensors=["ir"])
    assert ctl.parameter_sizes() == {"wander": 10, "avoid": 10, "links": 4}
    params = np.zeros((2, 10))
    params[1, -1] = 5.0
    ctl.set_parameters({"wander": params})
    ctl.reset(2)
    ctl.step({"ir": np.zeros((2, 8))})
    assert ctl.info.active[:, 0].tolist() == [False, True]
    with pytest.raises(KeyError, match="ghost"):
        ctl.set_parameters({"ghost": params})


def test_weighted_links_excite_and_inhibit():
    mods = [Scripted(name="a", wheels=0.2), Scripted(name="b", wheels=0.7)]
    w = np.array([[0.0, -6.0], [0.0, 0.0]])  # a strongly inhibits b
    ctl = Controller(mods, w, sensors=sensors("a", "b"), resources=["wheels"], weighted=True)
    ctl.reset(1)
    ctl.step(levels(1, a=0.9, b=0.95))
    assert ctl.info.winners[0, 0] == 1  # link input comes from the previous step
    ctl.step(levels(1, a=0.9, b=0.95))
    assert ctl.info.activations[0, 1] < 0.5 and ctl.info.winners[0, 0] == 0
    ctl.set_parameters(links=np.array([[0.0, 0.0], [4.0, 0.0]]))  # b excites a
    ctl.reset(1)
    for _ in range(2):
        ctl.step(levels(1, a=0.3, b=0.6))
    assert ctl.info.activations[0, 0] > 0.5
    assert ctl.graph().edges["b", "a"]["weight"] == 4.0


def test_step_requires_reset_and_sensors():
    ctl = Controller([AVOID()], sensors=["ir"])
    with pytest.raises(RuntimeError, match="reset"):
        ctl.step({"ir": np.zeros((1, 8))})
    ctl.reset(1)
    with pytest.raises(KeyError, match="ir"):
        ctl.step({})
