"""The gripper module: two degrees of freedom, an optical barrier, real carrying.

The arm and fingers are kinematic (their positions move toward the commanded
targets at the module's speeds, in numpy, for the whole batch); the object
is physical. Closing the lowered fingers on an object that the barrier sees
ties it to the robot with a fixed pybullet constraint, whose pivot rises with
the arm, so the object is carried, still collides with everything but its
carrier, and falls where the fingers open. The pybullet calls are made only
for the entries where something happens (a grasp, a release, a moving arm
with an object in it), never for the rest of the batch.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from evosub.robots.body import Body
from evosub.robots.model import GripperSpec
from evosub.robots.physics import pb

ARM_DOWN = 0.95  # the arm counts as lowered (grasping possible) from here
CLOSED = 0.95  # fingers count as closed from here…
OPEN = 0.5  # …and let go of an object below here
HOLD_FORCE = 20.0  # N: the fixed constraint's strength
KNOCKED_OUT = 0.012  # m: a carried object pushed this far from its grip is lost


class GripperBank:
    """The grippers of robot ``index`` in every batch entry."""

    def __init__(
        self,
        spec: GripperSpec,
        bodies: Sequence[Body],
        objects: Sequence[Sequence[int]],
        heights: Sequence[float],
    ):
        self.spec = spec
        self.bodies = list(bodies)  # one per entry
        self.objects = [list(o) for o in objects]  # object uids per entry
        self.heights = [list(heights) for _ in self.objects]
        self._uid_to_index = [{uid: j for j, uid in enumerate(o)} for o in self.objects]
        batch = len(self.bodies)
        self.arm = np.zeros(batch)
        self.fingers = np.zeros(batch)
        self.arm_target = np.zeros(batch)
        self.finger_target = np.zeros(batch)
        self.held = np.full(batch, -1)  # index of the object held, −1 for none
        self.seen = np.full(batch, -1)  # object across the barrier after the last step
        self.grasped = np.zeros(batch, dtype=bool)  # events of the last step
        self.released = np.zeros(batch, dtype=bool)
        self._constraints: list[int | None] = [None] * batch

    # -- geometry -------------------------------------------------------------------
    def barrier_ray(self, radius: float) -> tuple[np.ndarray, np.ndarray]:
        """The barrier's end points in each entry's robot frame, ``(P, 3)`` each.

        The beam crosses the opening ``reach`` beyond the rim and rides up
        with the arm, so it sees a carried object as well as one about to be
        grasped.
        """
        x = radius + self.spec.reach
        z = self.spec.barrier_height + raised(self.arm) * self.spec.lift
        half = self.spec.opening / 2
        start = np.stack([np.full_like(z, x), np.full_like(z, -half), z], -1)
        end = np.stack([np.full_like(z, x), np.full_like(z, half), z], -1)
        return start, end

    def observe(self, hit_uids: Sequence[int]) -> None:
        """Record which object, if any, each entry's barrier beam hit."""
        self.seen = np.array(
            [m.get(uid, -1) for m, uid in zip(self._uid_to_index, hit_uids)], dtype=int
        )

    def readings(self) -> tuple[np.ndarray, np.ndarray]:
        """``barrier (P, 1)`` and ``gripper_state (P, 2)`` (arm, fingers) in [0, 1]."""
        barrier = ((self.seen >= 0) | (self.held >= 0)).astype(float)[:, None]
        return barrier, np.stack([self.arm, self.fingers], -1)

    # -- motion -----------------------------------------------------------------------
    def command(self, targets: np.ndarray) -> None:
        """Set the arm and finger targets from ``(P, 2)`` commands in [0, 1]."""
        targets = np.clip(np.nan_to_num(targets, nan=0.0), 0.0, 1.0)
        self.arm_target, self.finger_target = targets[:, 0], targets[:, 1]

    def advance(self, dt: float, z_body: float) -> None:
        """Move the arm and fingers for ``dt`` seconds; grasp, carry, release."""
        arm_before = self.arm
        self.arm = _toward(self.arm, self.arm_target, dt / self.spec.arm_time)
        self.fingers = _toward(self.fingers, self.finger_target, dt / self.spec.finger_time)
        holding = self.held >= 0
        self.released = holding & (self.fingers < OPEN)
        self.grasped = (
            ~holding & (self.arm >= ARM_DOWN) & (self.fingers >= CLOSED) & (self.seen >= 0)
        )
        for i in np.flatnonzero(self.released).tolist():
            self._release(i)
        for i in np.flatnonzero(self.grasped).tolist():
            self._grasp(i, z_body)
        moving = (self.held >= 0) & ~self.grasped & (self.arm != arm_before)
        for i in np.flatnonzero(moving).tolist():
            self._lift(i)

    def check_grip(self, radius: float) -> None:
        """After the physics step: lose objects that something knocked out of the gripper.

        A carried object collides with walls, objects and robots, but pybullet
        does not pass the constraint's reaction back to the planar-joint chain,
        so a blocked object slips instead of stopping the robot; once it is
        more than ``KNOCKED_OUT`` from where the gripper holds it, it is
        dropped there (and counted as released).
        """
        for i in np.flatnonzero(self.held >= 0).tolist():
            body = self.bodies[i]
            uid = self.objects[i][self.held[i]]
            pos = pb.getBasePositionAndOrientation(uid, physicsClientId=body.client)[0]
            x, y, heading = body.pose()
            grip = np.array([x, y]) + (radius + self.spec.reach) * np.array(
                [np.cos(heading), np.sin(heading)]
            )
            if np.hypot(pos[0] - grip[0], pos[1] - grip[1]) > KNOCKED_OUT:
                self._release(i)
                self.released[i] = True

    def reset(self, mask: np.ndarray | None = None) -> None:
        """Drop anything held and return to arm up, fingers open (before a state restore).

        Only the entries in ``mask`` (default: all).
        """
        todo = np.ones(len(self.bodies), dtype=bool) if mask is None else mask
        for i in np.flatnonzero(todo & (self.held >= 0)).tolist():
            self._release(i)
        for a in (self.arm, self.fingers, self.arm_target, self.finger_target):
            a[todo] = 0.0
        self.seen[todo] = -1
        self.grasped[todo] = False
        self.released[todo] = False

    # -- the pybullet side --------------------------------------------------------------
    def _grasp(self, i: int, z_body: float) -> None:
        body = self.bodies[i]
        uid = self.objects[i][self.seen[i]]
        cid = body.client
        _, _, heading = body.pose()
        pos, orn = pb.getBasePositionAndOrientation(uid, physicsClientId=cid)
        # Closing fingers centre the object between them: it is held on the
        # gripper's axis, ``reach`` beyond the rim, at the height it was taken.
        local = (body.model.radius + self.spec.reach, 0.0, pos[2] - z_body)
        # Hold the object as it lies now: the child frame's orientation, in the
        # object's frame, is the one that lines up with the robot's.
        robot_orn = pb.getQuaternionFromEuler((0.0, 0.0, heading))
        _, relative = pb.multiplyTransforms(
            (0, 0, 0), pb.invertTransform((0, 0, 0), orn)[1], (0, 0, 0), robot_orn
        )
        pb.setCollisionFilterPair(body.uid, uid, 2, -1, 0, physicsClientId=cid)
        self._constraints[i] = pb.createConstraint(
            body.uid,
            2,
            uid,
            -1,
            pb.JOINT_FIXED,
            (0, 0, 0),
            local,
            (0, 0, 0),
            parentFrameOrientation=(0, 0, 0, 1),
            childFrameOrientation=relative,
            physicsClientId=cid,
        )
        pb.changeConstraint(self._constraints[i], maxForce=HOLD_FORCE, physicsClientId=cid)
        self.held[i] = self.seen[i]

    def _lift(self, i: int) -> None:
        """Move the carried object up with the arm (the constraint's child pivot)."""
        rise = float(raised(self.arm[i])) * self.spec.lift
        pb.changeConstraint(
            self._constraints[i],
            jointChildPivot=(0.0, 0.0, -rise),
            maxForce=HOLD_FORCE,
            physicsClientId=self.bodies[i].client,
        )

    def _release(self, i: int) -> None:
        """Let go: the object comes to rest upright on the floor below the gripper.

        The fall itself is not simulated: Bullet drops a 10 mm body through
        the floor or topples it at random from a few centimetres at control-
        rate physics steps, so the object is set down where it was let go.
        """
        body = self.bodies[i]
        cid = body.client
        constraint = self._constraints[i]
        if constraint is not None:
            pb.removeConstraint(constraint, physicsClientId=cid)
            self._constraints[i] = None
        uid = self.objects[i][self.held[i]]
        pos, _ = pb.getBasePositionAndOrientation(uid, physicsClientId=cid)
        half_height = self.heights[i][self.held[i]] / 2
        pb.resetBasePositionAndOrientation(
            uid, (pos[0], pos[1], half_height), (0, 0, 0, 1), physicsClientId=cid
        )
        pb.resetBaseVelocity(uid, (0, 0, 0), (0, 0, 0), physicsClientId=cid)
        pb.setCollisionFilterPair(body.uid, uid, 2, -1, 1, physicsClientId=cid)
        self.held[i] = -1


def raised(arm: np.ndarray) -> np.ndarray:
    """How far up the arm is, 0 lowered (from ``ARM_DOWN``) to 1 fully lifted."""
    return np.clip((ARM_DOWN - arm) / ARM_DOWN, 0.0, 1.0)


def _toward(value: np.ndarray, target: np.ndarray, step: float) -> np.ndarray:
    return value + np.clip(target - value, -step, step)
