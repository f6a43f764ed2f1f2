<?xml version="1.0"?>
<!--
SCARA pick-and-place arm (RRRP, tutorial Section 1): base column 0.5 m high; joints 1-3
revolute about +z (joint 1 at (0, 0, 0.5), joint 2 0.4 m further along x, joint 3 a
further 0.3 m); joint 4 prismatic along -z, stroke 0 .. 0.2 m.  The tool sits at the
end of the quill, 0.25 m below the arm plane: at rest at (0.7, 0,
0.25) with identity rotation.  Units: metres, radians.
-->
<robot name="scara">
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

  <!-- base frame on the floor, under the joint 1 axis -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.2243333333" ixy="0" ixz="0" iyy="0.2243333333" iyz="0" izz="0.032"/>
    </inertial>
    <visual name="column">
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.5"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <!-- shoulder: about +z through (0, 0, 0.5) -->
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="50.0" velocity="3.0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.0034" ixy="0" ixz="0" iyy="0.0409" iyz="0" izz="0.0425"/>
    </inertial>
    <visual name="link1_bar">
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.1 0.06"/></geometry>
      <material name="blue"/>
    </visual>
    <visual name="link1_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.08"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- elbow: about +z, 0.4 m along link 1 -->
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="30.0" velocity="3.0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.001483333333" ixy="0" ixz="0" iyy="0.01541666667" iyz="0" izz="0.01606666667"/>
    </inertial>
    <visual name="link2_bar">
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.08 0.05"/></geometry>
      <material name="orange"/>
    </visual>
    <visual name="link2_joint">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.07"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- wrist roll: about +z, 0.3 m along link 2 -->
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10.0" velocity="6.0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00035" ixy="0" ixz="0" iyy="0.00035" iyz="0" izz="0.0004"/>
    </inertial>
    <visual name="wrist_housing">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.06"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- quill: prismatic along -z (down) -->
  <joint name="joint4" type="prismatic">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.2" effort="100.0" velocity="0.5"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.002266875" ixy="0" ixz="0" iyy="0.002266875" iyz="0" izz="3.375e-05"/>
    </inertial>
    <visual name="quill">
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.3"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <!-- tool at the lower end of the quill -->
  <joint name="tool_joint" type="fixed">
    <parent link="link4"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <!-- tool frame: the default tip -->
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.6e-06" ixy="0" ixz="0" iyy="1.6e-06" iyz="0" izz="1.6e-06"/>
    </inertial>
    <visual name="tool_marker">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="red"/>
    </visual>
  </link>
</robot>
