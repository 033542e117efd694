name: coverage
description: >
  The generality paper (R7): the Type 1 robot explores a 3 x 3 m environment for 30 s
  from a fixed start at the top left, driven by a perceptron without hidden
  layer (8 IR + a bias onto each wheel, 18 weights in [-1, 1], the bounded
  linear transfer of its fig. 5); the fitness is the share of the 100 cells of
  a 0.3 m grid it visited. Noise-free and deterministic, as the seed's
  simulator. This file trains in one environment (coverage_a); `evosub study
  experiments/coverage_study.yaml` trains in each of the eight and in all of
  them at once (evolution.worlds) and tests every champion in every world.
world: coverage_a
episode:
  # Evolution runs on the kinematic engine (numba); champions are re-checked in
  # pybullet by the study. The seed integrates at 0.01 s; one action per 0.1 s
  # (the robot moves at most 5 cm, less than its radius, per action) keeps a
  # generation of 100 individuals well under a second.
  engine: kinematic
  control_dt: 0.1
  steps: 300               # 30 s
  seed: 0
architecture:
  modules:
    - name: brain
      type: module
      # The whole controller: always active, nothing to arbitrate.
      activation: {inputs: [], recurrent: false, params: [10.0], evolve: false}
      config:
        generator:
          class: perceptron
          config:
            inputs: [ir]
            drives: [wheels]
            transfer: linear          # fig. 5: clip(net, -1, 1), the motors' limits
            weight_range: [-1, 1]     # "the synaptic weights are bounded in the same interval"
task:
  name: coverage
  params:
    cell: 0.3               # "a sampling rate of 30 cm for each axis": 100 squares
    # "when a robot is jammed its evaluation is stopped": a stateless controller in a
    # noiseless world cannot move again once a step left it where it was
    stop_when_stuck: true
evolution:
  batch: 1000               # kinematic: the whole generation in one batch
  # The generality paper §2.4: 100 individuals, 250 generations; real-valued genes; roulette
  # wheel P_n = f_n / sum f (eq. 3; coverage is never negative); each pair of
  # parents makes children gene by gene, each gene from either parent with
  # probability 0.5; then 10 % of the new individuals get one gene replaced by
  # a uniform draw in [-1, 1]. The seed keeps no elite; with deterministic
  # fitness the best ever is the champion all the same.
  population: 100
  generations: 250
  trials: 1                 # deterministic: one episode says everything
  seed: 0
  selection: proportional
  elitism: 0
  crossover: uniform
  crossover_prob: 1.0
  crossover_params: {swap_prob: 0.5}
  mutations: [{kind: uniform_replacement, rate: 0.1, per: individual}]
  genome:
    encoding: real
    generator_range: [-1, 1]
    links: architecture
