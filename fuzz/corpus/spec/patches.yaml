# tactigrasp experiment patches (paper Sec. 4.4-4.5 and 5.2.3): planning on explored
# quadric patches against planning on the true mesh (upper bound) and no adjustment (lower
# bound), on the paper's five objects standing on a table with pose errors.
objects: [snapple_bottle, box, detergent_bottle, cup, rock]
trials: 10                 # per object
seed: 1
# The paper's uncertainty space: uniform in x, y in [-30, 30] mm, theta in [-20, 20] deg,
# applied to the object about its centre of mass after the initial grasp was placed.
pose_error: {x: 0.03, y: 0.03, theta_deg: 20}
# Initial grasp: a side approach toward the centre of mass of the NOMINAL pose (object
# frame direction from the centre to the palm), fingers closing horizontally. The rock is
# too low (71 mm) for the open hand beside it on the table: it is approached at 45 deg
# from above.
initial_grasp:
  approach_dir: [1, 0, 0]
  roll: 0
  spread: 0
  objects:
    rock: {approach_dir: [1, 0, 1]}
# Sec. 4.4: 11 x 11 waypoints, 50 mm at 5 mm in the palm's x and z (z backing away).
exploration: {x_min: -0.025, x_max: 0.025, z_min: -0.05, z_max: 0.0, step: 0.005}
fit: {loss: huber, loss_scale: 0.001, outlier_distance: 0.003, mesh_margin: 0.002}
# The same local planner (and budget) on the patches and on the true mesh.
planner: {algorithm: LN_BOBYQA, max_evaluations: 400, starts: 2, target_epsilon: 0.2, backoff: 0.05,
          replay_offset: 0.003, keep_current: true}
epsilon_threshold: 0.1
