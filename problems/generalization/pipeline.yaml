# The closed loop on objects nobody tuned for (docs/results/generalization.md):
# `tactigrasp run problems/generalization/pipeline.yaml --out DIR`.
# 14 objects that are not the paper's five (objects.yaml: 7 procedural objects at seed 7, the
# catalog's mug, wine glass, cylinder and sphere, 3 scanned shapes), each with its own
# stable grasp and experience (experience.yaml, built into DIR), 30 pose errors per object
# drawn at seed 7 (the paper's run: seed 1), through the pipeline and the conventional
# baseline, scored by the lift test. Every decision rule is problems/paper/pipeline.yaml's,
# unchanged: none was chosen on these objects.
experience_spec: experience.yaml
stability_model: ../../models/stability   # the shipped classifier
seed: 7
trials: 30
objects: []                 # every object of the database
mode: full
baseline: conventional
max_adjustments: 10
give_up_lift: none
adjust: {k: 20, local: 5, t1: 0.010, t2: 0.030}
execution: {standoff: 0.05, max_backoff: 0.25}
stall_adjustments: 3
stall_distance: 0.001
lift: {squeeze_torque: 1.0, shake_deg: 60, non_backdrivable: true, worm_lock: true, exact_solver: true, link_contacts: 3}
