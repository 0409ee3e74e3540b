# Grasp-stability dataset (paper Sec. 5.1): `tactigrasp dataset generate --spec THIS --out FILE.sqlite`.
# 17 families x 18 objects = 306 objects, 100 accepted grasps each = 30,600 grasps.
seed: 1
families: all
objects_per_family: 18
grasps_per_object: 100
max_attempts_per_object: 400
min_pads: 2                 # Sec. 5.1.1: grasps with fewer pads in contact are rejected
sampling:
  elevation_deg: [-60, 90]  # direction from the object's centre to the palm
  roll_deg: [-180, 180]
  spread_deg: [0, 180]
  aim_offset: 0.035         # the approach aims at the centre of mass +- this (each axis)
quality:                    # labels, Eq. 9: stable iff epsilon > 0.07 and volume > 0.1
  mu: 1.0
  gws: l1
  epsilon_threshold: 0.07
  volume_threshold: 0.1
tactile:
  force_model: joint_torque
  grid: 10
