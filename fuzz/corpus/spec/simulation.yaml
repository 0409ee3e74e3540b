# Hand adjustment in simulation (paper Sec. 5.2.3, Figs. 13 and 14):
# `tactigrasp experiment adjust --spec THIS --out DIR --json`.
# 110 pose errors per object drawn uniformly over the database's uncertainty space,
# the stable grasp executed on the moved object, then 5 consecutive adjustments.
experience_spec: experience.yaml
seed: 1
trials: 110
steps: 5
scope: object               # the robot knows which object it grasps; `all`: every stable grasp
stable_epsilon: 0.1         # Fig. 14
stop_when_close: true       # decision close_enough (nearest stable grasp within t1): keep the grasp
spread_errors: false        # pose errors <x, y, theta> as the paper (true: also a spread error)
stop_when_stable: false     # true: oracle stability estimator (Fig. 2): keep grasps with epsilon > stable_epsilon
adjust:
  k: 20                     # stable neighbours (original default)
  local: 5                  # nearest local entries (Algorithm 1)
  t1: 0.010                 # metres, Eq. 6
  t2: 0.030
execution:                  # Sec. 4.6
  standoff: 0.05
  max_backoff: 0.25
