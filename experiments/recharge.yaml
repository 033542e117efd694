name: recharge
description: >
  The evolution-and-learning chapter §1.5.1, stage 1: a Khepera without its gripper explores the arena
  without hitting the walls and returns to the charger (a light is above it)
  before its battery runs out. Four modules: wander, follow_light, recharge,
  avoid. The links and activation genes below are set by hand so that the
  architecture already does the task tolerably; evolution (stage 1) searches
  them.
world: recharge
episode:
  # Evolution runs on the kinematic engine (numba; tests/worlds/test_kinematic_*.py: the
  # same sensors to 1e-6 where walls are flat, the same trajectories in free space) and every
  # generation's best is re-checked in pybullet, the physics reference (evolution.validation).
  engine: kinematic
  # The evolution-and-learning chapter §1.5.1 limits life to 200 actions, "roughly corresponding to twice
  # the battery life span" (40-60 s), and says the most Φ a robot can score without
  # recharging is "approximately 0.55" (fig. 1.18). One action every 0.35 s meets both:
  # 200 actions are 70 s, 1.75 battery lives at full speed, and a robot that never
  # recharges can score at most 0.57 (`phi_ceiling_without_recharge`: full speed, empty
  # after 114 actions, in a world without walls). Measured (docs/results/README.md "R1"):
  # at 0.5 s that ceiling is 0.40; at 0.3 s it is 0.67 and an evolved robot that never
  # recharges (0.44 on fresh episodes) did as well as the best of five that did (0.38-0.44).
  control_dt: 0.35
  steps: 200
  seed: 1
architecture:
  modules:
    - type: wander
      config: {speed: 0.8}
    - type: follow_light
    - type: recharge
    - type: avoid
      time_slice: 2
      # `evosub pretrain experiments/pretrain_avoid.yaml`: avoid alone, 8 robots, 12
      # simulated minutes in this arena; reinforcement average +1.00 at the end. One row
      # per action (forward, left, right, back): 8 IR weights, bias. It turns away from
      # walls; trained beside wander it learned to back straight up instead, and then a
      # robot rocks back and forth at the first wall it meets.
      pretrained:
        weights:
          [[2.4716, -0.1984, -1.3073, -2.2670, -1.9391, 2.4419, 1.1785, 1.4254, -1.1204],
          [-1.2737, -0.4846, -0.8274, -0.6837, 0.3147, -0.1696, 0.4345, 0.6104, -2.7233],
          [-0.6736, 0.0999, 0.3626, 0.2003, -0.3287, -0.3282, -0.3906, -0.8782, 6.0991],
          [-0.5243, 0.5830, 1.7720, 2.7504, 1.9530, -1.9441, -1.2224, -1.1576, -2.2555]]
  links:
    - {from: recharge, to: wander}
    - {from: recharge, to: follow_light}
    - {from: recharge, to: avoid}
    - {from: avoid, to: wander}
    - {from: avoid, to: follow_light}
    - {from: follow_light, to: wander}

# --- Evolution (issue 4): R1, the evolution-and-learning chapter §1.5.1 stage 1 ------------------------
# A population of genomes, each the four activation networks and the pattern
# of inhibitory links, randomly initialised and evolved with Φ; the hand-set
# genes above are not used by evolution.
task:
  # Φ = V (1 − √Δv)(1 − i) per action, accumulated and normalised by the life
  # limit (episode.steps, 200 actions); an empty battery stops the robot. Hand-set
  # strategies in this world (benchmarks/seed003_strategies.py, docs/results/README.md):
  # explore-and-return beats camping at the charger and never recharging.
  name: phi
evolution:
  batch: 1000               # kinematic: the whole generation in one batch
  validation: {engine: pybullet, top: 3, episodes: 3}
  # The evolution-and-learning chapter gives no population size: 80 is the population of Floreano and
  # Mondada's Khepera runs that the generality paper §1 recounts. 20 generations: "after
  # only 20 generations, there are individuals who are capable of performing
  # the desired task" (the evolution-and-learning chapter §1.5.1).
  population: 80
  generations: 20
  # Three episodes per individual (random start pose and heading each),
  # averaged: with one, the champion is the luckiest start rather than the
  # best controller (measured here: a one-trial champion scores 0.49 ± 0.09 on
  # fresh starts, a three-trial one 0.55 ± 0.04).
  trials: 3
  seed: 0
  # The evolution-and-learning chapter uses "a simple genetic algorithm" (Goldberg): fitness-proportional
  # selection, single-point crossover, bit mutation; one elite keeps the best.
  selection: roulette
  elitism: 1
  crossover: single_point
  crossover_prob: 0.1
  mutations: [{kind: bit_flip, rate: 0.01}]
  genome:
    # 8 bits per activation weight in [-10, 10]; one bit per link. `links:
    # all` evolves every inhibitory link (the evolution-and-learning chapter: "the pattern of
    # connectivity among the modules ... [is] encoded as a binary string").
    encoding: binary
    bits: 8
    activation_range: [-10, 10]
    links: all
stages:
  - name: recharge
    modules: [wander, follow_light, recharge, avoid]
