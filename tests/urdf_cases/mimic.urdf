<?xml version="1.0"?>
<!--
Mimic joints with multipliers and offsets, a tree with three leaves and a gripper to lock.
  j1 (revolute z, leader) -> j2 (revolute y, mimics j1: -0.5 q1 + 0.2) -> j3 (prismatic x, leader)
  -> j4 (prismatic z, mimics j3: 2 q3 + 0.01) -> tool_joint (fixed) -> tool
  from l1: finger_a_joint (revolute x, leader, off the tool path) -> finger_a
           finger_b_joint (revolute x, mimics finger_a_joint: 1.5 q - 0.1) -> finger_b
Leaves: tool, finger_a, finger_b.  Units: metres, radians.
-->
<robot name="mimic">
  <link name="base_link"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="l1"/>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="-0.5" offset="0.2"/>
  </joint>
  <link name="l2"/>
  <joint name="j3" type="prismatic">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.1 0 0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" effort="1" velocity="1"/>
  </joint>
  <link name="l3"/>
  <joint name="j4" type="prismatic">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/>
    <mimic joint="j3" multiplier="2" offset="0.01"/>
  </joint>
  <link name="l4"/>
  <joint name="tool_joint" type="fixed">
    <parent link="l4"/><child link="tool"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
  <joint name="finger_a_joint" type="revolute">
    <parent link="l1"/><child link="finger_a"/>
    <origin xyz="0.05 0 0.05" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <link name="finger_a"/>
  <joint name="finger_b_joint" type="revolute">
    <parent link="l1"/><child link="finger_b"/>
    <origin xyz="-0.05 0 0.05" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.65" effort="1" velocity="1"/>
    <mimic joint="finger_a_joint" multiplier="1.5" offset="-0.1"/>
  </joint>
  <link name="finger_b"/>
</robot>
