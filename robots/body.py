"""The robot's body in pybullet: a cylinder on planar joints.

The alternatives were measured (docs/architecture.md, "Performance"): a free body whose
velocity is reset every step sinks into walls and tips over at 0.1 s steps; the same cylinder on a
fixed base with a prismatic x, a prismatic y and a revolute yaw joint, each
velocity-controlled toward the differential-drive velocities under a force
limit, stops short of walls at any speed and step, never tips, and still pushes
movable objects. That is what this module builds, with no URDF file.

Collision groups make the robot's own rays pass through it: the scene is in
group 1, robot ``k`` of a world in group ``2 << k``; robot ``k`` casts its rays
with a mask that leaves out its own bit, so rays may start inside the body and
still see every other robot.
"""

from __future__ import annotations

from dataclasses import dataclass

from evosub.robots.model import RobotModel
from evosub.robots.physics import pb

SCENE_GROUP = 1
ALL_GROUPS = 0x7FFFFFFF
CLEARANCE = 0.001  # the body floats 1 mm above the floor: no floor friction to fight
FORCE_PER_KG = 50.0  # N/kg: reaches full speed well within one 0.1 s control step
# The yaw servo may hold twice the torque that wall friction (at the full pushing
# force, a friction coefficient up to 2) exerts on the rim: a robot pressed against a
# wall slides along it rather than being spun round, as a wheeled robot would.
YAW_TORQUE_PER_FORCE_RADIUS = 2.0


def robot_group(index: int) -> int:
    """The collision group bit of robot ``index`` in a world."""
    return 2 << index


def ray_mask(index: int) -> int:
    """The ray mask of robot ``index``: everything but its own body."""
    return ALL_GROUPS & ~robot_group(index)


@dataclass
class Body:
    """One robot's pybullet handles inside one client."""

    client: int
    uid: int
    index: int
    model: RobotModel
    joints: tuple[int, int, int] = (0, 1, 2)
    limits: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        force = FORCE_PER_KG * self.model.mass
        self.limits = (force, force, YAW_TORQUE_PER_FORCE_RADIUS * force * self.model.radius)

    def set_pose(self, x: float, y: float, heading: float) -> None:
        """Teleport the robot (and stop it): used when a trial resets."""
        for joint, value in zip(self.joints, (x, y, heading)):
            pb.resetJointState(self.uid, joint, value, 0.0, physicsClientId=self.client)

    def pose(self) -> tuple[float, float, float]:
        """x, y and heading (radians) from the three joint positions."""
        states = pb.getJointStates(self.uid, self.joints, physicsClientId=self.client)
        return states[0][0], states[1][0], states[2][0]

    def drive(self, vx: float, vy: float, yaw_rate: float) -> None:
        """Servo the planar joints toward a world-frame velocity."""
        pb.setJointMotorControlArray(
            self.uid,
            self.joints,
            pb.VELOCITY_CONTROL,
            targetVelocities=(vx, vy, yaw_rate),
            forces=self.limits,
            physicsClientId=self.client,
        )


def create_body(client: int, model: RobotModel, index: int) -> Body:
    """Build the planar-joint robot in ``client`` at the origin."""
    cyl = pb.createCollisionShape(
        pb.GEOM_CYLINDER, radius=model.radius, height=model.height, physicsClientId=client
    )
    # A white nose on the front rim shows the heading in rendered frames.
    visual = pb.createVisualShapeArray(
        shapeTypes=[pb.GEOM_CYLINDER, pb.GEOM_BOX],
        radii=[model.radius, 0.0],
        lengths=[model.height, 0.0],
        halfExtents=[[0, 0, 0], [model.radius * 0.25, model.radius * 0.2, model.height * 0.02]],
        rgbaColors=[[0.15, 0.35, 0.8, 1.0], [1.0, 1.0, 1.0, 1.0]],
        visualFramePositions=[[0, 0, 0], [model.radius * 0.6, 0, model.height / 2 + 0.002]],
        physicsClientId=client,
    )
    z = CLEARANCE + model.height / 2
    tiny = 1e-3 * model.mass  # the two carriage links: massless in spirit, not in Bullet
    uid = pb.createMultiBody(
        baseMass=0.0,
        basePosition=(0.0, 0.0, z),
        linkMasses=(tiny, tiny, model.mass),
        linkCollisionShapeIndices=(-1, -1, cyl),
        linkVisualShapeIndices=(-1, -1, visual),
        linkPositions=((0, 0, 0), (0, 0, 0), (0, 0, 0)),
        linkOrientations=((0, 0, 0, 1),) * 3,
        linkInertialFramePositions=((0, 0, 0),) * 3,
        linkInertialFrameOrientations=((0, 0, 0, 1),) * 3,
        linkParentIndices=(0, 1, 2),
        linkJointTypes=(pb.JOINT_PRISMATIC, pb.JOINT_PRISMATIC, pb.JOINT_REVOLUTE),
        linkJointAxis=((1, 0, 0), (0, 1, 0), (0, 0, 1)),
        physicsClientId=client,
    )
    group = robot_group(index)
    for link in (-1, 0, 1, 2):
        pb.setCollisionFilterGroupMask(uid, link, group, ALL_GROUPS, physicsClientId=client)
        pb.changeDynamics(uid, link, linearDamping=0.0, angularDamping=0.0, physicsClientId=client)
    # No friction between the body and what it touches: pressed against a wall
    # at an angle the robot slides along it, as the seeds' kinematic simulators
    # do, instead of being spun round by the friction torque on its rim.
    pb.changeDynamics(uid, 2, lateralFriction=0.0, physicsClientId=client)
    for joint in range(3):
        pb.changeDynamics(uid, joint, jointDamping=0.0, physicsClientId=client)
    return Body(client, uid, index, model)
