# The closed loop of Fig. 2 (paper Sec. 5.2.4, Table 4, Fig. 18), in simulation:
# `tactigrasp run problems/paper/pipeline.yaml [--out DIR] [--db FILE] [--trials N]`.
# Per object, `trials` pose errors <x, y, theta> drawn uniformly over the database's
# uncertainty space (x, y in [-30, 30] mm, theta in [-20, 20] deg), each run through the
# pipeline and through the conventional baseline (execute, then lift), then lifted and
# shaken in ODE (score 0 fell, 0.5 moved, 1 held).
experience_spec: experience.yaml          # the database (built into OUT when --db is not given)
stability_model: ../../models/stability   # the shipped classifier
seed: 1
trials: 10
objects: []                 # empty: every object of the database
mode: full                  # full | ground_truth | experience_only | exploration_only
baseline: conventional      # no estimation, no adjustment
max_adjustments: 10
give_up_lift: none          # none | current | best: a trial the loop gives up on is not lifted (score 0)
adjust: {k: 20, local: 5, t1: 0.010, t2: 0.030}   # Algorithm 1; t1, t2 of Eq. 6 in metres
execution: {standoff: 0.05, max_backoff: 0.25}    # Sec. 4.6
stall_adjustments: 3        # explore after 3 experience adjustments that get no closer
stall_distance: 0.001       # m
# The lift test with the BH8's worm drives (a ratchet until each finger stalls, then a
# compliant lock carrying the squeeze's preload) and ODE's exact solver; every LiftOptions
# key can be set here. With the default model held Barrett grasps creep in the hand and
# almost all score 0.5.
lift: {squeeze_torque: 1.0, shake_deg: 60, non_backdrivable: true, worm_lock: true, exact_solver: true, link_contacts: 3}
