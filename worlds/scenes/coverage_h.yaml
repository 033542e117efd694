name: coverage_h
description: >
  The generality paper (fig. 1.h), mixed: three rooms joined by doors and, on the right, a 0.5 m corridor open at one end.
arena:
  size: [3.0, 3.0]
  wall_height: 0.15
  wall_thickness: 0.05
  walls:
    - {from: [0.0, 1.5], to: [0.0, 0.6]}
    - {from: [0.0, 0.0], to: [0.0, -1.0]}
    - {from: [-1.5, 0.0], to: [-0.9, 0.0]}
    - {from: [-0.3, 0.0], to: [0.0, 0.0]}
    - {from: [0.5, 0.0], to: [1.5, 0.0]}
    - {from: [0.5, -0.5], to: [1.5, -0.5]}
robots:
  - model: type1
    pose: [-1.3, 1.3, 0]
control_dt: 0.1
physics_dt: 0.025
