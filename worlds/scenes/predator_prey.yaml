name: predator_prey
description: >
  The evolution-and-learning chapter §1.4 (R4): two Kheperas in a 47 x 47 cm square arena with
  high white walls. Robot 0 is the predator: a 1-D camera of 36 degrees whose 5 sectors each
  average 7 photoreceptors, seeing the prey (the camera shades robots black) as a dark spot on
  the white walls, and 8 IR of 3 cm range. Robot 1 is the prey: 8 IR of 3 cm range and twice
  the predator's maximum wheel speed (robots/models/khepera_prey.yaml). Each robot is a solid
  the other's IR and camera see. They start as in the chapter's fig. 1.12 (right): the prey in
  the left half, the predator in the right half, on the arena's middle line; each
  tournament's orientations are random. The event `contact` says when they touch.
# Choices where the chapter is silent: fig. 1.12 shows the two start positions but gives no
# coordinates, so each robot starts at the centre of its half (x = -/+ 11.75 cm, y = 0); the
# walls are 2 cm thick (the arena's `size` is their centre line: 49 cm, 47 cm inside), so that
# the prey's 16 cm/s moves less than half a wall per 50 ms physics step (check_scene); sensor
# noise of 5 % as the CTRNN paper's scenes (the chapter's simulation sampled real sensors,
# which are noisy, and does not give the amplitude).
arena:
  size: [0.49, 0.49]
  wall_thickness: 0.02
  wall_height: 0.05
  colour: [1.0, 1.0, 1.0]
robots:
  - model: khepera_predator
    pose: [0.1175, 0.0, 180]
    randomise: {heading: 180}
    camera: {pixels: 35, fov: 36, sectors: 5}
  - model: khepera_prey
    pose: [-0.1175, 0.0, 0]
    randomise: {heading: 180}
control_dt: 0.1
physics_dt: 0.05
noise: 0.05
