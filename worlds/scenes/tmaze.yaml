name: tmaze
description: >
  The CTRNN paper §4 (fig. 7): a T-maze. The robot starts at the foot of the stem; a
  reward zone lies at the end of one arm and, from the second trial of an
  epoch on, a poison zone at the end of the other. Tasks switch the zones.
arena:
  walls:
    # the stem, 12 cm wide, 50 cm long
    - {from: [-0.06, -0.40], to: [0.06, -0.40]}
    - {from: [-0.06, -0.40], to: [-0.06, 0.10]}
    - {from: [0.06, -0.40], to: [0.06, 0.10]}
    # the arms, 12 cm wide, 40 cm each side of the stem
    - {from: [-0.06, 0.10], to: [-0.40, 0.10]}
    - {from: [0.06, 0.10], to: [0.40, 0.10]}
    - {from: [-0.40, 0.10], to: [-0.40, 0.22]}
    - {from: [0.40, 0.10], to: [0.40, 0.22]}
    - {from: [-0.40, 0.22], to: [0.40, 0.22]}
zones:
  - {name: reward_left, kind: reward, shape: rectangle, position: [-0.34, 0.16], size: [0.10, 0.10]}
  - {name: reward_right, kind: reward, shape: rectangle, position: [0.34, 0.16], size: [0.10, 0.10], enabled: false}
  - {name: poison_left, kind: poison, shape: rectangle, position: [-0.34, 0.16], size: [0.10, 0.10], enabled: false}
  - {name: poison_right, kind: poison, shape: rectangle, position: [0.34, 0.16], size: [0.10, 0.10], enabled: false}
robots:
  - model: khepera
    pose: [0.0, -0.34, 90]
    randomise: {position: 0.01, heading: 10}
control_dt: 0.1
physics_dt: 0.05
noise: 0.05
