name: held_out_00_large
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
    - -0.781
    to:
    - 0.539
    - -0.781
  - from:
    - -1.5
    - -0.642
    to:
    - -0.831
    - -0.642
  - from:
    - -0.271
    - -1.5
    to:
    - -0.271
    - -0.829
  - from:
    - 0.066
    - 1.5
    to:
    - 0.066
    - 0.612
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
  - 0.815
  - 0.135
  radius: 0.11
  height: 0.15
