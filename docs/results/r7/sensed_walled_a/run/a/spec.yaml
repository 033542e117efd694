name: coverage
world: coverage_a
architecture:
  modules:
  - type: module
    name: brain
    config:
      generator:
        class: perceptron
        config:
          inputs: [ir]
          drives: [wheels]
          transfer: linear
          weight_range: [-1, 1]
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
episode: {steps: 300, control_dt: 0.1, seed: 0, epochs: 1, trials: 1, trial_steps: null,
  reward: null, poison: null, engine: kinematic}
description: 'The generality paper (R7): the Type 1 robot explores a 3 x 3 m environment
  for 30 s from a fixed start at the top left, driven by a perceptron without hidden
  layer (8 IR + a bias onto each wheel, 18 weights in [-1, 1], the bounded linear
  transfer of its fig. 5); the fitness is the share of the 100 cells of a 0.3 m grid
  it visited. Noise-free and deterministic, as the seed''s simulator. This file trains
  in one environment (coverage_a); `evosub study experiments/coverage_study.yaml`
  trains in each of the eight and in all of them at once (evolution.worlds) and tests
  every champion in every world.

  '
task:
  name: coverage
  params: {cell: 0.3, stop_when_stuck: true, reach: 0.265}
evolution:
  population: 100
  generations: 250
  trials: 1
  aggregate: mean
  seed: 0
  selection: proportional
  selection_params: {}
  elitism: 0
  crossover: uniform
  crossover_prob: 1.0
  crossover_params: {swap_prob: 0.5}
  mutations:
  - {kind: uniform_replacement, rate: 0.1, per: individual}
  genome:
    encoding: real
    bits: 0
    activation_range: [-10.0, 10.0]
    generator_range: [-1.0, 1.0]
    links: architecture
  batch: 1000
  optimiser: ga
  esp: {population: 51, trials: 10, elitism: 1, crossover_prob: 0.75, mutation_rate: 0.01,
    mutation_noise: gaussian, mutation_scale: 0.3, outsiders: 2, outsider_scale: 0.05,
    init_scale: 0.25}
  target: null
  validation: null
  worlds: null
stages:
- name: coverage
  modules: [brain]
  world: coverage_a
  task:
    name: coverage
    params: {cell: 0.3, stop_when_stuck: true, reach: 0.265}
  generations: 250
  start: champion
