name: collect
description: >
  The evolution-and-learning chapter §1.5.1, stage 2: the gripper module is plugged on the Khepera and
  the task becomes collecting the small objects and releasing them outside
  the arena, recharging when needed. Three modules are appended to stage 1's
  four: identify (tells graspable objects from walls by exploring them with
  the gripper), grasp and release. Links and activation genes are set by hand
  so that the architecture already does the task tolerably.
world: collect
episode:
  # Evolution runs on the kinematic engine (numba; tests/worlds/test_kinematic_*.py: the
  # same sensors to 1e-6 where walls are flat, the same trajectories in free space) and every
  # generation's best is re-checked in pybullet, the physics reference (evolution.validation).
  engine: kinematic
  # As recharge.yaml (stage 1): 200 actions of 0.5 s, about twice a battery life.
  control_dt: 0.5
  steps: 200
  seed: 1
architecture:
  modules:
    - type: wander
      config: {speed: 0.8}
    - type: follow_light
      # active when the battery is below one half (weights: 8 light sensors,
      # battery, previous activation; bias)
      activation: {params: [0, 0, 0, 0, 0, 0, 0, 0, -10, 0, 5]}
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
    - type: identify
      config: {near: 0.8, speed: 0.3, back_speed: 0.1, lower_steps: 4, probe_steps: 6}
      # `evosub pretrain experiments/pretrain_identify.yaml --steps 3000`: 8 robots,
      # 15 simulated minutes each; held-out balanced accuracy 0.99. It keeps
      # learning during life (and re-adapts when the objects change).
      pretrained: {weights: [-0.7102, -6.2542, 2.7475, -0.4103, -7.2616, -1.1279, 0.0, 0.0, 3.7652]}
    - type: grasp
      config: {near: 0.8, speed: 0.3, back_speed: 0.1, back_steps: 8, move_steps: 4}
    - type: release
      config: {near: 0.95, speed: 0.3, back_speed: 0.3, move_steps: 4}
  links:
    - {from: recharge, to: wander}
    - {from: recharge, to: follow_light}
    - {from: recharge, to: avoid}
    - {from: recharge, to: identify}
    - {from: recharge, to: grasp}
    - {from: recharge, to: release}
    - {from: avoid, to: wander}
    - {from: avoid, to: follow_light}
    - {from: follow_light, to: wander}
    - {from: follow_light, to: identify}
    - {from: follow_light, to: grasp}
    - {from: follow_light, to: release}
    - {from: identify, to: avoid}
    - {from: identify, to: wander}
    - {from: grasp, to: avoid}
    - {from: grasp, to: wander}
    - {from: grasp, to: identify}
    - {from: release, to: avoid}
    - {from: release, to: wander}
    - {from: release, to: identify}

# --- Evolution (issue 4): R2, the evolution-and-learning chapter §1.5.1 stages 1 and 2 -----------------
# Stage 1 is recharge.yaml's task with this file's first four modules, in the
# recharge arena without the gripper. Stage 2 plugs the gripper on (the collect
# world), appends identify, grasp and release — their activation networks and
# every link between a new module and any other — masks stage 1's genes, and
# adds 0.5 per grasped object and 0.5 per object released outside the arena.
task:
  name: collect
  params: {grasp_bonus: 0.5, release_bonus: 0.5}
evolution:
  batch: 1000               # kinematic: the whole generation in one batch
  validation: {engine: pybullet, top: 3, episodes: 3}
  # Population 80: see recharge.yaml (Floreano and Mondada's, via the generality paper §1).
  population: 80
  generations: 20
  trials: 3  # see recharge.yaml
  seed: 0
  selection: roulette
  elitism: 1
  crossover: single_point
  crossover_prob: 0.1
  mutations: [{kind: bit_flip, rate: 0.01}]
  genome:
    encoding: binary
    bits: 8
    activation_range: [-10, 10]
    links: all
stages:
  - name: recharge
    modules: [wander, follow_light, recharge, avoid]
    world: recharge
    task: {name: phi}
    generations: 20
  - name: collect
    # "After a few generation of incremental evolution" (the evolution-and-learning chapter §1.5.1)
    modules: [identify, grasp, release]
    world: collect
    task: {name: collect}
    generations: 10
    start: champion
