name: coverage_e
description: >
  The generality paper (fig. 1.e), mixed: the left half a serpentine of 0.6 m corridors, the right half an open room with one block, joined at the bottom.
arena:
  size: [3.0, 3.0]
  wall_height: 0.15
  wall_thickness: 0.05
  walls:
    - {from: [0.0, 1.5], to: [0.0, -0.9]}
    - {from: [-1.5, 0.9], to: [-0.6, 0.9]}
    - {from: [-0.9, 0.3], to: [0.0, 0.3]}
    - {from: [-1.5, -0.3], to: [-0.6, -0.3]}
    - {from: [-0.9, -0.9], to: [0.0, -0.9]}
obstacles:
  - {shape: box, position: [0.8, 0.5], size: [0.4, 0.4], height: 0.15}
robots:
  - model: type1
    pose: [-1.3, 1.3, 0]
control_dt: 0.1
physics_dt: 0.025
