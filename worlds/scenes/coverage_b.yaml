name: coverage_b
description: >
  The generality paper (fig. 1.b), large spaces: an open square with two walls jutting in from the outline (one from the left wall, one from the top) and a round pillar; the Type 1 robot starts at the top left.
arena:
  size: [3.0, 3.0]
  wall_height: 0.15
  wall_thickness: 0.05
  walls:
    - {from: [-1.5, 0.0], to: [-0.3, 0.0]}
    - {from: [0.5, 1.5], to: [0.5, 0.6]}
obstacles:
  - {shape: cylinder, position: [0.6, -0.7], radius: 0.25, height: 0.15}
robots:
  - model: type1
    pose: [-1.3, 1.3, 0]
control_dt: 0.1
physics_dt: 0.025
