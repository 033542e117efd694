name: plastic_corridor
world: corridor
architecture:
  modules:
  - type: module
    name: brain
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
          gene_order: synapse
          gain: 2
          reset_on: episode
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
episode: {steps: 80, control_dt: 0.3, seed: 1, epochs: 1, trials: 1, trial_steps: null,
  reward: null, poison: null, engine: kinematic}
description: "The evolution-and-learning chapter \xA71.3 (R3): a Khepera in a looping\
  \ corridor learns, during its life, to move straight and fast without touching the\
  \ walls. The genes do not set any synaptic strength: each of the 27 synapses of\
  \ a three-neuron network (one hidden neuron, two motor neurons, each fed by the\
  \ 8 IR sensors and the hidden neuron) is driving or modulatory, excitatory or inhibitory,\
  \ and follows one of four Hebb rules at one of four rates; strengths start random\
  \ in [0, 0.1] at birth and change every action.\n"
task:
  name: phi
  params: {}
evolution:
  population: 80
  generations: 50
  trials: 1
  aggregate: mean
  seed: 0
  selection: roulette
  selection_params: {}
  elitism: 1
  crossover: single_point
  crossover_prob: 0.1
  crossover_params: {}
  mutations:
  - {kind: bit_flip, rate: 0.01}
  genome:
    encoding: binary
    bits: 8
    activation_range: [-10.0, 10.0]
    generator_range: [-1.0, 1.0]
    links: architecture
  batch: 1000
  optimiser: ga
  esp: {population: 51, trials: 10, elitism: 1, crossover_prob: 0.75, mutation_rate: 0.01,
    mutation_noise: gaussian, mutation_scale: 0.3, outsiders: 2, outsider_scale: 0.05,
    init_scale: 0.25}
  target: null
  validation: {top: 3, episodes: 3, engine: pybullet, every: 1}
  worlds: null
stages:
- name: plastic_corridor
  modules: [brain]
  world: corridor
  task:
    name: phi
    params: {}
  generations: 50
  start: champion
