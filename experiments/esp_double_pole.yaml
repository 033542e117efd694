name: esp_double_pole
description: >
  Wieland's double pole balanced by an ESP network, with velocities (the
  Markov task): the benchmark on which Gomez & Miikkulainen (1999) report
  ESP's evaluation counts (3,800 on average, as tabulated by Stanley &
  Miikkulainen 2002 beside NEAT's 3,600). Solved when a network keeps both
  poles up for 100,000 actions (33 simulated minutes) from the 4.5 degree start.
  Without velocities is experiments/esp_double_pole_nv.yaml: a different
  network (3 inputs, memory), so a different file rather than a task switch.
world: pole                # the numpy cart-pole (evosub/worlds/pole.py), no pybullet scene
task:
  name: double_pole
  params:
    velocities: true       # x, x', theta1, theta1', theta2, theta2' (scaled) on channel `pole`
    max_steps: 100000      # fitness = actions balanced, at most this
    signal: force          # the module signal that pushes the cart, in [-1, 1] x 10 N
architecture:
  modules:
    - type: module
      name: brain
      config:
        channel_widths: {pole: 6}
        generator:
          class: esp
          config:
            inputs: [pole]
            channel_widths: {pole: 6}
            n_hidden: 5
            hidden_activation: tanh
            heads: [{name: force, size: 1}]
            output_activation: tanh
            n_memory: 0
            wheels: null         # no actuators: the force is a signal
            motor_response: 1.0  # the force acts at once
            # the scaled observations need gains above the ESP robots paper's +-1 cap
            weight_range: [-10, 10]
      activation: {inputs: [], recurrent: false, params: [10], evolve: false}
evolution:
  optimiser: esp
  # tests/reference/test_ref_pole_esp.py's settings (10/10 seeds solved there,
  # median 5,633 evaluations): 5 sub-populations of 20 plus the bias, 10
  # networks per member (200 a generation), Cauchy mutation at 0.1 per allele,
  # weights started wider (init_scale 1) than the ESP robots paper's near-zero start.
  esp:
    population: 20
    trials: 10
    mutation_noise: cauchy
    mutation_scale: 0.3
    mutation_rate: 0.1
    init_scale: 1.0
  target: 100000           # stop in the generation that first balances 100,000 steps
  generations: 200         # 40,000 evaluations at most
  trials: 1
  seed: 0
  genome:
    encoding: real
    generator_range: [-10, 10]
  batch: 100
