name: discrim
description: >
  evorobotpy2's ErDiscrim environment, for engine benchmarks and discrimination
  tasks: a 0.40 x 0.40 m walled arena with one cylinder, one Khepera, 0.1 s
  control steps (episodes of 500 steps). The robot starts anywhere clear of the
  walls and the cylinder, facing anywhere.
arena:
  size: [0.40, 0.40]
obstacles:
  - {shape: cylinder, position: [0.07, 0.06], radius: 0.0125}
robots:
  - model: khepera
    pose: [-0.06, -0.06, 0]
    randomise: {position: 0.1, heading: 180}
control_dt: 0.1
physics_dt: 0.05
