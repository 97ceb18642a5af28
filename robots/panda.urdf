<?xml version="1.0"?>
<!--
  Franka Emika Panda: kinematic description written for ppfc (kinematics only: no
  meshes, no inertias, no collision geometry).

  Source of the numbers: Franka Emika's published robot and interface specifications
  ("Control parameters documentation", https://frankaemika.github.io/docs/control_parameters.html):
  the modified Denavit-Hartenberg (Craig) table and the joint position and velocity limits.

    joint   a [m]     d [m]   alpha [rad]
    1       0         0.333    0
    2       0         0        -pi/2
    3       0         0.316    pi/2
    4       0.0825    0        pi/2
    5      -0.0825    0.384   -pi/2
    6       0         0        pi/2
    7       0.088     0        pi/2
    flange  0         0.107    0

  Craig convention: T_i = RotX(alpha_i) TransX(a_i) RotZ(theta_i) TransZ(d_i). Since
  RotZ(theta) and TransZ(d) commute, joint i has the fixed origin
    xyz = (a_i, -d_i sin(alpha_i), d_i cos(alpha_i)),  rpy = (alpha_i, 0, 0)
  followed by a rotation theta_i = q_i about its local z axis. The flange (panda_link8)
  is a fixed joint 0.107 m along the z axis of panda_link7.

  Joint acceleration limits (15, 7.5, 10, 12.5, 15, 20, 20 rad/s^2) are not URDF data;
  they are ppfc::kinematics::kPandaAccelerationLimits in ppfc/kinematics/panda.hpp.
  The effort limits (87 N m for joints 1-4, 12 N m for joints 5-7) are Franka's
  published joint torque limits; ppfc does not use them.
-->
<robot name="panda">
  <link name="panda_link0"/>
  <link name="panda_link1"/>
  <link name="panda_link2"/>
  <link name="panda_link3"/>
  <link name="panda_link4"/>
  <link name="panda_link5"/>
  <link name="panda_link6"/>
  <link name="panda_link7"/>
  <link name="panda_link8"/>

  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>

  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.1750" effort="87"/>
  </joint>

  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>

  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.1750" effort="87"/>
  </joint>

  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>

  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.6100" effort="12"/>
  </joint>

  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>

  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
</robot>
