name: esp_avoid
description: >
  The ESP robots paper's first scenario, obstacle avoidance, with its controller and its
  learning algorithm: a three-layer network of 6 hidden neurons evolved by
  Enforced Sub-Populations (one sub-population of 51 per hidden neuron, a
  seventh for the hidden bias; 10 networks per member and generation). One
  Khepera in the cluttered arena instead of the seed's eight robots in a
  building map, and its 8 IR sensors instead of the seed's 26 inputs (speed,
  7 laser ranges, 16 robot/waypoint sensors that see nothing when a robot is
  alone without waypoints).
world: cluttered
episode:
  # Evolution runs on the kinematic engine (numba; tests/worlds/test_kinematic_*.py: the
  # same sensors to 1e-6 where walls are flat, the same trajectories in free space) and every
  # generation's best is re-checked in pybullet, the physics reference (evolution.validation).
  engine: kinematic
  # The seed's trials last 7500 time steps and its robots have no battery.
  # 120 actions of 0.3 s (36 s) stay within the Khepera's virtual battery
  # (40 s at full speed, robots/models/khepera.yaml), so Phi measures moving
  # and avoiding only, and keep a generation of 510 networks to about half a
  # minute here. Start pose and heading are random per episode (the scene's
  # `randomise`).
  steps: 120
  seed: 1
architecture:
  modules:
    - type: module
      name: brain
      config:
        generator:
          class: esp
          config:
            inputs: [ir]
            n_hidden: 6            # the ESP robots paper: 6 hidden neurons, "simple summation"
            hidden_activation: linear
            # default heads: 5 steering angles (-15, -5, 0, 5, 15 deg) and 3 speeds
            # (0.02, 0.1, 0.5 m/s), each chosen by argmax; 2 memory outputs fed
            # back as inputs, capped to +-10
            n_memory: 2
            wheels: steer_speed    # steering and speed onto the Khepera's two wheels
            motor_response: 0.5    # "half-way between the current state and the requested"
            weight_range: [-1, 1]  # "capped the ranges between -1.0 and +1.0"
      # The network is the whole controller: always active, nothing to evolve here.
      activation: {inputs: [], recurrent: false, params: [10], evolve: false}
task:
  # The ESP robots paper does not give its obstacle-avoidance fitness (points "added or
  # deducted"; a collision wrecks the robot for the rest of the trial). Phi
  # (the evolution-and-learning chapter eq. 1.1) rewards what the seed's scenario asks for: moving fast,
  # straight, and away from obstacles (its (1 - i) term).
  name: phi
evolution:
  optimiser: esp
  esp:
    population: 51         # members per sub-population
    trials: 10             # networks each member takes part in per generation
    elitism: 1
    crossover_prob: 0.75   # single-point
    mutation_rate: 0.01
    outsiders: 2           # perturbed copies of the best ("every allele changed a small amount")
  trials: 1                # episodes per network
  generations: 100         # the seed: 100-200 generations
  seed: 0
  genome:
    encoding: real         # the genes are the weights
  batch: 1000               # kinematic: the whole generation in one batch
  validation: {engine: pybullet, top: 3, episodes: 3}
