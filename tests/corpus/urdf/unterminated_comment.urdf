<?xml version="1.0"?>
<robot name="comment">
  <link name="base"/>
  <!-- the tip link is
  <link name="tip"/>
</robot>
