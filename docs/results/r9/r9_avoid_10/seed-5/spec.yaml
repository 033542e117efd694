name: r9_avoid_10
world: avoid_10
architecture:
  modules:
  - type: module
    name: avoid
    config:
      generator:
        class: mlp
        config:
          inputs: [ir]
          n_hidden: 5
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
episode: {steps: 1500, control_dt: 0.1, seed: 1, epochs: 1, trials: 1, trial_steps: null,
  reward: null, poison: null, engine: kinematic}
description: "The behaviour-switching paper \xA73 (R9, first stage): the obstacle-avoidance\
  \ module evolved on its own, an 8-5-2 network (8 IR, 5 sigmoid hidden neurons, 2\
  \ sigmoid outputs onto the wheels; its fig. 2) in the environment with 10 obstacles.\
  \ The fitness rewards going straight at full speed in free space and punishes each\
  \ collision tenfold (\xA73.3). Population 40, 40 generations, 1,500 steps (\xA7\
  3.3). `r9_avoid_4` is the same in the 4-obstacle environment. This file's champion\
  \ (seed 0) is the fixed avoidance behaviour of `r9_switch`.\n"
task:
  name: straight_avoid
  params: {penalty: 10.0}
evolution:
  population: 40
  generations: 40
  trials: 2
  aggregate: mean
  seed: 5
  selection: roulette
  selection_params: {}
  elitism: 2
  crossover: single_point
  crossover_prob: 0.6
  crossover_params: {}
  mutations:
  - {kind: bit_flip, rate: 0.005}
  genome:
    encoding: binary
    bits: 8
    activation_range: [-10.0, 10.0]
    generator_range: [-10.0, 10.0]
    links: architecture
  batch: 1000
  optimiser: ga
  esp: {population: 51, trials: 10, elitism: 1, crossover_prob: 0.75, mutation_rate: 0.01,
    mutation_noise: gaussian, mutation_scale: 0.3, outsiders: 2, outsider_scale: 0.05,
    init_scale: 0.25}
  target: null
  validation: {top: 1, episodes: 2, engine: pybullet, every: 10}
  worlds: null
stages:
- name: r9_avoid_10
  modules: [avoid]
  world: avoid_10
  task:
    name: straight_avoid
    params: {penalty: 10.0}
  generations: 40
  start: champion
