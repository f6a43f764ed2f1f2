<?xml version="1.0"?>
<!--
A floating joint at the root (world -> base): a floating base is no part of the chain, which starts
at "base" by default.  Units: metres, radians.
-->
<robot name="floating_root">
  <link name="world"/>
  <joint name="float" type="floating">
    <parent link="world"/><child link="base"/>
    <origin xyz="0.5 0 0.3" rpy="0 0 0.4"/>
  </joint>
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <link name="l1"/>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="tool"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <link name="tool"/>
</robot>
