<?xml version="1.0"?>
<!DOCTYPE robot>
<robot name="lonely">
  <link name="base"/>
</robot>
