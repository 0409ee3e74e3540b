<?xml version="1.0"?>
<!-- Barrett BH8-280, after GraspIt!'s model (see ../../../docs/formats.md, "Hand directory").
     Frames: palm at the centre of the palm surface, z = approach (out of the palm), the
     palm body below z = 0, F1/F2 on +y (F1 at +x), thumb F3 on -y. Every finger link:
     x along the finger, y toward the palmar side, z along the flexion axis, origin on its
     joint axis. Flexion joints rotate about +z and close toward the palm normal.
     Coupling is stated only here: F2's spread mimics F1's with the opposite axis, and each
     distal joint mimics its proximal joint: distal = dof / 3 + 42.46 deg (0.7410668 rad).
     Lengths in metres. -->
<robot name="barrett_bh8_280">
  <link name="palm">
    <inertial>
      <origin xyz="0 0 -0.03935" rpy="0 0 0"/>
      <mass value="0.506"/>
      <inertia ixx="0.0005117" ixy="0" ixz="0" iyy="0.0005117" iyz="0" izz="0.000501"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.03935" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0445" length="0.0787"/></geometry>
    </collision>
  </link>
  <link name="f1_knuckle">
    <inertial>
      <origin xyz="0.046 -0.004 0" rpy="0 0 0"/>
      <mass value="0.141"/>
      <inertia ixx="1.914e-05" ixy="0" ixz="0" iyy="1.914e-05" iyz="0" izz="2.406e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.046 -0.004 0" rpy="0 0 0"/>
      <geometry><box size="0.032 0.032 0.0246"/></geometry>
    </collision>
  </link>
  <link name="f1_proximal">
    <inertial>
      <origin xyz="0.0355 0.00025 0" rpy="0 0 0"/>
      <mass value="0.0621"/>
      <inertia ixx="5.647e-06" ixy="0" ixz="0" iyy="3.624e-05" iyz="0" izz="3.732e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.0355 0.00025 0" rpy="0 0 0"/>
      <geometry><box size="0.081 0.0255 0.021"/></geometry>
    </collision>
  </link>
  <link name="f1_distal">
    <inertial>
      <origin xyz="0.0248 0.00075 0" rpy="0 0 0"/>
      <mass value="0.0414"/>
      <inertia ixx="3.275e-06" ixy="0" ixz="0" iyy="1.801e-05" iyz="0" izz="1.764e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.019625 0.00075 0" rpy="0 0 0"/>
      <geometry><box size="0.05825 0.0205 0.023"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.04875 0.00075 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01025" length="0.023"/></geometry>
    </collision>
  </link>
  <link name="f2_knuckle">
    <inertial>
      <origin xyz="0.046 -0.004 0" rpy="0 0 0"/>
      <mass value="0.141"/>
      <inertia ixx="1.914e-05" ixy="0" ixz="0" iyy="1.914e-05" iyz="0" izz="2.406e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.046 -0.004 0" rpy="0 0 0"/>
      <geometry><box size="0.032 0.032 0.0246"/></geometry>
    </collision>
  </link>
  <link name="f2_proximal">
    <inertial>
      <origin xyz="0.0355 0.00025 0" rpy="0 0 0"/>
      <mass value="0.0621"/>
      <inertia ixx="5.647e-06" ixy="0" ixz="0" iyy="3.624e-05" iyz="0" izz="3.732e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.0355 0.00025 0" rpy="0 0 0"/>
      <geometry><box size="0.081 0.0255 0.021"/></geometry>
    </collision>
  </link>
  <link name="f2_distal">
    <inertial>
      <origin xyz="0.0248 0.00075 0" rpy="0 0 0"/>
      <mass value="0.0414"/>
      <inertia ixx="3.275e-06" ixy="0" ixz="0" iyy="1.801e-05" iyz="0" izz="1.764e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.019625 0.00075 0" rpy="0 0 0"/>
      <geometry><box size="0.05825 0.0205 0.023"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.04875 0.00075 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01025" length="0.023"/></geometry>
    </collision>
  </link>
  <link name="f3_proximal">
    <inertial>
      <origin xyz="0.0355 0.00025 0" rpy="0 0 0"/>
      <mass value="0.0621"/>
      <inertia ixx="5.647e-06" ixy="0" ixz="0" iyy="3.624e-05" iyz="0" izz="3.732e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.0355 0.00025 0" rpy="0 0 0"/>
      <geometry><box size="0.081 0.0255 0.021"/></geometry>
    </collision>
  </link>
  <link name="f3_distal">
    <inertial>
      <origin xyz="0.0248 0.00075 0" rpy="0 0 0"/>
      <mass value="0.0414"/>
      <inertia ixx="3.275e-06" ixy="0" ixz="0" iyy="1.801e-05" iyz="0" izz="1.764e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.019625 0.00075 0" rpy="0 0 0"/>
      <geometry><box size="0.05825 0.0205 0.023"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.04875 0.00075 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01025" length="0.023"/></geometry>
    </collision>
  </link>
  <!-- spread: knuckle frame x along the finger (palm +y at spread 0), y = palm z -->
  <joint name="f1_spread_joint" type="revolute">
    <parent link="palm"/>
    <child link="f1_knuckle"/>
    <origin xyz="0.025 0 -0.00332" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="3.141592653589793" effort="5" velocity="2"/>
  </joint>
  <joint name="f2_spread_joint" type="revolute">
    <parent link="palm"/>
    <child link="f2_knuckle"/>
    <origin xyz="-0.025 0 -0.00332" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="3.141592653589793" effort="5" velocity="2"/>
    <mimic joint="f1_spread_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="f1_proximal_joint" type="revolute">
    <parent link="f1_knuckle"/>
    <child link="f1_proximal"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.4435" effort="5" velocity="2"/>
  </joint>
  <joint name="f1_distal_joint" type="revolute">
    <parent link="f1_proximal"/>
    <child link="f1_distal"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.7410668" upper="1.5555668" effort="5" velocity="2"/>
    <mimic joint="f1_proximal_joint" multiplier="0.3333333" offset="0.7410668"/>
  </joint>
  <joint name="f2_proximal_joint" type="revolute">
    <parent link="f2_knuckle"/>
    <child link="f2_proximal"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.4435" effort="5" velocity="2"/>
  </joint>
  <joint name="f2_distal_joint" type="revolute">
    <parent link="f2_proximal"/>
    <child link="f2_distal"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.7410668" upper="1.5555668" effort="5" velocity="2"/>
    <mimic joint="f2_proximal_joint" multiplier="0.3333333" offset="0.7410668"/>
  </joint>
  <!-- the thumb has no spread: its flexion axis is fixed at (0, -50) mm, pointing -y -->
  <joint name="f3_proximal_joint" type="revolute">
    <parent link="palm"/>
    <child link="f3_proximal"/>
    <origin xyz="0 -0.05 -0.00305" rpy="1.5707963267948966 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.4435" effort="5" velocity="2"/>
  </joint>
  <joint name="f3_distal_joint" type="revolute">
    <parent link="f3_proximal"/>
    <child link="f3_distal"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.7410668" upper="1.5555668" effort="5" velocity="2"/>
    <mimic joint="f3_proximal_joint" multiplier="0.3333333" offset="0.7410668"/>
  </joint>
</robot>
