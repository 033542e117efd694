"""Object identification by exploration (the evolution-and-learning chapter §1.5.1, fig. 1.19–1.21).

"If some sensors are active, it formulates a hypothesis on the object type; then, it moves
the robot toward the direction of the population vector resulting from the sensor activity
and it lowers the gripper while backing a little bit. If the encountered object is
graspable, then the light barrier becomes on." The barrier is the reinforcement: a logistic
classifier on the IR pattern, captured when the approach ends (a consistent distance), is
updated by the delta rule toward 1 (barrier seen during the probe: graspable) or 0 (wall).
Learning keeps running (or resumes, in ``auto`` mode, when the indicator drops), which is
what lets the module re-adapt when the objects change size (fig. 1.21).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from evosub.behaviours.activation import sigmoid
from evosub.behaviours.channels import FRONT
from evosub.behaviours.generators import GeneratorOutput, Scope
from evosub.behaviours.geometry import population_vector, steer
from evosub.behaviours.learning import LearningMode, LearningSwitch, ReinforcementWindow
from evosub.behaviours.sequence import PhaseMachine

IDLE, APPROACH, LOWER, PROBE, RETRACT, DONE = range(6)


class IdentifyLearner(PhaseMachine):
    """Explore-and-classify state machine with a per-entry logistic classifier ``(P, 9)``.

    Signals: ``object_class`` = ``[graspable, wall]`` evidence for what is in front now:
    ``detected · [p, 1 − p]`` with ``p`` the classifier's p(graspable) on the current IR
    and ``detected`` = 1 when the front IR max reaches ``detect`` (both 0 when nothing is
    there); ``performance`` = moving-window average of ±1 (hypothesis right / wrong).

    Phases: idle → approach (steer along the front-IR population vector, arm up) → lower
    (stopped, arm going down, until ``gripper_state`` says it is down or ``lower_steps``)
    → probe (fingers open, backing slowly, watching the barrier) → retract (arm up)
    → done (this object is explored; back to idle when it is no longer detected).
    The hypothesis is formed on the IR pattern when the approach ends, at a consistent
    distance; the probe backs the finger tips over the object, so a graspable one crosses
    the barrier and a wall never does.
    """

    phases = ("idle", "approach", "lower", "probe", "retract", "done")
    state_keys = ("weights",)
    busy_phases = (APPROACH, LOWER, PROBE, RETRACT)
    spent_phases = (DONE,)

    def __init__(
        self,
        *,
        learning_rate: float = 0.5,
        learning: LearningMode = "on",
        resume_below: float = 0.0,
        pause_above: float | None = None,
        window: int = 30,
        detect: float = 0.15,
        near: float = 0.5,
        approach_steps: int = 20,
        lower_steps: int = 6,
        probe_steps: int = 5,
        retract_steps: int = 3,
        speed: float = 0.3,
        back_speed: float = 0.2,
        hypothesis_near: bool = False,
        keep_lowered: bool = False,
        scale_to_near: bool = False,
        idle_when_clear: bool = False,
        idle_when_holding: bool = False,
    ) -> None:
        super().__init__()
        self.inputs = ("ir", "barrier", "gripper_state")
        # The chapter's grasp and release act when identify "recognizes" a graspable object
        # or a wall. ``hypothesis_near``: the graspable evidence is emitted only where
        # identify forms its hypothesis — at ``near``, the distance its classifier learned
        # at (the approach's end) — and, once the thing is explored, as what the probe found
        # (barrier seen or not); the wall evidence stays the guess at any distance, so that
        # a robot carrying an object can head for the wall it sees. Off, both are the guess
        # at any distance: a wall seen from afar reads weak, like a small object, and grasp
        # went for it (docs/results/README.md "R2").
        self.hypothesis_near = bool(hypothesis_near)
        # ``keep_lowered``: a probe that found the barrier on ends there, the arm left down
        # with the object between the open fingers, for grasp to close on (below)
        self.keep_lowered = bool(keep_lowered)
        # ``scale_to_near``: the class emitted from afar is the classifier's on the IR
        # pattern scaled up to the reading it learned at (below)
        self.scale_to_near = bool(scale_to_near)
        # ``idle_when_clear``: nothing in front, nothing to do (``idle``, below)
        self.idle_when_clear = bool(idle_when_clear)
        # ``idle_when_holding``: the barrier already on, nothing to explore (``idle``, below)
        self.idle_when_holding = bool(idle_when_holding)
        self.drives = {"wheels": 2, "gripper": 2}
        self.signals = {"object_class": 2, "performance": 1}
        self.lr = float(learning_rate)
        self.window = ReinforcementWindow(window)
        self.switch = LearningSwitch(learning, resume_below, pause_above)
        self.detect, self.near = float(detect), float(near)
        self.approach_steps, self.probe_steps = int(approach_steps), int(probe_steps)
        self.lower_steps, self.retract_steps = int(lower_steps), int(retract_steps)
        self.speed, self.back_speed = float(speed), float(back_speed)
        self.initial = np.zeros((1, 9))
        # Pretraining can keep every explored pattern and its outcome, to judge
        # classifiers on all the robots' experience (off in evolution: it grows).
        self.keep_experience = False
        self.experience: list[tuple[np.ndarray, np.ndarray]] = []
        b = -self.back_speed
        self._wheels = np.array([[0, 0], [0, 0], [0, 0], [b, b], [0, 0], [0, 0]], dtype=float)
        self._gripper = np.array([[0, 0], [0, 0], [1, 0], [1, 0], [0, 0], [0, 0]], dtype=float)
        # the gripper is only commanded while probing: approaching, it stays as it was
        self._gripper_defer = np.array([True, True, False, False, False, True])

    def allocate(self, batch: int) -> None:
        """Classifier weights, the hypothesis under test and the barrier memory."""
        super().allocate(batch)
        self.weights = np.zeros((batch, 9))
        self.hypothesis = np.full(batch, 0.5)
        self.outcome = np.full(batch, -1.0)
        self._x = np.zeros((batch, 9))
        self._seen = np.zeros(batch, dtype=bool)
        self.probes = np.zeros((batch, 2), dtype=np.int64)  # objects, walls explored
        self.window.allocate(batch)
        self.switch.allocate(batch)

    def on_reset(self, mask: np.ndarray, scope: Scope) -> None:
        """Back to the initial (pretrained, if imported) classifier."""
        super().on_reset(mask, scope)
        self.weights[mask] = np.broadcast_to(self.initial, self.weights.shape)[mask]
        self.hypothesis[mask] = 0.5
        self.outcome[mask] = -1.0
        self._seen[mask] = False
        self.probes[mask] = 0
        self.window.reset(mask)
        self.switch.reset(mask)

    def on_inhibit(self, mask: np.ndarray) -> None:
        """Abort a probe in progress; an explored object stays explored."""
        abort = mask & (self.phase != DONE)
        self.phase[abort] = IDLE
        self.timer[abort] = 0

    @property
    def performance(self) -> np.ndarray:
        """``(P,)`` moving-window average of ±1 classification outcomes."""
        return self.window.mean

    def idle(self, inputs: Mapping[str, np.ndarray]) -> np.ndarray | None:
        """``(P,)`` bool: not exploring, and (``idle_when_clear``) nothing in front or
        (``idle_when_holding``) the optical barrier already on.

        "If some sensors are active, it formulates a hypothesis" (§1.5.1): with none active
        it has nothing to do, and an activation network that rated it highest there gave the
        wheels to a machine that stood still (85 actions in one life; random stage-2 genes
        did so in most lives).

        "The signal coming from the optical barrier (off or on) is used to provide the
        reinforcement value": with the barrier already on — an object held, or left between
        the fingers by a probe — a probe can learn nothing (every wall would read
        graspable), and with an object held its open fingers drop it wherever the robot
        stands. Evolved stage-2 genes did exactly that: they carried each object to the next
        wall and let identify's probe drop it there, so that release, the module the chapter
        gives the drop to, never drove (docs/results/README.md "R2"). Idle, identify still
        emits its class, which is what release reads to recognise the wall. """
        if not (self.idle_when_clear or self.idle_when_holding):
            return None
        nothing = np.zeros(self.phase.shape, dtype=bool)
        clear = nothing
        if self.idle_when_clear:
            clear = inputs["ir"][:, FRONT].max(axis=1) < self.detect
        holding = inputs["barrier"][:, 0] > 0.5 if self.idle_when_holding else nothing
        return (self.phase == IDLE) & (clear | holding)

    @property
    def done(self) -> np.ndarray:
        """``(P,)`` bool: the object in front has been explored."""
        return self.spent

    def export_state(self) -> dict[str, np.ndarray]:
        """Current classifier weights ``(P, 9)`` (8 IR weights, then the bias)."""
        return {"weights": self.weights.copy()}

    def import_state(self, state: Mapping[str, np.ndarray]) -> None:
        """Pretrained weights ``(9,)`` or ``(P, 9)``; every reset restores them."""
        self.initial = np.asarray(state["weights"], dtype=float).reshape(-1, 9)
        if self.batch_size:
            self.weights[:] = np.broadcast_to(self.initial, self.weights.shape)

    def consolidate(self, x: np.ndarray, y: np.ndarray, epochs: int = 2000) -> np.ndarray:
        """Fit one classifier to many robots' explored patterns (``x (N, 9)``, ``y (N,)``).

        The same delta rule as online learning, run in epochs over the pooled
        experience with the two classes weighted equally, so that a robot
        that met mostly objects does not learn to call everything graspable.
        Returns the weights ``(9,)``; :meth:`import_state` installs them.
        """
        y = np.asarray(y, dtype=float)
        share = np.clip(y.mean(), 1e-9, 1 - 1e-9)
        weight = np.where(y > 0.5, 0.5 / share, 0.5 / (1.0 - share)) / len(y)
        w = np.zeros(9)
        for _ in range(epochs):
            w += self.lr * ((weight * (y - sigmoid(x @ w))) @ x)
        return w

    def classify(self, ir: np.ndarray) -> np.ndarray:
        """p(graspable) ``(P,)`` of IR patterns ``(P, 8)`` under the current weights."""
        x = np.concatenate([ir, np.ones((ir.shape[0], 1))], axis=1)
        return sigmoid((self.weights * x).sum(axis=1))

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """Advance the exploration, learn from finished probes, emit the class."""
        ir = inputs["ir"]
        barrier = inputs["barrier"][:, 0] > 0.5
        p = ir.shape[0]
        prox = ir[:, FRONT].max(axis=1)
        detected = prox >= self.detect
        x = np.concatenate([ir, np.ones((p, 1))], axis=1)
        p_now = sigmoid((self.weights * x).sum(axis=1))
        ph, t = self.phase, self.timer

        arrived = (ph == APPROACH) & ((prox >= self.near) | (t >= self.approach_steps))
        capture = arrived & control
        self._x = np.where(capture[:, None], x, self._x)
        self.hypothesis = np.where(capture, p_now, self.hypothesis)
        lowered = (ph == LOWER) & (
            (inputs["gripper_state"][:, 0] >= 0.95) | (t >= self.lower_steps)
        )
        probing = (ph == PROBE) & control
        self._seen = np.where(capture, False, self._seen | (probing & barrier))
        finished = probing & ((t >= self.probe_steps) | barrier)
        self._learn(finished)

        self.transition(
            [
                (IDLE, detected, APPROACH),
                (APPROACH, ~detected, IDLE),
                (APPROACH, arrived, LOWER),
                (LOWER, lowered, PROBE),
                # The chapter's probe "lowers the gripper while backing a little bit. If the
                # encountered object is graspable, then the light barrier becomes on"; it does
                # not say the arm goes up again. Left down (a choice), grasp closes on the
                # object instead of lowering and backing onto it a second time (8 actions
                # at Φ ≈ 0 per object; docs/results/README.md "R2").
                (PROBE, finished & self._seen & self.keep_lowered, DONE),
                (PROBE, finished, RETRACT),
                (RETRACT, t >= self.retract_steps, DONE),
            ],
            control,
            free=[(DONE, ~detected, IDLE)],
        )
        ph = self.phase
        wheels = self._wheels[ph]
        front = ir.copy()
        front[:, 6:] = 0.0
        bearing, _ = population_vector(front)
        wheels = np.where((ph == APPROACH)[:, None], steer(bearing, self.speed), wheels)
        if self.scale_to_near:
            # The classifier learned on patterns captured at the approach's end (front max
            # at ``near``); from afar a wall reads weak, as a small object does close up, and
            # the unscaled guess took objects for walls: a robot carrying one dropped it at
            # the next object it met, inside the arena (docs/results/README.md "R2"). Scaled
            # so that its front maximum reads ``near``, the pattern's shape is what is
            # classified — a wall lights several sensors, a small object one or two (a
            # choice: the chapter says only that identify "formulates a hypothesis").
            gain = np.where(detected, self.near / np.maximum(prox, 1e-9), 1.0)
            gain = np.maximum(gain, 1.0)
            xs = np.concatenate([np.clip(ir * gain[:, None], 0.0, 1.0), np.ones((p, 1))], axis=1)
            p_now = sigmoid((self.weights * xs).sum(axis=1))
        evidence = detected.astype(float)[:, None] * np.stack([p_now, 1.0 - p_now], axis=1)
        if self.hypothesis_near:
            known = ph == DONE
            p_now = np.where(known, self.outcome, p_now)
            sure = detected & (known | (prox >= self.near))
            evidence[:, 0] = np.where(sure, p_now, 0.0)
        return GeneratorOutput(
            {"wheels": wheels, "gripper": self._gripper[ph]},
            {"object_class": evidence, "performance": self.window.mean[:, None]},
            {"gripper": self._gripper_defer[ph]},
        )

    def _learn(self, finished: np.ndarray) -> None:
        """Delta rule on the captured pattern; ±1 into the performance window."""
        if not finished.any():
            return
        target = self._seen.astype(float)
        self.outcome = np.where(finished, target, self.outcome)
        self.probes[finished & self._seen, 0] += 1
        self.probes[finished & ~self._seen, 1] += 1
        if self.keep_experience:
            self.experience.append((self._x[finished].copy(), target[finished].copy()))
        right = (self.hypothesis > 0.5) == self._seen
        self.window.push(np.where(right, 1.0, -1.0), finished)
        learn = finished & self.switch.learning
        err = np.where(learn, target - self.hypothesis, 0.0)
        self.weights += self.lr * err[:, None] * self._x
        self.switch.update(self.window)
