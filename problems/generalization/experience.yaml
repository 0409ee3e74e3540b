# Tactile-experience database of the generalization suite (pipeline.yaml builds it into OUT):
# the paper's recipe (problems/paper/experience.yaml: one stable grasp per object from a side
# approach, 13 x 13 x 9 x 3 = 4,563 perturbed grasps each) on the objects of objects.yaml,
# at seed 7 (the paper's database: seed 1).
seed: 7
catalog: objects.yaml
objects: [bottle_s7, can_s7, jar_s7, ellipsoid_s7, flask_s7, jug_s7, prism_s7,
          mug, wine_glass, cylinder, sphere, elephant, helmet, blob]
stable_grasps_per_object: 1
planner:
  approach_dir: [1, 0, 0]   # object frame: the palm starts on the +x side
  roll_deg: 0
  algorithm: LN_BOBYQA
  max_evaluations: 600
  starts: 2
  candidates: 8             # distinct plans re-executed on the table
  min_pads: 2               # pads the kept stable grasp must touch (the pipeline's rule)
space:                      # [min, max, step]
  x_mm: [-30, 30, 5]
  y_mm: [-30, 30, 5]
  theta_deg: [-20, 20, 5]   # about the table normal
  spread_deg: [-5, 5, 5]    # change of the spread
quality:                    # the stable grasps' quality (point contacts)
  mu: 1.0
  gws: l1
  cone_edges: 8
distance:
  alpha: 0.1                # Eq. 6, m/rad on the spread (the paper's 100 mm/rad)
batch: 512                  # perturbed grasps per transaction
