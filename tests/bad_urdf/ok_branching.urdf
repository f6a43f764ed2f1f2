<?xml version="1.0"?>
<robot name="torso">
  <link name="torso"/>
  <link name="head"/>
  <link name="l_arm"/>
  <link name="l_hand"/>
  <link name="r_arm"/>
  <joint name="neck" type="revolute">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
  </joint>
  <joint name="l_shoulder" type="revolute">
    <parent link="torso"/>
    <child link="l_arm"/>
    <origin xyz="0 0.2 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
  </joint>
  <joint name="l_wrist" type="fixed">
    <parent link="l_arm"/>
    <child link="l_hand"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <joint name="r_shoulder" type="continuous">
    <parent link="torso"/>
    <child link="r_arm"/>
    <origin xyz="0 -0.2 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
