<?xml version="1.0"?>
<!DOCTYPE robot SYSTEM "file:///etc/passwd">
<robot name="arm">
  <link name="base"/>
</robot>
