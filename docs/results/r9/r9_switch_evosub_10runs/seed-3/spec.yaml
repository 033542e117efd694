name: r9_switch_evosub
world: switching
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
          weights: [8.0392, 4.6667, -1.0588, 7.6471, -4.9804, -0.0392, -4.1176, 0.5882,
            -8.902, -5.1373, 5.8431, 8.7451, 4.1176, 7.3333, 3.6471, -1.7647, -1.9216,
            -1.2157, -5.6078, 7.5686, 2.3137, -0.0392, 4.1176, -6.6275, 4.2745, -5.1373,
            9.6863, 6.1569, -5.7647, -7.7255, -1.2941, -5.6078, 2, -1.2941, 6.6275,
            -0.4314, 9.7647, -1.6863, -0.9804, -0.6667, -7.8824, -5.8431, -3.1765,
            5.1373, -9.9216, -3.5686, -8.0392, -2.6275, 7.1765, 2.8627, 8.4314, -6.3922,
            7.8824, -1.8431, -6.1569, -8.6667, 8.9804]
    activation:
      inputs: [ir, goal]
      recurrent: true
      params: null
      evolve: true
    time_slice: null
    pretrained: null
  - type: module
    name: approach
    config:
      generator:
        class: goal_approach
        config: {speed: 1.0, turn: 1.0}
    activation:
      inputs: [ir, goal]
      recurrent: true
      params: null
      evolve: true
    time_slice: null
    pretrained: null
  links: []
  other_links: evolvable
  weighted: false
episode: {steps: 2250, control_dt: 0.1, seed: 1, epochs: 1, trials: 1, trial_steps: null,
  reward: null, poison: null, engine: kinematic}
description: "The behaviour-switching paper \xA74 (R9) in evosub's usual encoding:\
  \ r9_switch's world, task and fixed behaviours (avoidance, the 8-5-2 network evolved\
  \ alone in r9_avoid_10; approach, steering by the two approach sensors), but no\
  \ switching network: the switch is the architecture itself \u2014 each behaviour's\
  \ activation network (8 IR and the two approach sensors, its previous activation\
  \ and a bias; 8 bits per weight in [-10, 10]) and the inhibitory links between the\
  \ two, 194 bits in all. r9_switch evolves the paper's own 94-bit switching network\
  \ instead.\n"
task:
  name: goals
  params: {full: 2000.0, deadlock_steps: 100, deadlock_distance: 0.01}
evolution:
  population: 50
  generations: 40
  trials: 3
  aggregate: mean
  seed: 3
  selection: roulette
  selection_params: {}
  elitism: 1
  crossover: single_point
  crossover_prob: 0.6
  crossover_params: {}
  mutations:
  - {kind: bit_flip, rate: 0.005}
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
  validation: {top: 3, episodes: 10, engine: kinematic, every: 1}
  worlds: null
stages:
- name: r9_switch_evosub
  modules: [avoid, approach]
  world: switching
  task:
    name: goals
    params: {full: 2000.0, deadlock_steps: 100, deadlock_distance: 0.01}
  generations: 40
  start: champion
