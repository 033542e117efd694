# The Khepera II of the behaviour-switching paper §4.4 (K-Team): the Khepera I's body,
# sensors and wheels (khepera.yaml) with its battery left out of the task — the paper's
# robots run 2,250 steps and never recharge, so the battery here lasts ten hours and never
# stops one within an episode.
name: khepera_ii
radius: 0.0275
height: 0.030
mass: 0.070
max_speed: 0.08
axis: 0.053
ir:
  angles: [90, 45, 10, -10, -45, -90, -170, 170]
  range: 0.045
  aperture: 30
  rays: 3
  exponent: 1.0
  height: 0.012
light:
  aperture: 120
battery:
  life_idle: 36000.0
  life_active: 36000.0
  recharge: 5.0
