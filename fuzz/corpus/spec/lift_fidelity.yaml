# Lift-test fidelity comparison (docs/results/lift-fidelity.md): 10 side grasps of the
# paper objects. Add to options e.g. non_backdrivable: true, worm_lock: true, exact_solver: true
# (the pipeline's set; every LiftOptions key can be given, see docs/reference/lift-options.md).
# tactigrasp lift-batch --spec problems/physics/lift_fidelity.yaml --jobs 2 --csv OUT.csv
hand: ../../models/hands/barrett_bh8_280
seed: 1
options: {iterations: 50}
runs:
  - {object: snapple_bottle, approach_dir: [1, 0, 0]}
  - {object: box, approach_dir: [1, 0, 0]}
  - {object: detergent_bottle, approach_dir: [1, 0, 0]}
  - {object: cup, approach_dir: [1, 0, 0]}
  - {object: rock, approach_dir: [1, 0, 0]}
  - {object: snapple_bottle, approach_dir: [0, 1, 0]}
  - {object: detergent_bottle, approach_dir: [0, 1, 0]}
  - {object: cup, approach_dir: [0, 1, 0]}
  - {object: rock, approach_dir: [0, 1, 0]}
  - {object: box, approach_dir: [1, 1, 0]}
