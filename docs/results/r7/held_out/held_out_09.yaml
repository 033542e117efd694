name: held_out_09_large
description: A generated large coverage layout (held out from training).
arena:
  size:
  - 3.0
  - 3.0
  wall_height: 0.15
  wall_thickness: 0.05
  walls:
  - from:
    - 0.341
    - 1.5
    to:
    - 0.341
    - 0.339
  - from:
    - -1.5
    - -0.41
    to:
    - -0.64
    - -0.41
robots:
- model: type1
  pose:
  - -1.3
  - 1.3
  - 0
control_dt: 0.1
physics_dt: 0.025
obstacles:
- shape: box
  position:
  - -0.881
  - -0.953
  size:
  - 0.54
  - 0.54
  height: 0.15
- shape: cylinder
  position:
  - -0.977
  - -0.329
  radius: 0.22
  height: 0.15
