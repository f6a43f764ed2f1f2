<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
</robot>
<robot name="second">
  <link name="x"/>
</robot>
