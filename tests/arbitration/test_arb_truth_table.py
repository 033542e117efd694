"""The arbitration truth table (docs/architecture.md, "Concepts"; docs/arbitration.md)."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.arbitration import apply_time_slices, arbitrate, arbitrate_details

WHEELS = np.array([[True]] * 3)  # three modules, all driving one resource


def win(act, links=None, drives=WHEELS):
    a = np.asarray([act], dtype=float)
    lk = None if links is None else np.asarray([links], dtype=bool)
    return arbitrate(a, lk, np.asarray(drives, dtype=bool))[0].tolist()


def edges(m, *pairs):
    out = np.zeros((m, m), dtype=bool)
    for a, b in pairs:
        out[a, b] = True
    return out


def test_no_links_highest_activation_wins():
    assert win([0.6, 0.9, 0.7]) == [1]


def test_ties_go_to_declaration_order():
    assert win([0.8, 0.8, 0.8]) == [0]
    assert win([0.1, 0.8, 0.8]) == [1]


def test_nobody_active_gives_minus_one():
    assert win([0.1, 0.5, 0.0]) == [-1]  # 0.5 is not above the threshold


def test_non_finite_activation_is_inactive():
    assert win([np.nan, 0.6, np.inf]) == [1]


def test_a_inhibits_b_even_when_b_is_stronger():
    assert win([0.6, 0.9, 0.0], edges(3, (0, 1))) == [0]


def test_inactive_module_does_not_inhibit():
    assert win([0.4, 0.9, 0.0], edges(3, (0, 1))) == [1]


def test_suppressed_modules_still_inhibit_chain():
    # 0 -> 1 -> 2: 1 is suppressed by 0 but, being active, still suppresses 2.
    drives = [[False], [True], [True]]
    assert win([0.6, 0.7, 0.9], edges(3, (0, 1), (1, 2)), drives) == [-1]


def test_mutual_inhibition_resolved_by_activation():
    assert win([0.6, 0.9, 0.0], edges(3, (0, 1), (1, 0))) == [1]
    assert win([0.9, 0.6, 0.0], edges(3, (0, 1), (1, 0))) == [0]


def test_mutual_inhibition_tie_resolved_by_index():
    assert win([0.8, 0.8, 0.0], edges(3, (0, 1), (1, 0))) == [0]
    assert win([0.0, 0.8, 0.8], edges(3, (2, 1), (1, 2))) == [1]


def test_three_cycle_inhibition_only_runs_downhill():
    # 0 -> 1 -> 2 -> 0 with activations 0.9, 0.6, 0.7: only 0 -> 1 takes effect
    # (1 -> 2 and 2 -> 0 point uphill), so 0 and 2 are free and 1 is suppressed.
    links = edges(3, (0, 1), (1, 2), (2, 0))
    det = arbitrate_details(np.array([[0.9, 0.6, 0.7]]), links[None], WHEELS)
    assert det.suppressed[0].tolist() == [False, True, False]
    assert det.winners[0].tolist() == [0]
    # if 2 alone drives a second resource, it gets it
    drives = np.array([[True, False], [True, False], [False, True]])
    assert arbitrate(np.array([[0.9, 0.6, 0.7]]), links[None], drives)[0].tolist() == [0, 2]


def test_external_inhibition_beats_cycle_resolution():
    # 2 (drives nothing here) inhibits 0; 0 <-> 1. 0 is stronger inside the cycle, so 1 is
    # suppressed by 0; 0 is suppressed by 2 from outside the cycle: nobody wins.
    drives = [[True], [True], [False]]
    links = edges(3, (0, 1), (1, 0), (2, 0))
    assert win([0.9, 0.6, 0.7], links, drives) == [-1]
    # without the cycle, 1 would win
    assert win([0.9, 0.6, 0.7], edges(3, (2, 0)), drives) == [1]


def test_self_links_are_ignored():
    assert win([0.6, 0.0, 0.0], edges(3, (0, 0))) == [0]


def test_several_actuators():
    # recharge drives wheels+gripper, avoid wheels, grasp wheels+gripper
    drives = np.array([[True, True], [True, False], [True, True]])
    act = np.array([[0.1, 0.8, 0.9]])
    assert arbitrate(act, None, drives)[0].tolist() == [2, 2]
    links = edges(3, (1, 2))  # avoid inhibits grasp
    assert arbitrate(act, links[None], drives)[0].tolist() == [1, -1]
    act2 = np.array([[0.95, 0.8, 0.9]])
    links2 = edges(3, (0, 1), (0, 2))  # recharge inhibits both
    assert arbitrate(act2, links2[None], drives)[0].tolist() == [0, 0]


def test_shared_links_broadcast_over_batch():
    act = np.array([[0.6, 0.9, 0.0], [0.9, 0.6, 0.0]])
    links = edges(3, (0, 1))
    assert arbitrate(act, links, WHEELS).tolist() == [[0], [0]]
    assert arbitrate(act, None, WHEELS).tolist() == [[1], [0]]


def test_shape_errors_are_clear():
    with pytest.raises(ValueError, match="links"):
        arbitrate(np.zeros((2, 3)), np.zeros((2, 4, 4), bool), WHEELS)
    with pytest.raises(ValueError, match="drives"):
        arbitrate(np.zeros((2, 3)), None, np.zeros((2, 1), bool))


def run_slices(fresh_seq, active_seq, slices):
    holder = np.full((1, 1), -1)
    held = np.zeros((1, 1), dtype=int)
    out = []
    for fresh, active in zip(fresh_seq, active_seq, strict=True):
        w, holder, held = apply_time_slices(
            np.array([[fresh]]), np.array([active]), np.array(slices), holder, held
        )
        out.append(int(w[0, 0]))
    return out


def test_time_slice_holds_then_releases():
    # module 0 (slice 3) wins at t0; module 1 is the fresh winner from t1 on
    fresh = [0, 1, 1, 1, 1]
    active = [[True, True]] * 5
    assert run_slices(fresh, active, [3, 1]) == [0, 0, 0, 1, 1]


def test_time_slice_released_when_holder_goes_inactive():
    fresh = [0, 1, 1, 1]
    active = [[True, True], [True, True], [False, True], [False, True]]
    assert run_slices(fresh, active, [5, 1]) == [0, 0, 1, 1]


def test_time_slice_one_means_rearbitrate_every_step():
    assert run_slices([0, 1, 0, -1], [[True, True]] * 4, [1, 1]) == [0, 1, 0, -1]


def test_time_slice_new_slice_on_regain():
    # 0 holds for 2, loses to 1, regains: a fresh slice of 2 again
    fresh = [0, 1, 1, 0, 1, 1]
    assert run_slices(fresh, [[True, True]] * 6, [2, 1]) == [0, 0, 1, 0, 0, 1]
