# Example lift-batch spec: `tactigrasp lift-batch --spec tests/physics/lift_batch_example.yaml`.
# Paths are relative to this file. Run i's ODE seed is seed + i unless it sets `seed`.
hand: ../../models/hands/barrett_bh8_280
seed: 1
options:            # any of: mu, table_mu, squeeze_torque, squeeze_force, squeeze_speed,
  squeeze_torque: 1.0   # settle_time, squeeze_time, lift_height, lift_time, shake_deg,
  lift_height: 0.15     # shake_time, hold_time, slip_mm, slip_deg, time_step, iterations
runs:
  - {object: cylinder, direction: [1, 0, 0]}
  - {object: cylinder, direction: [1, 0, 0], mu: 0.1}
  - {object: mug, direction: [0, 1, 0]}
  - {object: snapple_bottle, direction: [1, 0, 0], roll_deg: 0}
  - {object: box, direction: [1, 0, 0], roll_deg: 90}
  - {object: sphere, direction: [0, 0, 1]}
