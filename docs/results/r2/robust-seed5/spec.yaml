name: collect
world: collect
architecture:
  modules:
  - type: wander
    name: null
    config: {speed: 0.8}
    activation: {inputs: null, recurrent: true, params: null, evolve: true}
    time_slice: null
    pretrained: null
  - type: follow_light
    name: null
    config: {}
    activation: {inputs: null, recurrent: true, params: null, evolve: true}
    time_slice: null
    pretrained: null
  - type: recharge
    name: null
    config: {}
    activation: {inputs: null, recurrent: true, params: null, evolve: true}
    time_slice: null
    pretrained: null
  - type: avoid
    name: null
    config: {}
    activation: {inputs: null, recurrent: true, params: null, evolve: true}
    time_slice: 2
    pretrained:
      weights:
      - [2.4716, -0.1984, -1.3073, -2.267, -1.9391, 2.4419, 1.1785, 1.4254, -1.1204]
      - [-1.2737, -0.4846, -0.8274, -0.6837, 0.3147, -0.1696, 0.4345, 0.6104, -2.7233]
      - [-0.6736, 0.0999, 0.3626, 0.2003, -0.3287, -0.3282, -0.3906, -0.8782, 6.0991]
      - [-0.5243, 0.583, 1.772, 2.7504, 1.953, -1.9441, -1.2224, -1.1576, -2.2555]
  - type: identify
    name: null
    config: {near: 0.8, speed: 0.3, back_speed: 0.2, lower_steps: 4, probe_steps: 4,
      hypothesis_near: true, scale_to_near: true, keep_lowered: true, idle_when_clear: true,
      idle_when_holding: true}
    activation:
      inputs: null
      recurrent: true
      params: [0.0, -2.0, 3.0, 3.0, -2.0, 0.0, 0.0, 0.0, -10.0, 0.0, -0.5]
      evolve: true
    time_slice: null
    pretrained:
      weights: [-0.7102, -6.2542, 2.7475, -0.4103, -7.2616, -1.1279, 0.0, 0.0, 3.7652]
  - type: grasp
    name: null
    config: {near: 0.8, speed: 0.3, back_speed: 0.2, back_steps: 5, move_steps: 4,
      close_on_barrier: true, idle_when_unneeded: true}
    activation:
      inputs: null
      recurrent: true
      params: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -5.0, 10.0, 0.0, 0.0, -5.0]
      evolve: true
    time_slice: null
    pretrained: null
  - type: release
    name: null
    config: {near: 0.95, speed: 0.3, back_speed: 0.3, move_steps: 4, abort_lost: true,
      threshold: 0.25, retreat_steps: 1, idle_when_unneeded: true}
    activation:
      inputs: null
      recurrent: true
      params: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 4.0, 0.0, 4.0, 0.0, 4.0, 0.0, -9.0]
      evolve: true
    time_slice: null
    pretrained: null
  links:
  - {source: recharge, target: wander, state: present, initial: true, weight: -1.0}
  - {source: recharge, target: follow_light, state: present, initial: true, weight: -1.0}
  - {source: recharge, target: avoid, state: present, initial: true, weight: -1.0}
  - {source: recharge, target: identify, state: present, initial: true, weight: -1.0}
  - {source: recharge, target: grasp, state: present, initial: true, weight: -1.0}
  - {source: recharge, target: release, state: present, initial: true, weight: -1.0}
  - {source: avoid, target: wander, state: present, initial: true, weight: -1.0}
  - {source: avoid, target: follow_light, state: present, initial: true, weight: -1.0}
  - {source: follow_light, target: wander, state: present, initial: true, weight: -1.0}
  - {source: follow_light, target: identify, state: present, initial: true, weight: -1.0}
  - {source: follow_light, target: grasp, state: present, initial: true, weight: -1.0}
  - {source: follow_light, target: release, state: present, initial: true, weight: -1.0}
  - {source: identify, target: avoid, state: present, initial: true, weight: -1.0}
  - {source: identify, target: wander, state: present, initial: true, weight: -1.0}
  - {source: grasp, target: avoid, state: present, initial: true, weight: -1.0}
  - {source: grasp, target: wander, state: present, initial: true, weight: -1.0}
  - {source: grasp, target: identify, state: present, initial: true, weight: -1.0}
  - {source: release, target: avoid, state: present, initial: true, weight: -1.0}
  - {source: release, target: wander, state: present, initial: true, weight: -1.0}
  - {source: release, target: identify, state: present, initial: true, weight: -1.0}
  other_links: absent
  weighted: false
episode: {steps: 200, control_dt: 0.35, seed: 1, epochs: 1, trials: 1, trial_steps: null,
  reward: null, poison: null, engine: kinematic}
description: "The evolution-and-learning chapter \xA71.5.1, stage 2: the gripper module\
  \ is plugged on the Khepera and the task becomes collecting the small objects and\
  \ releasing them outside the arena, recharging when needed. Three modules are appended\
  \ to stage 1's four: identify (tells graspable objects from walls by exploring them\
  \ with the gripper), grasp and release. Links and activation genes are set by hand\
  \ so that the architecture already does the task tolerably.\n"
task:
  name: collect
  params: {grasp_bonus: 0.5, release_bonus: 0.5, settle: 10}
evolution:
  population: 80
  generations: 20
  trials: 6
  aggregate: mean
  seed: 5
  selection: roulette
  selection_params: {}
  elitism: 1
  crossover: single_point
  crossover_prob: 0.1
  crossover_params: {}
  mutations:
  - {kind: bit_flip, rate: 0.01}
  genome:
    encoding: binary
    bits: 8
    activation_range: [-10.0, 10.0]
    generator_range: [-1.0, 1.0]
    links: all
  batch: 1000
  optimiser: ga
  esp: {population: 51, trials: 10, elitism: 1, crossover_prob: 0.75, mutation_rate: 0.01,
    mutation_noise: gaussian, mutation_scale: 0.3, outsiders: 2, outsider_scale: 0.05,
    init_scale: 0.25}
  target: null
  validation: {top: 3, episodes: 8, engine: pybullet, every: 1}
  worlds: null
stages:
- name: recharge
  modules: [wander, follow_light, recharge, avoid]
  world: recharge
  task:
    name: phi
    params: {}
  generations: 20
  start: champion
- name: collect
  modules: [identify, grasp, release]
  world: collect
  task:
    name: collect
    params: {grasp_bonus: 0.5, release_bonus: 0.5, settle: 10}
  generations: 20
  start: champion
