<?xml version="1.0"?>
<robot name="arm">
  <material name="grey"><color rgba="0.5 nan 0.5 1"/></material>
  <link name="base"/>
</robot>
