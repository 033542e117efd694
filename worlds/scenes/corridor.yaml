name: corridor
description: >
  The evolution-and-learning chapter §1.3 (fig. 1.6, 1.8): a looping corridor about 60 x 50 cm outside,
  around an inner block, for obstacle avoidance with straight, fast motion.
arena:
  size: [0.60, 0.50]
obstacles:
  - shape: box
    position: [0.0, 0.0]
    size: [0.30, 0.20]
    height: 0.05
robots:
  # A real Khepera's IR response (steep, saturating near contact; robots/models/khepera_calibrated.yaml):
  # the chapter's robot kept "a distance of 2 cm" from the wall, where the linear model read 0.56
  # and a real sensor reads about 0.8; in mid-lane it reads nothing.
  - model: khepera_calibrated
    pose: [0.0, -0.175, 0]
    randomise: {position: 0.02, heading: 180}
control_dt: 0.3
physics_dt: 0.05
