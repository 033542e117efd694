name: ctrnn_line
description: >
  The CTRNN paper §3 (R5): a "simple reinforcement learning task" solved by a CTRNN
  without any synaptic change. A Khepera on a line between a light bulb (left)
  and a black stripe (right) must find which end the reward zone is at, go
  there and stay, and remember it: the zone stays put for 3 trials, then moves
  to the other end for 3 more. The network's neuron states are reset at the
  start of each epoch, never between its trials, so what it found in trial 1
  can steer trials 2 and 3 — and trial 4 must notice that the floor stays dark
  and turn back.
world: line
episode:
  # Evolution runs on the kinematic engine (numba; tests/worlds/test_kinematic_*.py: the
  # same sensors to 1e-6 where walls are flat, the same trajectories in free space) and every
  # generation's best is re-checked in pybullet, the physics reference (evolution.validation).
  engine: kinematic
  # 150 sensory-motor steps of 100 ms per trial (15 s), 6 trials per epoch,
  # 3 epochs per individual (the CTRNN paper §3).
  control_dt: 0.1
  steps: 150
  trials: 6
  epochs: 3
  seed: 1
  reward:
    # "At the beginning, the position of the reward-zone is randomly chosen,
    # either to the left ... or to the right ... and remains the same for 3
    # consecutive trials. After 3 trials, the reward-zone is switched."
    zones: [reward_left, reward_right]
    first: random
    switch_after: 3
architecture:
  modules:
    - name: brain
      type: module
      # The whole controller: always active, nothing to arbitrate.
      activation: {inputs: [], recurrent: false, params: [10.0], evolve: false}
      config:
        generator:
          class: ctrnn
          config:
            # 6 receptors (fig. 3): the two rear light sensors, the camera's 3
            # sectors, the floor sensor; values in [0, 1].
            inputs: ["light[6:8]", camera, floor]
            channel_widths: {camera: 3}
            n_hidden: 4
            # One motor neuron drives both wheels. Its activation is scaled to
            # [-10, 10] Khepera speed units (8 mm/s each): the body's full
            # speed, so [-1, 1] in wheel-command fractions.
            shared_motor: true
            motor_range: [-1.0, 1.0]
            # Forward Euler with Δt = 1 step (the CTRNN paper eq. 2); τ ≥ Δt always.
            dt: 1.0
            tau_range: [1.0, 70.0]
            theta_range: [-1.0, 1.0]
            weight_range: [-5.0, 5.0]
            bits: 5
            reset_on: epoch
task:
  # (Σ_epochs f1 + f2 − |f1 − f2|) / (epochs × trials × steps): per epoch, the
  # steps on the reward zone in trials with reward left (f1) and right (f2).
  name: reward_time
evolution:
  batch: 1000               # kinematic: the whole generation in one batch
  # x 3 epochs of 6 trials each, every 5th generation: in pybullet these 12 epochs take ~20 s,
  # 8x a kinematic generation (docs/evolution.md "Validation")
  validation: {engine: pybullet, top: 2, episodes: 2, every: 5}
  # "A simple genetic algorithm with rank-based selection was used. A
  # population of 100 neural controllers was evolved for 100 generations. At
  # every generation the best 20 individuals made 5 copies each. One copy of
  # the best individual remained unchanged (elitism). Single-point crossover
  # with a 0.04 probability and bit-switch mutation with a 0.02 probability per
  # bit was used."
  population: 100
  generations: 100
  trials: 1
  aggregate: mean
  seed: 0
  selection: truncation
  selection_params: {k: 20, copies: 5}
  elitism: 1
  crossover: single_point
  crossover_prob: 0.04
  mutations: [{kind: bit_flip, rate: 0.02}]
  genome:
    # 5 bits per parameter, linear in its range (the CTRNN's own ranges):
    # 5 neurons × 13 parameters = 325 bits.
    encoding: binary
    bits: 5
    links: architecture
