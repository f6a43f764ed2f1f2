<?xml version="1.0"?>
<robot name="arm">
  <link name="base">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </visual>
  </link>
</robot>
