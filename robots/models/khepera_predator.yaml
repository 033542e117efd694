# The predator Khepera of the evolution-and-learning chapter §1.4: the Khepera (khepera.yaml)
# with the IR range the chapter measured in its co-evolution arena — "max detection range was
# 3 cm in our environment" (fig. 1.11) — instead of §1.3's 4 cm. The 1-D camera is not part of
# the model: a scene plugs it on (`camera:` on the robot, worlds/scenes/predator_prey.yaml).
name: khepera_predator
radius: 0.0275
height: 0.030
mass: 0.070
max_speed: 0.08
axis: 0.053
ir:
  # As khepera.yaml: six front sensors from the left (+90 deg) to the right (-90 deg), then
  # the two rear ones (right, left); angles relative to the heading, counter-clockwise.
  angles: [90, 45, 10, -10, -45, -90, -170, 170]
  range: 0.03
  aperture: 30
  rays: 3
  exponent: 1.0
  height: 0.012
light:
  aperture: 120
# §1.4 has no battery: a life far longer than a tournament's 50 s (the stock 40-60 s would
# stop both robots before a 500-step tournament ends).
battery:
  life_idle: 3600.0
  life_active: 3600.0
  recharge: 5.0
