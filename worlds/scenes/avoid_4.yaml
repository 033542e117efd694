name: avoid_4
description: >
  The behaviour-switching paper §3.4's first obstacle-avoidance environment: the 1 x 1 m
  arena of the `switching` scene with four fixed obstacles, where the 8-5-2 avoidance
  network is evolved alone (1,500 steps).
arena:
  size: [1.0, 1.0]
obstacles:
  - {shape: cylinder, position: [-0.25, 0.25], radius: 0.05}
  - {shape: box, position: [0.20, 0.30], size: [0.12, 0.06], yaw: 20}
  - {shape: cylinder, position: [0.30, -0.20], radius: 0.035}
  - {shape: box, position: [-0.30, -0.25], size: [0.05, 0.15]}
robots:
  - model: khepera_ii
    pose: [-0.40, -0.40, 45]
    randomise: {position: 0.03, heading: 180}
control_dt: 0.1
physics_dt: 0.05
