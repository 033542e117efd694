name: predator_prey_hebb
description: >
  The evolution-and-learning chapter §1.4 (R4), condition 3 (directional change): a predator Khepera
  with a 1-D camera (36°, 5 units of 7 photoreceptors) and 8 IR co-evolves
  with a prey Khepera (8 IR, twice the predator's top speed) in a 47 x 47 cm
  white-walled arena. Both are perceptrons with two sigmoid outputs and
  recurrent output connections, updated every 100 ms; 5 bits per synapse:
  sign, one of four Hebb rules (2 bits) and a learning rate (2 bits: 0, 0.337, 0.667, 1.0); strengths start small and random and change every activation by the Floreano–Urzelai rules of §1.3. A tournament ends at contact or after 500 updates; the predator
  scores 1 − TtC/500, the prey TtC/500 (docs/coevolution.md says why this
  way round). 2 x 100 individuals, 100 generations, each individual tested
  against the other population's champions of the 10 previous generations.
  Needs the predator_prey scene, the pursuit task and the recurrent_perceptron
  generator (issue 12's world half).
world: predator_prey   # robot 0 = predator, robot 1 = prey; starting positions as fig. 1.12
episode:
  engine: kinematic    # bulk evolution; replay and validate in pybullet
  control_dt: 0.1      # "every 100ms"
  steps: 500           # "after 500 motor updates (corresponding to 50 seconds)"
  seed: 0
task:
  name: pursuit        # per robot: predator 1 - TtC/life, prey TtC/life
roles:
  predator:
    robot: 0
    architecture:
      modules:
        - name: brain
          type: module
          activation: {inputs: [], recurrent: false, params: [10.0], evolve: false}
          config:
            generator:
              class: recurrent_perceptron
              config: {inputs: [camera, ir], invert: [camera], synapses: hebb, channel_widths: {camera: 5}}
            channel_widths: {camera: 5}
  prey:
    robot: 1
    architecture:
      modules:
        - name: brain
          type: module
          activation: {inputs: [], recurrent: false, params: [10.0], evolve: false}
          config:
            generator:
              class: recurrent_perceptron
              config: {inputs: [ir], synapses: hebb}
coevolution:
  # "Each individual was tested against the best competitors of the ten previous
  # generations": the hall of fame of the other population; generations 0-9 as
  # docs/coevolution.md says (generation 0 meets 10 random members of the
  # other's initial population, generations 1-9 the champions so far, cycled).
  opponents: hall_of_fame
  n: 10
evolution:
  # run-wide: 100 generations; one tournament against each of the 10 opponents
  # ("further averaged over the number of tournaments (10)")
  generations: 100
  trials: 1
  aggregate: mean
  seed: 0
  batch: 2000          # kinematic: a whole generation's 2 x 100 x 10 meetings at once
  # every role's optimiser unless its own evolution: says otherwise. The section
  # gives no GA settings; these are the CTRNN experiments' (Nolfi's habit: the best
  # 20 make 5 copies each, one elite) with the chapter's 5-bit genes.
  population: 100
  selection: truncation
  selection_params: {k: 20, copies: 5}
  elitism: 1
  crossover: single_point
  crossover_prob: 0.1
  mutations: [{kind: bit_flip, rate: 0.02}]
  genome:
    encoding: binary
    bits: 5
    links: architecture
