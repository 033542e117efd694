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
  # the battery life span", with a battery lasting 40–60 s: so one action every
  # 0.5 s (200 actions = 100 s). §1.3's 300 ms is the corridor experiment's; at
  # 300 ms, 200 actions are 60 s, a robot at full speed never needs to recharge
  # more than once, and a non-recharging robot can score 0.67 — recharging
  # barely pays, and did not evolve here. At 0.5 s the most Φ a robot that never
  # recharges can score is 0.40 (`phi_ceiling_without_recharge`: full speed,
  # battery empty after 80 actions); the seed's figure for its world is 0.55.
  control_dt: 0.5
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
      # `evosub pretrain experiments/pretrain_avoid.yaml`: 8 robots, 10 simulated
      # minutes in the cluttered arena; reinforcement average +1.00 at the end.
      # One row per action (forward, left, right, back): 8 IR weights, bias.
      pretrained:
        weights:
          [[0.0618, -0.5890, -0.5206, -0.5293, -1.2648, -1.2836, 0.5168, 0.8512, -1.8161],
          [-0.1275, 0.1249, -0.0212, -1.5589, -2.5331, 0.6893, 0.6312, 1.3271, -0.8712],
          [-0.0126, -1.3027, -1.1200, -0.8491, -0.9869, -1.1437, 0.6863, 0.1949, -1.2145],
          [0.0784, 1.7668, 1.6619, 2.9374, 4.7847, 1.7380, -1.8343, -2.3732, 3.9018]]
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
  # limit (episode.steps, 200 actions); an empty battery stops the robot. Above
  # 0.40 only a robot that recharges.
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
