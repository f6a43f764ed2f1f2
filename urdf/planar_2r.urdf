<?xml version="1.0"?>
<!--
Planar 2R arm of the tutorial, Section 8.1, Eq. 8.1: two equal links l1 = l2 = 1.0 m.
Joints revolute about +z; at rest link 1 lies along base +x, joint 2 at (1, 0), tool at (2, 0).
The tool frame is aligned with link 2 (identity rotation at rest).  Units: metres, radians.
-->
<robot name="planar_2r">
  <material name="grey">
    <color rgba="0.6 0.6 0.6 1"/>
  </material>
  <material name="dark">
    <color rgba="0.2 0.2 0.2 1"/>
  </material>
  <material name="blue">
    <color rgba="0.2 0.4 0.8 1"/>
  </material>
  <material name="orange">
    <color rgba="0.9 0.5 0.1 1"/>
  </material>
  <material name="red">
    <color rgba="0.8 0.1 0.1 1"/>
  </material>

  <!-- base frame S -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 -0.0375" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00234375" ixy="0" ixz="0" iyy="0.00234375" iyz="0" izz="0.00375"/>
    </inertial>
    <visual name="base">
      <origin xyz="0 0 -0.0375" rpy="0 0 0"/>
      <geometry><box size="0.15 0.15 0.075"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001066666667" ixy="0" ixz="0" iyy="0.08386666667" iyz="0" izz="0.08386666667"/>
    </inertial>
    <visual name="link1_bar">
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.08 0.08"/></geometry>
      <material name="blue"/>
    </visual>
    <visual name="link1_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001066666667" ixy="0" ixz="0" iyy="0.08386666667" iyz="0" izz="0.08386666667"/>
    </inertial>
    <visual name="link2_bar">
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.08 0.08"/></geometry>
      <material name="orange"/>
    </visual>
    <visual name="link2_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
  <!-- tool frame: the default tip -->
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <visual name="tool_marker">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="red"/>
    </visual>
  </link>
</robot>
