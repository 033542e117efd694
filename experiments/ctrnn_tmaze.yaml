name: ctrnn_tmaze
description: >
  The CTRNN paper §4 (R6): a CTRNN drives a Khepera through a T-maze. The reward zone
  is at the end of one arm for a whole epoch of 5 trials; the first trial is
  long enough to explore both arms, the other four only to go straight to the
  reward — and from trial 2 on a poison zone in the other arm kills the robot.
  Nothing in the network changes but its neuron states, which are reset per
  epoch, not per trial: the robot must remember, in them, where the reward was.
world: tmaze
episode:
  # Evolution runs on the kinematic engine (numba; tests/worlds/test_kinematic_*.py: the
  # same sensors to 1e-6 where walls are flat, the same trajectories in free space) and every
  # generation's best is re-checked in pybullet, the physics reference (evolution.validation).
  engine: kinematic
  # 4 epochs of 5 trials, 360 sensory-motor steps of 100 ms in the first trial
  # of each epoch and 180 in the others (the CTRNN paper §4).
  control_dt: 0.1
  steps: 180
  trials: 5
  trial_steps: [360, 180, 180, 180, 180]
  epochs: 4
  seed: 1
  reward:
    # "two epochs with the reward-zone in each arm of the maze"
    zones: [reward_left, reward_right]
    first: by_epoch
  poison:
    # "a poison-zone was positioned opposite the reward-zone in the last 4 but
    # not the first trial of each epoch"
    zones: [poison_right, poison_left]
    from_trial: 2
architecture:
  modules:
    - name: brain
      type: module
      activation: {inputs: [], recurrent: false, params: [10.0], evolve: false}
      config:
        generator:
          class: ctrnn
          config:
            # 5 receptors (fig. 8): the 8 IR sensors paired two by two (left,
            # front, right, back), and the floor sensor.
            inputs: [ir, floor]
            input_groups: [[0, 1], [2, 3], [4, 5], [6, 7], [8]]
            n_hidden: 4
            # 2 motor neurons, one per wheel, scaled to [-10, 10] speed units:
            # the Khepera's full speed backwards to forwards.
            shared_motor: false
            motor_range: [-1.0, 1.0]
            dt: 1.0
            # "the range of the time-constant τ was changed to [0, 50]": the
            # generator integrates with max(τ, Δt), so the lowest gene value
            # (τ = 0) is a purely reactive neuron, never an unstable one.
            tau_range: [0.0, 50.0]
            theta_range: [-1.0, 1.0]
            weight_range: [-5.0, 5.0]
            bits: 5
            reset_on: epoch
task:
  # The number of trials the robot ends inside the reward zone; poison kills it
  # for the rest of the epoch. Summed over the 4 epochs: at most 20.
  name: reward_end
evolution:
  batch: 1000               # kinematic: the whole generation in one batch
  # x 4 epochs of 5 trials, every 5th generation: ~12 s in pybullet, twice a kinematic generation
  validation: {engine: pybullet, top: 2, episodes: 1, every: 5}
  # "the population size was increased to 200, where 40 parents make 5 copies
  # each. The elite size was set to 5 ... The evolution was run for 200
  # generations and replicated 10 times." Crossover and mutation as in §3.
  population: 200
  generations: 200
  trials: 1
  aggregate: sum
  seed: 0
  selection: truncation
  selection_params: {k: 40, copies: 5}
  elitism: 5
  crossover: single_point
  crossover_prob: 0.04
  mutations: [{kind: bit_flip, rate: 0.02}]
  genome:
    # 6 neurons × 13 parameters × 5 bits = 390 bits (the CTRNN paper §4).
    encoding: binary
    bits: 5
    links: architecture
