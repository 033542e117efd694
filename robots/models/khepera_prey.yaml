# The prey Khepera of the evolution-and-learning chapter §1.4: khepera_predator.yaml with twice
# its maximum wheel speed — "its maximum speed is twice that of the predator" (fig. 1.11); the
# chapter multiplies the prey's output activations by 2 before setting the wheel speed, which
# is the same as a wheel command of 1 turning the wheel at 2 x 80 mm/s. 3 cm IR, no camera.
name: khepera_prey
radius: 0.0275
height: 0.030
mass: 0.070
max_speed: 0.16
axis: 0.053
ir:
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
