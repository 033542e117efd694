# Khepera I (K-Team) with a real robot's IR response: khepera.yaml but for ir.response.
# It becomes the Khepera once the stock modules' IR thresholds and pretrained weights are
# redone for it (they were set on the linear response; a saturating one moves "near").
# 55 mm diameter, 30 mm high, 70 g; wheels at +-0.5 of the controller range turn
# at 80 mm/s (the evolution-and-learning chapter §1.3), wheel axis about 53 mm (K-Team's Khepera I specification).
name: khepera_calibrated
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
  height: 0.012
  # Reading vs distance from the rim to a white wall: a real Khepera's, steep and saturating
  # near contact. From the sampled Khepera wall responses distributed with evorobotpy2
  # (xdiscrim/khepera-wall.sample: a real robot's 8 sensors read at 180 orientations and 20
  # distances, 5 to 43 mm every 2 mm, after Miglino, Lund & Nolfi 1995; docs/references.md),
  # each value here is the mean over the six front sensors of each sensor's highest reading
  # at that distance (the wall on its axis); 0 at the 45 mm range.
  response:
    - [0.000, 1.0]
    - [0.015, 1.0]
    - [0.017, 0.972]
    - [0.019, 0.912]
    - [0.021, 0.800]
    - [0.023, 0.662]
    - [0.025, 0.474]
    - [0.027, 0.308]
    - [0.029, 0.280]
    - [0.031, 0.188]
    - [0.033, 0.122]
    - [0.035, 0.076]
    - [0.037, 0.045]
    - [0.039, 0.036]
    - [0.041, 0.025]
    - [0.043, 0.018]
    - [0.045, 0.0]
light:
  aperture: 120
battery:
  life_idle: 60.0
  life_active: 40.0
  recharge: 5.0
