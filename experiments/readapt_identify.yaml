name: readapt_identify
description: >
  The evolution-and-learning chapter fig. 1.21: identify, trained on 10 mm objects (its pretrained
  classifier is the one in collect.yaml), meets 25 mm objects. They light more
  IR sensors and look like walls at first; its performance indicator drops,
  and learning during life brings it back.
world: collect_large
episode:
  control_dt: 0.3
  steps: 2000
  seed: 7
architecture:
  modules:
    - type: wander
      config: {speed: 0.8}
    - type: avoid
      time_slice: 2
    - type: identify
      config: {near: 0.8, speed: 0.3, back_speed: 0.1, lower_steps: 4, probe_steps: 6}
      pretrained: {weights: [-0.7102, -6.2542, 2.7475, -0.4103, -7.2616, -1.1279, 0.0, 0.0, 3.7652]}
  links:
    - {from: avoid, to: wander}
    - {from: identify, to: avoid}
    - {from: identify, to: wander}
