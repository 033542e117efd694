name: r9_switch_evosub
description: >
  The behaviour-switching paper §4 (R9) in evosub's usual encoding: r9_switch's world, task
  and fixed behaviours (avoidance, the 8-5-2 network evolved alone in r9_avoid_10; approach,
  steering by the two approach sensors), but no switching network: the switch is the
  architecture itself — each behaviour's activation network (8 IR and the two approach
  sensors, its previous activation and a bias; 8 bits per weight in [-10, 10]) and the
  inhibitory links between the two, 194 bits in all. r9_switch evolves the paper's own
  94-bit switching network instead.
world: switching
episode:
  engine: kinematic
  control_dt: 0.1
  steps: 2250              # §4.2: all ten goals "within 2250 time steps"
  seed: 1
architecture:
  modules:
    - name: avoid
      type: module
      activation: {inputs: [ir, goal], recurrent: true}
      config:
        generator:
          class: mlp
          config:
            inputs: [ir]
            n_hidden: 5
            # python benchmarks/seed001_weights.py runs/r9_avoid_10/seed-0
            weights: [8.0392, 4.6667, -1.0588, 7.6471, -4.9804, -0.0392, -4.1176, 0.5882, -8.902,
                     -5.1373, 5.8431, 8.7451, 4.1176, 7.3333, 3.6471, -1.7647, -1.9216, -1.2157,
                     -5.6078, 7.5686, 2.3137, -0.0392, 4.1176, -6.6275, 4.2745, -5.1373, 9.6863,
                     6.1569, -5.7647, -7.7255, -1.2941, -5.6078, 2, -1.2941, 6.6275, -0.4314,
                     9.7647, -1.6863, -0.9804, -0.6667, -7.8824, -5.8431, -3.1765, 5.1373, -9.9216,
                     -3.5686, -8.0392, -2.6275, 7.1765, 2.8627, 8.4314, -6.3922, 7.8824, -1.8431,
                     -6.1569, -8.6667, 8.9804]
    - name: approach
      type: module
      activation: {inputs: [ir, goal], recurrent: true}
      config:
        generator: {class: goal_approach, config: {speed: 1.0, turn: 1.0}}
  # either may inhibit the other: both links are genes
  other_links: evolvable
task:
  # §4.2: 2,000 for all ten goals without touching anything; 0 on a collision or a
  # deadlock; in between, 2,000 x the share of goals reached.
  name: goals
  params: {full: 2000.0, deadlock_steps: 100, deadlock_distance: 0.01}
evolution:
  batch: 1000
  # Champion selection. The fitness is all or nothing (0 at the first touch), so one
  # episode's 2,000 is as much the start's luck as the genome's skill: the first runs'
  # champion, chosen by a pybullet re-check of 2 episodes every 10th generation, was a
  # generation-0 genome while genomes scoring 2,000 in training were never re-checked.
  # So every individual plays 3 training trials (mean: 2,000 only from three random
  # starts), and every generation's best 3 are re-checked on the same 10 fixed episodes;
  # the champion is the best by that re-check. The re-check runs on the kinematic engine:
  # 30 pybullet episodes of 2,250 steps would cost minutes a generation on this machine
  # (pybullet: about 1,000 robot-steps/s), where the kinematic pass costs about one
  # training pass; the champion's pybullet transfer is measured afterwards, on fresh
  # episodes (benchmarks/seed001_r9.py replay --engine pybullet; docs/results R9).
  validation: {engine: kinematic, top: 3, episodes: 10}
  population: 50           # §4.2: "the number of individuals is increased up to 50"
  generations: 40          # §4.2: "still 40"
  trials: 3                # three random starts per individual, averaged (above)
  seed: 0
  # §4.2: elitism; Table 2: crossover 0.5-0.7; one flipped bit per child on average (194 bits).
  selection: roulette
  elitism: 1
  crossover: single_point
  crossover_prob: 0.6
  mutations: [{kind: bit_flip, rate: 0.005}]
  genome:
    encoding: binary
    bits: 8
    activation_range: [-10, 10]
    links: architecture    # the two links other_links makes evolvable
