"""Grasp and release state machines step through their phases on scripted inputs."""

from __future__ import annotations

import numpy as np

from evosub.behaviours import GRASP, RELEASE


class Bench:
    """One object (or wall) straight ahead at distance ``d``; a gripper that moves 0.35/step."""

    def __init__(self, p: int, d: float, arm: float, fingers: float, barrier: bool) -> None:
        self.d = np.full(p, d)
        self.state = np.tile([arm, fingers], (p, 1)).astype(float)
        self.barrier = np.full(p, barrier)
        self.lowered_at = np.full(p, np.nan)

    def obs(self, cls: list[float]) -> dict[str, np.ndarray]:
        p = self.d.shape[0]
        ir = np.zeros((p, 8))
        ir[:, 2:4] = np.clip(1.0 - self.d / 0.1, 0.0, 1.0)[:, None]
        return {"ir": ir, "barrier": self.barrier[:, None].astype(float),
                "gripper_state": self.state.copy(),
                "identify.object_class": np.tile(cls, (p, 1))}

    def apply(self, wheels: np.ndarray, gripper: np.ndarray, grasp: bool) -> None:
        self.d = self.d - 0.03 * wheels.mean(axis=1)
        self.state += np.clip(gripper - self.state, -0.35, 0.35)
        down = self.state[:, 0] > 0.9
        if grasp:  # backing with the arm down brings the object between the fingers
            self.barrier |= down & (self.d >= 0.06)
        else:  # opening the fingers drops the object
            self.barrier &= self.state[:, 1] > 0.5


def drive(module, bench: Bench, cls, steps: int, grasp: bool):
    phases = []
    for _ in range(steps):
        _, cmd, _ = module.step({k: v for k, v in bench.obs(cls).items() if k in module.channels})
        bench.apply(cmd["wheels"], cmd["gripper"], grasp)
        phases.append(module.generator.phase_names()[0])
    return phases, cmd


def order(seq):
    out = []
    for s in seq:
        if not out or out[-1] != s:
            out.append(s)
    return out


ON = np.r_[np.zeros(10), 10.0]


def test_grasp_sequence():
    g = GRASP(activation_params=ON)
    g.reset(2)
    bench = Bench(2, d=0.08, arm=0.0, fingers=0.0, barrier=False)
    phases, cmd = drive(g, bench, [0.9, 0.1], 40, grasp=True)
    assert order(phases) == ["approach", "lower", "back", "close", "lift", "done"]
    assert cmd["gripper"].tolist() == [[0.0, 1.0]] * 2  # arm up, fingers closed
    assert bench.barrier.all() and (bench.state[:, 1] > 0.95).all()
    assert (cmd["wheels"] == 0).all()


def test_grasp_does_not_start_on_walls_or_with_barrier_on():
    for cls, barrier in (([0.1, 0.9], False), ([0.9, 0.1], True)):
        g = GRASP(activation_params=ON)
        g.reset(1)
        phases, cmd = drive(g, Bench(1, 0.08, 0.0, 0.0, barrier), cls, 5, grasp=True)
        assert set(phases) == {"idle"}
        assert (cmd["wheels"] == 0).all()


def test_grasp_aborts_when_inhibited():
    g = GRASP(activation_params=ON)
    g.reset(2)
    bench = Bench(2, 0.08, 0.0, 0.0, False)
    drive(g, bench, [0.9, 0.1], 3, grasp=True)
    assert g.generator.busy.all()
    obs = bench.obs([0.9, 0.1])
    g.compute_activation(obs)
    g.act(obs, {"wheels": np.array([True, False]), "gripper": np.array([True, False])})
    assert g.generator.phase_names()[1] == "idle" and g.generator.busy[0]


def test_grasp_latches_activation_while_busy():
    g = GRASP(activation_params=np.r_[np.zeros(10), 10.0])
    g.reset(1)
    bench = Bench(1, 0.08, 0.0, 0.0, False)
    drive(g, bench, [0.9, 0.1], 2, grasp=True)
    g.set_params(np.r_[np.zeros(10), -10.0])  # the network now says "inactive"
    level = g.compute_activation(bench.obs([0.9, 0.1]))
    assert level[0] >= 0.9


