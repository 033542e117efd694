name: coverage_study_sensed
description: >
  The generality paper (R7) with the other reading of its fitness: a cell counts as
  explored once the robot has come within sensing range of it (its 6.5 cm radius
  plus the 20 cm of its IR, and no wall between), not only once its centre entered
  it (experiments/coverage_study.yaml). The paper's diagonal (76-100 % in 30 s) is
  out of reach of a centre at 0.5 m/s (15 m of path, a new cell at most every
  0.21-0.3 m); the sensed band of 0.53 m makes it reachable. Otherwise the same
  study: is a controller evolved in one environment general? The
  coverage experiment (experiments/coverage.yaml: Type 1 robot, 18-weight
  perceptron, 30 s, 0.3 m grid, 100 individuals, 250 generations) trained in
  each of the eight 3 x 3 m environments alone (its Table 3: every champion
  tested in all eight), and in all eight at once with the mean (§4.2) and the
  worst case (§4.3) as fitness, and with one environment drawn at random per
  generation (§4.1). Every champion is tested in all eight worlds on the
  kinematic engine it was evolved on and in pybullet.
experiment: coverage.yaml
sets: ["task.params.reach=0.265"]
worlds: [coverage_a, coverage_b, coverage_c, coverage_d, coverage_e, coverage_f, coverage_g, coverage_h]
labels: [a, b, c, d, e, f, g, h]
single: true
combined: [mean, worst, random]
# every run advances 50 generations a round, so a study stopped early has all
# its runs equally far, and the table is rewritten after every round
rounds: 5
test_engines: [kinematic, pybullet]
# beyond the paper: every champion also meets 12 generated layouts of the same
# three kinds (4 each) that no run trained in; held_out.md reports the gap
held_out: 12
held_out_seed: 0
