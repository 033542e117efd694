name: r9_avoid_10
description: >
  The behaviour-switching paper §3 (R9, first stage): the obstacle-avoidance module evolved
  on its own, an 8-5-2 network (8 IR, 5 sigmoid hidden neurons, 2 sigmoid outputs onto the
  wheels; its fig. 2) in the environment with 10 obstacles. The fitness rewards going straight
  at full speed in free space and punishes each collision tenfold (§3.3). Population 40,
  40 generations, 1,500 steps (§3.3). `r9_avoid_4` is the same in the 4-obstacle
  environment. This file's champion (seed 0) is the fixed avoidance behaviour of `r9_switch`.
world: avoid_10
episode:
  # Evolution on the kinematic engine; each validated generation's best is re-checked in
  # pybullet (evolution.validation).
  engine: kinematic
  control_dt: 0.1
  steps: 1500              # §3.3: "the simulation steps is setup 1500"
  seed: 1
architecture:
  modules:
    - name: avoid
      type: module
      # The network is the whole controller here: always active.
      activation: {inputs: [], recurrent: false, params: [10.0], evolve: false}
      config:
        generator:
          class: mlp
          config: {inputs: [ir], n_hidden: 5}
task:
  name: straight_avoid
  params:
    penalty: 10.0          # §3.3: "the weighted factor of collision punishment takes a value of 10"
evolution:
  batch: 1000
  validation: {engine: pybullet, top: 1, episodes: 2, every: 10}
  population: 40           # §3.3
  generations: 40          # §3.3
  trials: 2                # two random starts per individual, averaged
  seed: 0
  # §2.4 and §3.3: roulette-wheel selection (eq. 7; shifted so negative fitness works),
  # single-point crossover, bit mutation, elitism. Table 2: crossover 0.5-0.7; the paper's
  # per-chromosome mutation rate of 0.1 "divided by the chromosome bits" is read as about two
  # flipped bits per child of the 456 here.
  selection: roulette
  elitism: 2
  crossover: single_point
  crossover_prob: 0.6
  mutations: [{kind: bit_flip, rate: 0.005}]
  genome:
    # 8 bits per weight, in [-10, 10]
    encoding: binary
    bits: 8
    generator_range: [-10, 10]
