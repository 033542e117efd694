"""Where each robot's rays go, and what their answers mean.

Per robot, one ``rayTestBatch`` per control step carries every ray: the IR
rays, one occlusion ray per light, the camera's pixels and, with a gripper,
the optical barrier. This module lays those rays out once (:class:`RayLayout`),
only rotates and moves them each step, and turns the hit fractions (and, for
the camera, the brightness of what each pixel hit) into readings with the
numpy sensor models of ``robots.sensors`` — for the whole batch at once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evosub.robots.model import CameraSpec, GripperSpec, RobotModel
from evosub.robots.physics import pb
from evosub.robots.sensors import ir_readings, light_readings

LIT = 1.0 - 1e-6  # a light ray that reaches this fraction met nothing on its way


@dataclass
class RayLayout:
    """One robot's rays for a whole batch: ``buffer (P, 2, rays, 3)``, starts then ends.

    In order: the IR rays, from the body's centre (the collision mask hides
    the body from its own rays) to the rim plus the range; one ray per light,
    from the centre to the light (the sensors sit within a body radius of it,
    and one ray costs a tenth of one per sensor); with a camera, one ray per
    pixel; with a gripper, the barrier beam across the finger tips (last).
    """

    model: RobotModel
    n_ir: int
    n_lights: int
    ends_x: np.ndarray  # IR then camera ray ends, in the robot frame
    ends_y: np.ndarray
    sensor_x: np.ndarray  # (S,) unit axes of the sensors in the robot frame
    sensor_y: np.ndarray
    buffer: np.ndarray
    gripper: GripperSpec | None
    camera: CameraSpec | None

    @classmethod
    def build(
        cls,
        model: RobotModel,
        lights: np.ndarray,
        batch: int,
        gripper: GripperSpec | None = None,
        camera: CameraSpec | None = None,
    ) -> RayLayout:
        angles = model.ir.ray_angles().ravel()
        reach = model.radius + model.ir.range
        ends_x, ends_y = reach * np.cos(angles), reach * np.sin(angles)
        if camera is not None:
            sight = model.radius + camera.range
            pixels = camera.pixel_angles()
            ends_x = np.concatenate([ends_x, sight * np.cos(pixels)])
            ends_y = np.concatenate([ends_y, sight * np.sin(pixels)])
        n_ir, n_lights = angles.size, len(lights)
        n_pixels = 0 if camera is None else camera.pixels
        buffer = np.zeros((batch, 2, n_ir + n_lights + n_pixels + (gripper is not None), 3))
        buffer[:, :, :, 2] = model.sensor_height
        buffer[:, 1, n_ir : n_ir + n_lights, :] = lights[:, :3]
        sensor = np.radians(np.asarray(model.ir.angles, dtype=float))
        return cls(
            model, n_ir, n_lights, ends_x, ends_y, np.cos(sensor), np.sin(sensor), buffer,
            gripper, camera,
        )

    @property
    def n_rays(self) -> int:
        """Rays this robot casts (the barrier beam, with a gripper, is the last)."""
        return int(self.buffer.shape[2])

    @property
    def lights(self) -> slice:
        return slice(self.n_ir, self.n_ir + self.n_lights)

    @property
    def pixels(self) -> slice:
        start = self.n_ir + self.n_lights
        return slice(start, start + (0 if self.camera is None else self.camera.pixels))

    def place(
        self,
        pose: np.ndarray,
        cos_h: np.ndarray,
        sin_h: np.ndarray,
        barrier: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> np.ndarray:
        """Move the rays to ``pose (P, 3)``; ``barrier``: the beam's ends in the robot frame."""
        buf = self.buffer
        x, y = pose[:, 0, None], pose[:, 1, None]
        c, s = cos_h[:, None], sin_h[:, None]
        buf[:, 0, :, 0] = x
        buf[:, 0, :, 1] = y
        n = self.n_ir
        buf[:, 1, :n, 0] = x + c * self.ends_x[:n] - s * self.ends_y[:n]
        buf[:, 1, :n, 1] = y + s * self.ends_x[:n] + c * self.ends_y[:n]
        if self.camera is not None:
            px, py = self.ends_x[n:], self.ends_y[n:]
            buf[:, 1, self.pixels, 0] = x + c * px - s * py
            buf[:, 1, self.pixels, 1] = y + s * px + c * py
        if barrier is not None:
            for end, local in enumerate(barrier):  # (P, 3) each
                buf[:, end, -1, 0] = x[:, 0] + c[:, 0] * local[:, 0] - s[:, 0] * local[:, 1]
                buf[:, end, -1, 1] = y[:, 0] + s[:, 0] * local[:, 0] + c[:, 0] * local[:, 1]
                buf[:, end, -1, 2] = local[:, 2]
        return buf

    def readings(
        self,
        fractions: np.ndarray,
        pose: np.ndarray,
        cos_h: np.ndarray,
        sin_h: np.ndarray,
        lights: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """IR and light readings ``(P, S)`` from the hit fractions ``(P, rays)``."""
        batch = fractions.shape[0]
        s = self.model.ir.count
        ir = ir_readings(fractions[:, : self.n_ir].reshape(batch, s, -1), self.model)
        if not self.n_lights:
            return ir, np.zeros_like(ir)
        lit = fractions[:, None, self.lights] >= LIT  # (P, 1, L)
        c, sn = cos_h[:, None], sin_h[:, None]
        axis_x = c * self.sensor_x - sn * self.sensor_y  # the unit axis of each sensor
        axis_y = sn * self.sensor_x + c * self.sensor_y
        radius = self.model.radius
        sensor_x = pose[:, 0, None] + radius * axis_x
        sensor_y = pose[:, 1, None] + radius * axis_y
        light = light_readings(
            sensor_x, sensor_y, self.model.sensor_height, axis_x, axis_y, lights, lit,
            self.model.light.aperture,
        )
        return ir, light

    def camera_readings(
        self, surface: np.ndarray, fractions: np.ndarray, pose: np.ndarray, lights: np.ndarray
    ) -> np.ndarray:
        """The ``camera`` channel ``(P, sectors)``.

        Args:
            surface: ``(P, pixels)`` brightness of what each pixel's ray hit (0: nothing).
            fractions: ``(P, rays)`` hit fractions (for which lights are in view).
            pose: ``(P, 3)``.
            lights: ``(L, 5)``.

        A light in view whose bulb (a disc of ``bulb_radius``) covers a
        pixel's direction makes that pixel read 1.
        """
        assert self.camera is not None
        pixels = surface
        if self.n_lights:
            dx = lights[:, 0] - pose[:, 0, None]  # (P, L)
            dy = lights[:, 1] - pose[:, 1, None]
            bearing = np.arctan2(dy, dx) - pose[:, 2, None]
            bearing = (bearing + np.pi) % (2 * np.pi) - np.pi
            half_width = np.arctan2(self.camera.bulb_radius, np.hypot(dx, dy))
            offset = np.abs(self.camera.pixel_angles()[None, :, None] - bearing[:, None, :])
            in_view = (fractions[:, self.lights] >= LIT)[:, None, :]
            covered = ((offset <= half_width[:, None, :]) & in_view).any(-1)  # (P, pixels)
            pixels = np.where(covered, 1.0, surface)
        starts = self.camera.sector_starts()
        sizes = np.diff(np.append(starts, self.camera.pixels))
        return np.add.reduceat(pixels, starts, axis=1) / sizes


def cast(
    clients: list, buffers: list[np.ndarray], masks: list[int], want_uids: bool
) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
    """One ``rayTestBatch`` and one contact query per robot per client.

    Returns hit fractions ``(P, R, rays)``, the hit bodies' uids ``(P, R,
    rays)`` (only if ``want_uids``: the camera and the barrier need them) and
    whether each robot touches anything ``(P, R)``. Robots with fewer rays than
    the most (a predator's camera, a prey without one) are padded with misses
    (fraction 1, uid −1) after their own rays, which every reader indexes by its
    own layout.
    """
    fractions, uids, contacts = [], [], []
    width = max(b.shape[2] for b in buffers)
    for i, client in enumerate(clients):
        cid = client.cid
        row_f, row_u, row_c = [], [], []
        for k, body in enumerate(client.bodies):
            buf = buffers[k][i]
            hits = pb.rayTestBatch(
                buf[0], buf[1], collisionFilterMask=masks[k], physicsClientId=cid
            )
            fracs = [h[2] for h in hits]
            pad = width - len(hits)
            if pad:
                fracs += [1.0] * pad
            row_f.append(fracs)
            if want_uids:
                row_u.append([h[0] for h in hits] + [-1] * pad)
            row_c.append(len(pb.getContactPoints(bodyA=body.uid, physicsClientId=cid)) > 0)
        fractions.append(row_f)
        uids.append(row_u)
        contacts.append(row_c)
    uid_array = np.array(uids, dtype=np.int64) if want_uids else None
    return np.array(fractions, dtype=float), uid_array, np.array(contacts, dtype=bool)
