name: coverage_a
description: >
  The generality paper (fig. 1.a), large spaces: an open square with one block and no wall but
  the outline (the paper: "the environment a. has no wall (except the outline walls)"), for the
  coverage task of the Type 1 robot, which always starts at the top left.
arena:
  size: [3.0, 3.0]
  wall_height: 0.15
  wall_thickness: 0.05
obstacles:
  - {shape: box, position: [-0.9, -0.8], size: [0.5, 0.5], height: 0.15}
robots:
  - model: type1
    pose: [-1.3, 1.3, 0]
control_dt: 0.1
physics_dt: 0.025
