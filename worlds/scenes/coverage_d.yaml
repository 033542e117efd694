name: coverage_d
description: >
  The generality paper (fig. 1.d), narrow corridors: a serpentine of five 0.6 m corridors, walls jutting alternately from the left and the right outline; the robot starts at the top left, at the closed end of the first corridor.
arena:
  size: [3.0, 3.0]
  wall_height: 0.15
  wall_thickness: 0.05
  walls:
    - {from: [-1.5, 0.9], to: [0.9, 0.9]}
    - {from: [-0.9, 0.3], to: [1.5, 0.3]}
    - {from: [-1.5, -0.3], to: [0.9, -0.3]}
    - {from: [-0.9, -0.9], to: [1.5, -0.9]}
robots:
  - model: type1
    pose: [-1.3, 1.3, 0]
control_dt: 0.1
physics_dt: 0.025
