# A small experience space on the box for the viewer's trial page (tests/viz): one stable
# grasp, 3 x positions x 3 thetas, no spread change (9 perturbed grasps; built in seconds).
seed: 1
objects: [box]
stable_grasps_per_object: 1
planner:
  approach_dir: [1, 0, 0]
  roll_deg: 0
  algorithm: LN_BOBYQA
  max_evaluations: 300
  starts: 1
space:
  x_mm: [-10, 10, 10]
  y_mm: [0, 0, 0]
  theta_deg: [-5, 5, 5]
  spread_deg: [0, 0, 0]
