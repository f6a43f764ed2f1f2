<?xml version="1.0"?>
<!--
A chain with a prismatic and a mimic joint, and links off the chain that move with it (interactive pages).
  chain base_link → tool:
    j1 (revolute z, [-1, 1]) -> j2 (revolute y, mimics j1: -0.5 q1 + 0.2) -> j3 (prismatic x, [0.05, 0.2])
    -> j4 (continuous y) -> tool_joint (fixed) -> tool
  variables q = (j1, j3, j4); 0 is outside j3's limits, so the default configuration clips it to 0.05.
  off the chain:
    from l4: finger_a_joint (prismatic y, mimics j3: 0.5 q3 + 0.01) -> finger_a     (moves with q3)
             finger_b_joint (prismatic y, mimics j3: -0.5 q3 - 0.01) -> finger_b       (moves with q3)
    from l1: sensor_joint (fixed, tilted) -> sensor                                  (rigid on l1)
             flap_joint (revolute x, [-0.5, 1], no mimic) -> flap                   (held at 0)
Every link has a visual.  Units: metres, radians.
-->
<robot name="mimic_gripper">
  <material name="grey"><color rgba="0.6 0.6 0.62 1"/></material>
  <material name="orange"><color rgba="0.9 0.5 0.1 1"/></material>
  <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0 0 0.025"/><geometry><box size="0.2 0.2 0.05"/></geometry><material name="grey"/></visual>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="l1">
    <visual><origin xyz="0 0 0.1"/><geometry><box size="0.05 0.05 0.2"/></geometry><material name="orange"/></visual>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="-0.5" offset="0.2"/>
  </joint>
  <link name="l2">
    <visual><origin xyz="0.05 0 0.05"/><geometry><box size="0.1 0.04 0.1"/></geometry><material name="blue"/></visual>
  </link>
  <joint name="j3" type="prismatic">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.1 0 0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.05" upper="0.2" effort="1" velocity="1"/>
  </joint>
  <link name="l3">
    <visual><origin xyz="-0.05 0 0"/><geometry><box size="0.15 0.03 0.03"/></geometry><material name="orange"/></visual>
  </link>
  <joint name="j4" type="continuous">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l4">
    <visual><origin xyz="0.02 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.02" length="0.04"/></geometry><material name="blue"/></visual>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="l4"/><child link="tool"/>
    <origin xyz="0.08 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <visual><geometry><sphere radius="0.008"/></geometry><material name="orange"/></visual>
  </link>
  <joint name="finger_a_joint" type="prismatic">
    <parent link="l4"/><child link="finger_a"/>
    <origin xyz="0.05 0.01 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.2" effort="1" velocity="1"/>
    <mimic joint="j3" multiplier="0.5" offset="0.01"/>
  </joint>
  <link name="finger_a">
    <visual><origin xyz="0.015 0 0"/><geometry><box size="0.03 0.01 0.02"/></geometry><material name="grey"/></visual>
  </link>
  <joint name="finger_b_joint" type="prismatic">
    <parent link="l4"/><child link="finger_b"/>
    <origin xyz="0.05 -0.01 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="0" effort="1" velocity="1"/>
    <mimic joint="j3" multiplier="-0.5" offset="-0.01"/>
  </joint>
  <link name="finger_b">
    <visual><origin xyz="0.015 0 0"/><geometry><box size="0.03 0.01 0.02"/></geometry><material name="grey"/></visual>
  </link>
  <joint name="sensor_joint" type="fixed">
    <parent link="l1"/><child link="sensor"/>
    <origin xyz="0.04 0 0.15" rpy="0.3 -0.2 0.5"/>
  </joint>
  <link name="sensor">
    <visual><geometry><box size="0.03 0.02 0.01"/></geometry><material name="blue"/></visual>
  </link>
  <joint name="flap_joint" type="revolute">
    <parent link="l1"/><child link="flap"/>
    <origin xyz="-0.04 0 0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="flap">
    <visual><origin xyz="-0.01 0 0.02"/><geometry><box size="0.01 0.04 0.04"/></geometry><material name="grey"/></visual>
  </link>
</robot>
