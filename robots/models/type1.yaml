# The "Type 1" robot of the generality paper (Lucidarme 2006): a 13 cm, 10 cm high cylinder,
# wheel radius 0.05 m, wheels 0.1 m apart, 8 infrared receivers of 0.2 m range.
# The generality paper's Table 2 gives the wheels' maximum angular speed as 0.1 rad/s, which
# would make the robot crawl at 5 mm/s and cover nothing of a 3 x 3 m arena in
# 30 s; we read it as 10 rad/s (0.5 m/s at the rim). Its figure 3 (the sensor
# layout) is not in the text: the receivers are spread evenly, 45 deg apart.
name: type1
radius: 0.065
height: 0.10
mass: 2.0
max_speed: 0.5
axis: 0.10
ir:
  angles: [90, 45, 0, -45, -90, -135, 180, 135]
  range: 0.20
  aperture: 20
  rays: 3
  exponent: 1.0
light:
  aperture: 120
battery:
  life_idle: 7200.0
  life_active: 3600.0
  recharge: 5.0
