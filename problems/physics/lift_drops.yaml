# Drops in the lift test (docs/results/lift-fidelity.md, "Stopping at a drop"): side and
# tilted Barrett grasps with the closed loop's lift options; the tilted ones often let the
# object fall, so the protocol's stop at a drop (end_reason, ended_at) shows.
# tactigrasp lift-batch --spec problems/physics/lift_drops.yaml --jobs 1
hand: ../../models/hands/barrett_bh8_280
seed: 1
options: {squeeze_torque: 1.0, shake_deg: 60, non_backdrivable: true, worm_lock: true, exact_solver: true, link_contacts: 3}
runs:
  - {object: cylinder, approach_dir: [1, 0, 0]}
  - {object: cylinder, approach_dir: [1, 0, 0.5], roll: 0.5}
  - {object: cylinder, approach_dir: [1, 0, 0.5], roll: -0.5}
  - {object: box, approach_dir: [1, 0, 0]}
  - {object: box, approach_dir: [1, 0, 0.5], roll: 0.5}
  - {object: box, approach_dir: [0, 1, 0.3], roll: 1.0}
  - {object: snapple_bottle, approach_dir: [1, 0, 0]}
  - {object: snapple_bottle, approach_dir: [1, 0, 0.5], roll: -0.5}
  - {object: snapple_bottle, approach_dir: [0, 1, 0.5], roll: 0.5}
  - {object: cup, approach_dir: [1, 0, 0]}
  - {object: cup, approach_dir: [1, 0, 0.5], roll: 0.5}
  - {object: detergent_bottle, approach_dir: [1, 0, 0.5], roll: 0.5}
