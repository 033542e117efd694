# Khepera I (K-Team), as used in the evolution-and-learning chapter and the CTRNN paper.
# 55 mm diameter, 30 mm high, 70 g; wheels at +-0.5 of the controller range turn
# at 80 mm/s (the evolution-and-learning chapter §1.3), wheel axis about 53 mm (K-Team's Khepera I specification).
name: khepera
radius: 0.0275
height: 0.030
mass: 0.070
max_speed: 0.08
axis: 0.053
ir:
  # Six front sensors from the left (+90 deg) sweeping to the right (-90 deg),
  # then the two rear ones (right, left). Angles are relative to the heading,
  # counter-clockwise positive.
  angles: [90, 45, 10, -10, -45, -90, -170, 170]
  range: 0.045
  aperture: 30
  rays: 3
  exponent: 1.0
  height: 0.012
light:
  aperture: 120
battery:
  life_idle: 60.0
  life_active: 40.0
  recharge: 5.0
