name: pair
description: >
  Two Kheperas in the evolution-and-learning chapter's recharge arena (a charger under a light in one corner),
  sharing one charger: the smallest multi-robot scene, what the PettingZoo environment
  evosub/Pair plays (docs/adapters.md). Each robot senses the other with its IR ring and
  bumps into it.
arena:
  size: [0.60, 0.45]
  wall_height: 0.05
lights:
  - position: [0.22, 0.145, 0.04]
    intensity: 1.0
    falloff: 0.25
zones:
  - name: charger
    kind: charger
    shape: circle
    position: [0.22, 0.145]
    radius: 0.06
robots:
  - model: khepera
    pose: [-0.17, -0.10, 0]
    randomise: {position: 0.05, heading: 180}
  - model: khepera
    pose: [0.05, -0.12, 180]
    randomise: {position: 0.05, heading: 180}
control_dt: 0.5   # an action time of the chapter's Khepera runs (recharge.yaml now acts every 0.35 s)
physics_dt: 0.05
