name: recharge
description: >
  The evolution-and-learning chapter §1.5.1 stage 1: a walled Khepera arena with a battery charger in one
  corner and a light source above it.
arena:
  size: [0.60, 0.45]
  wall_height: 0.05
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
robots:
  - model: khepera
    pose: [-0.15, -0.05, 0]
    randomise: {position: 0.08, heading: 180}
control_dt: 0.1
physics_dt: 0.05
