name: switching
description: >
  The behaviour-switching paper §4.1 and §4.4: a walled 1 x 1 m arena with ten obstacles of
  varied size, shape and position — eight fixed cylinders and boxes and two robots that move
  on their own, bouncing off the walls and seeing nothing else (robots 1 and 2, `motion`) —
  and ten goals that disappear once reached. The controlled Khepera II (robot 0) starts near
  the lower left corner facing anywhere; its approach sensors (`goal`) point at the nearest
  goal left.
arena:
  size: [1.0, 1.0]
obstacles:
  - {shape: cylinder, position: [-0.25, 0.25], radius: 0.05}
  - {shape: box, position: [0.20, 0.30], size: [0.12, 0.06], yaw: 20}
  - {shape: cylinder, position: [0.30, -0.20], radius: 0.035}
  - {shape: box, position: [-0.30, -0.25], size: [0.05, 0.15]}
  - {shape: cylinder, position: [0.00, -0.35], radius: 0.03}
  - {shape: box, position: [0.05, 0.10], size: [0.08, 0.08], yaw: 45}
  - {shape: cylinder, position: [-0.05, -0.12], radius: 0.025}
  - {shape: box, position: [0.38, 0.05], size: [0.04, 0.10]}
robots:
  - model: khepera_ii
    pose: [-0.40, -0.40, 45]
    randomise: {position: 0.03, heading: 180}
  - model: khepera_ii
    pose: [0.00, 0.22, 20]
    motion: {rule: bounce, speed: 0.5}
  - model: khepera_ii
    pose: [-0.12, -0.42, 100]
    motion: {rule: bounce, speed: 0.5}
goals:
  - {position: [-0.40, 0.10]}
  - {position: [-0.15, 0.42]}
  - {position: [0.10, 0.42]}
  - {position: [0.42, 0.42]}
  - {position: [0.25, 0.12]}
  - {position: [0.42, -0.40]}
  - {position: [0.15, -0.20]}
  - {position: [-0.15, -0.28]}
  - {position: [-0.20, 0.05]}
  - {position: [0.10, -0.05]}
goal_sensor: {range: null, ahead: 10}
control_dt: 0.1
physics_dt: 0.05
