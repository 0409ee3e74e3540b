# Lift-test fidelity comparison (bench/RESULTS.md, "Lift test creep"): 10 side grasps of the
# paper objects. Add to options: non_backdrivable: true, torsion: 0.003, exact_solver: true.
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
