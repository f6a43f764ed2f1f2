<?xml version="1.0"?>
<robot name="arm">
  <link name="base">
    <visual>
      <geometry><box size="1 1 1"/><sphere radius="1"/></geometry>
    </visual>
  </link>
</robot>
