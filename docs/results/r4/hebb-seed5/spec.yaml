name: predator_prey_hebb
world: predator_prey
roles:
  predator:
    robot: 0
    architecture:
      modules:
      - type: module
        name: brain
        config:
          generator:
            class: recurrent_perceptron
            config:
              inputs: [camera, ir]
              invert: [camera]
              synapses: hebb
              channel_widths: {camera: 5}
          channel_widths: {camera: 5}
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
    evolution:
      population: 100
      selection: truncation
      selection_params: {k: 20, copies: 5}
      elitism: 1
      crossover: single_point
      crossover_prob: 0.1
      crossover_params: {}
      mutations:
      - {kind: bit_flip, rate: 0.02}
      genome:
        encoding: binary
        bits: 5
        activation_range: [-10.0, 10.0]
        generator_range: [-1.0, 1.0]
        links: architecture
      optimiser: ga
      esp: {population: 51, trials: 10, elitism: 1, crossover_prob: 0.75, mutation_rate: 0.01,
        mutation_noise: gaussian, mutation_scale: 0.3, outsiders: 2, outsider_scale: 0.05,
        init_scale: 0.25}
  prey:
    robot: 1
    architecture:
      modules:
      - type: module
        name: brain
        config:
          generator:
            class: recurrent_perceptron
            config:
              inputs: [ir]
              synapses: hebb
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
    evolution:
      population: 100
      selection: truncation
      selection_params: {k: 20, copies: 5}
      elitism: 1
      crossover: single_point
      crossover_prob: 0.1
      crossover_params: {}
      mutations:
      - {kind: bit_flip, rate: 0.02}
      genome:
        encoding: binary
        bits: 5
        activation_range: [-10.0, 10.0]
        generator_range: [-1.0, 1.0]
        links: architecture
      optimiser: ga
      esp: {population: 51, trials: 10, elitism: 1, crossover_prob: 0.75, mutation_rate: 0.01,
        mutation_noise: gaussian, mutation_scale: 0.3, outsiders: 2, outsider_scale: 0.05,
        init_scale: 0.25}
coevolution: {opponents: hall_of_fame, n: 10}
episode: {steps: 500, control_dt: 0.1, seed: 0, epochs: 1, trials: 1, trial_steps: null,
  reward: null, poison: null, engine: kinematic}
description: "The evolution-and-learning chapter \xA71.4 (R4), condition 3 (directional\
  \ change): a predator Khepera with a 1-D camera (36\xB0, 5 units of 7 photoreceptors)\
  \ and 8 IR co-evolves with a prey Khepera (8 IR, twice the predator's top speed)\
  \ in a 47 x 47 cm white-walled arena. Both are perceptrons with two sigmoid outputs\
  \ and recurrent output connections, updated every 100 ms; 5 bits per synapse: sign,\
  \ one of four Hebb rules (2 bits) and a learning rate (2 bits: 0, 0.337, 0.667,\
  \ 1.0); strengths start small and random and change every activation by the Floreano\u2013\
  Urzelai rules of \xA71.3. A tournament ends at contact or after 500 updates; the\
  \ predator scores 1 \u2212 TtC/500, the prey TtC/500 (docs/coevolution.md says why\
  \ this way round). 2 x 100 individuals, 100 generations, each individual tested\
  \ against the other population's champions of the 10 previous generations. Needs\
  \ the predator_prey scene, the pursuit task and the recurrent_perceptron generator\
  \ (issue 12's world half).\n"
task:
  name: pursuit
  params: {predator: 0}
evolution:
  population: 100
  generations: 100
  trials: 1
  aggregate: mean
  seed: 5
  selection: truncation
  selection_params: {k: 20, copies: 5}
  elitism: 1
  crossover: single_point
  crossover_prob: 0.1
  crossover_params: {}
  mutations:
  - {kind: bit_flip, rate: 0.02}
  genome:
    encoding: binary
    bits: 5
    activation_range: [-10.0, 10.0]
    generator_range: [-1.0, 1.0]
    links: architecture
  batch: 2000
  optimiser: ga
  esp: {population: 51, trials: 10, elitism: 1, crossover_prob: 0.75, mutation_rate: 0.01,
    mutation_noise: gaussian, mutation_scale: 0.3, outsiders: 2, outsider_scale: 0.05,
    init_scale: 0.25}
  target: null
  validation: null
  worlds: null
