<?xml version="1.0"?>
<robot name="arm">
  <link name="base">
    <visual>
      <origin xyz="nan 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.1"/></geometry>
    </visual>
  </link>
</robot>
