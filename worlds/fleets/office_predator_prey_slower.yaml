name: office_predator_prey_slower
description: >
  The ESP robots paper's predator-prey interaction with one team slightly slower (the paper's diverse-group variant): the red predators' top speed is 0.4 m/s instead of 0.5. Fitness: task fleet_predator_prey.
map: ../maps/office.yaml
control_dt: 1.0
randomise: {position: 0.5, heading: 30}
# Mixed starts (18 Dec): each red robot faces a green one 8 m along the same corridor, in
# sight, so the interaction this task pays for can happen from the first generation. With
# the teams at opposite ends of the floor (until 17 Dec) no 400-step trial had a meeting
# (docs/results/r8/README.md). The paper does not give its start positions.
teams:
  red:
    robots: [[10.0, 2.25, 0], [80.0, 2.25, 180], [10.0, 49.75, 0], [80.0, 49.75, 180]]
    max_speed: 0.4
  green:
    robots: [[18.0, 2.25, 180], [72.0, 2.25, 0], [18.0, 49.75, 180], [72.0, 49.75, 0]]
