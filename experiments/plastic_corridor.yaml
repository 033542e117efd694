name: plastic_corridor
description: >
  The evolution-and-learning chapter §1.3 (R3): a Khepera in a looping corridor learns, during its life,
  to move straight and fast without touching the walls. The genes do not set
  any synaptic strength: each of the 27 synapses of a three-neuron network (one
  hidden neuron, two motor neurons, each fed by the 8 IR sensors and the hidden
  neuron) is driving or modulatory, excitatory or inhibitory, and follows one
  of four Hebb rules at one of four rates; strengths start random in [0, 0.1]
  at birth and change every action.
world: corridor
episode:
  # Evolution runs on the kinematic engine (numba; tests/worlds/test_kinematic_*.py: the
  # same sensors to 1e-6 where walls are flat, the same trajectories in free space) and every
  # generation's best is re-checked in pybullet, the physics reference (evolution.validation).
  engine: kinematic
  # "the robot was let free to move for 24 s (80 motor actions) ... Each
  # sensorimotor loop lasted 300 ms".
  control_dt: 0.3
  steps: 80
  seed: 1
architecture:
  modules:
    - name: brain
      type: module
      # The whole controller: always active, nothing to arbitrate.
      activation: {inputs: [], recurrent: false, params: [10.0], evolve: false}
      config:
        generator:
          class: plastic
          config:
            inputs: [ir]
            n_hidden: 1
            synapse: hebb
            two_component: true
            rates: [0.0, 0.3, 0.7, 1.0]
            initial_weights: [0.0, 0.1]
            # Genes synapse by synapse, as on the seed's chromosome: mode (1
            # bit), sign (1), rule (2), rate (2) — 27 × 6 = 162 bits.
            gene_order: synapse
            # The slope of every neuron's sigmoid, y = σ(2·A). The chapter gives the activation's
            # range ("an output between 0 and 1", "transformed in the range ± 0.5" for the
            # motor) but not its slope. At slope 1, strengths in [0, 1] and a mid-lane robot
            # that senses nothing, a motor neuron's input is at most the hidden neuron's
            # output (≤ 1), so no wheel can turn faster than σ(1) → 0.46 of full speed; the
            # champions crawled (Φ 0.13, backwards). At slope 3 the wheels reverse at full
            # speed within one action, and the champion rocked 2 cm to and fro against a wall
            # (Φ 0.49: Φ counts |wheel speed|, and the model's wheels reach any speed at
            # once). At 2 the champions drive forward round the corridor at about 0.7 of full
            # speed (docs/results/README.md, R3). Chosen: 2.
            gain: 2
            reset_on: episode
task:
  # Φ = V (1 − √Δv)(1 − i) per action, normalised by the 80 actions.
  name: phi
evolution:
  batch: 1000               # kinematic: the whole generation in one batch
  validation: {engine: pybullet, top: 3, episodes: 3}
  # "A simple genetic algorithm (as described in [20]) was employed": Goldberg's
  # fitness-proportional selection, single-point crossover, bit mutation. The
  # seed gives no population size or rates: 80 as for R1 (Floreano and
  # Mondada's Khepera runs, the generality paper §1), the recharge experiment's operators.
  # "In all runs the best individual fitness reached a maximum value around the
  # 50th generation".
  population: 80
  generations: 50
  # One life per individual, as on the real robot (whose start was the previous
  # individual's end position after 5 s of random wheel speeds; here a random
  # pose along the corridor).
  trials: 1
  seed: 0
  selection: roulette
  elitism: 1
  crossover: single_point
  crossover_prob: 0.1
  mutations: [{kind: bit_flip, rate: 0.01}]
  genome:
    encoding: binary
    bits: 8  # unused: every synapse field has its own width
    links: architecture
