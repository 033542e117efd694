name: ctrnn_tmaze
world: tmaze
architecture:
  modules:
  - type: module
    name: brain
    config:
      generator:
        class: ctrnn
        config:
          inputs: [ir, floor]
          input_groups:
          - [0, 1]
          - [2, 3]
          - [4, 5]
          - [6, 7]
          - [8]
          n_hidden: 4
          shared_motor: false
          motor_range: [-1.0, 1.0]
          dt: 1.0
          tau_range: [0.0, 50.0]
          theta_range: [-1.0, 1.0]
          weight_range: [-5.0, 5.0]
          bits: 5
          reset_on: epoch
    activation:
      inputs: []
      recurrent: false
      params: [10.0]
      evolve: false
    time_slice: null
    pretrained: null
  links: []
  other_links: absent
  weighted: false
episode:
  steps: 180
  control_dt: 0.1
  seed: 1
  epochs: 4
  trials: 5
  trial_steps: [360, 180, 180, 180, 180]
  reward:
    zones: [reward_left, reward_right]
    first: by_epoch
    switch_after: null
  poison:
    zones: [poison_right, poison_left]
    from_trial: 2
  engine: kinematic
description: "Seed 004 \xA74 (R6): a CTRNN drives a Khepera through a T-maze. The\
  \ reward zone is at the end of one arm for a whole epoch of 5 trials; the first\
  \ trial is long enough to explore both arms, the other four only to go straight\
  \ to the reward \u2014 and from trial 2 on a poison zone in the other arm kills\
  \ the robot. Nothing in the network changes but its neuron states, which are reset\
  \ per epoch, not per trial: the robot must remember, in them, where the reward was.\n"
task:
  name: reward_end
  params: {}
evolution:
  population: 200
  generations: 200
  trials: 1
  aggregate: sum
  seed: 9
  selection: truncation
  selection_params: {k: 40, copies: 5}
  elitism: 5
  crossover: single_point
  crossover_prob: 0.04
  crossover_params: {}
  mutations:
  - {kind: bit_flip, rate: 0.02}
  genome:
    encoding: binary
    bits: 5
    activation_range: [-10.0, 10.0]
    generator_range: [-1.0, 1.0]
    links: architecture
  batch: 1000
  optimiser: ga
  esp: {population: 51, trials: 10, elitism: 1, crossover_prob: 0.75, mutation_rate: 0.01,
    mutation_noise: gaussian, mutation_scale: 0.3, outsiders: 2, outsider_scale: 0.05,
    init_scale: 0.25}
  target: null
  validation: {top: 2, episodes: 1, engine: pybullet, every: 5}
stages:
- name: ctrnn_tmaze
  modules: [brain]
  world: tmaze
  task:
    name: reward_end
    params: {}
  generations: 200
  start: champion