def test_release_sequence():
    r = RELEASE(activation_params=np.r_[np.zeros(12), 10.0])
    r.reset(2)
    bench = Bench(2, d=0.08, arm=0.0, fingers=1.0, barrier=True)
    phases, cmd = drive(r, bench, [0.1, 0.9], 30, grasp=False)
    assert order(phases) == ["approach", "lower", "open", "retreat", "idle"]
    assert cmd["gripper"].tolist() == [[0.0, 0.0]] * 2  # arm up, open (held from retreat)
    assert not bench.barrier.any() and (bench.state[:, 1] < 0.05).all()


def test_release_needs_a_held_object_and_a_wall():
    for cls, fingers, barrier in (([0.9, 0.1], 1.0, True), ([0.1, 0.9], 0.0, True),
                                  ([0.1, 0.9], 1.0, False)):
        r = RELEASE(activation_params=np.r_[np.zeros(12), 10.0])
        r.reset(1)
        phases, _ = drive(r, Bench(1, 0.08, 0.0, fingers, barrier), cls, 5, grasp=False)
        assert set(phases) == {"idle"}


def test_release_with_abort_lost_gives_up_an_approach_where_nothing_is_sensed():
    # the wall leaves the IR (d past 0.1 m: every reading 0) while the robot approaches it
    for abort_lost in (True, False):
        r = RELEASE(activation_params=np.r_[np.zeros(12), 10.0], abort_lost=abort_lost)
        r.reset(1)
        bench = Bench(1, d=0.08, arm=0.0, fingers=1.0, barrier=True)
        drive(r, bench, [0.1, 0.9], 1, grasp=False)
        assert r.generator.phase_names() == ["approach"]
        bench.d[:] = 0.2  # and identify's wall evidence with it
        phases, _ = drive(r, bench, [0.0, 0.0], 40, grasp=False)
        if abort_lost:  # back to idle at once, the object still held
            assert set(phases) == {"idle"} and bench.barrier.all()
        else:  # the approach times out and the object is dropped in the open
            assert "open" in phases and not bench.barrier.any()


def test_grasp_with_close_on_barrier_closes_on_an_object_already_between_lowered_fingers():
    # identify's probe (keep_lowered) left the arm down, fingers open, the barrier on
    for close_on_barrier in (True, False):
        g = GRASP(activation_params=ON, close_on_barrier=close_on_barrier)
        g.reset(1)
        bench = Bench(1, d=0.07, arm=1.0, fingers=0.0, barrier=True)
        phases, cmd = drive(g, bench, [0.9, 0.1], 12, grasp=True)
        if close_on_barrier:  # no approach, lowering or backing: closed, lifted, held
            assert order(phases) == ["close", "lift", "done"]
            assert bench.barrier.all() and (bench.state[0] > [-0.01, 0.95]).all()
        else:  # the chapter's grasp starts with the barrier off only
            assert set(phases) == {"idle"}
    # a wall (no graspable evidence) with the barrier on is never closed on
    g = GRASP(activation_params=ON, close_on_barrier=True)
    g.reset(1)
    phases, _ = drive(g, Bench(1, 0.07, 1.0, 0.0, True), [0.1, 0.9], 5, grasp=True)
    assert set(phases) == {"idle"}


def test_grasp_and_release_with_idle_when_unneeded_stay_inactive_with_nothing_to_do():
    # an activation network that says "active" everywhere (bias +10)
    cases = [  # module, bench (d, arm, fingers, barrier), identify's class, has work to do
        (GRASP, (0.07, 0.0, 0.0, False), [0.9, 0.1], True),  # graspable, barrier off
        (GRASP, (0.07, 0.0, 0.0, False), [0.1, 0.9], False),  # a wall
        (GRASP, (0.07, 0.0, 1.0, True), [0.9, 0.1], False),  # already holding it
        (RELEASE, (0.07, 0.0, 1.0, True), [0.1, 0.9], True),  # holding, at a wall
        (RELEASE, (0.07, 0.0, 0.0, False), [0.1, 0.9], False),  # a wall, nothing held
        (RELEASE, (0.07, 0.0, 1.0, True), [0.9, 0.1], False),  # holding, at an object
    ]
    for preset, (d, arm, fingers, barrier), cls, work in cases:
        levels = {}
        for flag in (True, False):
            n = 11 if preset is GRASP else 13
            m = preset(activation_params=np.r_[np.zeros(n - 1), 10.0], idle_when_unneeded=flag)
            m.reset(1)
            levels[flag] = m.compute_activation(Bench(1, d, arm, fingers, barrier).obs(cls))[0]
        assert levels[False] > 0.9  # the network alone: active
        assert (levels[True] > 0.9) == work  # the hook: active only with something to do
