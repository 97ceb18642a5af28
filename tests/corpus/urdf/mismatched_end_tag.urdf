<?xml version="1.0"?>
<robot name="mismatch">
  <link name="base"></joint>
  <link name="tip"/>
</robot>
