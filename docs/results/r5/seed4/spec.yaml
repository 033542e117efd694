name: ctrnn_line
world: line
architecture:
  modules:
  - type: module
    name: brain
    config:
      generator:
        class: ctrnn
        config:
          inputs: ['light[6:8]', camera, floor]
          channel_widths: {camera: 3}
          n_hidden: 4
          shared_motor: true
          motor_range: [-1.0, 1.0]
          dt: 1.0
          tau_range: [1.0, 70.0]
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
  steps: 150
  control_dt: 0.1
  seed: 1
  epochs: 3
  trials: 6
  trial_steps: null
  reward:
    zones: [reward_left, reward_right]
    first: random
    switch_after: 3
  poison: null
  engine: kinematic
description: "The CTRNN paper \xA73 (R5): a \"simple reinforcement learning task\" solved\
  \ by a CTRNN without any synaptic change. A Khepera on a line between a light bulb\
  \ (left) and a black stripe (right) must find which end the reward zone is at, go\
  \ there and stay, and remember it: the zone stays put for 3 trials, then moves to\
  \ the other end for 3 more. The network's neuron states are reset at the start of\
  \ each epoch, never between its trials, so what it found in trial 1 can steer trials\
  \ 2 and 3 \u2014 and trial 4 must notice that the floor stays dark and turn back.\n"
task:
  name: reward_time
  params: {}
evolution:
  population: 100
  generations: 100
  trials: 1
  aggregate: mean
  seed: 4
  selection: truncation
  selection_params: {k: 20, copies: 5}
  elitism: 1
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
  validation: {top: 2, episodes: 2, engine: pybullet, every: 5}
stages:
- name: ctrnn_line
  modules: [brain]
  world: line
  task:
    name: reward_time
    params: {}
  generations: 100
  start: champion
