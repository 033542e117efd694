"""Object grasp and release (the evolution-and-learning chapter §1.5.1), scripted batched state
machines.

Gripper commands are targets: ``[arm, fingers]`` with arm 0 = up … 1 = lowered and fingers
0 = open … 1 = closed. Phases that wait for the gripper advance when ``gripper_state``
reaches the target (within ``tol``) or after ``move_steps``, so the machines work with a
gripper that moves slowly, instantly, or reports nothing useful.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from evosub.behaviours.channels import FRONT
from evosub.behaviours.generators import GeneratorOutput
from evosub.behaviours.geometry import population_vector, steer
from evosub.behaviours.sequence import PhaseMachine


class _Reacher(PhaseMachine):
    """Shared parameters and the approach step of grasp and release."""

    def __init__(
        self,
        *,
        class_channel: str,
        threshold: float,
        detect: float,
        near: float,
        approach_steps: int,
        move_steps: int,
        speed: float,
        back_speed: float,
        tol: float,
    ) -> None:
        super().__init__()
        self.class_channel = class_channel
        self.inputs = ("ir", "barrier", "gripper_state", class_channel)
        self.drives = {"wheels": 2, "gripper": 2}
        self.threshold, self.detect, self.near = float(threshold), float(detect), float(near)
        self.approach_steps, self.move_steps = int(approach_steps), int(move_steps)
        self.speed, self.back_speed, self.tol = float(speed), float(back_speed), float(tol)

    def _held(self, inputs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """What a machine's start condition reads: the class, the barrier, the arm and the
        fingers (all ``idle`` needs, without the steering :meth:`_sense` adds)."""
        gs = inputs["gripper_state"]
        return {
            "cls": inputs[self.class_channel],
            "barrier": inputs["barrier"][:, 0] > 0.5,
            "arm": gs[:, 0],
            "fingers": gs[:, 1],
        }

    def _sense(self, inputs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        ir = inputs["ir"]
        prox = ir[:, FRONT].max(axis=1)
        front = ir.copy()
        front[:, 6:] = 0.0  # steer on what is ahead, not on the rear sensors
        bearing, _ = population_vector(front)
        return {
            **self._held(inputs),
            "detected": prox >= self.detect,
            "arrived": (prox >= self.near) | (self.timer >= self.approach_steps),
            "steer": steer(bearing, self.speed),
            "late": self.timer >= self.move_steps,
        }


class GraspFSM(_Reacher):
    """idle → approach → lower → back (until barrier) → close → lift → done (holding).

    Starts when ``class_channel[:, 0]`` (graspable evidence) exceeds ``threshold`` and the
    barrier is off. Backing gives up after ``back_steps`` without the barrier (→ failed:
    the thing in front was not graspable after all; the machine waits, inactive, until it
    is no longer detected, rather than trying the same wall again and again); losing the
    object while closing, lifting or holding returns to idle.
    """

    phases = ("idle", "approach", "lower", "back", "close", "lift", "done", "failed")
    busy_phases = (1, 2, 3, 4, 5)
    spent_phases = (7,)

    def __init__(
        self,
        *,
        class_channel: str = "identify.object_class",
        threshold: float = 0.5,
        detect: float = 0.15,
        near: float = 0.5,
        approach_steps: int = 20,
        move_steps: int = 10,
        back_steps: int = 15,
        speed: float = 0.3,
        back_speed: float = 0.15,
        tol: float = 0.05,
        close_on_barrier: bool = False,
        idle_when_unneeded: bool = False,
    ) -> None:
        super().__init__(
            class_channel=class_channel,
            threshold=threshold,
            detect=detect,
            near=near,
            approach_steps=approach_steps,
            move_steps=move_steps,
            speed=speed,
            back_speed=back_speed,
            tol=tol,
        )
        self.back_steps = int(back_steps)
        # ``close_on_barrier``: an object already between lowered, open fingers is closed on
        self.close_on_barrier = bool(close_on_barrier)
        # ``idle_when_unneeded``: nothing to grasp, nothing to do (``idle``, below)
        self.idle_when_unneeded = bool(idle_when_unneeded)
        b = -self.back_speed
        self._wheels = np.array(
            [[0, 0], [0, 0], [0, 0], [b, b], [0, 0], [0, 0], [0, 0], [0, 0]], float
        )
        self._gripper = np.array(
            [[0, 0], [0, 0], [1, 0], [1, 0], [1, 1], [0, 1], [0, 1], [0, 0]], float
        )
        self._defer = np.array([True, False, False, False, False, False, False, True])

    def _starts(self, s: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """``(graspable & barrier off, object in place)``: the two ways a grasp starts."""
        bar = s["barrier"]
        graspable = s["cls"][:, 0] > self.threshold
        # Grasp "backs until the optical barrier is on (object well-positioned), closes the
        # gripper, and lifts the object" (§1.5.1): where identify's probe left the arm down
        # with the barrier on (``keep_lowered``), the backing is done already, and grasp
        # closes at once (a choice: the chapter starts grasp with the barrier off, and says
        # nothing of an object already in place).
        lowered = (s["arm"] >= 1.0 - self.tol) & (s["fingers"] <= self.tol)
        return graspable & ~bar, graspable & bar & lowered & self.close_on_barrier

    def idle(self, inputs: Mapping[str, np.ndarray]) -> np.ndarray | None:
        """``(P,)`` bool, with ``idle_when_unneeded``: idle and neither start holds, or done
        (holding the object: grasp's part is over).

        "If the Object-Identification module recognizes a graspable object, and if the
        optical barrier is off, it moves toward ..." (§1.5.1): otherwise it has nothing to
        do, and an activation network that rated it highest anyway gave the wheels to a
        machine that stood still."""
        if not self.idle_when_unneeded:
            return None
        start, in_place = self._starts(self._held(inputs))
        return ((self.phase == 0) & ~start & ~in_place) | (self.phase == 6)

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """One transition, then the phase's commands."""
        s = self._sense(inputs)
        bar, late, t = s["barrier"], s["late"], self.timer
        start, in_place = self._starts(s)
        self.transition(
            [
                (0, in_place, 4),
                (0, start, 1),
                (1, ~s["detected"], 0),
                (1, s["arrived"], 2),
                (2, (s["arm"] >= 1.0 - self.tol) | late, 3),
                (3, bar, 4),
                (3, t >= self.back_steps, 7),
                (4, ~bar, 0),
                (4, (s["fingers"] >= 1.0 - self.tol) | late, 5),
                (5, ~bar, 0),
                (5, (s["arm"] <= self.tol) | late, 6),
                (6, ~bar, 0),
            ],
            control,
            free=[(7, ~s["detected"], 0)],
        )
        ph = self.phase
        wheels = np.where((ph == 1)[:, None], s["steer"], self._wheels[ph])
        return GeneratorOutput(
            {"wheels": wheels, "gripper": self._gripper[ph]}, defer={"gripper": self._defer[ph]}
        )


class ReleaseFSM(_Reacher):
    """idle → approach → lower → open → retreat (arm up, backing) → idle.

    Starts when ``class_channel[:, 1]`` (wall evidence) exceeds ``threshold`` and an object
    is held: fingers closed (``gripper_state[:, 1]`` > 0.5) and the barrier on.
    """

    phases = ("idle", "approach", "lower", "open", "retreat")
    busy_phases = (1, 2, 3, 4)

    def __init__(
        self,
        *,
        class_channel: str = "identify.object_class",
        threshold: float = 0.5,
        detect: float = 0.15,
        near: float = 0.5,
        approach_steps: int = 20,
        move_steps: int = 10,
        retreat_steps: int = 5,
        speed: float = 0.3,
        back_speed: float = 0.2,
        tol: float = 0.05,
        abort_lost: bool = False,
        idle_when_unneeded: bool = False,
    ) -> None:
        super().__init__(
            class_channel=class_channel,
            threshold=threshold,
            detect=detect,
            near=near,
            approach_steps=approach_steps,
            move_steps=move_steps,
            speed=speed,
            back_speed=back_speed,
            tol=tol,
        )
        self.retreat_steps = int(retreat_steps)
        # ``abort_lost``: the approach gives up where nothing is sensed any more (below)
        self.abort_lost = bool(abort_lost)
        # ``idle_when_unneeded``: nothing held or no wall seen, nothing to do (``idle``)
        self.idle_when_unneeded = bool(idle_when_unneeded)
        b = -self.back_speed
        self._wheels = np.array([[0, 0], [0, 0], [0, 0], [0, 0], [b, b]], float)
        self._gripper = np.array([[0, 0], [0, 1], [1, 1], [1, 0], [0, 0]], float)
        self._defer = np.array([True, False, False, False, False])

    def _start(self, s: Mapping[str, np.ndarray]) -> np.ndarray:
        """``(P,)`` bool: wall evidence above ``threshold`` and an object held."""
        holding = (s["fingers"] > 0.5) & s["barrier"]
        return (s["cls"][:, 1] > self.threshold) & holding

    def idle(self, inputs: Mapping[str, np.ndarray]) -> np.ndarray | None:
        """``(P,)`` bool, with ``idle_when_unneeded``: idle and no object held before a wall
        (Object-Release acts "if the Object-Identification module recognizes a wall",
        §1.5.1, and has an object to drop only when one is held)."""
        if not self.idle_when_unneeded:
            return None
        return (self.phase == 0) & ~self._start(self._held(inputs))

    def __call__(self, inputs: Mapping[str, np.ndarray], control: np.ndarray) -> GeneratorOutput:
        """One transition, then the phase's commands."""
        s = self._sense(inputs)
        late = s["late"]
        self.transition(
            [
                (0, self._start(s), 1),
                # "moves toward the population vector resulting from the activation of the
                # proximity sensors" (§1.5.1): with nothing sensed there is no wall to reach,
                # and dropping the object where the approach timed out leaves it in the arena
                (1, ~s["detected"] & self.abort_lost, 0),
                (1, s["arrived"], 2),
                (2, (s["arm"] >= 1.0 - self.tol) | late, 3),
                (3, (s["fingers"] <= self.tol) | late, 4),
                (4, self.timer >= self.retreat_steps, 0),
            ],
            control,
        )
        ph = self.phase
        wheels = np.where((ph == 1)[:, None], s["steer"], self._wheels[ph])
        return GeneratorOutput(
            {"wheels": wheels, "gripper": self._gripper[ph]}, defer={"gripper": self._defer[ph]}
        )
