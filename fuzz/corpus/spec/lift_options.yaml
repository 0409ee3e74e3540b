mu: 0.8
time_step: 0.002
exact_solver: true
squeeze_limits: [1.0, 2.0, 2.0, 2.0]
non_backdrivable: true
shake_deg: 10
slip_mm: 5
