name: esp_fleet_parasitism
description: >
  Parasitism (R8): red hosts seek their goals and lose while a green parasite is near; the parasites earn exactly that time.
fleet: office_parasitism   # worlds/fleets/office_parasitism.yaml
# red hosts: goals + 0.25 x new ground - 0.5 x share near a parasite; green: that share + 0.25 x new ground (docs/scenarios_r8.md)
task: {name: fleet_parasitism}   # per robot (docs/scenarios_r8.md)
episode: {steps: 7500, seed: 0}   # a trial: the paper's 7,500 control steps
roles:               # one role per robot, its own ESP; robots 0-3 red, 4-7 green
  robot_1: {robot: 0, outsiders: team}
  robot_2: {robot: 1, outsiders: team}
  robot_3: {robot: 2, outsiders: team}
  robot_4: {robot: 3, outsiders: team}
  robot_5: {robot: 4, outsiders: team}
  robot_6: {robot: 5, outsiders: team}
  robot_7: {robot: 6, outsiders: team}
  robot_8: {robot: 7, outsiders: team}
esp:                 # every robot's ESP, the paper's: 7 sub-populations (6 hidden neurons + the
  population: 51     # hidden bias) of 51; each member in 10 trials per generation (510 trials);
  trials: 10         # elitism 1, 24 roulette pairs, 75 % single-point crossover, 1 % mutation,
  elitism: 1         # 2 outsiders
  crossover_prob: 0.75
  mutation_rate: 0.01
  outsiders: 2
network: {hidden: 6, hidden_activation: linear}   # 26-6-10 with biases; hidden units sum
evolution: {generations: 200, seed: 0, batch: 510}   # the paper: 100-200 generations
