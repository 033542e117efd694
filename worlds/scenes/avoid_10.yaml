name: avoid_10
description: >
  The behaviour-switching paper §3.4's second obstacle-avoidance environment: the 1 x 1 m
  arena with ten fixed obstacles (the `switching` scene's eight, and two more where its
  moving robots start).
arena:
  size: [1.0, 1.0]
obstacles:
  - {shape: cylinder, position: [-0.25, 0.25], radius: 0.05}
  - {shape: box, position: [0.20, 0.30], size: [0.12, 0.06], yaw: 20}
  - {shape: cylinder, position: [0.30, -0.20], radius: 0.035}
  - {shape: box, position: [-0.30, -0.25], size: [0.05, 0.15]}
  - {shape: cylinder, position: [0.00, -0.35], radius: 0.03}
  - {shape: box, position: [0.05, 0.10], size: [0.08, 0.08], yaw: 45}
  - {shape: cylinder, position: [-0.05, -0.12], radius: 0.025}
  - {shape: box, position: [0.38, 0.05], size: [0.04, 0.10]}
  - {shape: cylinder, position: [0.00, 0.22], radius: 0.04}
  - {shape: box, position: [-0.12, 0.42], size: [0.10, 0.04]}
robots:
  - model: khepera_ii
    pose: [-0.40, -0.40, 45]
    randomise: {position: 0.03, heading: 180}
control_dt: 0.1
physics_dt: 0.05
