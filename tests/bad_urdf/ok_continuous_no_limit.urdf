<?xml version="1.0"?>
<robot name="wheel">
  <link name="base"/>
  <link name="wheel"/>
  <joint name="spin" type="continuous">
    <parent link="base"/>
    <child link="wheel"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
