"""Building a scene into one pybullet DIRECT client.

One client per batch entry (docs/architecture.md, "Performance"): bodies are created once, the
initial
state is saved, and every trial starts by restoring that state and teleporting
the robots and objects — never by reconnecting or rebuilding, so memory stays
flat over thousands of episodes and an episode never depends on what the
client simulated before it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from evosub.robots.body import ALL_GROUPS, SCENE_GROUP, Body, create_body
from evosub.robots.physics import pb
from evosub.worlds.scene import SceneSpec

FLOOR_COLOUR = (1.0, 1.0, 1.0, 1.0)
ZONE_COLOURS = {
    "charger": (0.2, 0.2, 0.2, 1.0),
    "reward": (0.55, 0.55, 0.55, 1.0),
    "poison": (0.95, 0.85, 0.85, 1.0),
    "plain": (0.8, 0.8, 0.8, 1.0),
}


# the evolution-and-learning chapter §1.4: the prey is "a black spot on a white background"
ROBOT_BRIGHTNESS = 0.0


@dataclass
class Client:
    """The handles of one built scene."""

    cid: int
    bodies: list[Body]
    objects: list[int] = field(default_factory=list)
    initial_state: int = -1
    brightness: dict[int, float] = field(default_factory=dict)  # uid -> what a camera sees

    def brightness_table(self) -> np.ndarray:
        """``table[uid + 1]`` is the brightness of body ``uid``; ``table[0]`` (no hit) is 0."""
        top = max([*self.brightness, *(b.uid for b in self.bodies), 0])
        table = np.zeros(top + 2)
        for uid, value in self.brightness.items():
            table[uid + 1] = value
        for body in self.bodies:
            table[body.uid + 1] = ROBOT_BRIGHTNESS
        return table


def _shade(rgb) -> float:
    """A surface's brightness for the camera: the mean of its colour."""
    return float(np.mean(rgb))


def scene_body(cid: int, shape: int, visual: int, position, yaw: float = 0.0) -> int:
    orientation = pb.getQuaternionFromEuler((0.0, 0.0, yaw))
    uid = pb.createMultiBody(
        0.0,
        shape,
        visual,
        basePosition=position,
        baseOrientation=orientation,
        physicsClientId=cid,
    )
    pb.setCollisionFilterGroupMask(uid, -1, SCENE_GROUP, ALL_GROUPS, physicsClientId=cid)
    return uid


def _box(cid: int, half: tuple[float, float, float], rgb) -> tuple[int, int]:
    shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=cid)
    visual = pb.createVisualShape(
        pb.GEOM_BOX, halfExtents=half, rgbaColor=(*rgb, 1.0), physicsClientId=cid
    )
    return shape, visual


def _build_walls(cid: int, scene: SceneSpec, brightness: dict[int, float]) -> None:
    arena = scene.arena
    h = arena.wall_height
    for (ax, ay), (bx, by) in arena.segments():
        length = float(np.hypot(bx - ax, by - ay))
        half = (length / 2 + arena.wall_thickness / 2, arena.wall_thickness / 2, h / 2)
        shape, visual = _box(cid, half, arena.colour)
        yaw = float(np.arctan2(by - ay, bx - ax))
        uid = scene_body(cid, shape, visual, ((ax + bx) / 2, (ay + by) / 2, h / 2), yaw)
        brightness[uid] = _shade(arena.colour)


def _build_obstacles(cid: int, scene: SceneSpec, brightness: dict[int, float]) -> None:
    for ob in scene.solids:
        if ob.shape == "box":
            assert ob.size is not None
            shape, visual = _box(cid, (ob.size[0] / 2, ob.size[1] / 2, ob.height / 2), ob.colour)
        else:
            shape = pb.createCollisionShape(
                pb.GEOM_CYLINDER, radius=ob.radius, height=ob.height, physicsClientId=cid
            )
            visual = pb.createVisualShape(
                pb.GEOM_CYLINDER,
                radius=ob.radius,
                length=ob.height,
                rgbaColor=(*ob.colour, 1.0),
                physicsClientId=cid,
            )
        position = (*ob.position, ob.height / 2)
        uid = scene_body(cid, shape, visual, position, float(np.radians(ob.yaw)))
        brightness[uid] = _shade(ob.colour)


