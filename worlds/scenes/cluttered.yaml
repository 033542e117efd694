name: cluttered
description: >
  A cramped Khepera arena with cylinders and boxes, for training and testing
  obstacle avoidance (the evolution-and-learning chapter fig. 1.17: the avoidance module learns within
  the first minutes).
arena:
  size: [0.50, 0.40]
obstacles:
  - {shape: cylinder, position: [-0.12, 0.08], radius: 0.03}
  - {shape: cylinder, position: [0.10, -0.08], radius: 0.025}
  - {shape: box, position: [0.12, 0.10], size: [0.08, 0.04], yaw: 30}
  - {shape: box, position: [-0.10, -0.10], size: [0.04, 0.10]}
  - {shape: cylinder, position: [0.0, 0.0], radius: 0.02}
robots:
  - model: khepera
    pose: [0.06, 0.05, 0]
    randomise: {position: 0.03, heading: 180}
control_dt: 0.3
physics_dt: 0.05
