<?xml version="1.0"?>
<!-- A two-finger parallel-jaw gripper in the same format as the Barrett hand. Palm frame:
     centre of the palm's top face, z = approach. The jaws slide toward each other on
     prismatic joints; each jaw frame has x pointing at the other jaw (inward), z = palm z.
     The right jaw mimics the left one (the coupling is stated only here). Metres. -->
<robot name="parallel_jaw">
  <link name="palm">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="1.025e-4" ixy="0" ixz="0" iyy="5.3e-4" iyz="0" izz="5.525e-4"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.14 0.05 0.04"/></geometry>
    </collision>
  </link>
  <link name="left_jaw">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.875e-5" ixy="0" ixz="0" iyy="1.542e-5" iyz="0" izz="4.17e-6"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.01 0.03 0.06"/></geometry>
    </collision>
  </link>
  <link name="right_jaw">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.875e-5" ixy="0" ixz="0" iyy="1.542e-5" iyz="0" izz="4.17e-6"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.01 0.03 0.06"/></geometry>
    </collision>
  </link>
  <!-- q = 0: jaws open, inner faces 110 mm apart; q = 0.055: faces meet at x = 0. -->
  <joint name="left_jaw_joint" type="prismatic">
    <parent link="palm"/>
    <child link="left_jaw"/>
    <origin xyz="-0.06 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.055" effort="40" velocity="0.1"/>
  </joint>
  <joint name="right_jaw_joint" type="prismatic">
    <parent link="palm"/>
    <child link="right_jaw"/>
    <origin xyz="0.06 0 0" rpy="0 0 3.141592653589793"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.055" effort="40" velocity="0.1"/>
    <mimic joint="left_jaw_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
