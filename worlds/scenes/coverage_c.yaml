name: coverage_c
description: >
  The generality paper (fig. 1.c), large spaces with dead ends: a 0.6 m bay closed at the bottom, an L-shaped wall at the top right, and a block at the bottom right; a robot that drives into the bay can jam at its end (the paper's mean-trained champion does).
arena:
  size: [3.0, 3.0]
  wall_height: 0.15
  wall_thickness: 0.05
  walls:
    - {from: [-0.9, -1.5], to: [-0.9, -0.3]}
    - {from: [-0.3, -1.5], to: [-0.3, -0.3]}
    - {from: [0.3, 1.5], to: [0.3, 0.3]}
    - {from: [0.3, 0.3], to: [0.9, 0.3]}
obstacles:
  - {shape: box, position: [0.95, -0.85], size: [0.6, 0.6], height: 0.15}
robots:
  - model: type1
    pose: [-1.3, 1.3, 0]
control_dt: 0.1
physics_dt: 0.025
