name: line
description: >
  The CTRNN paper §3 (fig. 2): a rectangular arena with a light bulb at the left end
  and a black vertical stripe on the right wall. A reward zone (a half circle
  against the end wall) lies at one end; tasks choose and switch the side.
  The robot moves only back and forth on the middle line, one motor driving
  both wheels, always facing the stripe; it starts anywhere on the middle
  third of the line. Its linear camera (64 pixels over 36 degrees, 3 sectors)
  sees the stripe, its two rear light sensors the bulb.
arena:
  size: [0.80, 0.30]
  colour: [1.0, 1.0, 1.0]
obstacles:
  - {shape: box, position: [0.392, 0.0], size: [0.01, 0.06], colour: [0.0, 0.0, 0.0]}
lights:
  - position: [-0.37, 0.0, 0.04]
    intensity: 1.0
    falloff: 0.3
zones:
  - {name: reward_left, kind: reward, shape: circle, position: [-0.395, 0.0], radius: 0.09}
  - {name: reward_right, kind: reward, shape: circle, position: [0.395, 0.0], radius: 0.09, enabled: false}
robots:
  - model: khepera
    pose: [0.0, 0.0, 0]
    randomise: {x: 0.133, y: 0.0}
    camera: {pixels: 64, fov: 36, sectors: 3}
    constraint: line
control_dt: 0.1
physics_dt: 0.05
noise: 0.05
