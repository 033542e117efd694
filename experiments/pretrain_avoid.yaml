name: pretrain_avoid
description: >
  The evolution-and-learning chapter §1.5.1: the obstacle-avoidance module is trained before evolution,
  on its own ("Both the Wander and Obstacle-Avoidance modules were separately
  trained before evolution"; fig. 1.17: its reinforcement, averaged over a
  moving window, climbs above zero within the first minutes). Avoid alone
  drives the robot in the recharge arena, active at every step, and learns to
  minimise the proximity activation. `evosub pretrain` runs this and writes
  the learned policy for recharge.yaml.
world: recharge
episode:
  engine: kinematic
  # the recharge experiment's control period (one action every 0.35 s)
  control_dt: 0.35
  steps: 2000
  seed: 3
architecture:
  modules:
    - type: avoid
      # Alone, avoid must act everywhere to learn (never idle while it trains: near < 0).
      # Trained with wander instead, it only ever met walls while wander pushed it in, and
      # learned to back straight up — which, paired with wander, is an endless back-and-forth
      # at the first wall (measured at 0.3 s per action in R1's world, 20 episodes: a
      # hand-set explore-and-return robot scored 0.35 Φ with that policy, 0.44 with the
      # policy trained alone, which turns).
      config: {near: -1.0}
      activation: {inputs: [], recurrent: false, params: [10], evolve: false}
