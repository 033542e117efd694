name: office_parasitism
description: >
  The ESP robots paper's parasitic interaction: red hosts seek their six goals (green waypoints); green parasites gain by staying near them, at the hosts' cost. Fitness: task fleet_parasitism.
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
  green:
    robots: [[18.0, 2.25, 180], [72.0, 2.25, 0], [18.0, 49.75, 180], [72.0, 49.75, 0]]
waypoints:
  - {team: green, position: [26.42, 23.1], radius: 1.0, needs: 1}
  - {team: green, position: [63.65, 49.75], radius: 1.0, needs: 1}
  - {team: green, position: [2.25, 23.1], radius: 1.0, needs: 1}
  - {team: green, position: [89.75, 2.25], radius: 1.0, needs: 1}
  - {team: green, position: [44.62, 12.0], radius: 1.0, needs: 1}
  - {team: green, position: [44.62, 40.0], radius: 1.0, needs: 1}
