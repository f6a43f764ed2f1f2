<?xml version="1.0"?>
<robot name="arm">
  <link name="base">
    <visual>
      <geometry><mesh scale="1 1 1"/></geometry>
    </visual>
  </link>
</robot>
