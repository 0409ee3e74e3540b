# Tactile-experience database of the paper's simulation experiment (Sec. 5.2.2):
# `tactigrasp experience build --spec THIS --out FILE.sqlite`.
# Five objects on a table, one stable grasp each (planned from a side approach: the best of
# 8 distinct plans whose tactile frame touches at least 2 pads), and
# 13 x 13 x 9 x 3 = 4,563 perturbed grasps per stable grasp (22,815 in all).
seed: 1
objects: [snapple_bottle, box, detergent_bottle, cup, rock]
stable_grasps_per_object: 1
planner:
  approach_dir: [1, 0, 0]   # object frame: the palm starts on the +x side
  roll_deg: 0
  algorithm: LN_BOBYQA
  max_evaluations: 600
  starts: 2
  candidates: 8             # distinct plans re-executed on the table
  min_pads: 2               # pads the kept stable grasp must touch (the pipeline's rule)
  # measure: robust_epsilon # plan for the pose error: epsilon's mean over 16 errors of the
  #                         # object (planner.robustness; docs/results/robust-quality.md)
space:                      # [min, max, step]
  x_mm: [-30, 30, 5]
  y_mm: [-30, 30, 5]
  theta_deg: [-20, 20, 5]   # about the table normal
  spread_deg: [-5, 5, 5]    # change of the spread
  # 6-D uncertainty: add z_mm, roll_deg, pitch_deg the same way (default [0, 0, 0]).
quality:                    # the stable grasps' quality (point contacts)
  mu: 1.0
  gws: l1
  cone_edges: 8
distance:
  alpha: 0.1                # Eq. 6, m/rad on the spread (the paper's 100 mm/rad)
batch: 512                  # perturbed grasps per transaction
