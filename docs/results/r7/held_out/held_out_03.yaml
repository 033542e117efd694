name: held_out_03_large
description: A generated large coverage layout (held out from training).
arena:
  size:
  - 3.0
  - 3.0
  wall_height: 0.15
  wall_thickness: 0.05
  walls:
  - from:
    - -0.542
    - -1.5
    to:
    - -0.542
    - -0.562
  - from:
    - 1.5
    - -0.926
    to:
    - 0.879
    - -0.926
  - from:
    - 0.165
    - 1.5
    to:
    - 0.165
    - 0.795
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
  - -0.971
  - 0.24
  radius: 0.13
  height: 0.15
- shape: box
  position:
  - 0.331
  - 0.638
  size:
  - 0.48
  - 0.48
  height: 0.15
