name: held_out_06_large
description: A generated large coverage layout (held out from training).
arena:
  size:
  - 3.0
  - 3.0
  wall_height: 0.15
  wall_thickness: 0.05
  walls:
  - from:
    - 1.5
    - -0.402
    to:
    - 0.782
    - -0.402
  - from:
    - -1.5
    - -0.387
    to:
    - -0.64
    - -0.387
robots:
- model: type1
  pose:
  - -1.3
  - 1.3
  - 0
control_dt: 0.1
physics_dt: 0.025
obstacles:
- shape: cylinder
  position:
  - -0.245
  - -1.023
  radius: 0.14
  height: 0.15
