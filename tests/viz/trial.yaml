# The closed loop on the small box database (trial_experience.yaml), one trial per object:
# the viewer's browser test runs it and draws its trial page.
experience_spec: trial_experience.yaml
stability_model: ../../models/stability
seed: 6                     # trial 0 adjusts once from experience, then lifts
trials: 1
mode: full
baseline: conventional
max_adjustments: 3
lift: {squeeze_torque: 1.0, shake_deg: 60, non_backdrivable: true, worm_lock: true, exact_solver: true, link_contacts: 3}
