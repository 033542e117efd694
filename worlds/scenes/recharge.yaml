name: recharge
description: >
  The evolution-and-learning chapter §1.5.1 stage 1: a walled Khepera arena with a battery charger in one
  corner and a light source above it.
# Choices where the paper is silent (issue 11; docs/results/README.md "R1", hand-set
# strategies): a 60 x 45 cm arena; the charger in a corner, 8 cm from both walls, with the
# light above it; a Khepera with a real robot's IR response (khepera_calibrated: steep and
# saturating near contact, from sampled Khepera readings), so that IR reads near zero in the
# open and avoid has nothing to do there. The seed's environment also holds "several small
# objects" (its fig. 1.16); placed here as small fixed cylinders (three layouts were tried:
# in the middle, by the walls, in the corners) they trapped robots between the object, a
# wall and the light — at 0.3 s per action, with an avoid trained alone in a cluttered
# arena, the hand-set explore-and-return robot fell from 0.48 to 0.28-0.36 Φ and the
# no-recharge one from 0.42 to 0.25-0.33 (20 episodes each) — so stage 1 has none yet;
# stage 2's collect scene has them.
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
  - model: khepera_calibrated
    pose: [-0.15, -0.05, 0]
    randomise: {position: 0.08, heading: 180}
control_dt: 0.1
physics_dt: 0.05
