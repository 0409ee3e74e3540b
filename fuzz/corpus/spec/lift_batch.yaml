# Example lift-batch spec: `tactigrasp lift-batch --spec tests/physics/lift_batch_example.yaml`.
# Paths are relative to this file. Run i's ODE seed is seed + i unless it sets `seed`.
# A run's grasp keys are the grasp options without dashes: object, grasp, approach_dir,
# roll (rad), spread (rad), scale_to, no_approach.
hand: ../../models/hands/barrett_bh8_280
seed: 1
options:            # any of: mu, table_mu, squeeze_torque, squeeze_force, squeeze_speed,
  squeeze_torque: 1.0   # settle_time, squeeze_time, lift_height, lift_time, shake_deg,
  lift_height: 0.15     # shake_time, hold_time, slip_distance_mm, slip_angle_deg, time_step, iterations,
                        # link_contacts, link_contact_buffer, contact_stiffness, contact_damping
runs:
  - {object: cylinder, approach_dir: [1, 0, 0]}
  - {object: cylinder, approach_dir: [1, 0, 0], mu: 0.1}
  - {object: mug, approach_dir: [0, 1, 0]}
  - {object: snapple_bottle, approach_dir: [1, 0, 0]}
  - {object: box, approach_dir: [1, 0, 0], roll: 1.5707963}
  - {object: sphere, approach_dir: [0, 0, 1]}
