name: esp_fleet_avoid
description: >
  The ESP robots paper's obstacle avoidance (R8): eight robots, each its own ESP population, learn from scratch to roam the office floor (new ground pays) without touching a wall or each other. Outsiders are each robot's own perturbed best ("during initial training of obstacle avoidance behaviors, robots were not allowed to share genetic information"). Fitness: docs/scenarios_r8.md; the share of robots alive at the end of a trial is in metrics.csv (alive).
fleet: office_avoid   # worlds/fleets/office_avoid.yaml
# The paper names no fitness for obstacle avoidance ("safely moving about their environment";
# a collision costs points): fleet_avoid pays new ground — 1 m cells entered, as a share of
# what driving straight at top speed covers — and -0.02 per crash. It used to pay speed, and
# the robots learned to circle in place (docs/results/r8/README.md).
task: {name: fleet_avoid}   # per robot (docs/scenarios_r8.md)
episode: {steps: 7500, seed: 0}   # a trial: the paper's 7,500 control steps
roles:               # one role per robot, its own ESP; robots 0-3 red, 4-7 green
  robot_1: {robot: 0}
  robot_2: {robot: 1}
  robot_3: {robot: 2}
  robot_4: {robot: 3}
  robot_5: {robot: 4}
  robot_6: {robot: 5}
  robot_7: {robot: 6}
  robot_8: {robot: 7}
esp:                 # every robot's ESP, the paper's: 7 sub-populations (6 hidden neurons + the
  population: 51     # hidden bias) of 51; each member in 10 trials per generation (510 trials);
  trials: 10         # elitism 1, 24 roulette pairs, 75 % single-point crossover, 1 % mutation,
  elitism: 1         # 2 outsiders
  crossover_prob: 0.75
  mutation_rate: 0.01
  outsiders: 2
network: {hidden: 6, hidden_activation: linear}   # 26-6-10 with biases; hidden units sum
evolution: {generations: 200, seed: 0, batch: 510}   # the paper: 100-200 generations
