name: held_out_08_mixed
description: A generated mixed coverage layout (held out from training).
arena:
  size:
  - 3.0
  - 3.0
  wall_height: 0.15
  wall_thickness: 0.05
  walls:
  - from:
    - 0.04
    - 1.5
    to:
    - 0.04
    - -0.9
  - from:
    - -1.5
    - 1.0
    to:
    - -0.56
    - 1.0
  - from:
    - -0.9
    - 0.5
    to:
    - 0.04
    - 0.5
  - from:
    - -1.5
    - 0.0
    to:
    - -0.56
    - 0.0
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
  - 0.746
  - -0.448
  radius: 0.12
  height: 0.15
