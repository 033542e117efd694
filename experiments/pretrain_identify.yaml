name: pretrain_identify
description: >
  The evolution-and-learning chapter §1.5.1: the object-identification module is trained on its own
  before evolution ("after approximately 20 minutes of training with small
  metallic objects ... scattered around the arena"). The robot wanders and
  avoids; identify explores whatever it meets and learns, reinforced by the
  optical barrier, to tell the 10 mm objects from walls. `evosub pretrain`
  runs this and writes the learned classifier for collect.yaml.
world: collect
episode:
  control_dt: 0.3
  steps: 4000
  seed: 7
architecture:
  modules:
    - type: wander
      config: {speed: 0.8}
    - type: avoid
      time_slice: 2
    - type: identify
      config: {near: 0.8, speed: 0.3, back_speed: 0.1, lower_steps: 4, probe_steps: 6}
  links:
    - {from: avoid, to: wander}
    - {from: identify, to: avoid}
    - {from: identify, to: wander}
