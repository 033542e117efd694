name: coverage_f
description: >
  The generality paper (fig. 1.f), large spaces: an open square with four round pillars and a block in the middle.
arena:
  size: [3.0, 3.0]
  wall_height: 0.15
  wall_thickness: 0.05
obstacles:
  - {shape: cylinder, position: [-0.6, 0.6], radius: 0.15, height: 0.15}
  - {shape: cylinder, position: [0.6, 0.6], radius: 0.15, height: 0.15}
  - {shape: cylinder, position: [-0.6, -0.6], radius: 0.15, height: 0.15}
  - {shape: cylinder, position: [0.6, -0.6], radius: 0.15, height: 0.15}
  - {shape: box, position: [0.0, 0.0], size: [0.3, 0.3], height: 0.15}
robots:
  - model: type1
    pose: [-1.3, 1.3, 0]
control_dt: 0.1
physics_dt: 0.025
