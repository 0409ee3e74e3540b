# The kill test's lift batch (tests/cli/kill_resume_test.py lift_batch): ten short lift tests
# (1.6 s simulated each instead of 4.2) of which eight are lifted: the grasps of the mug and
# of the sphere from the side start in collision, so they have no lift test to resume.
hand: ../../models/hands/barrett_bh8_280
seed: 5
options:
  squeeze_torque: 1.0
  lift_height: 0.1
  lift_time: 0.3
  shake_time: 0.5
  hold_time: 0.1
runs:
  - {object: cylinder, approach_dir: [1, 0, 0]}
  - {object: cylinder, approach_dir: [0, 1, 0], mu: 0.1}
  - {object: cylinder, approach_dir: [1, 1, 0]}
  - {object: mug, approach_dir: [0, 1, 0]}
  - {object: snapple_bottle, approach_dir: [1, 0, 0]}
  - {object: snapple_bottle, approach_dir: [0, 1, 0], mu: 0.3}
  - {object: sphere, approach_dir: [0, 0, 1]}
  - {object: sphere, approach_dir: [1, 0, 0]}
  - {object: cylinder, approach_dir: [1, 0, 0], seed: 40}
  - {object: snapple_bottle, approach_dir: [1, -1, 0]}
