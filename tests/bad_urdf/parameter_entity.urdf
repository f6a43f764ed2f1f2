<?xml version="1.0"?>
<!DOCTYPE robot [
  <!ENTITY % remote SYSTEM "http://127.0.0.1:9/evil.dtd">
  %remote;
]>
<robot name="arm">
  <link name="base"/>
</robot>
