name: pretrain_avoid
description: >
  The evolution-and-learning chapter §1.5.1: the obstacle-avoidance module is trained before evolution
  (fig. 1.17: its reinforcement, averaged over a moving window, climbs above
  zero within the first minutes). The robot wanders in a cluttered arena;
  avoid takes over near obstacles and learns to minimise the proximity
  activation. `evosub pretrain` runs this and writes the learned policy for
  recharge.yaml and collect.yaml.
world: cluttered
episode:
  control_dt: 0.3
  steps: 2000
  seed: 3
architecture:
  modules:
    - type: wander
      config: {speed: 0.8}
    - type: avoid
      time_slice: 2
  links:
    - {from: avoid, to: wander}
