<?xml version="1.0"?>
<robot name="puck">
  <link name="ground"/>
  <link name="puck"/>
  <joint name="slide" type="planar">
    <parent link="ground"/>
    <child link="puck"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
