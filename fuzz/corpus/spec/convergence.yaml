# Convergence benchmark of the grasp planners: `tactigrasp bench planners --spec
# problems/planning/convergence.yaml --out DIR [--jobs N] [--repeats N]`.
#
# cold: the problem's reference palm pose (palm_pose_from_direction along approach_dir,
#       roll) perturbed by a pose error about the object's centre of mass (translation
#       uniform in ±position per axis, rotation about a random axis by up to ±angle_deg),
#       with a uniform random pre-shape; local bounds (±30 mm, ±20°, whole amplitude range).
# warm: the problem's stable grasp (planned once from the unperturbed reference with
#       reference_algorithm, reference_max_evaluations evaluations over reference_starts starts) moved by a smaller pose
#       error; warm-start bounds (±10 mm, ±7°, amplitudes ±0.3).
# A run succeeds when it reaches epsilon >= target_epsilon within its max_evaluations; with
# stop_at_target the run ends there (its curve stays at that value).
seed: 1
repeats: 10
max_evaluations: 2000
target_epsilon: 0.1
stop_at_target: true
algorithms: [LN_SBPLX, LN_BOBYQA, LN_COBYLA, LN_NELDERMEAD, GN_CRS2_LM, GN_ISRES, GN_DIRECT_L, GN_ESCH,
             GN_MLSL_LDS, SA, RANDOM]
cold: {position: 0.03, angle_deg: 15}
warm:
  algorithms: [LN_SBPLX, LN_BOBYQA, SA]
  max_evaluations: 300
  position: 0.01
  angle_deg: 5
  reference_algorithm: LN_SBPLX
  reference_max_evaluations: 1000
  reference_starts: 4
problems:
  # The paper's five objects (Sec. 5.2.3), side approaches as their stable grasps.
  - {name: snapple_bottle, object: snapple_bottle, approach_dir: [1, 0, 0.2], paper: true}
  - {name: box, object: box, approach_dir: [1, 0, 0.2], paper: true}
  - {name: detergent_bottle, object: detergent_bottle, approach_dir: [0, 1, 0.2], paper: true}
  - {name: cup, object: cup, approach_dir: [1, 0, 0.3], paper: true}
  - {name: rock, object: rock, approach_dir: [0, 0, 1], paper: true}
  - {name: mug, object: mug, approach_dir: [0, 1, 0.2]}
  # Real meshes from libcgal-demo (extracted at run time; skipped when absent), scaled to
  # a graspable 12 cm.
  - {name: elephant, cgal_mesh: elephant.off, scale_to: 0.12, approach_dir: [1, 0, 0]}
  - {name: pig, cgal_mesh: pig.off, scale_to: 0.12, approach_dir: [0, 1, 0]}
  - {name: mushroom, cgal_mesh: mushroom.off, scale_to: 0.12, approach_dir: [1, 0, 0]}
