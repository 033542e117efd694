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
            weights: [3.4118, 2.0784, -0.5098, -3.3333, 9.5294, -3.4902, 6.1569, -4.5882, -5.6078,
                     -2.6275, -4.1961, 8.7451, 4.1176, 7.3333, 1.1373, -1.7647, -4.4314, -2.4706,
                     -5.6078, 7.5686, -2.7059, -0.0392, 1.6078, -1.6078, 4.1176, -5.451, 9.2157,
                     -6.6275, -5.8431, 3.3333, 5.6078, -9.9216, -2.3922, -4.5882, 6.7059, -0.4314,
                     4.7451, -2.3137, -0.9804, -0.6667, -5.3725, -5.7647, 6.8627, 5.1373, -9.9216,
                     -3.5686, -8.0392, -3.8824, -2.8627, 3.4902, 8.4314, -1.3725, -7.1765, -1.8431,
                     -2.2353, -3.6471, 8.9804]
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
  validation: {engine: pybullet, top: 1, episodes: 2, every: 10}
  population: 50           # §4.2: "the number of individuals is increased up to 50"
  generations: 40          # §4.2: "still 40"
  trials: 1                # one random start per individual; the re-checks pick the champion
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
