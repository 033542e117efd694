name: esp_double_pole_nv
description: >
  Wieland's double pole balanced by an ESP network without velocities (the
  non-Markov task): the network sees x, theta1, theta2 only and must keep
  what it needs of the past in 3 memory outputs fed back as inputs. Solved
  here when a network keeps both poles up for 100,000 actions. The published
  protocol (Gruau's damping fitness over 1,000 steps, then a 100,000-step test
  and a generalisation test of 625 starts; ESP 169,466 evaluations in Stanley
  & Miikkulainen 2002, table 2) is not implemented: this fitness is the steps
  balanced, which lets a jiggling controller count as a solution.
world: pole                # the numpy cart-pole (evosub/worlds/pole.py), no pybullet scene
task:
  name: double_pole
  params:
    velocities: false      # x, theta1, theta2 (scaled) on channel `pole`
    max_steps: 100000      # fitness = actions balanced, at most this
    signal: force          # the module signal that pushes the cart, in [-1, 1] x 10 N
architecture:
  modules:
    - type: module
      name: brain
      config:
        channel_widths: {pole: 3}
        generator:
          class: esp
          config:
            inputs: [pole]
            channel_widths: {pole: 3}
            n_hidden: 5
            hidden_activation: tanh
            heads: [{name: force, size: 1}]
            output_activation: tanh
            n_memory: 3          # recurrence: outputs fed back as inputs, capped to +-10
            wheels: null         # no actuators: the force is a signal
            motor_response: 1.0  # the force acts at once
            # the scaled observations need gains above the ESP robots paper's +-1 cap
            weight_range: [-10, 10]
      activation: {inputs: [], recurrent: false, params: [10], evolve: false}
evolution:
  optimiser: esp
  # The settings of esp_double_pole.yaml (5 sub-populations of 20 plus the
  # bias, 10 networks per member, Cauchy mutation at 0.1 per allele).
  esp:
    population: 20
    trials: 10
    mutation_noise: cauchy
    mutation_scale: 0.3
    mutation_rate: 0.1
    init_scale: 1.0
  target: 100000           # stop in the generation that first balances 100,000 steps
  generations: 500         # 100,000 evaluations at most
  trials: 1
  seed: 0
  genome:
    encoding: real
    generator_range: [-10, 10]
  batch: 100
