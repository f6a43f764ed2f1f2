<?xml version="1.0"?>
<robot name="arm">
  <link name="base">
    <collision>
      <geometry><box size="0.1 0.1"/></geometry>
    </collision>
  </link>
</robot>
