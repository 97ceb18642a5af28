<?xml version="1.0"?>
<robot name="two" xmlns:drake="http://drake.mit.edu">
  <link name="base"/>
  <link name="mid"/>
  <link name="tip"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="mid"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1" drake:acceleration="-5"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="mid"/><child link="tip"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>
