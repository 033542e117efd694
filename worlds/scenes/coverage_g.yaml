name: coverage_g
description: >
  The generality paper (fig. 1.g), narrow corridors: a rectangular spiral of 0.5 m corridors winding inwards from the top left, where the robot starts at the closed end of the outer corridor.
arena:
  size: [3.0, 3.0]
  wall_height: 0.15
  wall_thickness: 0.05
  walls:
    - {from: [-1.5, 1.0], to: [1.0, 1.0]}
    - {from: [1.0, 1.0], to: [1.0, -1.0]}
    - {from: [1.0, -1.0], to: [-1.0, -1.0]}
    - {from: [-1.0, -1.0], to: [-1.0, 0.5]}
    - {from: [-1.0, 0.5], to: [0.5, 0.5]}
    - {from: [0.5, 0.5], to: [0.5, -0.5]}
    - {from: [0.5, -0.5], to: [-0.5, -0.5]}
    - {from: [-0.5, -0.5], to: [-0.5, 0.0]}
robots:
  - model: type1
    pose: [-1.3, 1.3, 0]
control_dt: 0.1
physics_dt: 0.025
