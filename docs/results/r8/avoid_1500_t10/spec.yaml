name: esp_fleet_avoid
fleet: office_avoid
roles:
  robot_1: {robot: 0, outsiders: own}
  robot_2: {robot: 1, outsiders: own}
  robot_3: {robot: 2, outsiders: own}
  robot_4: {robot: 3, outsiders: own}
  robot_5: {robot: 4, outsiders: own}
  robot_6: {robot: 5, outsiders: own}
  robot_7: {robot: 6, outsiders: own}
  robot_8: {robot: 7, outsiders: own}
task:
  name: fleet_avoid
  params: {speed_red: 0.0, speed_green: 0.0, explore_red: 1.0, explore_green: 1.0,
    visit_red: 0.0, visit_green: 0.0, complete_red: 0.0, complete_green: 0.0, near_red: 0.0,
    near_green: 0.0, apart_red: 0.0, apart_green: 0.0, crash: 0.02, distance: 2.0,
    top_speed: 0.5, cell: 1.0}
episode: {steps: 1500, seed: 0, engine: kinematic}
network: {hidden: 6, hidden_activation: linear}
esp: {population: 51, trials: 10, elitism: 1, crossover_prob: 0.75, mutation_rate: 0.01,
  mutation_noise: gaussian, mutation_scale: 0.3, outsiders: 2, outsider_scale: 0.05,
  init_scale: 0.25}
evolution: {generations: 200, seed: 0, batch: 510}
continue_from: null
description: 'The ESP robots paper''s obstacle avoidance (R8): eight robots, each
  its own ESP population, learn from scratch to roam the office floor (new ground
  pays) without touching a wall or each other. Outsiders are each robot''s own perturbed
  best ("during initial training of obstacle avoidance behaviors, robots were not
  allowed to share genetic information"). Fitness: docs/scenarios_r8.md; the share
  of robots alive at the end of a trial is in metrics.csv (alive).

  '
