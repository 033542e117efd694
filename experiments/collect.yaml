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
  # As recharge.yaml (stage 1): 200 actions of 0.35 s (the period that meets both of
  # the chapter's statements: 200 actions "roughly twice the battery life" and a
  # no-recharge maximum of "approximately 0.55"; see recharge.yaml).
  control_dt: 0.35
  steps: 200
  seed: 1
architecture:
  modules:
    - type: wander
      config: {speed: 0.8}
    - type: follow_light
      # the preset's genes, as recharge.yaml: active when the battery is below about 0.4
    - type: recharge
    - type: avoid
      time_slice: 2
      # `evosub pretrain experiments/pretrain_avoid.yaml`: avoid alone, 8 robots, 12
      # simulated minutes in the recharge arena; reinforcement average +1.00 at the end. One row
      # per action (forward, left, right, back): 8 IR weights, bias. It turns away from
      # walls; trained beside wander it learned to back straight up instead, and then a
      # robot rocks back and forth at the first wall it meets.
      pretrained:
        weights:
          [[2.4716, -0.1984, -1.3073, -2.2670, -1.9391, 2.4419, 1.1785, 1.4254, -1.1204],
          [-1.2737, -0.4846, -0.8274, -0.6837, 0.3147, -0.1696, 0.4345, 0.6104, -2.7233],
          [-0.6736, 0.0999, 0.3626, 0.2003, -0.3287, -0.3282, -0.3906, -0.8782, 6.0991],
          [-0.5243, 0.5830, 1.7720, 2.7504, 1.9530, -1.9441, -1.2224, -1.1576, -2.2555]]
    - type: identify
      # idle_when_clear (identify), idle_when_unneeded (grasp, release): a module whose
      # machine is idle and whose start condition does not hold has nothing to do and stays
      # inactive whatever its activation network says (the generators' `idle` hook, as
      # avoid's). Random stage-2 genes on the hand-set stage 1 (200 episodes): without it
      # Φ + bonuses 0.064, 1 grasp in 200 lives, recharging 0.22 per life — an always-on
      # new module held the wheels standing still; with it 0.339, 17 lives grasp, 0.85
      # recharges. The hand-set architecture: 1.727 -> 1.780 (100 episodes).
      # The chapter gives no speeds or step counts. Backing at 0.2 for at most 4 actions
      # (0.1 for 6 before): at 0.35 s per action a probe still backs the finger tips 2 cm
      # over what is in front, and a wall costs half as many actions at Φ ≈ 0 (hand-set:
      # docs/results/README.md "R2").
      # scale_to_near: the class it emits from afar is its classifier's on the IR pattern
      # scaled to the reading it learned at — unscaled, a robot carrying an object took the
      # next object it met for a wall and dropped its own there, inside the arena (released
      # outside per life 0.68 -> 1.24, 100 episodes). keep_lowered: a probe that finds the
      # barrier on leaves the arm down, and grasp (close_on_barrier) closes on the object
      # at once instead of lowering and backing onto it again. Both choices, see the module.
      # idle_when_holding: with the barrier already on a probe learns nothing, and with an
      # object held its open fingers drop it; evolved genes let identify drop every object
      # at the next wall, release never driving (docs/results/README.md "R2").
      config: {near: 0.8, speed: 0.3, back_speed: 0.2, lower_steps: 4, probe_steps: 4,
               hypothesis_near: true, scale_to_near: true, keep_lowered: true,
               idle_when_clear: true, idle_when_holding: true}
      # Active where something is in front and nothing is held (ir[8], barrier, previous
      # activation, bias). With the preset's IR weights (6 each) a wall lighting all six
      # front sensors beat the barrier's -8: a robot carrying an object explored the wall,
      # and the probe's open fingers dropped the object inside the arena. The two central
      # front sensors excite it and their neighbours inhibit it (1.5 on all six before): a
      # wall met head on lights four or more and is mostly left to avoid, a small object
      # straight ahead lights the central two (wall probes cost ~15 actions at Φ ≈ 0 each;
      # 100 episodes 1.14 -> 1.29 with this alone).
      activation: {params: [0, -2, 3, 3, -2, 0, 0, 0, -10, 0, -0.5]}
      # `evosub pretrain experiments/pretrain_identify.yaml --steps 3000`: 8 robots,
      # 15 simulated minutes each; held-out balanced accuracy 0.99. It keeps
      # learning during life (and re-adapts when the objects change).
      pretrained: {weights: [-0.7102, -6.2542, 2.7475, -0.4103, -7.2616, -1.1279, 0.0, 0.0, 3.7652]}
    - type: grasp
      # backs at 0.2 for at most 5 actions until the barrier is on (as identify's probe);
      # closes at once on an object identify's probe left between the lowered fingers
      config: {near: 0.8, speed: 0.3, back_speed: 0.2, back_steps: 5, move_steps: 4,
               close_on_barrier: true, idle_when_unneeded: true}
      # Active on identify's graspable evidence (ir[0:6], barrier, object_class[2],
      # previous activation, bias); the barrier weighs -5 (the preset's -8 kept it off
      # where the probe had left the object between the fingers, barrier on).
      activation: {params: [0, 0, 0, 0, 0, 0, -5, 10, 0, 0, -5]}
    - type: release
      # retreats 1 action after dropping (5, then 2 before); wall evidence above 0.25 starts it
      config: {near: 0.95, speed: 0.3, back_speed: 0.3, move_steps: 4, abort_lost: true,
               threshold: 0.25, retreat_steps: 1, idle_when_unneeded: true}
      # Active only while an object is held: barrier, fingers closed and identify's wall
      # evidence all needed (ir[0:6], barrier, gripper_state[2], object_class[2], previous
      # activation, bias). The preset's genes weigh the fingers as the barrier, so an object
      # between open, lowered fingers and a wall in front made release win and do nothing
      # (it waits for a held object) while it inhibited every other module.
      activation: {params: [0, 0, 0, 0, 0, 0, 4, 0, 4, 0, 4, 0, -9]}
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
