name: collect
description: >
  The evolution-and-learning chapter §1.5.1 stage 2: the recharge arena with low walls and small (10 mm)
  objects to collect; the Khepera carries the gripper module. Objects released
  over the walls fall outside the arena.
arena:
  size: [0.60, 0.45]
  wall_height: 0.025
lights:
  - position: [0.22, 0.145, 0.04]
    intensity: 1.0
    falloff: 0.25
zones:
  - name: charger
    kind: charger
    shape: circle
    position: [0.22, 0.145]
    radius: 0.06
objects:
  - {position: [-0.15, 0.12], diameter: 0.01, scatter: 0.05}
  - {position: [0.0, 0.10], diameter: 0.01, scatter: 0.05}
  - {position: [0.12, -0.10], diameter: 0.01, scatter: 0.05}
  - {position: [-0.05, -0.12], diameter: 0.01, scatter: 0.05}
  - {position: [-0.20, -0.10], diameter: 0.01, scatter: 0.04}
robots:
  - model: khepera
    pose: [-0.05, 0.0, 0]
    randomise: {position: 0.05, heading: 180}
    gripper: {}
control_dt: 0.1
physics_dt: 0.01
