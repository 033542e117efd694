name: office_waypoints
description: >
  The ESP robots paper's individual waypoint seeking: six goals per team (a waypoint is a goal of the other colour), each satisfied by one visit. Fitness: task fleet_waypoints.
map: ../maps/office.yaml
control_dt: 1.0
randomise: {position: 0.5, heading: 30}
teams:
  red:
    robots: [[10.0, 2.25, 0], [35.0, 2.25, 0], [55.0, 2.25, 180], [80.0, 2.25, 180]]
  green:
    robots: [[10.0, 49.75, 0], [35.0, 49.75, 180], [55.0, 49.75, 0], [80.0, 49.75, 180]]
waypoints:
  - {team: green, position: [26.42, 23.1], radius: 1.0, needs: 1}
  - {team: green, position: [63.65, 49.75], radius: 1.0, needs: 1}
  - {team: green, position: [2.25, 23.1], radius: 1.0, needs: 1}
  - {team: green, position: [89.75, 2.25], radius: 1.0, needs: 1}
  - {team: green, position: [44.62, 12.0], radius: 1.0, needs: 1}
  - {team: green, position: [44.62, 40.0], radius: 1.0, needs: 1}
  - {team: red, position: [63.65, 23.1], radius: 1.0, needs: 1}
  - {team: red, position: [26.42, 2.25], radius: 1.0, needs: 1}
  - {team: red, position: [89.75, 23.1], radius: 1.0, needs: 1}
  - {team: red, position: [2.25, 49.75], radius: 1.0, needs: 1}
  - {team: red, position: [26.42, 40.0], radius: 1.0, needs: 1}
  - {team: red, position: [63.65, 12.0], radius: 1.0, needs: 1}
