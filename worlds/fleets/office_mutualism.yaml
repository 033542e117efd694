name: office_mutualism
description: >
  The ESP robots paper's mutualistic interaction: both teams gain from the company of the other colour. Fitness: task fleet_mutualism.
map: ../maps/office.yaml
control_dt: 1.0
randomise: {position: 0.5, heading: 30}
teams:
  red:
    robots: [[10.0, 2.25, 0], [35.0, 2.25, 0], [55.0, 2.25, 180], [80.0, 2.25, 180]]
  green:
    robots: [[10.0, 49.75, 0], [35.0, 49.75, 180], [55.0, 49.75, 0], [80.0, 49.75, 180]]
