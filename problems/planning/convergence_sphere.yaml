# Hard planner problems (see docs/results/planner-convergence.md, "The whole sphere of
# approaches"): `tactigrasp bench planners --spec problems/planning/convergence_sphere.yaml
# --out DIR [--jobs N]`, then `bench/plot_success_curves.py DIR`.
#
# cold (space: approach_sphere): every run searches the whole sphere of approach directions
#       and every roll (planning::approach_sphere_space: azimuth, cos polar, roll, ±30 mm
#       across and along the approach, the whole amplitude ranges), starting from the
#       problem's approach_dir turned by a random rotation of up to angle_deg, with a random
#       pre-shape. With random_frame the sphere's coordinates lie in a random frame per
#       repeat (the same for every algorithm), so no algorithm profits from their alignment
#       with the upright object: GN_DIRECT_L, which ignores the start, samples the box
#       centre and its neighbours first, in the object's frame level side approaches that
#       reach epsilon 0.3 at evaluation 18-34 on four of these five objects. The approach_dir
#       of each problem is a side where no good grasp is (the underside of a base, the top
#       of a rim), so a start is far from any good grasp.
# A run succeeds when it reaches epsilon >= target_epsilon within max_evaluations; curves
# (curves.csv) for each of curve_targets.
seed: 1
repeats: 30
max_evaluations: 500
target_epsilon: 0.3
curve_targets: [0.2, 0.3]
stop_at_target: true
algorithms: [LN_SBPLX, LN_BOBYQA, LN_COBYLA, LN_NELDERMEAD, GN_CRS2_LM, GN_ISRES, GN_DIRECT_L, GN_ESCH, GN_MLSL_LDS,
             SA, RANDOM]
cold: {position: 0.0, angle_deg: 20, space: approach_sphere, random_frame: true}
warm: {algorithms: []}
problems:
  # Chosen where good grasps are rare: in a pilot with another seed (101; 8 uniform random
  # runs of 400 evaluations over the sphere), random search reached epsilon >= 0.3 in 5/8
  # (wine glass), 3/8 (procedural wine glass), 1/8 (box), 7/8 (prism; median 144) and 8/8
  # runs (jug; median 44.5), against a median of 2-10 evaluations on the mug, the spool,
  # the bowl and the procedural mug, whose bodies are easy to grasp from most sides.
  - {name: wine_glass, object: wine_glass, approach_dir: [0, 0, -1]}          # stem, from under the foot
  - {name: wine_glass_000, family: wine_glass, approach_dir: [0, 0, -1]}      # procedural, from under the foot
  - {name: jug_000, family: jug, approach_dir: [0, 0, -1]}                    # handled, from below
  - {name: prism_000, family: prism, approach_dir: [0, 0, 1]}                 # flat faces, from the top
  - {name: box, object: box, approach_dir: [0, 0, 1], paper: true}            # from the top face
