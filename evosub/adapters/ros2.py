"""An evolved controller as a ROS 2 node (rclpy), and a simulator bridge to close the loop.

:class:`ControllerNode` (``evosub ros2 CONTROLLER``) subscribes to one topic per sensor
channel the controller reads, steps the controller, and publishes the wheel commands.

Topics (names under the ``prefix`` parameter, default ``evosub``):

=====================  ===========================  =======================================
``<prefix>/<channel>``  ``std_msgs/Float64MultiArray``  subscribed: one per channel the
                                                     controller reads (``ir``: 8 values,
                                                     ``light``: 8, ``floor``: 1,
                                                     ``battery``: 1, ``camera``: sectors …),
                                                     the values the controller reads
                                                     (normalised to [0, 1] as in
                                                     docs/worlds.md)
``cmd_vel``             ``geometry_msgs/Twist``      published: ``linear.x`` =
                                                     (l + r) / 2 · max_speed, ``angular.z``
                                                     = (r − l) · max_speed / wheel_axis
``<prefix>/wheels``     ``std_msgs/Float64MultiArray``  published: the raw commands (left,
                                                     right) in [−1, 1]
``<prefix>/reset``      ``std_msgs/Int64``           subscribed: restart the controller with
                                                     this seed
=====================  ===========================  =======================================

One message per channel with the channel's whole vector, rather than ``sensor_msgs/Range``
per IR sensor: the controller reads normalised sensor activations, which is what a robot's
driver gives, and a Range's metres would need the robot's sensor response curve to become
one. Float64 keeps a simulator's readings exact, so the bridge's loop reproduces the
controller's episode bit for bit.

Parameters (declared, so ``ros2 param`` lists them): ``controller`` (path), ``control_dt``
(s; 0: the run's own, else 0.5), ``mode`` (``timer``: step every ``control_dt`` on the
latest readings; ``lockstep``: step once each time every channel has a new message — how a
simulator drives it), ``prefix``, ``cmd_vel_topic``, ``seed``, ``max_speed`` and
``wheel_axis`` (m/s and m; 0: the run's robot model, else the Khepera's).

:class:`SimulatorBridge` is the other end: a world of the World protocol published as those
topics, stepped with each wheel command it receives.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from evosub.adapters.controllers import LoadedController, load_controller
from evosub.adapters.extras import missing_extra
from evosub.robots.model import RobotModel
from evosub.spec.reader import load
from evosub.spec.stock import stock_path
from evosub.worlds.episode import robot_view
from evosub.worlds.protocol import Seed, World

try:
    import rclpy
    from geometry_msgs.msg import Twist
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from std_msgs.msg import Float64MultiArray, Int64
except ModuleNotFoundError as exc:
    raise missing_extra(exc, "ros2") from None

DEFAULT_CONTROL_DT = 0.5
"""Seconds per step of an exported controller that does not say (an action time of the
evolution-and-learning chapter's Khepera experiments)."""


def khepera() -> RobotModel:
    """The stock Khepera model: the body a controller without a run folder is assumed on."""
    path = stock_path("robot model", "khepera")
    assert path is not None
    model, _ = load(RobotModel, path)
    return model


def twist(wheels: np.ndarray, max_speed: float, wheel_axis: float) -> Twist:
    """The body velocity of a differential drive commanded ``wheels`` = (left, right)."""
    left, right = (float(w) * max_speed for w in np.asarray(wheels).reshape(2))
    msg = Twist()
    msg.linear.x = 0.5 * (left + right)
    msg.angular.z = (right - left) / wheel_axis
    return msg


def _array(values: np.ndarray) -> Float64MultiArray:
    msg = Float64MultiArray()
    msg.data = [float(v) for v in np.asarray(values).reshape(-1)]
    return msg


class ControllerNode(Node):  # type: ignore[misc]
    """An evolved controller on ROS 2 topics (see the module docstring).

    Args:
        loaded: The controller (default: the ``controller`` parameter's file).
        context: The rclpy context (default: the global one).
        parameters: Parameter overrides, ``{name: value}``.
        name: The node's name.
    """

    def __init__(self, loaded: LoadedController | None = None, *, context: Any = None,
                 parameters: dict[str, Any] | None = None,
                 name: str = "evosub_controller") -> None:
        overrides = [Parameter(k, value=v) for k, v in (parameters or {}).items()]
        super().__init__(name, context=context, parameter_overrides=overrides,
                         allow_undeclared_parameters=False)
        p = self._declare()
        if loaded is None:
            if not p["controller"]:
                raise ValueError("set the controller parameter to a run folder, "
                                 "champion.json or controller.json")
            loaded = load_controller(p["controller"])
        self.loaded = loaded
        self.policy = loaded.policy
        dt = p["control_dt"] or loaded.control_dt or DEFAULT_CONTROL_DT
        warning = loaded.period_warning(dt)
        if warning is not None:
            self.get_logger().warning(warning)
        self.control_dt = float(dt)
        model = loaded.model or khepera()
        self.max_speed = p["max_speed"] or model.max_speed
        self.wheel_axis = p["wheel_axis"] or model.axis
        self.mode = p["mode"]
        if self.mode not in ("timer", "lockstep"):
            raise ValueError(f"mode must be timer or lockstep, got {self.mode!r}")
        self.channels = dict(loaded.controller.sensors)
        prefix = p["prefix"].rstrip("/")
        self._latest: dict[str, np.ndarray] = {}
        self._fresh: set[str] = set()
        self.steps = 0
        for channel in self.channels:
            self.create_subscription(Float64MultiArray, f"{prefix}/{channel}",
                                     self._reader(channel), 10)
        self.create_subscription(Int64, f"{prefix}/reset", self._on_reset, 10)
        self.cmd_vel = self.create_publisher(Twist, p["cmd_vel_topic"], 10)
        self.wheels = self.create_publisher(Float64MultiArray, f"{prefix}/wheels", 10)
        self.restart(int(p["seed"]))
        if self.mode == "timer":
            self.create_timer(self.control_dt, self.tick)
        self.get_logger().info(
            f"{loaded.source}: {len(self.channels)} channels under {prefix}/, {self.mode} "
            f"every {self.control_dt:g} s, Twist on {p['cmd_vel_topic']}"
        )

    def _declare(self) -> dict[str, Any]:
        defaults: dict[str, Any] = {
            "controller": "", "control_dt": 0.0, "mode": "timer", "prefix": "evosub",
            "cmd_vel_topic": "cmd_vel", "seed": 0, "max_speed": 0.0, "wheel_axis": 0.0,
        }
        return {k: self.declare_parameter(k, v).value for k, v in defaults.items()}

    def restart(self, seed: int) -> None:
        """Start the controller afresh (a new episode), its random draws from ``seed``."""
        self.policy.reset(1, [np.random.default_rng(seed)], scope="epoch")
        self._fresh.clear()

    def _on_reset(self, msg: Int64) -> None:
        self.restart(int(msg.data))
        self.get_logger().info(f"controller restarted with seed {msg.data}")

    def _reader(self, channel: str) -> Callable[[Float64MultiArray], None]:
        width = self.channels[channel]

        def on_message(msg: Float64MultiArray) -> None:
            values = np.asarray(msg.data, dtype=np.float64)
            if values.shape != (width,):
                self.get_logger().warning(
                    f"{channel}: {values.size} values, expected {width}; ignored",
                    throttle_duration_sec=5.0)
                return
            self._latest[channel] = values[None, :]
            self._fresh.add(channel)
            if self.mode == "lockstep" and len(self._fresh) == len(self.channels):
                self.tick()

        return on_message

    def tick(self) -> None:
        """One control step on the latest readings (none until every channel has arrived)."""
        if len(self._latest) < len(self.channels):
            missing = sorted(set(self.channels) - set(self._latest))
            self.get_logger().info(f"waiting for {', '.join(missing)}",
                                   throttle_duration_sec=5.0)
            return
        commands = self.policy.step(dict(self._latest))
        self._fresh.clear()
        self.steps += 1
        wheels = commands["wheels"][0]
        self.wheels.publish(_array(wheels))
        self.cmd_vel.publish(twist(wheels, self.max_speed, self.wheel_axis))


class SimulatorBridge(Node):  # type: ignore[misc]
    """A world (batch 1, robot 0) as a robot on ROS 2: publishes every channel under
    ``prefix``, and steps the world with each wheel command it receives on
    ``<prefix>/wheels`` — lockstep with a :class:`ControllerNode` in ``lockstep`` mode."""

    def __init__(self, world: World, *, context: Any = None, prefix: str = "evosub",
                 name: str = "evosub_simulator") -> None:
        super().__init__(name, context=context)
        if world.batch != 1:
            raise ValueError(f"the bridge publishes one robot: world batch {world.batch}")
        self.world = world
        self.prefix = prefix.rstrip("/")
        self.publishers_ = {c: self.create_publisher(Float64MultiArray, f"{self.prefix}/{c}", 10)
                            for c in world.channels}
        self.create_subscription(Float64MultiArray, f"{self.prefix}/wheels", self._on_wheels, 10)
        self.poses: list[np.ndarray] = []
        self.commands: list[np.ndarray] = []
        self.max_steps = 0

    def start(self, seed: Seed, steps: int) -> None:
        """Reset the world and publish its first readings; run ``steps`` steps."""
        self.poses, self.commands, self.max_steps = [], [], int(steps)
        self._publish(robot_view(self.world.reset([seed])))

    @property
    def done(self) -> bool:
        return len(self.commands) >= self.max_steps

    def _publish(self, readings: dict[str, np.ndarray]) -> None:
        for channel, pub in self.publishers_.items():
            pub.publish(_array(readings[channel][0]))

    def _on_wheels(self, msg: Float64MultiArray) -> None:
        if self.done:
            return
        wheels = np.asarray(msg.data, dtype=np.float64).reshape(1, 1, 2)
        self.commands.append(wheels[0, 0])
        readings = robot_view(self.world.step({"wheels": wheels}))
        self.poses.append(self.world.poses()[0, 0].copy())
        if not self.done:
            self._publish(readings)


def wait_for(executor: Any, condition: Callable[[], bool], timeout: float) -> bool:
    """Spin ``executor`` until ``condition()`` holds or ``timeout`` seconds pass."""
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            return False
        executor.spin_once(timeout_sec=0.01)
    return True


def localhost_only() -> None:
    """Keep DDS discovery on this machine (tests, a simulator on one host)."""
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")


def run_node(controller: str | Path, ros_args: Sequence[str] = ()) -> int:
    """``evosub ros2 CONTROLLER [--ros-args ...]``: run the node until Ctrl-C or shutdown."""
    context = rclpy.Context()
    rclpy.init(args=["evosub", *ros_args], context=context)
    node = None
    try:
        node = ControllerNode(context=context, parameters={"controller": str(controller)})
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.get_logger().info(f"stopping after {node.steps} steps")
            node.destroy_node()
        rclpy.try_shutdown(context=context)
    return 0
