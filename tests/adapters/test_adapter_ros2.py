"""The ROS 2 node closes the loop through a real ROS 2 graph on this machine: a simulator
bridge publishes the world's readings, the evolved controller's node answers with wheel
commands and a Twist, and the trajectory is the one the controller gives without ROS."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import rclpy
from geometry_msgs.msg import Twist
from rclpy.executors import SingleThreadedExecutor
from std_msgs.msg import Float64MultiArray

from evosub.adapters.controllers import load_controller
from evosub.adapters.ros2 import ControllerNode, SimulatorBridge, twist, wait_for
from evosub.run.champion import load_champion
from evosub.worlds.engines import make_world
from evosub.worlds.episode import robot_view

ROOT = Path(__file__).resolve().parents[2]
RUN = ROOT / "docs" / "results" / "r5" / "seed0"  # R5's champion: a CTRNN on the line
STEPS = 40


@pytest.fixture
def context(monkeypatch):
    """A private rclpy context on a domain of its own, discovery on this machine only."""
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(np.random.default_rng().integers(100, 200)))
    yield ctx
    rclpy.try_shutdown(context=ctx)


def _without_ros(seed: int, controller_seed: int):
    loaded = load_controller(RUN)
    world = make_world(load_champion(RUN).setup.world, 1, "kinematic")
    loaded.policy.reset(1, [np.random.default_rng(controller_seed)], scope="epoch")
    poses, commands = [], []
    try:
        obs = world.reset([seed])
        for _ in range(STEPS):
            cmd = loaded.policy.step(robot_view(obs))
            commands.append(cmd["wheels"][0])
            obs = world.step({"wheels": cmd["wheels"][:, None]})
            poses.append(world.poses()[0, 0].copy())
    finally:
        world.close()
    return np.array(poses), np.array(commands)


def test_the_loop_through_ros_gives_the_controller_s_own_trajectory(context):
    seed, controller_seed = 5, 9
    node = ControllerNode(context=context, parameters={
        "controller": str(RUN), "mode": "lockstep", "seed": controller_seed})
    world = make_world(load_champion(RUN).setup.world, 1, "kinematic")
    bridge = SimulatorBridge(world, context=context)
    listener = rclpy.create_node("listener", context=context)
    twists: list[Twist] = []
    listener.create_subscription(Twist, "cmd_vel", twists.append, 100)
    executor = SingleThreadedExecutor(context=context)
    for n in (node, bridge, listener):
        executor.add_node(n)
    try:
        assert node.control_dt == 0.1  # the run's own period
        connected = wait_for(executor, lambda: all(
            p.get_subscription_count() > 0 for p in bridge.publishers_.values())
            and node.wheels.get_subscription_count() > 0
            and node.cmd_vel.get_subscription_count() > 0, timeout=10)
        assert connected, "the nodes did not discover each other on loopback"
        bridge.start(seed, STEPS)
        assert wait_for(executor, lambda: bridge.done and len(twists) >= STEPS, timeout=30)
    finally:
        executor.shutdown()
        for n in (node, bridge, listener):
            n.destroy_node()
        world.close()
    poses, commands = _without_ros(seed, controller_seed)
    np.testing.assert_array_equal(np.array(bridge.commands), commands)
    np.testing.assert_array_equal(np.array(bridge.poses), poses)
    assert np.ptp(poses[:, :2], axis=0).max() > 0.01  # the robot moved: a real trajectory
    model = load_controller(RUN).model
    for msg, wheels in zip(twists, commands):
        expected = twist(wheels, model.max_speed, model.axis)
        assert (msg.linear.x, msg.angular.z) == (expected.linear.x, expected.angular.z)
    assert node.steps == STEPS


def test_timer_mode_steps_at_the_control_period_on_the_latest_readings(context):
    node = ControllerNode(context=context, parameters={
        "controller": str(ROOT / "examples" / "recharge_controller.json"), "control_dt": 0.05})
    talker = rclpy.create_node("talker", context=context)
    pubs = {c: talker.create_publisher(Float64MultiArray, f"evosub/{c}", 10)
            for c in node.channels}
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    executor.add_node(talker)
    try:
        assert node.control_dt == 0.05 and node.mode == "timer"
        wait_for(executor, lambda: False, timeout=0.3)
        assert node.steps == 0  # no readings yet: it waits
        wait_for(executor, lambda: all(p.get_subscription_count() for p in pubs.values()), 10)
        for c, p in pubs.items():
            p.publish(Float64MultiArray(data=[0.0] * node.channels[c]))
        assert wait_for(executor, lambda: node.steps >= 4, timeout=10)
    finally:
        executor.shutdown()
        node.destroy_node()
        talker.destroy_node()


def test_the_cli_entry_point_names_a_missing_controller_in_one_line():
    done = subprocess.run([sys.executable, "-m", "evosub.cli", "ros2", "no/such/run"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [
        "no/such/run: no such file or folder (expected a run folder, a champion.json or a "
        "controller.json)"]
