<?xml version="1.0"?>
<!DOCTYPE robot [
  <!ENTITY xxe SYSTEM "file:///etc/passwd">
]>
<robot name="arm">
  <link name="&xxe;"/>
</robot>
