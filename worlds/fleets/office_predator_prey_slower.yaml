name: office_predator_prey_slower
description: >
  The ESP robots paper's predator-prey interaction with one team slightly slower (the paper's diverse-group variant): the red predators' top speed is 0.4 m/s instead of 0.5. Fitness: task fleet_predator_prey.
map: ../maps/office.yaml
control_dt: 1.0
randomise: {position: 0.5, heading: 30}
teams:
  red:
    robots: [[10.0, 2.25, 0], [35.0, 2.25, 0], [55.0, 2.25, 180], [80.0, 2.25, 180]]
    max_speed: 0.4
  green:
    robots: [[10.0, 49.75, 0], [35.0, 49.75, 180], [55.0, 49.75, 0], [80.0, 49.75, 180]]
