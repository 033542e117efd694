name: held_out_05_mixed
description: A generated mixed coverage layout (held out from training).
arena:
  size:
  - 3.0
  - 3.0
  wall_height: 0.15
  wall_thickness: 0.05
  walls:
  - from:
    - -0.13
    - 1.5
    to:
    - -0.13
    - -0.9
  - from:
    - -1.5
    - 0.9
    to:
    - -0.73
    - 0.9
  - from:
    - -0.9
    - 0.3
    to:
    - -0.13
    - 0.3
  - from:
    - -1.5
    - -0.3
    to:
    - -0.73
    - -0.3
robots:
- model: type1
  pose:
  - -1.3
  - 1.3
  - 0
control_dt: 0.1
physics_dt: 0.025
