<?xml version="1.0"?>
<!--
Highly redundant planar arm of the tutorial, Section 9, Figure 9.1: ten revolute joints about +z,
ten links of 0.5 m lying along base +x at rest (joint j at ((j-1) * 0.5, 0)), tool at (5, 0) with
identity rotation at rest.  Units: metres, radians.
-->
<robot name="planar_redundant">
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
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001333333333" ixy="0" ixz="0" iyy="0.01048333333" iyz="0" izz="0.01048333333"/>
    </inertial>
    <visual name="link1_bar">
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.04 0.04"/></geometry>
      <material name="blue"/>
    </visual>
    <visual name="link1_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001333333333" ixy="0" ixz="0" iyy="0.01048333333" iyz="0" izz="0.01048333333"/>
    </inertial>
    <visual name="link2_bar">
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.04 0.04"/></geometry>
      <material name="orange"/>
    </visual>
    <visual name="link2_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001333333333" ixy="0" ixz="0" iyy="0.01048333333" iyz="0" izz="0.01048333333"/>
    </inertial>
    <visual name="link3_bar">
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.04 0.04"/></geometry>
      <material name="blue"/>
    </visual>
    <visual name="link3_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001333333333" ixy="0" ixz="0" iyy="0.01048333333" iyz="0" izz="0.01048333333"/>
    </inertial>
    <visual name="link4_bar">
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.04 0.04"/></geometry>
      <material name="orange"/>
    </visual>
    <visual name="link4_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001333333333" ixy="0" ixz="0" iyy="0.01048333333" iyz="0" izz="0.01048333333"/>
    </inertial>
    <visual name="link5_bar">
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.04 0.04"/></geometry>
      <material name="blue"/>
    </visual>
    <visual name="link5_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001333333333" ixy="0" ixz="0" iyy="0.01048333333" iyz="0" izz="0.01048333333"/>
    </inertial>
    <visual name="link6_bar">
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.04 0.04"/></geometry>
      <material name="orange"/>
    </visual>
    <visual name="link6_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001333333333" ixy="0" ixz="0" iyy="0.01048333333" iyz="0" izz="0.01048333333"/>
    </inertial>
    <visual name="link7_bar">
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.04 0.04"/></geometry>
      <material name="blue"/>
    </visual>
    <visual name="link7_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint8" type="revolute">
    <parent link="link7"/>
    <child link="link8"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link8">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001333333333" ixy="0" ixz="0" iyy="0.01048333333" iyz="0" izz="0.01048333333"/>
    </inertial>
    <visual name="link8_bar">
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.04 0.04"/></geometry>
      <material name="orange"/>
    </visual>
    <visual name="link8_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint9" type="revolute">
    <parent link="link8"/>
    <child link="link9"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link9">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001333333333" ixy="0" ixz="0" iyy="0.01048333333" iyz="0" izz="0.01048333333"/>
    </inertial>
    <visual name="link9_bar">
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.04 0.04"/></geometry>
      <material name="blue"/>
    </visual>
    <visual name="link9_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint10" type="revolute">
    <parent link="link9"/>
    <child link="link10"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="link10">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001333333333" ixy="0" ixz="0" iyy="0.01048333333" iyz="0" izz="0.01048333333"/>
    </inertial>
    <visual name="link10_bar">
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.04 0.04"/></geometry>
      <material name="orange"/>
    </visual>
    <visual name="link10_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link10"/>
    <child link="tool"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
  </joint>
  <!-- tool frame: the default tip -->
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="2.5e-06" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="2.5e-06"/>
    </inertial>
    <visual name="tool_marker">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="red"/>
    </visual>
  </link>
</robot>
