<?xml version="1.0"?>
<!--
Planar RRR arm of the tutorial, Sections 2, 5 and 6 (errata.md, "Values to reproduce").
Link frames as in Eq. 5.1: X_1^s is a +90 deg rotation about z (so link 1 points along base +y at
rest), X_2^1 = X_3^2 = 3.5 m along the link x axis, X_t^3 = 2.5 m along the link x axis.
Joint axes at rest at (0, 0), (0, 3.5), (0, 7); tool at rest
T_base_tool(0) = [[0,-1,0,0],[1,0,0,9.5],[0,0,1,0],[0,0,0,1]] (tool x axis along base +y).
Units: metres, radians.
-->
<robot name="planar_3r">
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
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.0375" ixy="0" ixz="0" iyy="0.0375" iyz="0" izz="0.06"/>
    </inertial>
    <visual name="base">
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><box size="0.6 0.6 0.3"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="1.75 0 0" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.04573333333" ixy="0" ixz="0" iyy="3.595783333" iyz="0" izz="3.595783333"/>
    </inertial>
    <visual name="link1_bar">
      <origin xyz="1.75 0 0" rpy="0 0 0"/>
      <geometry><box size="3.5 0.28 0.28"/></geometry>
      <material name="blue"/>
    </visual>
    <visual name="link1_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.21" length="0.42"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="3.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="1.75 0 0" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.04573333333" ixy="0" ixz="0" iyy="3.595783333" iyz="0" izz="3.595783333"/>
    </inertial>
    <visual name="link2_bar">
      <origin xyz="1.75 0 0" rpy="0 0 0"/>
      <geometry><box size="3.5 0.28 0.28"/></geometry>
      <material name="orange"/>
    </visual>
    <visual name="link2_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.21" length="0.42"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="3.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="1.25 0 0" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.01666666667" ixy="0" ixz="0" iyy="1.310416667" iyz="0" izz="1.310416667"/>
    </inertial>
    <visual name="link3_bar">
      <origin xyz="1.25 0 0" rpy="0 0 0"/>
      <geometry><box size="2.5 0.2 0.2"/></geometry>
      <material name="blue"/>
    </visual>
    <visual name="link3_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.15" length="0.3"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="2.5 0 0" rpy="0 0 0"/>
  </joint>
  <!-- tool frame: the default tip -->
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="6.25e-05" ixy="0" ixz="0" iyy="6.25e-05" iyz="0" izz="6.25e-05"/>
    </inertial>
    <visual name="tool_marker">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.125"/></geometry>
      <material name="red"/>
    </visual>
  </link>
</robot>
