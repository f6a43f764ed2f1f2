<?xml version="1.0"?>
<!--
PhantomX Pincher arm of the tutorial, Section 10.5 (errata.md gives it in cm; this file is in metres).
Base frame S (base_link) at the intersection of the joint 1 and joint 2 axes.  At rest:
joint 1 about z through the origin, joint 2 about x through the origin, joint 3 about x through
(0, 0, 0.105), joint 4 about x through (0, 0, 0.21); tool at (0, 0, 0.275) with identity rotation.
Positive angles of joints 2-4 lean the arm backwards (towards -y).
Joints 1-4 are Dynamixel AX-12 servos: +-150 deg, 1.5 N m, 6.17 rad/s.
The gripper (joint5, and joint6 mimicking it) branches off link4 and is not on the chain to tool.
Units: metres, radians.
-->
<robot name="pincher">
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

  <!-- base frame S: intersection of the joint 1 and joint 2 axes -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0002166666667" ixy="0" ixz="0" iyy="0.0002166666667" iyz="0" izz="0.0004166666667"/>
    </inertial>
    <visual name="base_plate">
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.02"/></geometry>
      <material name="grey"/>
    </visual>
    <visual name="base_servo">
      <origin xyz="0 0 -0.035" rpy="0 0 0"/>
      <geometry><box size="0.035 0.05 0.025"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- joint 1: about z through the origin -->
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="1.5" velocity="6.17"/>
  </joint>
  <!-- turntable carrying the joint 2 servo -->
  <link name="link1">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="9.739583333e-06" ixy="0" ixz="0" iyy="1.558333333e-05" iyz="0" izz="1.707291667e-05"/>
    </inertial>
    <visual name="shoulder_servo">
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.05 0.035 0.03"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- joint 2: about x through the origin -->
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="1.5" velocity="6.17"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.0525" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="7.145833333e-05" ixy="0" ixz="0" iyy="6.664583333e-05" iyz="0" izz="9.479166667e-06"/>
    </inertial>
    <visual name="link2_bar">
      <origin xyz="0 0 0.0525" rpy="0 0 0"/>
      <geometry><box size="0.02 0.035 0.105"/></geometry>
      <material name="blue"/>
    </visual>
    <visual name="link2_axis">
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.012" length="0.05"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- joint 3: about x through (0, 0, 0.105) at rest -->
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.105" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="1.5" velocity="6.17"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.0525" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="7.145833333e-05" ixy="0" ixz="0" iyy="6.664583333e-05" iyz="0" izz="9.479166667e-06"/>
    </inertial>
    <visual name="link3_bar">
      <origin xyz="0 0 0.0525" rpy="0 0 0"/>
      <geometry><box size="0.02 0.035 0.105"/></geometry>
      <material name="orange"/>
    </visual>
    <visual name="link3_axis">
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.012" length="0.05"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- joint 4: about x through (0, 0, 0.210) at rest -->
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0.105" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="1.5" velocity="6.17"/>
  </joint>
  <!-- wrist and gripper body -->
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.25e-05" ixy="0" ixz="0" iyy="1.4125e-05" iyz="0" izz="1.0625e-05"/>
    </inertial>
    <visual name="wrist_servo">
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.035 0.03 0.04"/></geometry>
      <material name="blue"/>
    </visual>
    <visual name="link4_axis">
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.012" length="0.05"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- tool 6.5 cm above joint 4: (0, 0, 0.275) at rest, identity rotation -->
  <joint name="tool_joint" type="fixed">
    <parent link="link4"/>
    <child link="tool"/>
    <origin xyz="0 0 0.065" rpy="0 0 0"/>
  </joint>
  <!-- tool frame: the default tip -->
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.44e-07" ixy="0" ixz="0" iyy="1.44e-07" iyz="0" izz="1.44e-07"/>
    </inertial>
    <visual name="tool_marker">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.006"/></geometry>
      <material name="red"/>
    </visual>
  </link>
  <!-- gripper finger (opens along +x) -->
  <joint name="joint5" type="prismatic">
    <parent link="link4"/>
    <child link="finger_left"/>
    <origin xyz="0.004 0 0.04" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.0" upper="0.015" effort="10.0" velocity="0.05"/>
  </joint>
  <link name="finger_left">
    <inertial>
      <origin xyz="0.002 0 0.015" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.083333333e-06" ixy="0" ixz="0" iyy="7.633333333e-07" iyz="0" izz="3.466666667e-07"/>
    </inertial>
    <visual name="finger_left_pad">
      <origin xyz="0.002 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.004 0.02 0.03"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <!-- second finger, mirrors joint5 (opens along -x) -->
  <joint name="joint6" type="prismatic">
    <parent link="link4"/>
    <child link="finger_right"/>
    <origin xyz="-0.004 0 0.04" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0.0" upper="0.015" effort="10.0" velocity="0.05"/>
    <mimic joint="joint5" multiplier="1" offset="0"/>
  </joint>
  <link name="finger_right">
    <inertial>
      <origin xyz="-0.002 0 0.015" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.083333333e-06" ixy="0" ixz="0" iyy="7.633333333e-07" iyz="0" izz="3.466666667e-07"/>
    </inertial>
    <visual name="finger_right_pad">
      <origin xyz="-0.002 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.004 0.02 0.03"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
</robot>
