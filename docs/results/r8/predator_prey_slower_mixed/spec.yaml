name: esp_fleet_predator_prey_slower
fleet: office_predator_prey_slower
roles:
  robot_1: {robot: 0, outsiders: team}
  robot_2: {robot: 1, outsiders: team}
  robot_3: {robot: 2, outsiders: team}
  robot_4: {robot: 3, outsiders: team}
  robot_5: {robot: 4, outsiders: team}
  robot_6: {robot: 5, outsiders: team}
  robot_7: {robot: 6, outsiders: team}
  robot_8: {robot: 7, outsiders: team}
task:
  name: fleet_predator_prey
  params: {speed_red: 0.0, speed_green: 0.0, explore_red: 0.25, explore_green: 1.0,
    visit_red: 0.0, visit_green: 0.0, complete_red: 0.0, complete_green: 0.0, near_red: 1.0,
    near_green: -1.0, apart_red: 0.0, apart_green: 0.0, dead_red: 0.0, dead_green: -1.0,
    crash: 0.02, distance: 2.0, top_speed: 0.5, cell: 1.0}
episode: {steps: 1500, seed: 0, engine: kinematic}
network: {hidden: 6, hidden_activation: linear}
esp: {population: 51, trials: 2, elitism: 1, crossover_prob: 0.75, mutation_rate: 0.01,
  mutation_noise: gaussian, mutation_scale: 0.3, outsiders: 2, outsider_scale: 0.05,
  init_scale: 0.25}
evolution: {generations: 50, seed: 0, batch: 510}
continue_from: /work/runs/r8b/predator_prey
description: 'Predator-prey with one team slightly slower (R8): the red predators''
  top speed is 0.4 m/s. As in the paper, the robots come from the predator-prey run
  (continue_from) trained on their full-speed equipment and adapt to the slower one
  on the fly.

  '
