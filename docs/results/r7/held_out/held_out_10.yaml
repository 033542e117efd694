name: held_out_10_corridors
description: A generated corridors coverage layout (held out from training).
arena:
  size:
  - 3.0
  - 3.0
  wall_height: 0.15
  wall_thickness: 0.05
  walls:
  - from:
    - -0.9
    - 1.5
    to:
    - -0.9
    - -0.9
  - from:
    - -0.3
    - -1.5
    to:
    - -0.3
    - 0.9
  - from:
    - 0.3
    - 1.5
    to:
    - 0.3
    - -0.9
  - from:
    - 0.9
    - -1.5
    to:
    - 0.9
    - 0.9
robots:
- model: type1
  pose:
  - -1.3
  - 1.3
  - 0
control_dt: 0.1
physics_dt: 0.025
