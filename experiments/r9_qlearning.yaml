name: r9_qlearning
description: >
  The behaviour-switching paper's reinforcement-learning baseline (§2, §5.2, fig. 10; R9):
  the same Khepera II in the same world as r9_switch, driven by tabular Q-learning that learns
  during life over the paper's four actions (forward, left, right, backward), rewarded +1 at a
  goal and -1 on an obstacle, learning rate 0.3. One life is 8 trials of 500 steps (the
  robot re-placed and the goals back each trial, the Q table kept): 40 learning epochs of 100
  steps. Nothing evolves; `python benchmarks/seed001_rl.py` counts its collisions and reward
  per learning epoch beside the evolved switcher's (docs/results/README.md, R9).
world: switching
episode:
  engine: kinematic
  control_dt: 0.1
  steps: 500
  trials: 8
  seed: 1
architecture:
  modules:
    - name: rl
      type: module
      # the learner is the whole controller: always active
      activation: {inputs: [], recurrent: false, params: [10.0], evolve: false}
      config:
        generator:
          class: q_learning
          # Table 2: learning rate 0.3; the paper gives no discount or exploration rate
          config: {alpha: 0.3, gamma: 0.9, epsilon: 0.1, near: 0.1, speed: 1.0, turn: 0.5}
task:
  # what the evolved switcher is scored by; a learner's first collision ends its score
  # (not its learning: the benchmark counts every epoch)
  name: goals
