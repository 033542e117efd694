name: coverage_study_long
description: >
  The generality paper (R7) with twice the path: the coverage study of
  experiments/coverage_study.yaml (a cell counts once the robot's centre entered
  it) with 60 s trials at 0.5 m/s, 30 m of path, as a stand-in for the paper's
  30 s at a speed of 1 m/s with the control step per metre unchanged. The paper's
  Table 2 speed (0.1 rad/s) cannot be literal. Under the sensed reading
  (coverage_study_sensed.yaml) an outline follower in an open square counts
  two rings of cells (64 %), against the 40 % the paper's wall follower scored
  in environment a, about one ring. The hypothesis this study tests: a
  narrower count with more path gives both the paper's diagonal (76-100 %) and
  its worst-case finding (the worst-case champion above the mean champion in
  its worst world).
experiment: coverage.yaml
sets: ["episode.steps=600"]
worlds: [coverage_a, coverage_b, coverage_c, coverage_d, coverage_e, coverage_f, coverage_g, coverage_h]
labels: [a, b, c, d, e, f, g, h]
single: true
combined: [mean, worst, random]
# every run advances 50 generations a round, so a study stopped early has all
# its runs equally far, and the table is rewritten after every round
rounds: 5
test_engines: [kinematic, pybullet]
held_out: 12
held_out_seed: 0