def _build_floor_marks(cid: int, scene: SceneSpec) -> None:
    """Visual-only discs and squares for zones, and a sphere for each light.

    They have no collision shape: rays, robots and objects pass through them.
    Zones are drawn for the camera (GIFs) only; the floor sensor reads them
    from geometry, in numpy.
    """
    for zone in scene.zones:
        rgba = ZONE_COLOURS[zone.kind]
        if zone.shape == "circle":
            visual = pb.createVisualShape(
                pb.GEOM_CYLINDER,
                radius=zone.radius,
                length=0.0004,
                rgbaColor=rgba,
                physicsClientId=cid,
            )
        else:
            assert zone.size is not None
            visual = pb.createVisualShape(
                pb.GEOM_BOX,
                halfExtents=(zone.size[0] / 2, zone.size[1] / 2, 0.0002),
                rgbaColor=rgba,
                physicsClientId=cid,
            )
        pb.createMultiBody(
            0.0, -1, visual, basePosition=(*zone.position, 0.0002), physicsClientId=cid
        )
    for light in scene.lights:
        visual = pb.createVisualShape(
            pb.GEOM_SPHERE, radius=0.01, rgbaColor=(1.0, 0.9, 0.1, 1.0), physicsClientId=cid
        )
        pb.createMultiBody(0.0, -1, visual, basePosition=light.position, physicsClientId=cid)


def _build_objects(cid: int, scene: SceneSpec) -> list[int]:
    uids = []
    for obj in scene.objects:
        radius = obj.diameter / 2
        shape = pb.createCollisionShape(
            pb.GEOM_CYLINDER, radius=radius, height=obj.height, physicsClientId=cid
        )
        visual = pb.createVisualShape(
            pb.GEOM_CYLINDER,
            radius=radius,
            length=obj.height,
            rgbaColor=(*obj.colour, 1.0),
            physicsClientId=cid,
        )
        uid = pb.createMultiBody(
            obj.mass,
            shape,
            visual,
            basePosition=(*obj.position, obj.height / 2),
            physicsClientId=cid,
        )
        pb.setCollisionFilterGroupMask(uid, -1, SCENE_GROUP, ALL_GROUPS, physicsClientId=cid)
        pb.changeDynamics(
            uid,
            -1,
            lateralFriction=0.4,
            rollingFriction=0.0,
            spinningFriction=0.001,
            physicsClientId=cid,
        )
        uids.append(uid)
    return uids


def build_client(scene: SceneSpec) -> Client:
    """A new DIRECT client holding ``scene``; its robots at their nominal poses."""
    cid = pb.connect(pb.DIRECT)
    pb.setGravity(0.0, 0.0, -9.81, physicsClientId=cid)
    pb.setPhysicsEngineParameter(
        fixedTimeStep=scene.physics_dt,
        numSolverIterations=scene.solver_iterations,
        deterministicOverlappingPairs=1,
        physicsClientId=cid,
    )
    plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=cid)
    floor_visual = pb.createVisualShape(
        pb.GEOM_BOX, halfExtents=(5.0, 5.0, 0.0001), rgbaColor=FLOOR_COLOUR, physicsClientId=cid
    )
    scene_body(cid, plane, floor_visual, (0.0, 0.0, 0.0))
    brightness: dict[int, float] = {}
    _build_walls(cid, scene, brightness)
    _build_obstacles(cid, scene, brightness)
    _build_floor_marks(cid, scene)
    objects = _build_objects(cid, scene)
    brightness.update({uid: _shade(o.colour) for uid, o in zip(objects, scene.objects)})
    bodies = []
    for index, placement in enumerate(scene.robots):
        model = placement.model
        assert not isinstance(model, str), "scene robots must be resolved (load_scene)"
        body = create_body(cid, model, index)
        x, y, heading = placement.pose
        body.set_pose(x, y, float(np.radians(heading)))
        bodies.append(body)
    client = Client(cid, bodies, objects, brightness=brightness)
    client.initial_state = pb.saveState(physicsClientId=cid)
    return client
